/* The exact polygon beam tracer for convex casters under a directional light (DESIGN §4):
 * the run. It checks the input, derives n(λ) and κ(λ) per caster and sample, hands every
 * lit face to trace_beam.c, and totals the energy.
 *
 * Energy: every beam's flux is handed on whole (to its pieces, by their exact Beer–Lambert
 * cross-section integrals, normalised to sum to the parent's flux; to the Fresnel split,
 * T = flux − R) or counted where it stops (exit, absorbed, slivers, depth, flux and budget
 * cut-offs, rounding of the coverage), with compensated sums, so incident = exit + absorbed
 * + cut off to rounding of the totals. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "trace/trace_internal.h"

/* ---- geometry and materials ---------------------------------------------------------- */

static double face_area(const scene_polyhedron *p, int f)
{
    const int *idx = p->face_vertices + p->face_first[f];
    vec3 v0 = p->vertices[idx[0]], sum = {0, 0, 0};
    for (int i = 1; i + 1 < p->face_vertex_count[f]; i++)
        sum = vec3_add(sum, vec3_cross(vec3_sub(p->vertices[idx[i]], v0),
                                       vec3_sub(p->vertices[idx[i + 1]], v0)));
    return 0.5 * fabs(vec3_dot(sum, p->face_planes[f].normal));
}

/* ---- materials -------------------------------------------------------------------------- */

static optics_ior_model caster_ior(const trace_desc *desc, int c)
{
    if (desc->ior)
        return desc->ior[c];
    const scene_material *m = &desc->scene->casters[c].material;
    return optics_make_khr_ior(m->ior, m->dispersion);
}

static bool channel_kappas(const scene_material *m, double k[3])
{
    return optics_attenuation_channels(m->attenuation_color, m->attenuation_distance, k);
}

/* κ at one wavelength (optics_attenuation_coefficient says how RGB becomes a spectrum). */
static double attenuation_kappa(const scene_material *m, double lambda_nm)
{
    double k[3];
    return channel_kappas(m, k) ? optics_attenuation_coefficient(k, lambda_nm) : 0.0;
}

bool trace_needs_dispersion(const scene *s, const optics_ior_model *iors)
{
    for (int c = 0; c < s->caster_count; c++) {
        const scene_material *m = &s->casters[c].material;
        optics_ior_model model = iors ? iors[c] : optics_make_khr_ior(m->ior, m->dispersion);
        double k[3];
        if (!optics_ior_is_constant(&model) ||
            (channel_kappas(m, k) && !(k[0] == k[1] && k[1] == k[2])))
            return true;
    }
    return false;
}

/* ---- the run ---------------------------------------------------------------------------- */

static const scene_light *traced_light(const scene *s, scene_light *fallback)
{
    if (s->light_count > 0)
        return &s->lights[0];
    *fallback = scene_make_default_light();
    return fallback;
}

