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
#include "gpu/quantile.h"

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

static void polygon_centroid(double (*p)[2], int n, double c[2])
{
    c[0] = c[1] = 0.0;
    for (int i = 0; i < n; i++) {
        c[0] += p[i][0] / n;
        c[1] += p[i][1] / n;
    }
}

/* A run's bounds (every sample and both black ends) and its samples' centres in the fit. */
typedef struct run_box {
    double lo[2], hi[2];
    long first, count; /* into fit.centre */
} run_box;

/* What one walk over the runs collects for the fit: each lit sample's centre, by axis for
 * the quantiles and in run order for the core test, and each run's bounds. */
typedef struct fit {
    gpu_weighted *axis[2];
    double (*centre)[2];
    long n;
    double total;
    run_box *runs;
    long run_count, run_capacity;
} fit;

static void bounds_of(double (*p)[2], long n, double lo[2], double hi[2])
{
    lo[0] = hi[0] = p[0][0], lo[1] = hi[1] = p[0][1];
    for (long k = 1; k < n; k++)
        for (int c = 0; c < 2; c++)
            lo[c] = fmin(lo[c], p[k][c]), hi[c] = fmax(hi[c], p[k][c]);
}

/* Adds the run in w to f; false when out of memory. */
static bool fit_add_run(fit *f, const gpu_frame_desc *desc, const gpu_plan *plan,
                        const run_walk *w)
{
    if (f->run_count == f->run_capacity) {
        long cap = f->run_capacity ? 2 * f->run_capacity : 256;
        run_box *more = realloc(f->runs, sizeof *more * (size_t)cap);
        if (!more)
            return false;
        f->runs = more, f->run_capacity = cap;
    }
    const trace_batch *b = &desc->trace->batches[w->batch];
    int v = b->vertex_count;
    run_box *rb = &f->runs[f->run_count++];
    if (w->count > 1)
        bounds_of(w->uv, (long)(w->count + 2) * v, rb->lo, rb->hi);
    else
        bounds_of(&w->uv[v], v, rb->lo, rb->hi);
    rb->first = f->n;
    for (int s = 0; s < w->count && f->n < plan->beam_count; s++) {
        double flux = desc->trace->beams[b->beam_first + w->first + s].flux, *c = f->centre[f->n];
        if (!(flux > 0.0))
            continue;
        polygon_centroid(&w->uv[(s + 1) * v], v, c);
        f->axis[0][f->n] = (gpu_weighted){c[0], flux};
        f->axis[1][f->n++] = (gpu_weighted){c[1], flux};
        f->total += flux;
    }
    rb->count = f->n - rb->first;
    return true;
}

static void fit_free(fit *f)
{
    free(f->axis[0]);
    free(f->axis[1]);
    free(f->centre);
    free(f->runs);
}

/* The box holding the central GPU_EXTENT_FLUX_SHARE of the plane flux along each axis, by the
 * polygons' centres: where the caustic is, whatever a few grazing beams do far away. Then the
 * plan's bounds grow to hold every run with a sample centred in that box, whole (every sample
 * and both black ends), so a spectrum that starts in the core is shown to its dim ends. */
static cx_status fit_core(const gpu_frame_desc *desc, gpu_plan *plan, cx_diag *d)
{
    size_t cap = (size_t)plan->beam_count + 1;
    fit f = {.axis = {malloc(sizeof(gpu_weighted) * cap), malloc(sizeof(gpu_weighted) * cap)},
             .centre = malloc(sizeof f.centre[0] * cap)};
    run_walk w = {0};
    bool ok = f.axis[0] && f.axis[1] && f.centre;
    while (ok && walk_next(desc, plan, &w))
        ok = fit_add_run(&f, desc, plan, &w);
    free(w.uv);
    if (!ok) {
        fit_free(&f);
        return diag_fail(d, CX_RUNTIME, "out of memory");
    }
    double q = 0.5 * (1.0 - GPU_EXTENT_FLUX_SHARE), box[4];
    for (int a = 0; a < 2; a++) {
        box[a] = gpu_weighted_quantile(f.axis[a], f.n, f.total, q);
        box[a + 2] = gpu_weighted_quantile(f.axis[a], f.n, f.total, 1.0 - q);
    }
    for (long r = 0; r < f.run_count && f.n > 0; r++) {
        const run_box *rb = &f.runs[r];
        bool core = false;
        for (long k = rb->first; k < rb->first + rb->count && !core; k++) {
            const double *c = f.centre[k];
            core = c[0] >= box[0] && c[0] <= box[2] && c[1] >= box[1] && c[1] <= box[3];
        }
        if (core) {
            gpu_plan_grow_bounds(plan, rb->lo);
            gpu_plan_grow_bounds(plan, rb->hi);
        }
    }
    long n = f.n;
    fit_free(&f);
    return n > 0 ? CX_OK : CX_INPUT; /* CX_INPUT here only means: nothing reaches the plane */
}

cx_status gpu_plan_fit_extent(const gpu_frame_desc *desc, gpu_plan *plan, int width, int height,
                              double extent[4], cx_diag *d)
{
    if (fit_core(desc, plan, d) == CX_RUNTIME)
        return CX_RUNTIME;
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
