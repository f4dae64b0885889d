/* Energy balance, finiteness and batch invariants over many shapes, lights and materials,
 * the models in models/, repeatability, and the refusals (point lights, non-convex). */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "models.h"
#include "fixtures.h"
#include "trace/trace_internal.h"

static bool beam_finite(const trace_result *r, const trace_beam *b)
{
    bool ok = vec3_is_finite(b->dir) && isfinite(b->flux) && b->flux >= 0.0 &&
              isfinite(b->optical_path) && fabs(vec3_length(b->dir) - 1.0) < 1e-12;
    for (int i = 0; i < 4; i++)
        ok = ok && isfinite(b->stokes[i]);
    ok = ok && b->stokes[0] == b->flux && fabs(b->stokes[1]) <= b->flux * (1 + 1e-12);
    for (int i = 0; i < b->vertex_count; i++)
        ok = ok && vec3_is_finite(r->vertices[b->vertex_first + i]);
    return ok && b->vertex_count >= 3;
}

static bool same_point(vec3 a, vec3 b)
{
    return a.x == b.x && a.y == b.y && a.z == b.z;
}

/* The matched polygon with repeats removed is the beam's own polygon, cyclically rotated. */
static bool matched_is_own(const trace_result *r, const trace_batch *tb, int s)
{
    const trace_beam *b = &r->beams[tb->beam_first + s];
    const vec3 *m = r->batch_vertices + tb->vertex_first + s * tb->vertex_count;
    const vec3 *own = r->vertices + b->vertex_first;
    vec3 uniq[4096];
    int u = 0;
    for (int k = 0; k < tb->vertex_count && u < 4096; k++)
        if (u == 0 || !same_point(uniq[u - 1], m[k]))
            uniq[u++] = m[k];
    while (u > 1 && same_point(uniq[u - 1], uniq[0]))
        u--;
    if (u != b->vertex_count)
        return false;
    for (int shift = 0; shift < u; shift++) {
        bool all = true;
        for (int k = 0; k < u && all; k++)
            all = same_point(uniq[(k + shift) % u], own[k]);
        if (all)
            return true;
    }
    return false;
}

static int same_path(const trace_result *r, const trace_beam *a, const trace_beam *b)
{
    if (a->caster != b->caster || a->event_count != b->event_count)
        return 0;
    return memcmp(r->events + a->event_first, r->events + b->event_first,
                  sizeof *r->events * (size_t)a->event_count) == 0;
}

static void check_batches(const trace_result *r, const char *what)
{
    long covered = 0;
    int bad = 0;
    for (int t = 0; t < r->batch_count; t++) {
        const trace_batch *tb = &r->batches[t];
        covered += tb->sample_count;
        for (int s = 0; s < tb->sample_count; s++) {
            const trace_beam *b = &r->beams[tb->beam_first + s];
            bool ok = b->batch == t && b->sample == tb->sample_first + s &&
                      same_path(r, b, &r->beams[tb->beam_first]) && matched_is_own(r, tb, s);
            bad += !ok;
        }
    }
    /* maximal runs: no beam continues a batch's path in the next sample outside it, unless
     * the run was split (and counted) because the edge orders could not be matched */
    long continued = 0;
    for (int t = 0; t + 1 < r->batch_count; t++) {
        const trace_batch *a = &r->batches[t], *b = &r->batches[t + 1];
        const trace_beam *last = &r->beams[a->beam_first + a->sample_count - 1];
        continued += same_path(r, last, &r->beams[b->beam_first]) &&
                     r->beams[b->beam_first].sample == last->sample + 1;
    }
    /* no two beams share a path and a sample: sorted, such twins would be neighbours. The
     * order of the beams, and so the result on any number of threads, depends on nothing else. */
    long twins = 0;
    for (int i = 1; i < r->beam_count; i++)
        twins += r->beams[i].sample == r->beams[i - 1].sample &&
                 same_path(r, &r->beams[i], &r->beams[i - 1]);
    CHECK(twins == 0);
    CHECK(continued == r->stats.batch_splits);
    CHECK(covered == r->beam_count);
    CHECK(bad == 0);
    if (bad)
        fprintf(stderr, "%s: %d batch invariants broken\n", what, bad);
}

