/* Stiff optics through the exact tracer (DESIGN §7): n exactly 1, 1 + 1e-9 and 4, no, tiny and
 * huge dispersion, the critical angle and 1e-12 rad either side, normal and grazing incidence,
 * a light almost parallel to the plane, beams parallel to it, sliver faces. Every case keeps
 * the common invariants (stiff_trace) and asserts its own closed form. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "stiff.h"

static const double pi = 3.14159265358979323846;

static trace_desc desc_for(fixture *f, const optics_ior_model *m)
{
    return (trace_desc){.scene = &f->scene, .samples = &f->samples, .ior = m};
}

static void random_points(vec3 *pts, int n, unsigned seed)
{
    for (int i = 0; i < n; i++) {
        seed = seed * 1664525u + 1013904223u;
        double z = 2.0 * (seed >> 8) / 16777216.0 - 1.0;
        seed = seed * 1664525u + 1013904223u;
        double phi = 2.0 * pi * (seed >> 8) / 16777216.0, s = sqrt(1 - z * z);
        pts[i] = vec3_make(s * cos(phi), 0.7 * z, s * sin(phi));
    }
}

/* n = 1: nothing bends and nothing reflects. Every beam leaves along the light, the plane
 * receives the whole incident flux, and the beams' footprints tile the shadow: their areas
 * add up to the silhouette's area over |cos| of the plane. n = 1 + 1e-9 is the same caustic
 * to 1e-6. */
static void ior_one(double ior, double dir_tol, double refl_tol)
{
    vec3 pts[16];
    random_points(pts, 16, 7u);
    scene_polyhedron p;
    fixture_hull(&p, pts, 16);
    vec3 light = vec3_normalize(vec3_make(0.3, -1, 0.2));
    fixture f;
    fixture_init(&f, &p, ior, light, vec3_make(0, 1, 0), -2.0);
    optics_ior_model m = optics_make_khr_ior(ior, 0.0);
    trace_desc desc = desc_for(&f, &m);
    trace_result r = {0};
    CHECK(stiff_trace(&desc, &r, "ior 1"));
    const trace_stats *t = &r.stats;
    double reflected = 0.0, footprint = 0.0, dir_err = 0.0;
    for (int i = 0; i < r.beam_count; i++) {
        const trace_beam *b = &r.beams[i];
        if (b->event_count == 1)
            reflected += b->flux;
        else
            footprint += stiff_footprint_area(&r, b, &f.scene.plane);
        dir_err = fmax(dir_err, vec3_length(vec3_sub(b->dir, light)));
    }
    double shadow = stiff_silhouette_area(&p, light) / fabs(light.y);
    CHECK(reflected <= refl_tol * t->incident_flux);
    CHECK(dir_err <= dir_tol);
    CHECK_REL(t->plane_flux, t->incident_flux, refl_tol + 1e-12);
    CHECK_REL(footprint, shadow, ior == 1.0 ? 1e-9 : 1e-6);
    printf("ior %.10g: energy error %.2g, plane/incident - 1 = %.2g, reflected %.2g, "
           "shadow area %.12g vs %.12g, direction error %.2g\n",
           ior, t->energy_error, t->plane_flux / t->incident_flux - 1, reflected, footprint, shadow,
           dir_err);
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
}

/* A 1 × 0.2 × 1 slab lit at normal incidence, n = 4, depth 64 and no flux cut-off: the
 * incoherent series in closed form. With R = ((n − 1)/(n + 1))², T = 1 − R, interactions
 * 1, 3, … 63 leave through the bottom (T² R^(2k)), 2, 4, … 64 through the top (T² R^(2k+1)),
 * and the reflection at the 64th is cut by depth (T R^64). */
