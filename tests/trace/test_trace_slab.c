/* Plane-parallel slabs: the incoherent multiple-reflection series in closed form
 * (optics-data.md), per polarisation, with and without Beer–Lambert absorption. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "fixtures.h"

/* Textbook Fresnel power reflectances from air into n (independent of the optics module). */
static void textbook_fresnel(double cos_i, double n, double *rs, double *rp)
{
    double sin_t = sqrt(1.0 - cos_i * cos_i) / n, cos_t = sqrt(1.0 - sin_t * sin_t);
    double a = (cos_i - n * cos_t) / (cos_i + n * cos_t);
    double b = (cos_t - n * cos_i) / (cos_t + n * cos_i);
    *rs = a * a;
    *rp = b * b;
}

/* Flux of the exit beams leaving through face f by refraction. */
static double flux_through(const trace_result *r, int f)
{
    double sum = 0.0;
    for (int i = 0; i < r->beam_count; i++) {
        const trace_beam *b = &r->beams[i];
        const trace_event *last = &r->events[b->event_first + b->event_count - 1];
        if (last->face == f && last->kind == 'T' && b->event_count > 1)
            sum += b->flux;
    }
    return sum;
}

static void run(fixture *fx, trace_desc *desc, trace_result *r)
{
    cx_diag d = {0};
    desc->scene = &fx->scene;
    desc->samples = &fx->samples;
    if (trace_run(desc, r, &d) != CX_OK)
        diag_print(&d);
    CHECK(d.status == CX_OK);
    CHECK(r->stats.energy_error <= 1e-12);
}

static void normal_incidence(const char *material)
{
    optics_ior_model m;
    CHECK(optics_ior_preset(material, &m));
    double lambda = OPTICS_LAMBDA_D_NM, n = optics_ior(&m, lambda);
    scene_polyhedron p;
    fixture_box(&p, vec3_make(-0.5, -0.1, -0.5), vec3_make(0.5, 0.1, 0.5));
    fixture f;
    fixture_init(&f, &p, 1.5, vec3_make(0, -1, 0), vec3_make(0, 1, 0), -1.0);
    fixture_samples(&f, 1, &lambda);
    trace_result r = {0};
    trace_desc desc = {.ior = &m, .depth = 80, .min_flux = 1e-14};
    run(&f, &desc, &r);
    CHECK_NEAR(r.stats.plane_flux / r.stats.incident_flux, 2.0 * n / (1.0 + n * n), 1e-6);
    CHECK_NEAR(r.stats.incident_flux, 1.0, 1e-12); /* E = 1 lux on 1 m² */
    CHECK(r.stats.cutoff_flux < 1e-12);
    printf("%s: n = %.6f, T = %.9f (2n/(1+n^2) = %.9f)\n", material, n,
           r.stats.plane_flux / r.stats.incident_flux, 2.0 * n / (1.0 + n * n));
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
}

/* 45° incidence on a slab wide enough (1e8 thicknesses) that its side faces take < 1e-8. */
static void oblique(void)
{
    optics_ior_model m;
    CHECK(optics_ior_preset("n-bk7", &m));
    double lambda = OPTICS_LAMBDA_D_NM, n = optics_ior(&m, lambda), c = sqrt(0.5);
    scene_polyhedron p;
    fixture_box(&p, vec3_make(-1e8, -0.5, -1), vec3_make(1e8, 0.5, 1));
    int bottom = fixture_face_towards(&p, vec3_make(0, -1, 0));
    fixture f;
    fixture_init(&f, &p, 1.5, vec3_make(c, -c, 0), vec3_make(0, 1, 0), -10.0);
    fixture_samples(&f, 1, &lambda);
    trace_result r = {0};
    trace_desc desc = {.ior = &m, .depth = 60, .min_flux = 1e-15};
    run(&f, &desc, &r);
    double t_on = flux_through(&r, bottom) / r.stats.incident_flux;
    desc.polarization_off = true;
    run(&f, &desc, &r);
    double t_off = flux_through(&r, bottom) / r.stats.incident_flux;
    /* Light that leaves through the bottom after 2j reflections at the bottom and top only has
     * crossed the slab (thickness 1) 2j + 1 times at the refraction angle: its mean path is
     * (2j + 1) / cos θt. (Those that also met the far side faces are left out.) */
    int top = fixture_face_towards(&p, vec3_make(0, 1, 0));
    double sin_t = c / n, cos_t = sqrt(1.0 - sin_t * sin_t);
    int checked = 0;
    for (int i = 0; i < r.beam_count; i++) {
        const trace_beam *b = &r.beams[i];
        bool slab_only = true;
        for (int e = 0; e < b->event_count; e++) {
            int face = r.events[b->event_first + e].face;
            slab_only = slab_only && (face == top || face == bottom);
        }
        const trace_event *last = &r.events[b->event_first + b->event_count - 1];
        if (!slab_only || last->face != bottom || last->kind != 'T' || b->event_count > 8)
            continue;
        CHECK_REL(b->optical_path, (b->event_count - 1) / cos_t, 1e-9);
        checked++;
    }
    CHECK(checked == 4); /* T T, T R R T, T R R R R T, T R R R R R R T */
    double rs, rp;
    textbook_fresnel(c, n, &rs, &rp);
    double want_on = 0.5 * ((1 - rs) / (1 + rs) + (1 - rp) / (1 + rp));
    double rm = 0.5 * (rs + rp), want_off = (1 - rm) / (1 + rm);
    CHECK_NEAR(t_on, want_on, 1e-6);
    CHECK_NEAR(t_off, want_off, 1e-6);
    CHECK(fabs(want_on - want_off) > 1e-3); /* the two models really differ here */
    CHECK(fabs(t_on - t_off) > 1e-3);
    printf("oblique 45 deg: polarised %.9f (want %.9f), unpolarised %.9f (want %.9f)\n", t_on,
           want_on, t_off, want_off);
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
}