static void check_result(const trace_result *r, const char *what)
{
    const trace_stats *st = &r->stats;
    int bad = 0;
    for (int i = 0; i < r->beam_count; i++)
        bad += !beam_finite(r, &r->beams[i]);
    CHECK(bad == 0);
    CHECK(st->energy_error <= 1e-12);
    CHECK(isfinite(st->incident_flux) && st->incident_flux > 0.0);
    CHECK(st->absorbed_flux >= -1e-15 * st->incident_flux &&
          st->cutoff_flux >= -1e-15 * st->incident_flux);
    CHECK(st->plane_flux <= st->exit_flux * (1 + 1e-15));
    /* beam parts no face receives: only cracks of float-precision faces (the models) */
    CHECK(st->uncovered_flux <= 1e-6 * st->incident_flux);
    /* the cut-off by cause: each part counted once, so the parts make the whole */
    double parts[] = {st->depth_flux, st->dim_flux, st->budget_flux, st->sliver_flux,
                      st->uncovered_flux};
    double sum = 0.0;
    for (int i = 0; i < 5; i++) {
        CHECK(parts[i] >= -1e-15 * st->incident_flux);
        sum += parts[i];
    }
    CHECK(fabs(sum - st->cutoff_flux) <= 1e-12 * st->incident_flux);
    CHECK((st->cut_by_depth > 0) == (st->depth_flux > 0.0) &&
          (st->cut_by_budget > 0) == (st->budget_flux > 0.0));
    if (st->energy_error > 1e-12 || bad)
        fprintf(stderr, "%s: energy error %.3g, %d bad beams\n", what, st->energy_error, bad);
    check_batches(r, what);
}

static unsigned rng_state = 12345u;
static double rnd(void)
{
    rng_state = rng_state * 1664525u + 1013904223u;
    return (rng_state >> 8) / 16777216.0;
}

static void random_hull(scene_polyhedron *p, int n, double scale, vec3 centre)
{
    vec3 pts[32];
    for (int i = 0; i < n; i++) {
        double z = 2 * rnd() - 1, phi = 6.283185307179586 * rnd(), s = sqrt(1 - z * z);
        pts[i] = vec3_madd(centre, vec3_make(s * cos(phi), z, s * sin(phi)), scale);
    }
    fixture_hull(p, pts, n);
}

typedef struct variant {
    const char *material; /* preset name, or NULL for KHR ior/dispersion */
    double ior, dispersion;
    int samples;
    bool polarization_off, absorbing;
    int depth;
} variant;

static const variant variants[] = {
    {NULL, 2.42, 0.36, 3, false, false, 8}, {"n-bk7", 0, 0, 7, false, true, 12},
    {NULL, 1.0, 0.0, 1, false, false, 8},   {NULL, 4.0, 0.0, 1, true, false, 10},
    {"rutile", 0, 0, 5, false, false, 8},   {NULL, 2.42, 5.0, 20, true, false, 6},
    {NULL, 1.5, 0.0, 1, false, false, 64},
};

static void run_variant(const scene_polyhedron *p, vec3 light, const variant *v, const char *what)
{
    fixture f;
    vec3 c = vec3_scale(vec3_add(p->bounds_min, p->bounds_max), 0.5);
    fixture_init(&f, p, v->ior, light, vec3_make(0, 1, 0), p->bounds_min.y - 1.0);
    fixture_samples(&f, v->samples, NULL);
    if (v->absorbing) {
        f.caster.material.attenuation_distance =
            0.3 * vec3_length(vec3_sub(p->bounds_max, p->bounds_min));
        f.caster.material.attenuation_color[0] = 0.7;
        f.caster.material.attenuation_color[1] = 0.5;
        f.caster.material.attenuation_color[2] = 0.2;
    }
    optics_ior_model m = optics_make_khr_ior(v->ior, v->dispersion);
    if (v->material)
        CHECK(optics_ior_preset(v->material, &m));
    trace_desc desc = {.scene = &f.scene,
                       .samples = &f.samples,
                       .ior = &m,
                       .depth = v->depth,
                       .polarization_off = v->polarization_off,
                       .min_flux = v->depth > 20 ? 1e-5 : 0,
                       .max_beams = 200000};
    trace_result r = {0};
    cx_diag d = {0};
    CHECK(trace_run(&desc, &r, &d) == CX_OK);
    if (d.status != CX_OK)
        fprintf(stderr, "%s: %s\n", what, d.message);
    check_result(&r, what);
    /* planar faces near the origin: the pieces cover every beam and the flood fill finds
     * them. Far from the origin (world coordinates resolve 1e-9 of a 1e-4 gem at 3e3) the
     * faces are planar only to that, like float meshes, and hairline cracks appear. */
    bool exact = vec3_length(c) < 1e3 * vec3_length(vec3_sub(p->bounds_max, p->bounds_min));
    CHECK(!exact || r.stats.uncovered_flux <= 1e-12 * r.stats.incident_flux);
    CHECK(!exact || r.stats.flood_fallbacks == 0);
    if (exact &&
        (r.stats.flood_fallbacks || r.stats.uncovered_flux > 1e-12 * r.stats.incident_flux))
        fprintf(stderr, "%s: %ld fallbacks, uncovered %.3g\n", what, r.stats.flood_fallbacks,
                r.stats.uncovered_flux / r.stats.incident_flux);
    trace_result_free(&r);
    fixture_free(&f);
}

