/* The automatic wavelength count (DESIGN §9): how far neighbouring samples' polygons move on
 * the plane, measured in a pilot trace, against the size of a pixel.
 *
 * Discrete samples leave gaps (or coloured copies) where neighbouring polygons land more than
 * a pixel apart, and the sweeps' straight paths between samples depart from the true curved
 * ones by a fraction of that move: the move in pixels predicts the error of every mode. For a
 * smooth n(λ) the positions depend smoothly on λ, so the move between neighbours scales with
 * the sample spacing, 400 nm / N. */
#include <math.h>
#include <stdlib.h>

#include "report/report.h"

typedef struct weighted {
    double value, weight;
} weighted;

typedef struct auto_walk {
    weighted *moves, *us, *vs;
    long move_count, centre_count;
} auto_walk;

static int compare_weighted(const void *a, const void *b)
{
    double x = ((const weighted *)a)->value, y = ((const weighted *)b)->value;
    return (x > y) - (x < y);
}

/* The value below which the share q of the weight lies. */
static double weighted_quantile(weighted *w, long n, double q)
{
    if (n <= 0)
        return 0.0;
    qsort(w, (size_t)n, sizeof w[0], compare_weighted);
    double total = 0.0, run = 0.0;
    for (long k = 0; k < n; k++)
        total += w[k].weight;
    for (long k = 0; k < n; k++) {
        run += w[k].weight;
        if (run >= q * total)
            return w[k].value;
    }
    return w[n - 1].value;
}

/* Plane coordinates of the ray p + t dir where it meets the plane; false when it does not. */
static bool project(const scene_plane *pl, vec3 u, vec3 v, vec3 p, vec3 dir, double uv[2])
{
    double den = vec3_dot(pl->normal, dir);
    double t = den != 0.0 ? (pl->d - vec3_dot(pl->normal, p)) / den : -1.0;
    if (!(t >= 0.0) || !isfinite(t))
        return false;
    vec3 x = vec3_madd(p, dir, t);
    uv[0] = vec3_dot(u, x);
    uv[1] = vec3_dot(v, x);
    return true;
}

/* Sample s of batch b projected (vertex_count points into uv); false when one misses. */
static bool batch_polygon(const scene_plane *pl, vec3 u, vec3 v, const trace_result *r,
                          const trace_batch *b, int s, double (*uv)[2])
{
    const trace_beam *beam = &r->beams[b->beam_first + s];
    const vec3 *p = &r->batch_vertices[b->vertex_first + (long)s * b->vertex_count];
    if (!beam->reaches_plane)
        return false;
    for (int i = 0; i < b->vertex_count; i++)
        if (!project(pl, u, v, p[i], beam->dir, uv[i]))
            return false;
    return true;
}

static void walk_batch(const scene *sc, const trace_result *r, const trace_batch *b,
                       double (*uv)[2], auto_walk *w)
{
    vec3 u, v;
    scene_plane_basis(&sc->plane, &u, &v);
    int n = b->vertex_count;
    bool prev = false;
    for (int s = 0; s < b->sample_count; s++) {
        double(*cur)[2] = uv + (s % 2) * n, (*old)[2] = uv + ((s + 1) % 2) * n;
        bool ok = n > 0 && batch_polygon(&sc->plane, u, v, r, b, s, cur);
        double flux = r->beams[b->beam_first + s].flux, cu = 0.0, cv = 0.0, move = 0.0;
        for (int i = 0; ok && i < n; i++) {
            cu += cur[i][0] / n;
            cv += cur[i][1] / n;
            if (prev)
                move = fmax(move, hypot(cur[i][0] - old[i][0], cur[i][1] - old[i][1]));
        }
        if (ok) {
            w->us[w->centre_count] = (weighted){cu, flux};
            w->vs[w->centre_count++] = (weighted){cv, flux};
        }
        if (ok && prev) {
            double pair = 0.5 * (flux + r->beams[b->beam_first + s - 1].flux);
            w->moves[w->move_count++] = (weighted){move, pair};
        }
        prev = ok;
    }
}

/* The span of the caustic's core, by polygon centres: twice the range that holds the central
 * half of the plane flux along each axis, the larger of the two. (Beams leaving a face a hair
 * below the horizontal land far away with a few per cent of the flux; quantiles ignore them,
 * as the renderer's fitted extent does.) */
static double core_span(auto_walk *w)
{
    double du = weighted_quantile(w->us, w->centre_count, 0.75) -
                weighted_quantile(w->us, w->centre_count, 0.25);
    double dv = weighted_quantile(w->vs, w->centre_count, 0.75) -
                weighted_quantile(w->vs, w->centre_count, 0.25);
    return 2.0 * fmax(du, dv);
}

static cx_status measure(const report_auto_desc *desc, const trace_result *r,
                         report_auto_result *out, cx_diag *d)
{
    int max_vertices = 0;
    for (int k = 0; k < r->batch_count; k++)
        max_vertices =
            r->batches[k].vertex_count > max_vertices ? r->batches[k].vertex_count : max_vertices;
    size_t beams = (size_t)r->beam_count + 1;
    auto_walk w = {.moves = malloc(beams * sizeof(weighted)),
                   .us = malloc(beams * sizeof(weighted)),
                   .vs = malloc(beams * sizeof(weighted))};
    double(*uv)[2] = malloc(sizeof *uv * 2 * (size_t)(max_vertices + 1));
    cx_status s = CX_OK;
    if (!w.moves || !w.us || !w.vs || !uv) {
        s = diag_fail(d, CX_RUNTIME, "out of memory");
    } else {
        for (int k = 0; k < r->batch_count; k++)
            walk_batch(desc->scene, r, &r->batches[k], uv, &w);
        out->pixel_size =
            desc->pixel_size > 0.0 ? desc->pixel_size : core_span(&w) / REPORT_AUTO_PIXELS;
        double move = weighted_quantile(w.moves, w.move_count, 0.9);
        out->pilot_move_px = out->pixel_size > 0.0 ? move / out->pixel_size : 0.0;
    }
    free(w.moves);
    free(w.us);
    free(w.vs);
    free(uv);
    return s;
}

cx_status report_choose_wavelengths(const report_auto_desc *desc, report_auto_result *out,
                                    cx_diag *d)
{
    *out = (report_auto_result){.wavelengths = 1};
    if (!trace_needs_dispersion(desc->scene, desc->ior))
        return CX_OK;
    int pilot = REPORT_AUTO_PILOT_SAMPLES;
    optics_samples samples = {0};
    trace_result r = {0};
    if (optics_samples_init(&samples, &(optics_samples_desc){.count = pilot}, d) != CX_OK)
        return d->status;
    trace_desc td = {.scene = desc->scene,
                     .samples = &samples,
                     .ior = desc->ior,
                     .depth = desc->depth,
                     .min_flux = desc->min_flux,
                     .polarization_off = desc->polarization_off};
    cx_status s = trace_run(&td, &r, d);
    if (s == CX_OK)
        s = measure(desc, &r, out, d);
    trace_result_free(&r);
    optics_samples_deinit(&samples);
    if (s != CX_OK)
        return s;
    double tol = desc->tolerance_px > 0.0 ? desc->tolerance_px : REPORT_AUTO_DEFAULT_TOLERANCE;
    double n = ceil(pilot * out->pilot_move_px / tol - 1e-9);
    out->wavelengths = (int)fmin(fmax(n, 2.0), REPORT_AUTO_MAX_SAMPLES);
    out->predicted_move_px = out->pilot_move_px * pilot / out->wavelengths;
    out->pilot_samples = pilot;
    return CX_OK;
}