/* Luminance of linear sRGB (Rec. 709 weights): the light colour's share of luminous flux. */
static double rgb_luminance(const double c[3])
{
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

static cx_status check_caster(const trace_desc *desc, int c, cx_diag *d)
{
    const scene_caster *cs = &desc->scene->casters[c];
    const scene_polyhedron *p = &cs->poly;
    if (!p->closed || !p->convex)
        return diag_fail(d, CX_INPUT,
                         "trace: caster '%s' is %s; the exact tracer handles closed convex "
                         "casters only",
                         cs->name, !p->closed ? "not closed" : "not convex");
    if (p->face_count < 4 || p->vertex_count < 4)
        return diag_fail(d, CX_INPUT, "trace: caster '%s' has no volume", cs->name);
    for (int f = 0; f < p->face_count; f++)
        if (p->face_vertex_count[f] < 3 || p->face_vertex_count[f] > TRACE_MAX_FACE_EDGES)
            return diag_fail(d, CX_INPUT, "trace: caster '%s' face %d has %d vertices", cs->name, f,
                             p->face_vertex_count[f]);
    optics_ior_model m = caster_ior(desc, c);
    for (int k = 0; k < desc->samples->count; k++) {
        double n = optics_ior(&m, desc->samples->lambda_nm[k]);
        if (!(n > 0.0) || !isfinite(n))
            return diag_fail(d, CX_INPUT, "trace: caster '%s' has refractive index %g at %g nm",
                             cs->name, n, desc->samples->lambda_nm[k]);
    }
    return CX_OK;
}

static cx_status check_desc(const trace_desc *desc, cx_diag *d)
{
    if (!desc || !desc->scene || !desc->samples || desc->samples->count < 1)
        return diag_fail(d, CX_INPUT, "trace: no scene or no wavelength samples");
    if (desc->depth < 0 || desc->depth > TRACE_MAX_DEPTH)
        return diag_fail(d, CX_INPUT, "trace: depth %d is outside [1, %d]", desc->depth,
                         TRACE_MAX_DEPTH);
    if (!isfinite(desc->min_flux) || desc->max_beams < 0)
        return diag_fail(d, CX_INPUT, "trace: bad min_flux or max_beams");
    if (desc->threads < 0 || desc->threads > TRACE_MAX_THREADS)
        return diag_fail(d, CX_INPUT, "trace: threads %d is outside [0, %d]", desc->threads,
                         TRACE_MAX_THREADS);
    scene_light fallback;
    const scene_light *l = traced_light(desc->scene, &fallback);
    if (l->type != SCENE_LIGHT_DIRECTIONAL)
        return diag_fail(d, CX_INPUT,
                         "trace: light '%s' is a %s light; the exact tracer handles directional "
                         "lights only",
                         l->name, l->type == SCENE_LIGHT_POINT ? "point" : "spot");
    double len = vec3_length(l->direction), e = l->intensity * rgb_luminance(l->color);
    if (!(len > 0.0) || !isfinite(len) || !(e >= 0.0) || !isfinite(e))
        return diag_fail(d, CX_INPUT, "trace: light '%s' has no usable direction or intensity",
                         l->name);
    for (int c = 0; c < desc->scene->caster_count; c++)
        if (check_caster(desc, c, d) != CX_OK)
            return d->status;
    return CX_OK;
}

/* A sphere around face f (vertex mean, farthest vertex): its projection bounds the face's. */
static void face_circle(const scene_polyhedron *p, const vec3 *local, int f, vec3 *c, double *r)
{
    const int *idx = p->face_vertices + p->face_first[f];
    int k = p->face_vertex_count[f];
    vec3 sum = {0, 0, 0};
    for (int j = 0; j < k; j++)
        sum = vec3_add(sum, local[idx[j]]);
    *c = vec3_scale(sum, 1.0 / k);
    *r = 0.0;
    for (int j = 0; j < k; j++)
        *r = fmax(*r, vec3_length(vec3_sub(local[idx[j]], *c)));
    *r *= 1.0 + 1e-12;
}

static int compare_edges(const void *a, const void *b)
{
    const trace_edge *x = a, *y = b;
    if (x->lo != y->lo)
        return x->lo < y->lo ? -1 : 1;
    if (x->hi != y->hi)
        return x->hi < y->hi ? -1 : 1;
    return (x->slot > y->slot) - (x->slot < y->slot);
}

/* The number of face-vertex slots (face_vertices entries) the faces use, and in *edges the
 * number of face edges. */
static long face_slots(const scene_polyhedron *p, long *edges)
{
    long slots = 0;
    *edges = 0;
    for (int f = 0; f < p->face_count; f++) {
        long end = (long)p->face_first[f] + p->face_vertex_count[f];
        slots = slots > end ? slots : end;
        *edges += p->face_vertex_count[f];
    }
    return slots;
}

/* Sorts the edges of one lower vertex by (hi, slot): they arrive in slot order, and a vertex
 * has a few, so insertion sort; qsort for a vertex of very many (a cone's apex). */
static void sort_bucket(trace_edge *e, int n)
{
    if (n > 32) {
        qsort(e, (size_t)n, sizeof *e, compare_edges);
        return;
    }
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && compare_edges(&e[j - 1], &e[j]) > 0; j--) {
            trace_edge t = e[j];
            e[j] = e[j - 1];
            e[j - 1] = t;
        }
}

