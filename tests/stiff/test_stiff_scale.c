/* Extreme sizes through the exact tracer (DESIGN §7): the same gem at 1e-4 m and 1e4 m and
 * 1e6 m from the origin casts the same caustic up to scale; N = 1 and N = 1000 samples; a
 * mesh of 10⁶ triangles is built and traced in bounded time and memory, and the beam budget
 * cuts what it must and counts it; a sphere tessellated finer keeps its light. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "check.h"
#include "stiff.h"

static const double pi = 3.14159265358979323846;

static void gem_points(vec3 *pts, int n, double scale, vec3 origin)
{
    unsigned seed = 4242u;
    for (int i = 0; i < n; i++) {
        seed = seed * 1664525u + 1013904223u;
        double z = 2.0 * (seed >> 8) / 16777216.0 - 1.0;
        seed = seed * 1664525u + 1013904223u;
        double phi = 2.0 * pi * (seed >> 8) / 16777216.0, s = sqrt(1 - z * z);
        pts[i] = vec3_madd(origin, vec3_make(s * cos(phi), 0.6 * z, s * sin(phi)), scale);
    }
}

/* What "the same caustic" is measured by: fluxes over scale², and the flux-weighted centre
 * and spread of the footprints on the plane, relative to the gem's origin, over scale. */
typedef struct caustic {
    double incident, exit, plane;
    double centre[3], spread;
    int beams;
} caustic;

static caustic trace_at(double scale, vec3 origin)
{
    vec3 pts[18];
    gem_points(pts, 18, scale, origin);
    scene_polyhedron p;
    fixture_hull(&p, pts, 18);
    fixture f;
    fixture_init(&f, &p, 2.42, vec3_make(0.3, -1, 0.2), vec3_make(0, 1, 0), origin.y - 1.5 * scale);
    fixture_samples(&f, 3, NULL);
    optics_ior_model m = optics_make_khr_ior(2.42, 0.36);
    trace_desc desc = {.scene = &f.scene, .samples = &f.samples, .ior = &m};
    trace_result r = {0};
    CHECK(stiff_trace(&desc, &r, "scale"));
    double s2 = scale * scale;
    caustic c = {.incident = r.stats.incident_flux / s2,
                 .exit = r.stats.exit_flux / s2,
                 .plane = r.stats.plane_flux / s2,
                 .beams = r.beam_count};
    double w = 0.0, m2 = 0.0;
    const scene_plane *pl = &f.scene.plane;
    for (int i = 0; i < r.beam_count; i++) {
        const trace_beam *b = &r.beams[i];
        /* beams at grazing angles to the plane magnify any rounding by 1/cos²: the caustic
         * compared is the one within a few sizes of the gem */
        if (!b->reaches_plane || fabs(vec3_dot(pl->normal, b->dir)) < 0.2)
            continue;
        /* in the gem's frame, x = (world − origin) / scale, the plane is n·x = (d − n·origin)
         * / scale; the polygon's area centroid (unmoved when rounding merges two vertices far
         * from the origin) goes to the plane along the beam */
        const vec3 *wv = r.vertices + b->vertex_first;
        vec3 v0 = vec3_scale(vec3_sub(wv[0], origin), 1.0 / scale), v = {0, 0, 0};
        double area = 0.0;
        for (int j = 1; j + 1 < b->vertex_count; j++) {
            vec3 v1 = vec3_scale(vec3_sub(wv[j], origin), 1.0 / scale);
            vec3 v2 = vec3_scale(vec3_sub(wv[j + 1], origin), 1.0 / scale);
            double a = vec3_length(vec3_cross(vec3_sub(v1, v0), vec3_sub(v2, v0)));
            v = vec3_madd(v, vec3_add(v0, vec3_add(v1, v2)), a / 3.0);
            area += a;
        }
        v = vec3_scale(v, 1.0 / area);
        double d_rel = (pl->d - vec3_dot(pl->normal, origin)) / scale;
        vec3 hit =
            vec3_madd(v, b->dir, (d_rel - vec3_dot(pl->normal, v)) / vec3_dot(pl->normal, b->dir));
        w += b->flux;
        c.centre[0] += b->flux * hit.x, c.centre[1] += b->flux * hit.y;
        c.centre[2] += b->flux * hit.z;
        m2 += b->flux * vec3_dot(hit, hit);
    }
    for (int k = 0; k < 3; k++)
        c.centre[k] /= w;
    c.spread = sqrt(m2 / w - (c.centre[0] * c.centre[0] + c.centre[1] * c.centre[1] +
                              c.centre[2] * c.centre[2]));
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
    return c;
}