static void normal_depth64(void)
{
    scene_polyhedron p;
    fixture_box(&p, vec3_make(-0.5, -0.1, -0.5), vec3_make(0.5, 0.1, 0.5));
    fixture f;
    fixture_init(&f, &p, 4.0, vec3_make(0, -1, 0), vec3_make(0, 1, 0), -1.0);
    optics_ior_model m = optics_make_khr_ior(4.0, 0.0);
    trace_desc desc = desc_for(&f, &m);
    desc.depth = 64;
    desc.min_flux = -1.0;
    trace_result r = {0};
    double t0 = stiff_now();
    CHECK(stiff_trace(&desc, &r, "normal incidence, depth 64"));
    double ms = 1e3 * (stiff_now() - t0);
    double R = 0.36, T = 0.64, down = 0.0, up = 0.0;
    for (int k = 0; k < 32; k++) {
        down += T * T * pow(R, 2 * k);
        up += T * T * pow(R, 2 * k + 1);
    }
    int top = fixture_face_towards(&p, vec3_make(0, 1, 0));
    CHECK_REL(stiff_path_flux(&r, (trace_event[]){{top, 'R'}}, 1), R, 1e-14);
    CHECK_REL(r.stats.plane_flux, down, 1e-13);
    CHECK_REL(r.stats.exit_flux, R + down + up, 1e-13);
    CHECK_REL(r.stats.cutoff_flux, T * pow(R, 64), 1e-9);
    CHECK(r.beam_count == 65 && r.stats.cut_by_depth == 1);
    printf("n = 4, depth 64: %d beams, energy error %.2g, plane %.15f (series %.15f), cut "
           "%.3g (T R^64 = %.3g), %.2f ms\n",
           r.beam_count, r.stats.energy_error, r.stats.plane_flux, down, r.stats.cutoff_flux,
           T * pow(R, 64), ms);
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
}

/* Light 89.99° from the slab's top normal: the top face's external reflection is the textbook
 * Fresnel value at cos θ = cos 89.99° (nearly 1), and the beam through top and bottom leaves
 * parallel to the light (parallel faces). */
static void grazing(void)
{
    scene_polyhedron p;
    fixture_box(&p, vec3_make(-0.5, -0.1, -0.5), vec3_make(0.5, 0.1, 0.5));
    double theta = 89.99 * pi / 180.0;
    vec3 light = vec3_make(sin(theta), -cos(theta), 0);
    fixture f;
    fixture_init(&f, &p, 1.5, light, vec3_make(0, 1, 0), -1.0);
    optics_ior_model m = optics_make_khr_ior(1.5, 0.0);
    trace_desc desc = desc_for(&f, &m);
    desc.min_flux = -1.0;
    trace_result r = {0};
    CHECK(stiff_trace(&desc, &r, "grazing"));
    int top = fixture_face_towards(&p, vec3_make(0, 1, 0));
    int bottom = fixture_face_towards(&p, vec3_make(0, -1, 0));
    double cos_i = -vec3_dot(p.face_planes[top].normal, f.light.direction);
    double want = cos_i * stiff_fresnel_r(cos_i, 1.0, 1.5); /* top area 1, E = 1 */
    double got = stiff_path_flux(&r, (trace_event[]){{top, 'R'}}, 1);
    CHECK_REL(got, want, 1e-12);
    double dir_err = 0.0;
    for (int i = 0; i < r.beam_count; i++) {
        const trace_beam *b = &r.beams[i];
        const trace_event *e = r.events + b->event_first;
        if (b->event_count == 2 && e[0].face == top && e[1].face == bottom)
            dir_err = fmax(dir_err, vec3_length(vec3_sub(b->dir, f.light.direction)));
    }
    CHECK(dir_err <= 1e-12);
    printf("grazing 89.99 deg: R = %.15f (textbook %.15f), through-beam direction error %.2g, "
           "energy error %.2g\n",
           got / cos_i, want / cos_i, dir_err, r.stats.energy_error);
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
}

/* A wedge whose top face is lit at normal incidence and whose slanted face meets the beam
 * inside at angle alpha: the beam through both faces carries T0 · (1 − R(alpha)) with the
 * textbook R (long double), nothing beyond the critical angle. Returns that beam's flux. */