/* neighbour[slot] for every face edge: sorted by vertex pair, an edge meets its twin. The
 * sort is a counting sort by the lower vertex, then each vertex's few edges by the other:
 * a qsort of all of them took a fifth of a warm trace of a caster of 10⁶ triangles. */
static bool build_neighbours(trace_tracer *tr)
{
    const scene_polyhedron *p = tr->poly;
    trace_scratch *s = tr->s;
    long edges, slots = face_slots(p, &edges);
    int cap_q = s->stamp_capacity; /* stamp and queue grow together */
    if (!trace_grow((void **)&s->neighbour, &s->neighbour_capacity, slots, sizeof *s->neighbour) ||
        !trace_grow((void **)&s->edge_out, &s->edge_out_capacity, slots, sizeof *s->edge_out) ||
        !trace_grow((void **)&s->edge_offset, &s->edge_offset_capacity, slots,
                    sizeof *s->edge_offset) ||
        !trace_grow((void **)&s->edges, &s->edge_capacity, edges, sizeof *s->edges) ||
        !trace_grow((void **)&s->edge_start, &s->edge_start_capacity, p->vertex_count + 1L,
                    sizeof *s->edge_start) ||
        !trace_grow((void **)&s->stamp, &s->stamp_capacity, p->face_count, sizeof *s->stamp) ||
        !trace_grow((void **)&s->queue, &cap_q, s->stamp_capacity, sizeof *s->queue))
        return trace_out_of_memory(tr);
    int32_t *start = s->edge_start;
    for (int v = 0; v <= p->vertex_count; v++)
        start[v] = 0;
    for (int f = 0; f < p->face_count; f++)
        for (int j = 0, k = p->face_vertex_count[f]; j < k; j++) {
            int a = p->face_vertices[p->face_first[f] + j];
            int b = p->face_vertices[p->face_first[f] + (j + 1) % k];
            start[(a < b ? a : b) + 1]++;
        }
    for (int v = 0; v < p->vertex_count; v++)
        start[v + 1] += start[v];
    for (int f = 0; f < p->face_count; f++)
        for (int j = 0, k = p->face_vertex_count[f]; j < k; j++) {
            int slot = p->face_first[f] + j;
            int a = p->face_vertices[slot], b = p->face_vertices[p->face_first[f] + (j + 1) % k];
            int lo = a < b ? a : b;
            s->edges[start[lo]++] = (trace_edge){lo, a < b ? b : a, slot, f};
            s->neighbour[slot] = -1;
            s->edge_out[slot] = vec3_normalize(
                vec3_cross(vec3_sub(s->local[b], s->local[a]), p->face_planes[f].normal));
            s->edge_offset[slot] = vec3_dot(s->edge_out[slot], s->local[a]);
        }
    /* start[v] is now where vertex v's edges end, which is where v + 1's begin */
    int n = 0;
    for (int v = 0; v < p->vertex_count; v++) {
        sort_bucket(s->edges + n, start[v] - n);
        n = start[v];
    }
    for (int i = 0; i + 1 < n; i++) {
        const trace_edge *x = &s->edges[i], *y = &s->edges[i + 1];
        if (x->lo == y->lo && x->hi == y->hi) {
            s->neighbour[x->slot] = y->face;
            s->neighbour[y->slot] = x->face;
        }
    }
    return true;
}

/* Unmarks every face and vertex of the caster (the marks count up from stamp_now). */
static void reset_stamps(trace_scratch *s, const scene_polyhedron *p)
{
    for (int f = 0; f < p->face_count; f++)
        s->stamp[f] = 0;
    for (int v = 0; v < p->vertex_count; v++)
        s->vstamp[v] = 0;
    s->stamp_now = 0;
}

/* Extends h by n bytes: FNV-1a over 64-bit words, each step folding the high half into the
 * low (every step is a bijection of h, so a change in any one word changes the result). */