static void same_caustic(void)
{
    caustic ref = trace_at(1.0, vec3_make(0, 0, 0));
    const struct {
        double scale, far;
    } cases[] = {{1e-4, 0.0}, {1e4, 0.0}, {1e-4, 1e6}, {1.0, 1e6}, {1e4, 1e6}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        vec3 origin = vec3_scale(vec3_make(0.6, 0.48, 0.64), cases[k].far);
        caustic c = trace_at(cases[k].scale, origin);
        /* world coordinates resolve 2.2e-16 × 1e6 m: 2e-6 of a 1e-4 m gem */
        double tol = cases[k].far > 0.0 ? 1e-9 + 4e-16 * cases[k].far / cases[k].scale : 1e-9;
        CHECK_REL(c.incident, ref.incident, tol);
        CHECK_REL(c.exit, ref.exit, tol);
        CHECK_REL(c.plane, ref.plane, tol);
        double dc = 0.0;
        for (int i = 0; i < 3; i++)
            dc = fmax(dc, fabs(c.centre[i] - ref.centre[i]));
        CHECK(dc <= 10 * tol * ref.spread);
        CHECK_REL(c.spread, ref.spread, 10 * tol);
        printf("scale %g at %g m: %d beams (%d at 1 m), plane flux / scale^2 - ref = %.2g, "
               "centre moved %.2g, spread %.2g of the unit gem's\n",
               cases[k].scale, cases[k].far, c.beams, ref.beams, c.plane / ref.plane - 1,
               dc / ref.spread, c.spread / ref.spread - 1);
    }
}

/* N = 1 and N = 1000: the samples' luminance shares sum to one, so the incident flux is the
 * same; the balance holds and N = 1000 stays within its time. */
static void sample_counts(void)
{
    vec3 pts[10];
    gem_points(pts, 10, 1.0, vec3_make(0, 0, 0));
    scene_polyhedron p;
    fixture_hull(&p, pts, 10);
    double incident[2], ms[2];
    int counts[2] = {1, 1000};
    for (int k = 0; k < 2; k++) {
        fixture f;
        fixture_init(&f, &p, 1.5, vec3_make(0.3, -1, 0.2), vec3_make(0, 1, 0), -2.0);
        fixture_samples(&f, counts[k], NULL);
        optics_ior_model m = optics_make_khr_ior(1.5, 0.5);
        trace_desc desc = {.scene = &f.scene, .samples = &f.samples, .ior = &m, .depth = 4};
        trace_result r = {0};
        double t0 = stiff_now();
        CHECK(stiff_trace(&desc, &r, "sample count"));
        ms[k] = 1e3 * (stiff_now() - t0);
        incident[k] = r.stats.incident_flux;
        long covered = 0;
        for (int t = 0; t < r.batch_count; t++)
            covered += r.batches[t].sample_count;
        CHECK(covered == r.beam_count);
        printf("N = %d: %d beams, %d batches, energy error %.2g, %.1f ms\n", counts[k],
               r.beam_count, r.batch_count, r.stats.energy_error, ms[k]);
        trace_result_free(&r);
        fixture_free(&f);
    }
    CHECK_REL(incident[0], incident[1], 1e-12);
    fixture_free_poly(&p);
}

/* A UV sphere of bands × sectors quads (planar trapezoids) and triangle-fan caps: about
 * 2 · bands · sectors triangles. */
static int uv_sphere(int bands, int sectors, vec3 **pos, int **idx)
{
    int nv = (bands - 1) * sectors + 2, nt = 2 * sectors * (bands - 1);
    *pos = malloc(sizeof **pos * (size_t)nv);
    *idx = malloc(sizeof **idx * 3 * (size_t)nt);
    (*pos)[0] = vec3_make(0, 1, 0);
    (*pos)[nv - 1] = vec3_make(0, -1, 0);
    for (int b = 1; b < bands; b++)
        for (int s = 0; s < sectors; s++) {
            double th = pi * b / bands, ph = 2 * pi * s / sectors;
            (*pos)[1 + (b - 1) * sectors + s] =
                vec3_make(sin(th) * cos(ph), cos(th), sin(th) * sin(ph));
        }
    int t = 0, *x = *idx;
#define RING(b, s) (1 + ((b)-1) * sectors + ((s) % sectors))
    for (int s = 0; s < sectors; s++) {
        x[t++] = 0, x[t++] = RING(1, s + 1), x[t++] = RING(1, s);
        x[t++] = nv - 1, x[t++] = RING(bands - 1, s), x[t++] = RING(bands - 1, s + 1);
        for (int b = 1; b + 1 < bands; b++) {
            x[t++] = RING(b, s), x[t++] = RING(b, s + 1), x[t++] = RING(b + 1, s + 1);
            x[t++] = RING(b, s), x[t++] = RING(b + 1, s + 1), x[t++] = RING(b + 1, s);
        }
    }
#undef RING
    return t / 3;
}