static double wedge_exit(double n, double alpha)
{
    double xy[3][2] = {{0, 1 - tan(alpha)}, {1, 1}, {0, 1}};
    scene_polyhedron p;
    stiff_extrude(&p, (const double(*)[2])xy, 3, -0.5, 0.5);
    fixture f;
    fixture_init(&f, &p, n, vec3_make(0, -1, 0), vec3_make(0, 1, 0), -3.0);
    optics_ior_model m = optics_make_khr_ior(n, 0.0);
    trace_desc desc = desc_for(&f, &m);
    desc.min_flux = -1.0;
    trace_result r = {0};
    CHECK(stiff_trace(&desc, &r, "critical angle"));
    /* faces of stiff_extrude: 2 + i for edge i → i + 1; edge 0 is the slant, edge 1 the top */
    double got = stiff_path_flux(&r, (trace_event[]){{3, 'T'}, {2, 'T'}}, 2);
    double r0 = stiff_fresnel_r(1.0, 1.0, n);
    double cos_i = -p.face_planes[2].normal.y;
    double want = (1.0 - r0) * (1.0 - stiff_fresnel_r(cos_i, n, 1.0));
    /* near the critical angle T ∝ √δ: 1e-16 of rounding in cos θ is 1e-4 of 1e-12 */
    CHECK(want == 0.0 ? got == 0.0 : fabs(got - want) <= 1e-3 * want);
    if (!(want == 0.0 ? got == 0.0 : fabs(got - want) <= 1e-3 * want))
        fprintf(stderr, "alpha %.17g: got %.17g, want %.17g\n", alpha, got, want);
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
    return got;
}

static void critical_angle(void)
{
    double n = 1.5, theta_c = asin(1.0 / n);
    double below = wedge_exit(n, theta_c - 1e-12), at = wedge_exit(n, theta_c);
    double above = wedge_exit(n, theta_c + 1e-12);
    double far_below = wedge_exit(n, theta_c - 1e-3);
    CHECK(below > 0.0 && above == 0.0);
    CHECK(at >= 0.0 && at <= below);
    CHECK(below < far_below);
    printf("critical angle %.15f rad: exit flux %.6g at -1e-12, %.6g at, %.6g at +1e-12, %.6g at "
           "-1e-3\n",
           theta_c, below, at, above, far_below);
}

/* No dispersion, 1e-9 and 5 (20 / V_d: V_d = 4, n from 1.42 to 1.76), 7 samples each, depth
 * 5 with no flux cut-off so that every path exists in every sample. With none every batch
 * holds all 7 samples and their polygons are bitwise equal (sweeps that do not move); with
 * 1e-9 they move by less than 1e-6 of the size; with 5 the blends that are not convex are
 * counted (blend_nonconvex). */
static void dispersion(double disp)
{
    vec3 pts[16];
    random_points(pts, 16, 99u);
    scene_polyhedron p;
    fixture_hull(&p, pts, 16);
    fixture f;
    fixture_init(&f, &p, 1.5, vec3_make(0.2, -1, 0.4), vec3_make(0, 1, 0), -2.0);
    fixture_samples(&f, 7, NULL);
    optics_ior_model m = optics_make_khr_ior(1.5, disp);
    trace_desc desc = desc_for(&f, &m);
    desc.depth = 5;
    desc.min_flux = -1.0;
    trace_result r = {0};
    CHECK(stiff_trace(&desc, &r, "dispersion"));
    double move = 0.0;
    long full = 0;
    for (int t = 0; t < r.batch_count; t++) {
        const trace_batch *b = &r.batches[t];
        const vec3 *v = r.batch_vertices + b->vertex_first;
        full += b->sample_count == 7;
        for (int s = 1; s < b->sample_count; s++)
            for (int i = 0; i < b->vertex_count; i++)
                move = fmax(move, vec3_length(vec3_sub(v[s * b->vertex_count + i],
                                                       v[(s - 1) * b->vertex_count + i])));
    }
    long nonconvex = trace_nonconvex_blends(&r, &f.scene.plane);
    CHECK(nonconvex >= 0);
    if (disp == 0.0)
        CHECK(move == 0.0 && full == r.batch_count && nonconvex == 0);
    else if (disp < 1e-6)
        CHECK(move <= 1e-6 && nonconvex == 0);
    printf("dispersion %g: %d beams, %d batches (%ld with all 7 samples), largest move between "
           "neighbours %.3g, %ld non-convex blends, %ld splits, energy error %.2g, n %.4f..%.4f\n",
           disp, r.beam_count, r.batch_count, full, move, nonconvex,
           r.stats.batch_splits, r.stats.energy_error, optics_ior(&m, 780.0),
           optics_ior(&m, 380.0));
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
}