static uint64_t hash_bytes(uint64_t h, const void *data, size_t n)
{
    const unsigned char *b = data;
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        uint64_t w;
        memcpy(&w, b + i, sizeof w);
        h = (h ^ w) * 1099511628211ull;
        h ^= h >> 32;
    }
    for (; i < n; i++)
        h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

/* A hash of everything the caster's set-up reads: its vertices, faces and face planes. */
static uint64_t caster_key(const scene_polyhedron *p)
{
    long edges, slots = face_slots(p, &edges);
    int counts[2] = {p->vertex_count, p->face_count};
    uint64_t h = hash_bytes(14695981039346656037ull, counts, sizeof counts);
    h = hash_bytes(h, p->vertices, sizeof *p->vertices * (size_t)p->vertex_count);
    h = hash_bytes(h, p->face_first, sizeof *p->face_first * (size_t)p->face_count);
    h = hash_bytes(h, p->face_vertex_count, sizeof *p->face_vertex_count * (size_t)p->face_count);
    h = hash_bytes(h, p->face_vertices, sizeof *p->face_vertices * (size_t)slots);
    return hash_bytes(h, p->face_planes, sizeof *p->face_planes * (size_t)p->face_count);
}

/* Moves the caster's geometry next to the origin (precision far from it), sizes scratch and
 * finds the faces' neighbours and the walks' starts: unless the scratch holds them for this
 * geometry already, as for the same caster traced again (the viewer's moving light, a
 * benchmark's runs), where on a caster of 10⁶ triangles this took 30 ms of each run's 105. */
static bool setup_caster(trace_tracer *tr, int c)
{
    const scene_polyhedron *p = &tr->desc->scene->casters[c].poly;
    trace_scratch *s = tr->s;
    tr->poly = p;
    tr->caster = c;
    if (!s->seed_keys) {
        s->seed_keys = calloc(TRACE_SEED_SLOTS, sizeof *s->seed_keys);
        s->seed_faces = calloc(TRACE_SEED_SLOTS, sizeof *s->seed_faces);
        if (!s->seed_keys || !s->seed_faces)
            return trace_out_of_memory(tr);
    }
    /* FNV-1a's offset basis, made this run's own by a multiple of an odd constant */
    s->seed_root = 14695981039346656037ull ^ (++s->seed_runs * 0x9e3779b97f4a7c15ull);
    uint64_t key = caster_key(p);
    if (s->setup_valid && s->setup_key == key) {
        tr->origin = s->setup_origin;
        tr->scale = s->setup_scale;
        tr->max_face_vertices = s->setup_max_face_vertices;
        if (s->stamp_now > INT32_MAX / 2)
            reset_stamps(s, p);
        return true;
    }
    s->setup_valid = false;
    vec3 lo = p->vertices[0], hi = p->vertices[0];
    for (int i = 1; i < p->vertex_count; i++)
        lo = vec3_min(lo, p->vertices[i]), hi = vec3_max(hi, p->vertices[i]);
    tr->origin = vec3_scale(vec3_add(lo, hi), 0.5);
    tr->scale = vec3_length(vec3_sub(hi, lo));
    int cap_radius = s->face_capacity;
    if (!trace_grow((void **)&s->face_centre, &s->face_capacity, p->face_count,
                    sizeof *s->face_centre) ||
        !trace_grow((void **)&s->face_radius, &cap_radius, s->face_capacity,
                    sizeof *s->face_radius) ||
        !trace_grow((void **)&s->local, &s->local_capacity, p->vertex_count, sizeof *s->local) ||
        !trace_grow((void **)&s->proj, &s->proj_capacity, 2L * p->vertex_count, sizeof *s->proj) ||
        !trace_grow((void **)&s->vstamp, &s->vstamp_capacity, p->vertex_count, sizeof *s->vstamp) ||
        !trace_grow((void **)&s->plane_d, &s->plane_capacity, p->face_count, sizeof *s->plane_d))
        return trace_out_of_memory(tr);
    for (int i = 0; i < p->vertex_count; i++)
        s->local[i] = vec3_sub(p->vertices[i], tr->origin);
    tr->max_face_vertices = 0;
    for (int f = 0; f < p->face_count; f++)
        face_circle(p, s->local, f, &s->face_centre[f], &s->face_radius[f]);
    for (int f = 0; f < p->face_count; f++) {
        s->plane_d[f] = p->face_planes[f].d - vec3_dot(p->face_planes[f].normal, tr->origin);
        if (p->face_vertex_count[f] > tr->max_face_vertices)
            tr->max_face_vertices = p->face_vertex_count[f];
    }
    if (!trace_grow((void **)&s->face_xy, &s->face_xy_capacity, 2L * (tr->max_face_vertices + 1),
                    sizeof *s->face_xy))
        return trace_out_of_memory(tr);
    if (!build_neighbours(tr) || !trace_build_radial(tr))
        return false;
    reset_stamps(s, p);
    s->setup_key = key;
    s->setup_origin = tr->origin;
    s->setup_scale = tr->scale;
    s->setup_max_face_vertices = tr->max_face_vertices;
    s->setup_valid = true;
    return true;
}

