/* One photon's life: where it starts, its wavelength, its walk through a convex caster.
 *
 * The estimator: a photon carries the mean photon's luminous flux Φ_in / N times
 *     S(λ) cmf(λ) / (p(λ) ∫ S ȳ dλ)
 * (its colour; the expectation over λ ~ p of the ȳ part is 1), times the fraction of it that
 * survives absorption. Reflection versus transmission is a random choice with the Fresnel
 * probabilities, so the flux it carries needs no further weight (an unbiased "analogue" walk). */
#include <math.h>
#include <stdlib.h>

#include "mc/mc_internal.h"

/* ---- random numbers -------------------------------------------------------------------- */

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

void mc_rng_seed(mc_rng *r, uint64_t seed, uint64_t stream)
{
    /* Hash the seed, then offset by the stream with a second odd constant, so that
     * (seed, stream) pairs do not collide the way seed + stream would. */
    uint64_t x = seed;
    uint64_t base = splitmix64(&x);
    x = base ^ (stream * 0xD1B54A32D192ED03ULL + 0x8CB92BA72F3D8DD7ULL);
    for (int i = 0; i < 4; i++)
        r->s[i] = splitmix64(&x);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static uint64_t xoshiro_next(mc_rng *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double mc_rng_uniform(mc_rng *r) { return (double)(xoshiro_next(r) >> 11) * 0x1.0p-53; }

/* Smallest i in [0, n) with cdf[i] > u, for a non-decreasing cdf ending at 1 > u. */
static int search_cdf(const double *cdf, int n, double u)
{
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (cdf[mid] > u)
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

/* ---- absorption ------------------------------------------------------------------------ */

static bool channel_kappas(const scene_material *m, double k[3])
{
    return optics_attenuation_channels(m->attenuation_color, m->attenuation_distance, k);
}

double mc_attenuation_coefficient(const scene_material *m, double lambda_nm)
{
    double k[3];
    return channel_kappas(m, k) ? optics_attenuation_coefficient(k, lambda_nm) : 0.0;
}

/* ---- wavelengths ----------------------------------------------------------------------- */

/* Simpson's rule on [a, b] of S·g: exact, as S and the colour matching functions are both
 * linear on each 5 nm cell and the 1 nm bins never straddle a cell. which: 0..2 one of
 * x̄ ȳ z̄, 3 their sum. */
static double bin_integral(optics_spectrum s, double a, double b, int which)
{
    double x[3] = {a, 0.5 * (a + b), b}, wt[3] = {1.0, 4.0, 1.0}, sum = 0.0;
    for (int k = 0; k < 3; k++) {
        double cmf[3];
        optics_cmf(x[k], cmf);
        double g = which < 3 ? cmf[which] : cmf[0] + cmf[1] + cmf[2];
        sum += wt[k] * optics_spectrum_power(s, x[k]) * g;
    }
    return sum * (b - a) / 6.0;
}

/* The photon's colour at λ per unit of the mean photon's luminous flux. */
static void unit_colour(const mc_world *w, double lambda, double density, double xyz[3])
{
    optics_cmf(lambda, xyz);
    if (w->lambda_fixed > 0.0) {
        double y = xyz[1];
        for (int c = 0; c < 3; c++)
            xyz[c] /= y;
        return;
    }
    double f = optics_spectrum_power(w->spectrum, lambda) / (density * w->luminous_norm);
    for (int c = 0; c < 3; c++)
        xyz[c] *= f;
}

static void init_wavelengths(mc_world *w)
{
    double total = 0.0, y_total = 0.0;
    w->bin_cdf[0] = 0.0;
    for (int i = 0; i < MC_LAMBDA_BINS; i++) {
        double a = OPTICS_LAMBDA_MIN_NM + i, b = a + 1.0;
        total += bin_integral(w->spectrum, a, b, 3);
        y_total += bin_integral(w->spectrum, a, b, 1);
        w->bin_cdf[i + 1] = total;
    }
    for (int i = 1; i < MC_LAMBDA_BINS; i++)
        w->bin_cdf[i] /= total;
    w->bin_cdf[MC_LAMBDA_BINS] = 1.0;
    w->luminous_norm = y_total;
    /* The mass actually sampled, so the estimator's pdf is the sampler's to the last bit. */
    double bound = 0.0;
    for (int i = 0; i < MC_LAMBDA_BINS; i++) {
        w->bin_mass[i] = w->bin_cdf[i + 1] - w->bin_cdf[i];
        for (int k = 0; k < 3 && w->bin_mass[i] > 0.0; k++) {
            double xyz[3];
            unit_colour(w, OPTICS_LAMBDA_MIN_NM + i + 0.5 * k, w->bin_mass[i], xyz);
            bound = fmax(bound, fmax(fabs(xyz[0]), fmax(fabs(xyz[1]), fabs(xyz[2]))));
        }
    }
    w->xyz_bound = 2.0 * bound; /* the ends of a bin may exceed its sampled points a little */
}

static double sample_wavelength(const mc_world *w, mc_rng *rng, double xyz[3])
{
    if (w->lambda_fixed > 0.0) {
        unit_colour(w, w->lambda_fixed, 1.0, xyz);
        return w->lambda_fixed;
    }
    int i = search_cdf(w->bin_cdf + 1, MC_LAMBDA_BINS, mc_rng_uniform(rng));
    double lambda = OPTICS_LAMBDA_MIN_NM + i + mc_rng_uniform(rng);
    unit_colour(w, lambda, w->bin_mass[i], xyz);
    return lambda;
}

/* ---- the world ------------------------------------------------------------------------- */

static cx_status add_face_emitters(mc_world *w, int c, int f, int *cap, cx_diag *d)
{
    const scene_polyhedron *p = &w->scene->casters[c].poly;
    vec3 n = p->face_planes[f].normal;
    double cos_l = -vec3_dot(n, w->light);
    if (!(cos_l > 0.0))
        return CX_OK;
    const int *idx = p->face_vertices + p->face_first[f];
    vec3 a = p->vertices[idx[0]];
    for (int k = 1; k + 1 < p->face_vertex_count[f]; k++) {
        vec3 ab = vec3_sub(p->vertices[idx[k]], a), ac = vec3_sub(p->vertices[idx[k + 1]], a);
        double area = 0.5 * vec3_length(vec3_cross(ab, ac)) * cos_l;
        if (!(area > 0.0))
            continue;
        if (w->emitter_count == *cap) {
            int nc = *cap ? 2 * *cap : 64;
            mc_emitter *e = realloc(w->emitters, sizeof *e * (size_t)nc);
            double *cdf = realloc(w->emitter_cdf, sizeof *cdf * (size_t)nc);
            if (e)
                w->emitters = e;
            if (cdf)
                w->emitter_cdf = cdf;
            if (!e || !cdf)
                return diag_fail(d, CX_RUNTIME, "mc: out of memory");
            *cap = nc;
        }
        w->emitters[w->emitter_count] = (mc_emitter){c, f, a, ab, ac};
        w->cross_section += area;
        w->emitter_cdf[w->emitter_count++] = w->cross_section;
    }
    return CX_OK;
}

static cx_status init_casters(mc_world *w, const mc_desc *desc, cx_diag *d)
{
    const scene *s = desc->scene;
    int n = s->caster_count > 0 ? s->caster_count : 1;
    w->ior = calloc((size_t)n, sizeof *w->ior);
    w->absorbs = calloc((size_t)n, sizeof *w->absorbs);
    if (!w->ior || !w->absorbs)
        return diag_fail(d, CX_RUNTIME, "mc: out of memory");
    int cap = 0;
    for (int c = 0; c < s->caster_count; c++) {
        const scene_caster *cs = &s->casters[c];
        if (!cs->poly.closed || !cs->poly.convex)
            return diag_fail(d, CX_INPUT, "mc: caster '%s' is not a closed convex polyhedron",
                             cs->name);
        w->ior[c] = desc->ior ? desc->ior[c]
                              : optics_make_khr_ior(cs->material.ior, cs->material.dispersion);
        double n_test = optics_ior(&w->ior[c], OPTICS_LAMBDA_D_NM);
        if (!(n_test >= 1.0) || !isfinite(n_test))
            return diag_fail(d, CX_INPUT, "mc: caster '%s' has an unusable refractive index",
                             cs->name);
        double k[3];
        w->absorbs[c] = channel_kappas(&cs->material, k);
        for (int f = 0; f < cs->poly.face_count; f++)
            if (add_face_emitters(w, c, f, &cap, d) != CX_OK)
                return d->status;
    }
    for (int i = 0; i < w->emitter_count; i++)
        w->emitter_cdf[i] /= w->cross_section;
    if (w->emitter_count > 0)
        w->emitter_cdf[w->emitter_count - 1] = 1.0;
    return CX_OK;
}

static cx_status init_light(mc_world *w, const scene *s, cx_diag *d)
{
    scene_light l = s->light_count > 0 ? s->lights[0] : scene_make_default_light();
    if (l.type != SCENE_LIGHT_DIRECTIONAL)
        return diag_fail(d, CX_INPUT, "mc: light '%s' is not directional; the Monte Carlo "
                         "reference handles directional lights only", l.name);
    double len = vec3_length(l.direction);
    /* Luminous illuminance: the light's intensity times its colour's luminance (Rec. 709). */
    double e = l.intensity * (0.2126 * l.color[0] + 0.7152 * l.color[1] + 0.0722 * l.color[2]);
    if (!(len > 0.0) || !isfinite(len) || !(e >= 0.0) || !isfinite(e))
        return diag_fail(d, CX_INPUT, "mc: light '%s' has no usable direction or intensity",
                         l.name);
    w->light = vec3_scale(l.direction, 1.0 / len);
    w->illuminance = e;
    return CX_OK;
}

cx_status mc_world_init(mc_world *w, const mc_desc *desc, cx_diag *d)
{
    *w = (mc_world){.scene = desc->scene, .plane = desc->scene->plane,
                    .depth = desc->depth > 0 ? desc->depth : MC_DEFAULT_DEPTH,
                    .polarization_off = desc->polarization_off,
                    .lambda_fixed = desc->lambda_nm, .spectrum = desc->spectrum};
    scene_plane_basis(&w->plane, &w->axis_u, &w->axis_v);
    if (init_light(w, desc->scene, d) != CX_OK || init_casters(w, desc, d) != CX_OK) {
        mc_world_deinit(w);
        return d->status;
    }
    if (w->lambda_fixed > 0.0) {
        double xyz[3];
        unit_colour(w, w->lambda_fixed, 1.0, xyz);
        w->xyz_bound = fmax(fabs(xyz[0]), fmax(fabs(xyz[1]), fabs(xyz[2])));
    } else {
        init_wavelengths(w);
    }
    return CX_OK;
}

void mc_world_deinit(mc_world *w)
{
    free(w->ior);
    free(w->absorbs);
    free(w->emitters);
    free(w->emitter_cdf);
    *w = (mc_world){0};
}

/* ---- the walk -------------------------------------------------------------------------- */

typedef struct photon {
    vec3 p, d;
    vec3 s_axis;         /* the Stokes frame: s, p = d × s */
    optics_stokes stokes; /* S0 = 1 */
    double flux;         /* surviving fraction */
} photon;

static vec3 perpendicular(vec3 d)
{
    vec3 a = fabs(d.x) < 0.6 ? vec3_make(1, 0, 0) : vec3_make(0, 1, 0);
    return vec3_normalize(vec3_cross(d, a));
}

/* Puts the Stokes vector into the interface's frame, s = d × nn (nn: the normal towards the
 * incident side); at normal incidence any frame is one, and the old one is kept. */
static void enter_interface_frame(photon *ph, vec3 nn)
{
    vec3 s = vec3_cross(ph->d, nn);
    double len = vec3_length(s);
    if (!(len > 1e-9))
        return;
    s = vec3_scale(s, 1.0 / len);
    double phi = atan2(vec3_dot(ph->d, vec3_cross(ph->s_axis, s)), vec3_dot(ph->s_axis, s));
    ph->stokes = optics_stokes_rotate(ph->stokes, phi);
    ph->s_axis = s;
}

/* Reflect with the probability of the reflected part's S0 (the unpolarised mean when
 * polarisation is off); the Stokes vector becomes the chosen branch's, renormalised to S0 = 1. */
static void choose_branch(const mc_world *w, photon *ph, const optics_fresnel *f,
                            mc_rng *rng, bool *reflect)
{
    double u = mc_rng_uniform(rng);
    if (w->polarization_off) {
        double pr = 0.5 * (f->r_s + f->r_p);
        *reflect = u < pr;
        return;
    }
    optics_mueller mr = optics_mueller_reflect(f), mt = optics_mueller_transmit(f);
    optics_stokes sr = optics_mueller_apply(&mr, ph->stokes);
    optics_stokes st = optics_mueller_apply(&mt, ph->stokes);
    double pr = sr.s[0] / (sr.s[0] + st.s[0]);
    *reflect = u < pr;
    optics_stokes *chosen = *reflect ? &sr : &st;
    double s0 = chosen->s[0];
    for (int k = 0; k < 4; k++)
        ph->stokes.s[k] = chosen->s[k] / s0;
}

/* One interface from index n1 into n2; nn is the unit normal towards the incident side.
 * Returns true when the photon reflected. */
static bool interact(const mc_world *w, photon *ph, vec3 nn, double n1, double n2, mc_rng *rng)
{
    double cos_i = -vec3_dot(nn, ph->d);
    optics_fresnel f = optics_fresnel_dielectric(cos_i, n1, n2);
    if (!w->polarization_off)
        enter_interface_frame(ph, nn);
    bool reflect;
    choose_branch(w, ph, &f, rng, &reflect);
    cos_i = fmax(cos_i, 0.0);
    if (reflect || f.tir) {
        ph->d = vec3_madd(ph->d, nn, 2.0 * cos_i);
        reflect = true;
    } else {
        /* Snell in vector form: t = η d + (η cos θi − cos θt) nn, η = n1 / n2. */
        double eta = n1 / n2;
        ph->d = vec3_madd(vec3_scale(ph->d, eta), nn, eta * cos_i - f.cos_t);
    }
    ph->d = vec3_normalize(ph->d);
    /* Keep the frame exactly perpendicular to the new direction (rounding drift). */
    ph->s_axis = vec3_normalize(vec3_madd(ph->s_axis, ph->d, -vec3_dot(ph->s_axis, ph->d)));
    return reflect;
}

/* Nearest face the ray inside leaves through; -1 if none (not a closed convex solid). */
static int exit_face(const scene_polyhedron *poly, const photon *ph, int current, double *t_out)
{
    int best = -1;
    double best_t = INFINITY;
    for (int g = 0; g < poly->face_count; g++) {
        const scene_plane *pl = &poly->face_planes[g];
        double nd = vec3_dot(pl->normal, ph->d);
        if (g == current || !(nd > 0.0))
            continue;
        double t = (pl->d - vec3_dot(pl->normal, ph->p)) / nd;
        if (t < best_t) {
            best_t = t;
            best = g;
        }
    }
    *t_out = fmax(best_t, 0.0);
    return best;
}

static void leave(const mc_world *w, const photon *ph, mc_outcome *o)
{
    double nd = vec3_dot(w->plane.normal, ph->d);
    double t = (w->plane.d - vec3_dot(w->plane.normal, ph->p)) / nd;
    if (!(fabs(nd) > 1e-12) || !(t > 0.0) || !isfinite(t)) {
        o->missed = ph->flux;
        return;
    }
    vec3 q = vec3_madd(ph->p, ph->d, t);
    o->reached_plane = true;
    o->u = vec3_dot(w->axis_u, q);
    o->v = vec3_dot(w->axis_v, q);
    o->throughput = ph->flux;
}

static void start_photon(const mc_world *w, mc_rng *rng, photon *ph, const mc_emitter **em)
{
    const mc_emitter *e = &w->emitters[search_cdf(w->emitter_cdf, w->emitter_count,
                                                   mc_rng_uniform(rng))];
    double r = sqrt(mc_rng_uniform(rng)), u2 = mc_rng_uniform(rng);
    vec3 p = vec3_madd(vec3_madd(e->a, e->ab, r * (1.0 - u2)), e->ac, r * u2);
    *ph = (photon){.p = p, .d = w->light, .s_axis = perpendicular(w->light),
                   .stokes = optics_stokes_unpolarized(1.0), .flux = 1.0};
    *em = e;
}

void mc_photon_trace(const mc_world *w, mc_rng *rng, mc_outcome *o)
{
    *o = (mc_outcome){0};
    double lambda = sample_wavelength(w, rng, o->xyz);
    photon ph;
    const mc_emitter *e;
    start_photon(w, rng, &ph, &e);
    const scene_caster *c = &w->scene->casters[e->caster];
    const scene_polyhedron *poly = &c->poly;
    double n = optics_ior(&w->ior[e->caster], lambda);
    double kappa = w->absorbs[e->caster] ? mc_attenuation_coefficient(&c->material, lambda) : 0.0;
    if (interact(w, &ph, poly->face_planes[e->face].normal, 1.0, n, rng)) {
        leave(w, &ph, o); /* external reflection */
        return;
    }
    for (int hits = 1, face = e->face;; hits++) {
        double t;
        face = exit_face(poly, &ph, face, &t);
        if (face < 0) {
            o->cutoff = ph.flux;
            return;
        }
        if (kappa > 0.0) {
            double kept = exp(-kappa * t);
            o->absorbed += ph.flux * (1.0 - kept);
            ph.flux *= kept;
        }
        ph.p = vec3_madd(ph.p, ph.d, t);
        if (!interact(w, &ph, vec3_neg(poly->face_planes[face].normal), n, 1.0, rng)) {
            leave(w, &ph, o);
            return;
        }
        if (hits >= w->depth) {
            o->cutoff = ph.flux;
            return;
        }
    }
}