static long max_rss_kb(void)
{
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;
}

/* 10⁶ triangles: the build merges the quads into faces, and the trace under a beam budget of
 * 20 000 cuts the rest, counted, with the balance closed; then the mesh is traced whole. Time
 * and peak memory are printed; the bounds asserted are generous (sanitizer builds are ~10×
 * slower). */
static void million_triangles(void);

/* A glass UV sphere (n = 1.5, no dispersion) of unit radius, under the light (0.3, −1, 0.2),
 * with the plane at y = −2. */
typedef struct glass_sphere {
    vec3 *pos;
    int *idx;
    scene_polyhedron p;
    fixture f;
    optics_ior_model m;
} glass_sphere;

static void glass_sphere_init(glass_sphere *g, int bands, int sectors)
{
    int tris = uv_sphere(bands, sectors, &g->pos, &g->idx), nv = (bands - 1) * sectors + 2;
    cx_diag d = {0};
    CHECK(scene_polyhedron_build(&g->p, g->pos, nv, g->idx, tris, "uv sphere", &d) == CX_OK);
    CHECK(g->p.closed && g->p.convex);
    fixture_init(&g->f, &g->p, 1.5, vec3_make(0.3, -1, 0.2), vec3_make(0, 1, 0), -2.0);
    g->m = optics_make_khr_ior(1.5, 0.0);
}

static void glass_sphere_free(glass_sphere *g)
{
    fixture_free(&g->f);
    scene_polyhedron_free(&g->p);
    free(g->pos);
    free(g->idx);
}

/* A 60 × 120 sphere (7000 faces, found by walking) traced whole: the walk's seeds let the
 * flood fill cover every beam (no fallback scans, nothing uncovered). */
static void walked_sphere(void)
{
    glass_sphere g;
    glass_sphere_init(&g, 60, 120);
    CHECK(g.p.face_count > 256);
    trace_desc desc = {.scene = &g.f.scene, .samples = &g.f.samples, .ior = &g.m, .depth = 3};
    trace_result r = {0};
    double t0 = stiff_now();
    CHECK(stiff_trace(&desc, &r, "walked sphere"));
    CHECK(r.stats.flood_fallbacks == 0);
    CHECK(r.stats.uncovered_flux <= 1e-9 * r.stats.incident_flux);
    printf("sphere of %d faces: %d beams, %ld fallbacks, uncovered %.2g, energy error %.2g, "
           "%.2f s\n",
           g.p.face_count, r.beam_count, r.stats.flood_fallbacks,
           r.stats.uncovered_flux / r.stats.incident_flux, r.stats.energy_error, stiff_now() - t0);
    trace_result_free(&r);
    glass_sphere_free(&g);
}

/* The light of a glass sphere does not depend on how finely it is tessellated, once it is
 * fine: at the default cut-off the plane flux of a 60 × 120 and a 150 × 300 sphere (7 080 and
 * 43 110 faces) agree to 0.5 %, and the cut-off takes under 6 % of the incident flux of
 * either. A cut-off of the sample's incident flux alone cut the finer sphere's beams from
 * their first face on: 15 % of its flux, and 6 % less reached the plane. */
static double sphere_plane_share(int bands, int sectors)
{
    glass_sphere g;
    glass_sphere_init(&g, bands, sectors);
    trace_desc desc = {.scene = &g.f.scene, .samples = &g.f.samples, .ior = &g.m};
    trace_result r = {0};
    CHECK(stiff_trace(&desc, &r, "tessellated sphere"));
    const trace_stats *st = &r.stats;
    double share = st->plane_flux / st->incident_flux;
    CHECK(st->dim_flux <= 0.06 * st->incident_flux && st->cut_by_budget == 0);
    printf("sphere of %d faces: %d beams, plane flux %.4f and flux cut-off %.4f of the "
           "incident\n",
           g.p.face_count, r.beam_count, share, st->dim_flux / st->incident_flux);
    trace_result_free(&r);
    glass_sphere_free(&g);
    return share;
}

static void tessellated_sphere(void)
{
    double coarse = sphere_plane_share(60, 120), fine = sphere_plane_share(150, 300);
    CHECK_REL(fine, coarse, 5e-3);
}