/* Flux intercepted by face f of caster c per unit of a sample's luminous share (0 when the face
 * is not lit). */
static double face_flux_per_luminance(const trace_desc *desc, int c, int f, vec3 light, double e)
{
    const scene_polyhedron *p = &desc->scene->casters[c].poly;
    double cos_l = vec3_dot(p->face_planes[f].normal, light);
    if (!(cos_l < 0.0))
        return 0.0;
    return e * face_area(p, f) * -cos_l;
}

/* Flux intercepted by face f of caster c in sample k. */
static double face_flux(const trace_desc *desc, int c, int f, int k, vec3 light, double e)
{
    return desc->samples->luminance[k] * face_flux_per_luminance(desc, c, f, light, e);
}

bool trace_begin_caster(trace_tracer *tr, int c)
{
    tr->sample = -1; /* n and κ follow with the first pair */
    return setup_caster(tr, c);
}

void trace_pair(trace_tracer *tr, int k, int f, vec3 light, double e)
{
    const trace_desc *desc = tr->desc;
    if (k != tr->sample) {
        double lambda = desc->samples->lambda_nm[k];
        optics_ior_model m = caster_ior(desc, tr->caster);
        tr->sample = k;
        tr->n_in = optics_ior(&m, lambda);
        tr->kappa = attenuation_kappa(&desc->scene->casters[tr->caster].material, lambda);
        tr->flux_min = tr->flux_min_per_luminance * desc->samples->luminance[k];
    }
    double flux = face_flux(desc, tr->caster, f, k, light, e);
    if (flux > 0.0) {
        /* The face's beams are cut at its sample's cut-off, or at a share of what it lets in
         * where that is lower (TRACE_FACE_WEIGHT). */
        double own = tr->min_flux > 0.0 ? TRACE_FACE_WEIGHT * tr->min_flux * flux : 0.0;
        tr->flux_cut = own < tr->flux_min ? own : tr->flux_min;
        trace_sum_add(&tr->incident, flux);
        trace_enter_face(tr, f, light, flux);
    }
}

/* The caster's (sample, face) pairs face by face, each face's samples in order, as a lone
 * worker takes them (trace_parallel.c): the run that a budget spent on threads redoes. */
static void trace_caster(trace_tracer *tr, int c, vec3 light, double e)
{
    if (!trace_begin_caster(tr, c))
        return;
    int faces = tr->poly->face_count;
    for (int f = 0; f < faces && tr->status == CX_OK; f++) {
        for (int k = 0; k < tr->desc->samples->count && tr->status == CX_OK; k++)
            trace_pair(tr, k, f, light, e);
        trace_report(tr, (c + (double)(f + 1) / faces) / tr->desc->scene->caster_count);
    }
}

void trace_reset_result(trace_result *r)
{
    r->beam_count = r->vertex_count = r->event_count = 0;
    r->batch_count = r->batch_vertex_count = 0;
    r->stats = (trace_stats){0};
    trace_scratch *s = r->scratch;
    s->pt_count = s->vtx_count = s->piece_count = 0;
}

/* TRACE_DEFAULT_MAX_BEAMS, or fewer where a quarter of the physical memory would not hold
 * their TRACE_BYTES_PER_BEAM each (at least 10 000). */
