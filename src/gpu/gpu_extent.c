/* The default extent of the plane image, and how much traced flux falls inside an extent.
 *
 * Bounding every projected polygon is useless in practice: a beam leaving a prism or a girdle
 * facet a hair below the horizontal lands hundreds of metres away (the models carry a few per
 * cent of their plane flux that way), spread so thin that it is invisible. The extent is
 * therefore fitted to the shadow and to the core of the caustic: the box that holds the central
 * GPU_EXTENT_FLUX_SHARE of the plane flux along each axis (by polygon centres), grown to hold
 * every run of beams that has a sample centred in it, black ends included. The stats report
 * the flux inside the extent so that energy can be checked against it. */
#include <math.h>
#include <stdlib.h>

#include "gpu/gpu_internal.h"

#define EXTENT_MARGIN 0.05

/* The run's polygons in slot order (0 and count + 1: the extrapolated black ends), absolute
 * plane coordinates; false when a vertex does not project. */
static bool run_polygons(const gpu_plan *plan, const trace_result *tr, const trace_batch *b,
                         int first, int count, double (*uv)[2])
{
    int v = b->vertex_count;
    for (int s = 0; s < count; s++) {
        const trace_beam *beam = &tr->beams[b->beam_first + first + s];
        const vec3 *p = &tr->batch_vertices[b->vertex_first + (long)(first + s) * v];
        for (int i = 0; i < v; i++)
            if (!gpu_project_uv(plan, p[i], beam->dir, uv[(s + 1) * v + i]))
                return false;
    }
    for (int i = 0; count > 1 && i < v; i++)
        for (int c = 0; c < 2; c++) {
            uv[i][c] = 2 * uv[v + i][c] - uv[2 * v + i][c];
            uv[(count + 1) * v + i][c] = 2 * uv[count * v + i][c] - uv[(count - 1) * v + i][c];
        }
    return true;
}

typedef struct run_walk {
    int batch, next, first, count;
    double (*uv)[2];
    long capacity;
} run_walk;

/* Advances to the next run that projects, with its polygons in walk->uv. */
static bool walk_next(const gpu_frame_desc *desc, const gpu_plan *plan, run_walk *w)
{
    const trace_result *tr = desc->trace;
    while (gpu_next_run(tr, &w->batch, &w->next, &w->first, &w->count)) {
        const trace_batch *b = &tr->batches[w->batch];
        long need = (long)(w->count + 2) * b->vertex_count;
        if (need > w->capacity) {
            void *grown = realloc(w->uv, sizeof w->uv[0] * (size_t)need);
            if (!grown)
                return false;
            w->uv = grown;
            w->capacity = need;
        }
        if (run_polygons(plan, tr, b, w->first, w->count, w->uv))
            return true;
    }
    return false;
}

typedef struct weighted {
    double value, flux;
} weighted;

static int compare_value(const void *a, const void *b)
{
    double x = ((const weighted *)a)->value, y = ((const weighted *)b)->value;
    return (x > y) - (x < y);
}

/* The flux-weighted quantile q of e[0..n), sorted by value. */
static double weighted_quantile(const weighted *e, long n, double total, double q)
{
    double acc = 0.0;
    for (long k = 0; k < n; k++) {
        acc += e[k].flux;
        if (acc >= q * total)
            return e[k].value;
    }
    return n > 0 ? e[n - 1].value : 0.0;
}

static void polygon_centroid(double (*p)[2], int n, double c[2])
{
    c[0] = c[1] = 0.0;
    for (int i = 0; i < n; i++) {
        c[0] += p[i][0] / n;
        c[1] += p[i][1] / n;
    }
}

/* The box holding the central GPU_EXTENT_FLUX_SHARE of the plane flux along each axis, by the
 * polygons' centres: where the caustic is, whatever a few grazing beams do far away. */
static cx_status core_box(const gpu_frame_desc *desc, const gpu_plan *plan, double box[4],
                          cx_diag *d)
{
    weighted *e[2] = {malloc(sizeof(weighted) * (size_t)(plan->beam_count + 1)),
                      malloc(sizeof(weighted) * (size_t)(plan->beam_count + 1))};
    run_walk w = {0};
    long n = 0;
    double total = 0.0;
    while (e[0] && e[1] && walk_next(desc, plan, &w)) {
        const trace_batch *b = &desc->trace->batches[w.batch];
        for (int s = 0; s < w.count && n < plan->beam_count; s++) {
            double flux = desc->trace->beams[b->beam_first + w.first + s].flux, c[2];
            if (!(flux > 0.0))
                continue;
            polygon_centroid(&w.uv[(s + 1) * b->vertex_count], b->vertex_count, c);
            e[0][n] = (weighted){c[0], flux};
            e[1][n++] = (weighted){c[1], flux};
            total += flux;
        }
    }
    cx_status st = e[0] && e[1] ? CX_OK : diag_fail(d, CX_RUNTIME, "out of memory");
    double q = 0.5 * (1.0 - GPU_EXTENT_FLUX_SHARE);
    for (int a = 0; a < 2 && st == CX_OK; a++) {
        qsort(e[a], (size_t)n, sizeof e[a][0], compare_value);
        box[a] = weighted_quantile(e[a], n, total, q);
        box[a + 2] = weighted_quantile(e[a], n, total, 1.0 - q);
    }
    free(e[0]);
    free(e[1]);
    free(w.uv);
    return n > 0 ? st : CX_INPUT; /* CX_INPUT here only means: nothing reaches the plane */
}