static void million_triangles(void)
{
    vec3 *pos;
    int *idx;
    int tris = uv_sphere(500, 1000, &pos, &idx), nv = 499 * 1000 + 2;
    double t0 = stiff_now();
    fixture f;
    scene_polyhedron p;
    cx_diag d = {0};
    CHECK(scene_polyhedron_build(&p, pos, nv, idx, tris, "uv sphere", &d) == CX_OK);
    double build_s = stiff_now() - t0;
    /* quads are planar; near the poles neighbours within the coplanarity tolerance merge,
     * but every face stays planar (no chain of merges around a pole) */
    CHECK(p.closed && p.convex && p.face_count > 400000 && p.face_count <= 500000);
    double flat = 0.0;
    for (int fc = 0; fc < p.face_count; fc++)
        for (int j = 0; j < p.face_vertex_count[fc]; j++) {
            vec3 v = p.vertices[p.face_vertices[p.face_first[fc] + j]];
            flat = fmax(flat, fabs(vec3_dot(p.face_planes[fc].normal, v) - p.face_planes[fc].d));
        }
    CHECK(flat <= 1e-5);
    fixture_init(&f, &p, 1.5, vec3_make(0.3, -1, 0.2), vec3_make(0, 1, 0), -2.0);
    optics_ior_model m = optics_make_khr_ior(1.5, 0.0);
    /* A cut-off well below the 5e-6 of the incident flux that each face's beam carries: the
     * budget, not the cut-off, ends the run. */
    trace_desc desc = {
        .scene = &f.scene, .samples = &f.samples, .ior = &m, .max_beams = 20000, .min_flux = 1e-6};
    trace_result r = {0};
    t0 = stiff_now();
    CHECK(stiff_trace(&desc, &r, "10^6 triangles"));
    double trace_s = stiff_now() - t0;
    CHECK(r.beam_count == 20000 && r.stats.cut_by_budget > 0 && r.stats.max_beams == 20000);
    CHECK(r.stats.budget_flux > 0.0 && r.stats.budget_flux <= r.stats.cutoff_flux);
    CHECK(build_s + trace_s < 120.0);
    printf("%d triangles -> %d faces (flat to %.2g): build %.2f s, trace %.2f s (%d beams, %ld cut "
           "by the "
           "budget, %.3g of the flux cut, %.3g by it), %ld fallbacks, energy error %.2g, peak RSS "
           "%ld MiB\n",
           tris, p.face_count, flat, build_s, trace_s, r.beam_count, r.stats.cut_by_budget,
           r.stats.cutoff_flux / r.stats.incident_flux, r.stats.budget_flux / r.stats.incident_flux,
           r.stats.flood_fallbacks, r.stats.energy_error, max_rss_kb() / 1024);
    /* Traced whole, each face's refracted beam cut up by the far side (a cut-off of 1e-4 keeps
     * its beams over 30 % of the face's flux; at the default the budget would bind, and the
     * cut-off be raised pass by pass to fit it):
     * the walks start next to where they end (a cube map of exit faces), and a beam whose
     * flood fill met a piece too thin to keep is flooded again across every edge, not clipped
     * by all 433 394 faces (each took a minute here). */
    desc.max_beams = 0;
    desc.min_flux = 1e-4;
    t0 = stiff_now();
    cx_diag td = {0};
    CHECK(trace_run(&desc, &r, &td) == CX_OK);
    trace_s = stiff_now() - t0;
    CHECK(r.stats.cut_by_budget == 0 && r.stats.energy_error <= 1e-12);
    /* cracks: the merged faces are flat to 2e-6 only, and the beams are face-sized */
    CHECK(r.stats.uncovered_flux <= 1e-3 * r.stats.incident_flux);
    CHECK(trace_s < 30.0);
    /* Room for the pieces is made as each is cut: it took 6.4 GB (the tests fill what they
     * allocate, MALLOC_PERTURB_) when each level of the depth-first trace made room for a piece
     * on every face. */
    CHECK(max_rss_kb() < 2L * 1024 * 1024);
    printf("traced whole: %.2f s, %d beams, %ld refloods, uncovered %.2g, energy error %.2g\n",
           trace_s, r.beam_count, r.stats.flood_fallbacks,
           r.stats.uncovered_flux / r.stats.incident_flux, r.stats.energy_error);
    /* on 3 threads, which take runs of faces here: the same beams, the totals to rounding */
    trace_result on3 = {0};
    desc.threads = 3;
    CHECK(trace_run(&desc, &on3, &td) == CX_OK);
    CHECK(on3.beam_count == r.beam_count && on3.batch_count == r.batch_count &&
          on3.vertex_count == r.vertex_count && on3.event_count == r.event_count);
    CHECK(fabs(on3.stats.exit_flux - r.stats.exit_flux) <= 1e-12 * r.stats.incident_flux &&
          fabs(on3.stats.plane_flux - r.stats.plane_flux) <= 1e-12 * r.stats.incident_flux);
    trace_result_free(&on3);
    trace_result_free(&r);
    fixture_free(&f);
    scene_polyhedron_free(&p);
    free(pos);
    free(idx);
}

int main(void)
{
    same_caustic();
    sample_counts();
    walked_sphere();
    tessellated_sphere();
    million_triangles();
    return check_finish();
}