static long default_max_beams(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page <= 0)
        return TRACE_DEFAULT_MAX_BEAMS;
    double fit = (double)pages * (double)page / 4.0 / (double)TRACE_BYTES_PER_BEAM;
    return fit >= (double)TRACE_DEFAULT_MAX_BEAMS ? TRACE_DEFAULT_MAX_BEAMS
           : fit < 10000.0                        ? 10000L
                                                  : (long)fit;
}

/* The tracer of a pass of a run, cutting beams under min_flux of their sample's incident flux
 * (≤ 0: no cut-off). */
static void init_tracer(trace_tracer *tr, const trace_desc *desc, trace_result *r, vec3 light,
                        double e, double min_flux, int pass)
{
    *tr = (trace_tracer){.desc = desc,
                         .r = r,
                         .s = r->scratch,
                         .st = &r->stats,
                         .min_flux = min_flux,
                         .pass = pass,
                         .status = CX_OK};
    tr->depth = desc->depth > 0 ? desc->depth : TRACE_DEFAULT_DEPTH;
    tr->max_beams = desc->max_beams > 0 ? desc->max_beams : default_max_beams();
    tr->max_bytes = tr->max_beams * TRACE_BYTES_PER_BEAM;
    tr->polarized = !desc->polarization_off;
    tr->plane = desc->scene->plane;
    if (min_flux > 0.0) {
        /* Sample k's incident flux is its luminous share times this sum (face_flux). */
        trace_sum unit = {0};
        for (int c = 0; c < desc->scene->caster_count; c++)
            for (int f = 0; f < desc->scene->casters[c].poly.face_count; f++)
                trace_sum_add(&unit, face_flux_per_luminance(desc, c, f, light, e));
        tr->flux_min_per_luminance = min_flux * trace_sum_value(&unit);
    }
}

static void finish_stats(trace_tracer *tr)
{
    trace_stats *st = tr->st;
    st->incident_flux = trace_sum_value(&tr->incident);
    st->exit_flux = trace_sum_value(&tr->exit);
    st->plane_flux = trace_sum_value(&tr->on_plane);
    st->absorbed_flux = trace_sum_value(&tr->absorbed);
    st->cutoff_flux = trace_sum_value(&tr->cutoff);
    trace_sum bal = {0};
    trace_sum_add(&bal, st->incident_flux);
    trace_sum_add(&bal, -st->exit_flux);
    trace_sum_add(&bal, -st->absorbed_flux);
    trace_sum_add(&bal, -st->cutoff_flux);
    st->energy_error = st->incident_flux > 0.0 ? fabs(trace_sum_value(&bal)) / st->incident_flux
                                               : fabs(trace_sum_value(&bal));
    st->beams = tr->r->beam_count;
    st->max_beams = tr->max_beams;
    st->max_bytes = tr->max_bytes;
    st->traced_samples = tr->desc->samples->count;
}

static double ms_since(const struct timespec *t0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (double)(t1.tv_sec - t0->tv_sec) * 1e3 + (double)(t1.tv_nsec - t0->tv_nsec) * 1e-6;
}

cx_status trace_check(const trace_desc *desc, cx_diag *d)
{
    return check_desc(desc, d);
}

/* One pass of a run at the cut-off min_flux: the exit beams in r, not yet batched, and the
 * stats. With give_up the pass is one that trace_run traces again at another cut-off if it
 * spends the budget: a parallel pass then need not be redone in order to cut as one thread
 * would, and r holds an incomplete result, with cut_by_budget > 0 (trace_parallel). */