static void shapes(void)
{
    const vec3 lights[] = {{0, -1, 0}, {0.5, -1, 0.2}, {1, -0.05, 0}, {-0.3, -1, -0.7}, {0, 1, 0}};
    for (int shape = 0; shape < 6; shape++) {
        scene_polyhedron p;
        if (shape == 0)
            fixture_box(&p, vec3_make(-0.5, -0.5, -0.5), vec3_make(0.5, 0.5, 0.5));
        else if (shape == 1) /* an octahedron */
            fixture_hull(
                &p, (vec3[6]){{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
                6);
        else if (shape == 2) /* tiny and far from the origin */
            random_hull(&p, 14, 1e-4, vec3_make(3e3, 1e2, -2e3));
        else if (shape == 3) /* huge */
            random_hull(&p, 20, 1e4, vec3_make(0, 0, 0));
        else
            random_hull(&p, 10 + 4 * shape, 1.0, vec3_make(0.1, 0.2, 0.3));
        for (size_t l = 0; l < sizeof lights / sizeof lights[0]; l++)
            for (size_t v = 0; v < sizeof variants / sizeof variants[0]; v++) {
                char what[96];
                snprintf(what, sizeof what, "shape %d light %zu variant %zu", shape, l, v);
                run_variant(&p, lights[l], &variants[v], what);
            }
        fixture_free_poly(&p);
    }
}

/* The same beam, bit for bit, its polygon and path included (read through vertex_first and
 * event_first: where in the arrays a run puts them is its own affair). */
static bool same_beam(const trace_result *ra, const trace_beam *a, const trace_result *rb,
                      const trace_beam *b)
{
    return a->sample == b->sample && a->caster == b->caster && a->batch == b->batch &&
           a->vertex_count == b->vertex_count && a->event_count == b->event_count &&
           a->reaches_plane == b->reaches_plane && same_point(a->dir, b->dir) &&
           a->flux == b->flux && memcmp(a->stokes, b->stokes, sizeof a->stokes) == 0 &&
           a->optical_path == b->optical_path &&
           memcmp(ra->vertices + a->vertex_first, rb->vertices + b->vertex_first,
                  sizeof *ra->vertices * (size_t)a->vertex_count) == 0 &&
           memcmp(ra->events + a->event_first, rb->events + b->event_first,
                  sizeof *ra->events * (size_t)a->event_count) == 0;
}

static bool same_batch(const trace_batch *a, const trace_batch *b)
{
    return a->sample_first == b->sample_first && a->sample_count == b->sample_count &&
           a->vertex_count == b->vertex_count && a->vertex_first == b->vertex_first &&
           a->beam_first == b->beam_first;
}

/* True when a and b hold the same beams, polygons, paths and batches, bit for bit. */
static bool same_result(const trace_result *a, const trace_result *b)
{
    if (a->beam_count != b->beam_count || a->batch_count != b->batch_count ||
        a->vertex_count != b->vertex_count || a->event_count != b->event_count ||
        a->batch_vertex_count != b->batch_vertex_count)
        return false;
    int diff = 0;
    for (int i = 0; i < a->beam_count; i++)
        diff += !same_beam(a, &a->beams[i], b, &b->beams[i]);
    for (int i = 0; i < a->batch_count; i++)
        diff += !same_batch(&a->batches[i], &b->batches[i]);
    return diff == 0 &&
           memcmp(a->batch_vertices, b->batch_vertices,
                  sizeof *a->batch_vertices * (size_t)a->batch_vertex_count) == 0;
}

/* A random 16-point gem of diamond-like glass, lit from above at a slant, in 3 samples. */
static void random_gem(scene_polyhedron *p, fixture *f, optics_ior_model *m)
{
    random_hull(p, 16, 1.0, vec3_make(0, 0, 0));
    fixture_init(f, p, 2.42, vec3_make(0.3, -1, 0.1), vec3_make(0, 1, 0), -2.0);
    fixture_samples(f, 3, NULL);
    *m = optics_make_khr_ior(2.42, 0.36);
}

/* trace_run twice on the same result gives the same output (storage is reused). */
static void repeatable(void)
{
    scene_polyhedron p;
    fixture f;
    optics_ior_model m;
    random_gem(&p, &f, &m);
    trace_desc desc = {.scene = &f.scene, .samples = &f.samples, .ior = &m};
    trace_result a = {0}, b = {0};
    cx_diag d = {0};
    CHECK(trace_run(&desc, &a, &d) == CX_OK);
    CHECK(trace_run(&desc, &b, &d) == CX_OK);
    CHECK(trace_run(&desc, &b, &d) == CX_OK);
    CHECK(a.beam_count > 0 && a.batch_count > 0);
    CHECK(same_result(&a, &b));
    CHECK(a.stats.exit_flux == b.stats.exit_flux && a.stats.cutoff_flux == b.stats.cutoff_flux);
    /* the budget cuts, and says so, and the balance still closes */
    desc.max_beams = 10;
    CHECK(trace_run(&desc, &b, &d) == CX_OK);
    CHECK(b.beam_count == 10 && b.stats.cut_by_budget > 0 && b.stats.energy_error <= 1e-12);
    trace_result_free(&a);
    trace_result_free(&b);
    fixture_free(&f);
    fixture_free_poly(&p);
}

/* A result traced again keeps its caster's set-up (neighbours, walk starts) only for the same
 * geometry: after another gem, and after this gem's vertices moved in place, it traces what a
 * fresh result traces. */
static void setup_reused(void)
{
    scene_polyhedron p, q;
    fixture f, g;
    optics_ior_model m;
    random_gem(&p, &f, &m);
    random_hull(&q, 16, 1.0, vec3_make(0, 0, 0));
    fixture_init(&g, &q, 2.42, vec3_make(0.3, -1, 0.1), vec3_make(0, 1, 0), -2.0);
    fixture_samples(&g, 3, NULL);
    trace_desc a = {.scene = &f.scene, .samples = &f.samples, .ior = &m};
    trace_desc b = {.scene = &g.scene, .samples = &g.samples, .ior = &m};
    trace_result reused = {0}, fresh = {0};
    cx_diag d = {0};
    CHECK(trace_run(&a, &reused, &d) == CX_OK && trace_run(&b, &reused, &d) == CX_OK);
    CHECK(trace_run(&b, &fresh, &d) == CX_OK && same_result(&reused, &fresh));
    /* the same faces, moved: scaled by 1.25 about the origin, planes and all (the scene's
     * caster shares q's arrays) */
    for (int v = 0; v < q.vertex_count; v++)
        q.vertices[v] = vec3_scale(q.vertices[v], 1.25);
    for (int k = 0; k < q.face_count; k++)
        q.face_planes[k].d *= 1.25;
    trace_result moved = {0};
    CHECK(trace_run(&b, &reused, &d) == CX_OK && trace_run(&b, &moved, &d) == CX_OK);
    CHECK(same_result(&reused, &moved) && !same_result(&moved, &fresh));
    trace_result_free(&reused);
    trace_result_free(&fresh);
    trace_result_free(&moved);
    fixture_free(&f);
    fixture_free(&g);
    fixture_free_poly(&p);
    fixture_free_poly(&q);
}

static bool close_flux(double a, double b, double scale)
{
    return fabs(a - b) <= 1e-14 * scale;
}

/* The pairs shared out over threads: the same beams, batches and counts as on one thread, the
 * energy totals to rounding; two casters, so the merge must keep the caster-major order. */
static void threads_match(void)
{
    scene_polyhedron p, q;
    random_hull(&p, 16, 1.0, vec3_make(0, 0, 0));
    random_hull(&q, 12, 0.7, vec3_make(3, 0.5, -1));
    fixture f;
    fixture_init(&f, &p, 2.42, vec3_make(0.3, -1, 0.1), vec3_make(0, 1, 0), -2.0);
    fixture_samples(&f, 7, NULL);
    scene_caster two[2] = {f.caster, f.caster};
    two[1].poly = q;
    f.scene.casters = two;
    f.scene.caster_count = 2;
    optics_ior_model m[2] = {optics_make_khr_ior(2.42, 0.36), optics_make_khr_ior(1.7, 0.2)};
    trace_desc desc = {.scene = &f.scene, .samples = &f.samples, .ior = m};
    trace_result one = {0}, many = {0};
    cx_diag d = {0};
    CHECK(trace_run(&desc, &one, &d) == CX_OK);
    CHECK(one.beam_count > 100);
    const int counts[] = {2, 3, 7, TRACE_MAX_THREADS};
    for (size_t k = 0; k < sizeof counts / sizeof counts[0]; k++) {
        desc.threads = counts[k];
        CHECK(trace_run(&desc, &many, &d) == CX_OK);
        CHECK(same_result(&one, &many));
        const trace_stats *a = &one.stats, *b = &many.stats;
        CHECK(a->cut_by_depth == b->cut_by_depth && a->cut_by_flux == b->cut_by_flux &&
              a->missed_plane == b->missed_plane && a->cut_by_sliver == b->cut_by_sliver &&
              a->beams == b->beams && a->batches == b->batches);
        double e = a->incident_flux;
        CHECK(close_flux(a->incident_flux, b->incident_flux, e) &&
              close_flux(a->exit_flux, b->exit_flux, e) &&
              close_flux(a->plane_flux, b->plane_flux, e) &&
              close_flux(a->cutoff_flux, b->cutoff_flux, e) && b->energy_error <= 1e-13);
    }
    /* a budget the run just fits in: the workers share it, so none cuts (an equal share each
     * would be spent by the one with the most beams) */
    desc.max_beams = one.beam_count + 1;
    for (size_t k = 0; k < sizeof counts / sizeof counts[0]; k++) {
        desc.threads = counts[k];
        CHECK(trace_run(&desc, &many, &d) == CX_OK);
        CHECK(same_result(&one, &many) && many.stats.cut_by_budget == 0);
    }
    /* a budget the workers spend: the run is redone in order, so it cuts as on one thread (at
     * a cut-off given, which is not raised to fit the budget as the default is) */
    desc.threads = 1;
    desc.max_beams = one.beam_count / 2;
    desc.min_flux = TRACE_DEFAULT_MIN_FLUX;
    CHECK(trace_run(&desc, &one, &d) == CX_OK);
    desc.threads = 3;
    CHECK(trace_run(&desc, &many, &d) == CX_OK);
    CHECK(one.stats.cut_by_budget > 0 && same_result(&one, &many) &&
          one.stats.cutoff_flux == many.stats.cutoff_flux);
    desc.threads = TRACE_MAX_THREADS + 1;
    CHECK(trace_run(&desc, &many, &d) == CX_INPUT);
    trace_result_free(&one);
    trace_result_free(&many);
    fixture_free(&f);
    fixture_free_poly(&p);
    fixture_free_poly(&q);
}

static void refusals(void)
{
    scene_polyhedron p;
    fixture_box(&p, vec3_make(-1, -1, -1), vec3_make(1, 1, 1));
    fixture f;
    fixture_init(&f, &p, 1.5, vec3_make(0, -1, 0), vec3_make(0, 1, 0), -2.0);
    trace_desc desc = {.scene = &f.scene, .samples = &f.samples};
    trace_result r = {0};
    cx_diag d = {0};
    f.light.type = SCENE_LIGHT_POINT;
    CHECK(trace_run(&desc, &r, &d) == CX_INPUT && strstr(d.message, "point") != NULL);
    f.light.type = SCENE_LIGHT_DIRECTIONAL;
    f.caster.poly.convex = false;
    d = (cx_diag){0};
    CHECK(trace_run(&desc, &r, &d) == CX_INPUT && strstr(d.message, "convex") != NULL);
    f.caster.poly.convex = true;
    CHECK(!trace_needs_dispersion(&f.scene, NULL));
    f.caster.material.dispersion = 0.5;
    CHECK(trace_needs_dispersion(&f.scene, NULL));
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
}

static bool is_model(const char *name)
{
    size_t n = strlen(name);
    return (n > 5 && strcmp(name + n - 5, ".gltf") == 0) ||
           (n > 4 && strcmp(name + n - 4, ".glb") == 0);
}

/* Every model in models/ under several lights closes its energy balance. */
static void models(const char *dir)
{
    DIR *dp = opendir(dir);
    CHECK(dp != NULL);
    if (!dp)
        return;
    int traced = 0;
    struct dirent *e;
    const vec3 lights[] = {{0, -1, 0}, {0.5, -0.866, 0}, {0.2, -0.5, 0.7}, {-0.9, -0.1, 0.3}};
    while ((e = readdir(dp)) != NULL) {
        if (!is_model(e->d_name))
            continue;
        scene s;
        cx_diag d = {0};
        if (!check_load_model(dir, e->d_name, &s))
            continue;
        optics_samples sm;
        CHECK(optics_samples_init(&sm, &(optics_samples_desc){.count = 3}, &d) == CX_OK);
        for (size_t l = 0; l < sizeof lights / sizeof lights[0]; l++) {
            CHECK(scene_set_light_direction(&s, lights[l], &d) == CX_OK);
            trace_result r = {0};
            trace_desc desc = {.scene = &s, .samples = &sm};
            cx_diag td = {0};
            cx_status st = trace_run(&desc, &r, &td);
            if (st == CX_OK) {
                check_result(&r, e->d_name);
                traced++;
                /* The gems are symmetric: rays through edges and vertices are common. The
                 * result is still the same bit for bit when traced again (caches warm) and
                 * on 3 threads (caches split between workers). */
                trace_result again = {0};
                CHECK(trace_run(&desc, &again, &td) == CX_OK &&
                      trace_run(&desc, &again, &td) == CX_OK && same_result(&r, &again));
                desc.threads = 3;
                CHECK(trace_run(&desc, &again, &td) == CX_OK && same_result(&r, &again));
                check_result(&again, e->d_name); /* the workers' counts and sums merged */
                trace_result_free(&again);
            } else {
                printf("%s: not traced: %s\n", e->d_name, td.message);
                CHECK(st == CX_INPUT);
            }
            trace_result_free(&r);
        }
        optics_samples_deinit(&sm);
        scene_free(&s);
    }
    closedir(dp);
    CHECK(traced > 0);
    printf("models: %d traces balanced\n", traced);
}

/* The share of each sample's exit flux that the default cut-off loses (against a trace cut a
 * thousand times finer) into loss[0 .. n); returns the share of all the exit flux. */
static double cutoff_loss(const scene *s, int n, double *loss)
{
    optics_samples sm;
    cx_diag d = {0};
    CHECK(optics_samples_init(&sm, &(optics_samples_desc){.count = n}, &d) == CX_OK);
    double exit[2][64] = {{0}}, all[2] = {0};
    for (int fine = 0; fine < 2; fine++) {
        trace_desc desc = {
            .scene = s, .samples = &sm, .min_flux = fine ? 1e-3 * TRACE_DEFAULT_MIN_FLUX : 0.0};
        trace_result r = {0};
        CHECK(trace_run(&desc, &r, &d) == CX_OK && r.stats.cut_by_budget == 0);
        for (int i = 0; i < r.beam_count; i++)
            exit[fine][r.beams[i].sample] += r.beams[i].flux;
        all[fine] = r.stats.exit_flux;
        trace_result_free(&r);
    }
    for (int k = 0; k < n; k++)
        loss[k] = 1.0 - exit[0][k] / exit[1][k];
    optics_samples_deinit(&sm);
    return 1.0 - all[0] / all[1];
}

/* The flux cut-off is a share of each beam's own sample's incident flux, so on the brilliant
 * every sample loses about the same share of its exit flux to it (a cut-off relative to the
 * whole incident flux cut the red sample of three 18 times deeper than the green one, in
 * share, and so shifted the caustic's colours), and that share does not grow with N (the
 * same cut-off would have cut each of N samples N/3 times deeper than at N = 3). */
static void cutoff_per_sample(const char *dir)
{
    scene s;
    if (!check_load_model(dir, "brilliant.gltf", &s))
        return;
    double loss3[3], loss12[12];
    double all3 = cutoff_loss(&s, 3, loss3), all12 = cutoff_loss(&s, 12, loss12);
    double lo = loss3[0], hi = loss3[0];
    for (int k = 1; k < 3; k++)
        lo = fmin(lo, loss3[k]), hi = fmax(hi, loss3[k]);
    CHECK(lo > 0.0 && hi <= 1.5 * lo);
    CHECK(all3 > 0.0 && all12 >= all3 / 1.5 && all12 <= 1.5 * all3);
    printf("cut-off: samples of N = 3 lose %.3g %%, %.3g %%, %.3g %% of their exit flux; all "
           "%.3g %% at N = 3, %.3g %% at N = 12\n",
           100 * loss3[0], 100 * loss3[1], 100 * loss3[2], 100 * all3, 100 * all12);
    scene_free(&s);
}

/* The brilliant under its own light at N = 3, for the cut-off checks below. */
typedef struct brilliant3 {
    scene s;
    optics_samples sm;
} brilliant3;

static bool brilliant3_load(const char *dir, brilliant3 *b)
{
    if (!check_load_model(dir, "brilliant.gltf", &b->s))
        return false;
    cx_diag d = {0};
    CHECK(optics_samples_init(&b->sm, &(optics_samples_desc){.count = 3}, &d) == CX_OK);
    return true;
}

static void brilliant3_free(brilliant3 *b)
{
    optics_samples_deinit(&b->sm);
    scene_free(&b->s);
}

/* min_flux_auto lowers the cut-off tenfold until it takes at most TRACE_AUTO_DIM_SHARE of the
 * incident flux: on the brilliant the default's 0.36 % takes a second pass at 3e-7. Where the
 * lower cut-off would spend the budget, the run keeps the one before. */
static void cutoff_auto(const char *dir)
{
    brilliant3 b;
    if (!brilliant3_load(dir, &b))
        return;
    cx_diag d = {0};
    trace_desc desc = {.scene = &b.s, .samples = &b.sm};
    trace_result plain = {0}, automatic = {0};
    CHECK(trace_run(&desc, &plain, &d) == CX_OK);
    const trace_stats *p = &plain.stats, *a = &automatic.stats;
    CHECK(p->min_flux == TRACE_DEFAULT_MIN_FLUX && p->min_flux_passes == 1);
    CHECK(p->dim_flux > TRACE_AUTO_DIM_SHARE * p->incident_flux);
    desc.min_flux_auto = true;
    CHECK(trace_run(&desc, &automatic, &d) == CX_OK);
    CHECK(a->min_flux == TRACE_DEFAULT_MIN_FLUX / 10 && a->min_flux_passes == 2);
    CHECK(a->dim_flux <= TRACE_AUTO_DIM_SHARE * a->incident_flux && a->energy_error <= 1e-12);
    CHECK(automatic.beam_count > plain.beam_count);
    /* a budget between the two passes' beams: the lower cut-off spends it and is undone */
    desc.max_beams = (plain.beam_count + automatic.beam_count) / 2;
    CHECK(trace_run(&desc, &automatic, &d) == CX_OK);
    CHECK(a->min_flux == TRACE_DEFAULT_MIN_FLUX && a->min_flux_passes == 3 &&
          a->cut_by_budget == 0 && automatic.beam_count == plain.beam_count);
    trace_result_free(&plain);
    trace_result_free(&automatic);
    brilliant3_free(&b);
}

/* How many of the entry faces that send light out in `all` send some out in r too. */
static int faces_kept(const trace_result *all, const trace_result *r, int *lit)
{
    bool seen[256] = {false}, kept[256] = {false};
    for (int i = 0; i < all->beam_count; i++)
        seen[all->events[all->beams[i].event_first].face & 255] = true;
    for (int i = 0; i < r->beam_count; i++)
        kept[r->events[r->beams[i].event_first].face & 255] = true;
    int n = 0;
    *lit = 0;
    for (int f = 0; f < 256; f++)
        *lit += seen[f], n += seen[f] && kept[f];
    return n;
}

/* The default cut-off whose pass spends the budget is raised until the beams fit, so that no
 * face is left dark; a cut-off the caller gives is kept, and the budget cuts the faces traced
 * last. On the brilliant, with a budget of three quarters of its default beams. */
static void cutoff_fit(const char *dir)
{
    brilliant3 b;
    if (!brilliant3_load(dir, &b))
        return;
    cx_diag d = {0};
    trace_desc desc = {.scene = &b.s, .samples = &b.sm};
    trace_result plain = {0}, fitted = {0}, given = {0};
    CHECK(trace_run(&desc, &plain, &d) == CX_OK && !plain.stats.min_flux_raised);
    desc.max_beams = plain.beam_count * 3 / 4;
    CHECK(trace_run(&desc, &fitted, &d) == CX_OK);
    const trace_stats *st = &fitted.stats;
    CHECK(st->min_flux_raised && st->cut_by_budget == 0 && st->min_flux_passes == 2);
    CHECK_REL(st->min_flux, TRACE_DEFAULT_MIN_FLUX * TRACE_FIT_FACTOR, 1e-15);
    CHECK(fitted.beam_count <= desc.max_beams && st->energy_error <= 1e-12);
    desc.min_flux = TRACE_DEFAULT_MIN_FLUX;
    CHECK(trace_run(&desc, &given, &d) == CX_OK);
    CHECK(!given.stats.min_flux_raised && given.stats.cut_by_budget > 0 &&
          given.beam_count == desc.max_beams);
    int lit, fit = faces_kept(&plain, &fitted, &lit), cut = faces_kept(&plain, &given, &lit);
    printf("budget of %ld beams: the default raised to %g keeps light from %d of %d faces, "
           "%g cut by the budget from %d\n",
           desc.max_beams, st->min_flux, fit, lit, TRACE_DEFAULT_MIN_FLUX, cut);
    CHECK(fit == lit && cut < lit);
    /* on threads the raise ends where it ends on one: the passes that spend the budget are
     * given up without a redo in order, and the last one is the same result */
    desc.min_flux = 0.0;
    for (int threads = 2; threads <= 7; threads += 5) {
        desc.threads = threads;
        CHECK(trace_run(&desc, &given, &d) == CX_OK);
        CHECK(given.stats.min_flux == st->min_flux &&
              given.stats.min_flux_passes == st->min_flux_passes &&
              given.stats.cut_by_budget == 0 && same_result(&fitted, &given));
    }
    trace_result_free(&plain);
    trace_result_free(&fitted);
    trace_result_free(&given);
    brilliant3_free(&b);
}

/* Deep paths take more than a beam's share of the budget's memory: the bytes bind before the
 * beam count, the kept results stay within them (past them by the last beam's at most: far
 * less than 16 kB here), the energy balance closes, and on threads the run is cut as on one. */
static void byte_budget(void)
{
    scene_polyhedron p;
    fixture f;
    optics_ior_model m;
    random_gem(&p, &f, &m);
    trace_desc desc = {.scene = &f.scene,
                       .samples = &f.samples,
                       .ior = &m,
                       .depth = 300,
                       .min_flux = -1.0,
                       .max_beams = 4000};
    trace_result one = {0}, many = {0};
    cx_diag d = {0};
    CHECK(trace_run(&desc, &one, &d) == CX_OK);
    long bytes = trace_kept_bytes(&one);
    CHECK(one.stats.max_bytes == desc.max_beams * TRACE_BYTES_PER_BEAM);
    CHECK(one.stats.cut_by_budget > 0 && one.beam_count < desc.max_beams / 2);
    CHECK(bytes >= one.stats.max_bytes && bytes < one.stats.max_bytes + 16384);
    check_result(&one, "byte budget");
    desc.threads = 3;
    CHECK(trace_run(&desc, &many, &d) == CX_OK);
    CHECK(same_result(&one, &many) && one.stats.cutoff_flux == many.stats.cutoff_flux);
    printf("byte budget: %d beams of %ld bytes each on average\n", one.beam_count,
           bytes / (one.beam_count > 0 ? one.beam_count : 1));
    trace_result_free(&one);
    trace_result_free(&many);
    fixture_free(&f);
    fixture_free_poly(&p);
}

/* What trace_desc.progress was told, in order. */
typedef struct progress_log {
    int calls, batch_calls, last_pass, highest_pass;
    double last_done, batch_min_flux;
    bool ordered; /* passes in order, the batching last, done in [0, 1] and rising in each */
} progress_log;

static void log_progress(void *user, int pass, double min_flux, double done)
{
    progress_log *g = user;
    bool batching = pass == TRACE_PROGRESS_BATCHING;
    bool in_order = g->calls == 0 ? pass == 0
                    : batching    ? true
                                  : g->last_pass != TRACE_PROGRESS_BATCHING && pass >= g->last_pass;
    bool rising = g->calls == 0 || pass != g->last_pass || done >= g->last_done;
    g->ordered = g->ordered && in_order && rising && done >= 0.0 && done <= 1.0;
    if (batching) {
        g->ordered = g->ordered && (g->batch_calls > 0 || done == 0.0) && done < 1.0;
        g->batch_calls++;
        g->batch_min_flux = min_flux;
    } else if (pass > g->highest_pass) {
        g->highest_pass = pass;
    }
    g->calls++;
    g->last_pass = pass, g->last_done = done;
}

/* The progress of a run: each pass from 0 up, the share of faces rising, then the batching
 * of the kept beams (87 015 at N = 20 on the brilliant with --min-flux auto, reported every
 * 16 384 from 0). */
static void progress_reported(const char *dir)
{
    scene s;
    if (!check_load_model(dir, "brilliant.gltf", &s))
        return;
    cx_diag d = {0};
    optics_samples sm;
    CHECK(optics_samples_init(&sm, &(optics_samples_desc){.count = 20}, &d) == CX_OK);
    progress_log g = {.ordered = true};
    trace_desc desc = {.scene = &s, .samples = &sm, .min_flux_auto = true,
                       .progress = log_progress, .progress_user = &g};
    trace_result r = {0};
    CHECK(trace_run(&desc, &r, &d) == CX_OK);
    CHECK(g.ordered && g.last_pass == TRACE_PROGRESS_BATCHING);
    CHECK(g.highest_pass == r.stats.min_flux_passes - 1 && r.stats.min_flux_passes > 1);
    /* at 0 and at the first batch past each 16 384 · k < beams (a batch holds at most one
     * beam per sample, so only the last batch can hide a k) */
    int most = 1 + (r.beam_count - 1) / 16384, least = 1 + (r.beam_count - sm.count) / 16384;
    CHECK(r.beam_count > 3 * 16384 && g.batch_calls >= least && g.batch_calls <= most);
    CHECK(g.batch_min_flux == r.stats.min_flux);
    trace_result_free(&r);
    optics_samples_deinit(&sm);
    scene_free(&s);
}

int main(int argc, char **argv)
{
    shapes();
    repeatable();
    setup_reused();
    threads_match();
    byte_budget();
    refusals();
    if (argc > 1) {
        models(argv[1]);
        cutoff_per_sample(argv[1]);
        cutoff_auto(argv[1]);
        cutoff_fit(argv[1]);
        progress_reported(argv[1]);
    }
    return check_finish();
}