/* The light at eps rad to the plane y = −1.5 under a unit cube. Beams heading down reach the
 * plane (at up to ~1/eps of the cube away) and those heading up do not; when eps is under the
 * tracer's 1e-12 parallel threshold no beam reaches it, and the flux is counted as exit flux
 * that misses the plane (missed_plane). */
static void grazing_plane(double eps)
{
    scene_polyhedron p;
    fixture_box(&p, vec3_make(-0.5, -0.5, -0.5), vec3_make(0.5, 0.5, 0.5));
    fixture f;
    fixture_init(&f, &p, 1.5, vec3_make(cos(eps), -sin(eps), 0), vec3_make(0, 1, 0), -1.5);
    optics_ior_model m = optics_make_khr_ior(1.5, 0.0);
    trace_desc desc = desc_for(&f, &m);
    trace_result r = {0};
    CHECK(stiff_trace(&desc, &r, "plane nearly parallel to the light"));
    double down = 0.0, largest = 0.0, emax = 0.0;
    long bad = 0, missed = 0;
    for (int i = 0; i < r.beam_count; i++) {
        const trace_beam *b = &r.beams[i];
        bool heads = b->dir.y < -1e-12;
        bad += heads != b->reaches_plane;
        missed += !b->reaches_plane;
        if (!heads)
            continue;
        down += b->flux;
        double a = stiff_footprint_area(&r, b, &f.scene.plane);
        largest = fmax(largest, a);
        bad += !(a > 0.0) || !isfinite(a);
        emax = fmax(emax, b->flux / a);
    }
    CHECK(bad == 0 && missed == r.stats.missed_plane);
    CHECK_REL(r.stats.plane_flux, down, 1e-15);
    CHECK(eps >= 1e-12 || r.stats.plane_flux == 0.0);
    CHECK(eps < 1e-12 || r.stats.plane_flux > 0.5 * r.stats.incident_flux);
    printf("light %g rad from the plane: plane %.6g of %.6g, %ld of %d beams miss, largest "
           "footprint %.3g m^2, max irradiance %.3g\n",
           eps, r.stats.plane_flux, r.stats.incident_flux, r.stats.missed_plane, r.beam_count,
           largest, emax);
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
}

/* A 2 × 2 × 2 prism with one edge bevelled into a face of 1e-9 of the surface, lit on it. */
static void sliver_face(void)
{
    double w = 8.5e-9;
    double xy[5][2] = {{-1, -1}, {1, -1}, {1, 1 - w}, {1 - w, 1}, {-1, 1}};
    scene_polyhedron p;
    stiff_extrude(&p, (const double(*)[2])xy, 5, -1, 1);
    double rel = 2.0 * w * sqrt(2.0) / 24.0;
    vec3 lights[] = {{-1, -1, -0.3}, {-1, -1, 0}, {-0.2, -1, 0.1}};
    for (int l = 0; l < 3; l++) {
        fixture f;
        fixture_init(&f, &p, 2.42, lights[l], vec3_make(0, 1, 0), -2.0);
        fixture_samples(&f, 3, NULL);
        optics_ior_model m = optics_make_khr_ior(2.42, 0.36);
        trace_desc desc = desc_for(&f, &m);
        trace_result r = {0};
        CHECK(stiff_trace(&desc, &r, "sliver face"));
        CHECK(r.stats.uncovered_flux <= 1e-12 * r.stats.incident_flux);
        printf("sliver face (%.2g of the area), light %d: %d beams, %ld slivers cut, energy "
               "error %.2g, uncovered %.2g\n",
               rel, l, r.beam_count, r.stats.cut_by_sliver, r.stats.energy_error,
               r.stats.uncovered_flux);
        trace_result_free(&r);
        fixture_free(&f);
    }
    fixture_free_poly(&p);
}

int main(void)
{
    ior_one(1.0, 1e-15, 0.0);
    /* the deviation is (n − 1) times tangents of the angles met, up to ~20 near grazing faces */
    ior_one(1.0 + 1e-9, 1e-7, 1e-9);
    normal_depth64();
    grazing();
    critical_angle();
    dispersion(0.0);
    dispersion(1e-9);
    dispersion(5.0);
    grazing_plane(1e-6);
    grazing_plane(1e-13);
    sliver_face();
    return check_finish();
}