/* Grey attenuation, internal transmittance τ per pass: T = (1 − R)² τ / (1 − R² τ²). */
static void absorbing(void)
{
    double h = 0.2, n = 1.6, color = 0.5, dist = 0.1, tau = pow(color, h / dist);
    scene_polyhedron p;
    fixture_box(&p, vec3_make(-0.5, -h / 2, -0.5), vec3_make(0.5, h / 2, 0.5));
    fixture f;
    fixture_init(&f, &p, n, vec3_make(0, -1, 0), vec3_make(0, 1, 0), -1.0);
    f.caster.material.attenuation_distance = dist;
    for (int c = 0; c < 3; c++)
        f.caster.material.attenuation_color[c] = color;
    trace_result r = {0};
    trace_desc desc = {.depth = 80, .min_flux = 1e-15};
    run(&f, &desc, &r);
    double r0 = (n - 1) * (n - 1) / ((n + 1) * (n + 1));
    double want = (1 - r0) * (1 - r0) * tau / (1 - r0 * r0 * tau * tau);
    CHECK_NEAR(r.stats.plane_flux / r.stats.incident_flux, want, 1e-9);
    /* absorbed: what enters, (1 − R), less what leaves either way */
    double back = r0 + (1 - r0) * (1 - r0) * r0 * tau * tau / (1 - r0 * r0 * tau * tau);
    CHECK_NEAR(r.stats.absorbed_flux / r.stats.incident_flux, 1 - want - back, 1e-9);
    printf("absorbing slab: T = %.12f (want %.12f)\n", r.stats.plane_flux / r.stats.incident_flux,
           want);
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
}

/* A red attenuation colour absorbs blue light more than red light. */
static void coloured_attenuation(void)
{
    scene_polyhedron p;
    fixture_box(&p, vec3_make(-0.5, -0.1, -0.5), vec3_make(0.5, 0.1, 0.5));
    fixture f;
    fixture_init(&f, &p, 1.5, vec3_make(0, -1, 0), vec3_make(0, 1, 0), -1.0);
    f.caster.material.attenuation_distance = 0.2;
    f.caster.material.attenuation_color[1] = f.caster.material.attenuation_color[2] = 0.2;
    CHECK(trace_needs_dispersion(&f.scene, NULL));
    double lambdas[2] = {450.0, 650.0};
    fixture_samples(&f, 2, lambdas);
    trace_result r = {0};
    trace_desc desc = {.depth = 40, .min_flux = 1e-14};
    run(&f, &desc, &r);
    double t[2] = {0, 0};
    for (int i = 0; i < r.beam_count; i++)
        if (r.beams[i].reaches_plane)
            t[r.beams[i].sample] += r.beams[i].flux / f.samples.luminance[r.beams[i].sample];
    CHECK(t[1] > 2.0 * t[0]);
    CHECK(isfinite(t[0]) && t[0] > 0.0);
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
}

/* At Brewster's angle, tan θ_B = n, the external reflection is purely s-polarised:
 * S1 = S0 in the s/p frame of the face (S1 > 0 = s), and R = R_s / 2. */
static void brewster(void)
{
    double n = 1.5, theta = atan(n);
    scene_polyhedron p;
    fixture_box(&p, vec3_make(-1, -0.1, -1), vec3_make(1, 0.1, 1));
    int top = fixture_face_towards(&p, vec3_make(0, 1, 0));
    fixture f;
    fixture_init(&f, &p, n, vec3_make(sin(theta), -cos(theta), 0), vec3_make(0, 1, 0), -1.0);
    trace_result r = {0};
    trace_desc desc = {.depth = 4};
    run(&f, &desc, &r);
    int found = 0;
    for (int i = 0; i < r.beam_count; i++) {
        const trace_beam *b = &r.beams[i];
        const trace_event *e = &r.events[b->event_first];
        if (b->event_count != 1 || e->face != top || e->kind != 'R')
            continue;
        found++;
        double rs, rp, top_flux = 4.0 * cos(theta); /* E = 1 on a 2 × 2 face */
        textbook_fresnel(cos(theta), n, &rs, &rp);
        CHECK(rp < 1e-30);
        CHECK_NEAR(b->stokes[1] / b->stokes[0], 1.0, 1e-12);
        CHECK_NEAR(b->flux / top_flux, 0.5 * rs, 1e-12);
    }
    CHECK(found == 1);
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
}

int main(void)
{
    brewster();
    normal_incidence("n-bk7");
    normal_incidence("diamond");
    oblique();
    absorbing();
    coloured_attenuation();
    return check_finish();
}