static cx_status trace_pass(const trace_desc *desc, trace_result *r, double min_flux, int pass,
                            bool give_up, cx_diag *d)
{
    trace_reset_result(r);
    scene_light fallback;
    const scene_light *l = traced_light(desc->scene, &fallback);
    vec3 light = vec3_normalize(l->direction);
    double e = l->intensity * rgb_luminance(l->color);
    trace_tracer tr;
    init_tracer(&tr, desc, r, light, e, min_flux, pass);
    if (!trace_grow((void **)&r->scratch->path, &r->scratch->path_capacity, tr.depth + 2L,
                    sizeof *r->scratch->path))
        return diag_fail(d, CX_RUNTIME, "trace: out of memory");
    /* One thread too runs as a worker: it takes each face with all its samples, so the later
     * samples find the first one's seeds in the cache before other faces' paths push them
     * out (trace_beam.c). The batches put the beams in order whoever traced them. */
    if (!trace_parallel(&tr, desc->threads > 1 ? desc->threads : 1, light, e, give_up)) {
        if (tr.status == CX_OK) { /* the budget was spent on threads: redo in order */
            trace_reset_result(r);
            init_tracer(&tr, desc, r, light, e, min_flux, pass);
        }
        for (int c = 0; c < desc->scene->caster_count && tr.status == CX_OK; c++)
            trace_caster(&tr, c, light, e);
    }
    if (tr.status != CX_OK)
        return diag_fail(d, tr.status, "trace: out of memory after %d beams", r->beam_count);
    finish_stats(&tr);
    return CX_OK;
}

/* With min_flux_auto, whether the pass just traced at min_flux ends the run. */
static bool auto_done(const trace_stats *st, double min_flux)
{
    return st->cut_by_budget > 0 || st->dim_flux <= TRACE_AUTO_DIM_SHARE * st->incident_flux ||
           min_flux * 0.1 < TRACE_AUTO_MIN_FLUX;
}

cx_status trace_run(const trace_desc *desc, trace_result *r, cx_diag *d)
{
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (check_desc(desc, d) != CX_OK)
        return d->status;
    if (!r->scratch && !(r->scratch = calloc(1, sizeof *r->scratch)))
        return diag_fail(d, CX_RUNTIME, "trace: out of memory");
    /* With min_flux_auto, pass k cuts at start / 10^k (one rounding, so 3e-6 gives 3e-7). */
    double start = desc->min_flux == 0.0 ? TRACE_DEFAULT_MIN_FLUX : desc->min_flux;
    double min_flux = start, lower = 1.0;
    int passes = 0;
    /* A pass that spends the budget is traced again at another cut-off (given up) where it is
     * a lowered one of min_flux_auto (the one before is kept) or at the default (raised), but
     * for the last raise. */
    for (;;) {
        bool give_up = passes > 0 || desc->min_flux == 0.0;
        if (trace_pass(desc, r, min_flux, passes, give_up, d) != CX_OK)
            return d->status;
        passes++;
        if (!desc->min_flux_auto || !(min_flux > 0.0) || auto_done(&r->stats, min_flux))
            break;
        lower *= 10.0;
        min_flux = start / lower;
    }
    /* A lowered cut-off that spent the budget: the one before it, which did not, is kept. */
    bool raised = false;
    if (passes > 1 && r->stats.cut_by_budget > 0) {
        min_flux = start / (lower / 10.0);
        if (trace_pass(desc, r, min_flux, passes, false, d) != CX_OK)
            return d->status;
        passes++;
    } else if (desc->min_flux == 0.0 && r->stats.cut_by_budget > 0) {
        /* The default spent the budget: the faces traced last would lose all their light, and
         * part of the caustic with it. Raised, the cut-off dims the whole caster evenly. A
         * cut-off the caller chose is kept as it is. */
        raised = true;
        for (int k = 0; k < TRACE_FIT_RAISES && r->stats.cut_by_budget > 0; k++) {
            min_flux *= TRACE_FIT_FACTOR;
            if (trace_pass(desc, r, min_flux, passes, k < TRACE_FIT_RAISES - 1, d) != CX_OK)
                return d->status;
            passes++;
        }
    }
    r->stats.min_flux = min_flux > 0.0 ? min_flux : 0.0;
    r->stats.min_flux_passes = passes;
    r->stats.min_flux_raised = raised;
    if (trace_build_batches(r, r->scratch->labels, desc, d) != CX_OK)
        return d->status;
    r->stats.batches = r->batch_count;
    r->stats.trace_ms = ms_since(&t0);
    return CX_OK;
}