static void grow_polygon(gpu_plan *plan, double (*p)[2], int n)
{
    for (int i = 0; i < n; i++)
        gpu_plan_grow_bounds(plan, p[i]);
}

/* Bounds of the runs with a sample centred in the core box, whole (every sample and both black
 * ends), so a spectrum that starts in the core is shown to its dim ends. */
static void grow_core_runs(const gpu_frame_desc *desc, gpu_plan *plan, const double box[4])
{
    run_walk w = {0};
    while (walk_next(desc, plan, &w)) {
        const trace_batch *b = &desc->trace->batches[w.batch];
        int v = b->vertex_count;
        bool core = false;
        for (int s = 0; s < w.count && !core; s++) {
            double c[2];
            polygon_centroid(&w.uv[(s + 1) * v], v, c);
            core = desc->trace->beams[b->beam_first + w.first + s].flux > 0.0 && c[0] >= box[0] &&
                   c[0] <= box[2] && c[1] >= box[1] && c[1] <= box[3];
        }
        if (core && w.count > 1)
            grow_polygon(plan, w.uv, (w.count + 2) * v);
        else if (core)
            grow_polygon(plan, &w.uv[v], v);
    }
    free(w.uv);
}

cx_status gpu_plan_fit_extent(const gpu_frame_desc *desc, gpu_plan *plan, int width, int height,
                              double extent[4], cx_diag *d)
{
    double box[4];
    cx_status st = core_box(desc, plan, box, d);
    if (st == CX_RUNTIME)
        return st;
    if (st == CX_OK)
        grow_core_runs(desc, plan, box);
    double lo[2] = {plan->anchor_uv[0] - 1, plan->anchor_uv[1] - 1};
    double hi[2] = {plan->anchor_uv[0] + 1, plan->anchor_uv[1] + 1};
    if (plan->has_bounds) {
        lo[0] = plan->bounds[0], lo[1] = plan->bounds[1];
        hi[0] = plan->bounds[2], hi[1] = plan->bounds[3];
    }
    double size = fmax(hi[0] - lo[0], hi[1] - lo[1]);
    double margin = size > 0.0 ? EXTENT_MARGIN * size : 0.5;
    double aspect = (double)width / (double)height;
    double w = hi[0] - lo[0] + 2 * margin, h = hi[1] - lo[1] + 2 * margin;
    if (w < h * aspect)
        w = h * aspect;
    else
        h = w / aspect;
    double cx = 0.5 * (lo[0] + hi[0]), cz = 0.5 * (lo[1] + hi[1]);
    extent[0] = cx - 0.5 * w, extent[1] = cz - 0.5 * h;
    extent[2] = cx + 0.5 * w, extent[3] = cz + 0.5 * h;
    return CX_OK;
}

void gpu_plan_extent_flux(const gpu_frame_desc *desc, const gpu_plan *plan,
                          const double extent[4], double *inside, double *partial)
{
    double lo[2] = {fmin(extent[0], extent[2]), fmin(extent[1], extent[3])};
    double hi[2] = {fmax(extent[0], extent[2]), fmax(extent[1], extent[3])};
    run_walk w = {0};
    *inside = *partial = 0.0;
    while (walk_next(desc, plan, &w)) {
        const trace_batch *b = &desc->trace->batches[w.batch];
        long points = (long)(w.count + (w.count > 1 ? 2 : 0)) * b->vertex_count, in = 0;
        double (*p)[2] = w.count > 1 ? w.uv : &w.uv[b->vertex_count];
        for (long k = 0; k < points; k++)
            in += p[k][0] >= lo[0] && p[k][0] <= hi[0] && p[k][1] >= lo[1] && p[k][1] <= hi[1];
        double flux = 0.0;
        for (int s = 0; s < w.count; s++)
            flux += desc->trace->beams[b->beam_first + w.first + s].flux;
        if (in == points)
            *inside += flux;
        else if (in > 0)
            *partial += flux;
    }
    free(w.uv);
}
