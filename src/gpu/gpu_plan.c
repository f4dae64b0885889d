/* The CPU side of a frame: which beams go to the GPU, in what records, and the direct light
 * with the casters' shadow. Loops over batches and beams only; the sweeps are the GPU's. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gpu/gpu_internal.h"

/* ---- which samples are drawn ----------------------------------------------------------- */

static bool sample_ok(const trace_result *tr, const trace_batch *b, int s)
{
    const trace_beam *beam = &tr->beams[b->beam_first + s];
    if (!beam->reaches_plane || !(beam->flux >= 0.0) || !isfinite(beam->flux) ||
        !vec3_is_finite(beam->dir))
        return false;
    const vec3 *p = &tr->batch_vertices[b->vertex_first + (long)s * b->vertex_count];
    for (int i = 0; i < b->vertex_count; i++)
        if (!vec3_is_finite(p[i]))
            return false;
    return true;
}

bool gpu_next_run(const trace_result *tr, int *batch, int *next, int *first, int *count)
{
    for (; *batch < tr->batch_count; (*batch)++, *next = 0) {
        const trace_batch *b = &tr->batches[*batch];
        if (b->vertex_count < 3)
            continue;
        while (*next < b->sample_count && !sample_ok(tr, b, *next))
            (*next)++;
        if (*next >= b->sample_count)
            continue;
        *first = *next;
        while (*next < b->sample_count && sample_ok(tr, b, *next))
            (*next)++;
        *count = *next - *first;
        return true;
    }
    return false;
}

/* Must match the record numbering of shaders/sweeps.comp. */
static long records_per_run(int mode, int samples, int vertex_count)
{
    bool too_big = mode == GPU_MODE_ANALYTIC && vertex_count > GPU_SWEEP_MAX_VERTICES;
    if (mode == GPU_MODE_DISCRETE || too_big)
        return samples;
    return samples > 1 ? samples + 1 : 1;
}

static long hull_slots(int vertex_count) { return vertex_count * 2 > 4 ? vertex_count * 2 : 4; }

/* ---- projection in double (bounds, shadow) --------------------------------------------- */

bool gpu_project_uv(const gpu_plan *plan, vec3 origin, vec3 dir, double uv[2])
{
    vec3 o = vec3_sub(origin, plan->anchor);
    double denom = vec3_dot(plan->n, dir);
    if (!(fabs(denom) > 0.0))
        return false;
    double t = (plan->plane_offset - vec3_dot(plan->n, o)) / denom;
    vec3 p = vec3_madd(o, dir, t > 0.0 ? t : 0.0);
    uv[0] = vec3_dot(p, plan->u) + plan->anchor_uv[0];
    uv[1] = vec3_dot(p, plan->v) + plan->anchor_uv[1];
    return isfinite(uv[0]) && isfinite(uv[1]);
}

void gpu_plan_grow_bounds(gpu_plan *plan, const double uv[2])
{
    if (!plan->has_bounds) {
        plan->bounds[0] = plan->bounds[2] = uv[0];
        plan->bounds[1] = plan->bounds[3] = uv[1];
        plan->has_bounds = true;
        return;
    }
    plan->bounds[0] = fmin(plan->bounds[0], uv[0]);
    plan->bounds[1] = fmin(plan->bounds[1], uv[1]);
    plan->bounds[2] = fmax(plan->bounds[2], uv[0]);
    plan->bounds[3] = fmax(plan->bounds[3], uv[1]);
}

/* ---- convex hull ---------------------------------------------------------------------- */

static int compare_points(const void *pa, const void *pb)
{
    const double *a = pa, *b = pb;
    if (a[0] != b[0])
        return a[0] < b[0] ? -1 : 1;
    return (a[1] > b[1]) - (a[1] < b[1]);
}

static double cross3(const double *o, const double *a, const double *b)
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

int gpu_convex_hull(double (*p)[2], int n)
{
    if (n < 3)
        return n;
    qsort(p, (size_t)n, sizeof p[0], compare_points);
    double (*h)[2] = malloc(sizeof h[0] * (size_t)(2 * n));
    if (!h)
        return 0;
    int k = 0;
    for (int i = 0; i < n; i++) { /* lower chain */
        while (k >= 2 && cross3(h[k - 2], h[k - 1], p[i]) <= 0)
            k--;
        memcpy(h[k++], p[i], sizeof h[0]);
    }
    for (int i = n - 2, lower = k + 1; i >= 0; i--) { /* upper chain */
        while (k >= lower && cross3(h[k - 2], h[k - 1], p[i]) <= 0)
            k--;
        memcpy(h[k++], p[i], sizeof h[0]);
    }
    k = k > 1 ? k - 1 : k; /* the last point repeats the first */
    memcpy(p, h, sizeof h[0] * (size_t)k);
    free(h);
    return k;
}

/* ---- direct light and shadow ---------------------------------------------------------- */

static void light_colour(const optics_samples *samples, double rgb[3])
{
    rgb[0] = rgb[1] = rgb[2] = samples ? 0.0 : 1.0;
    for (int k = 0; samples && k < samples->count; k++)
        for (int c = 0; c < 3; c++)
            rgb[c] += samples->rgb[k][c]; /* Σ c_k: the light's colour at unit luminance */
}

/* Directional light: E |cos θ| on the plane, 0 inside the convex hull of the casters'
 * vertices projected along the light (DESIGN §2). Other light types get no direct term. */
static cx_status plan_direct(const gpu_frame_desc *desc, gpu_plan *plan, cx_diag *d)
{
    const scene *s = desc->scene;
    if (desc->direct_off || s->light_count < 1 || s->lights[0].type != SCENE_LIGHT_DIRECTIONAL)
        return CX_OK;
    vec3 l = vec3_normalize(s->lights[0].direction);
    double cos_theta = fabs(vec3_dot(l, plan->n));
    plan->direct_irradiance = s->lights[0].intensity * cos_theta;
    double rgb[3];
    light_colour(desc->samples, rgb);
    for (int c = 0; c < 3; c++)
        plan->direct_rgb[c] = rgb[c] * plan->direct_irradiance;
    long total = 0;
    for (int k = 0; k < s->caster_count; k++)
        total += s->casters[k].poly.vertex_count;
    if (total == 0 || !(cos_theta > 1e-12))
        return CX_OK;
    plan->shadow = malloc(sizeof plan->shadow[0] * (size_t)total);
    if (!plan->shadow)
        return diag_fail(d, CX_RUNTIME, "out of memory for the shadow");
    int n = 0;
    for (int k = 0; k < s->caster_count; k++)
        for (int i = 0; i < s->casters[k].poly.vertex_count; i++)
            n += gpu_project_uv(plan, s->casters[k].poly.vertices[i], l, plan->shadow[n]) ? 1 : 0;
    plan->shadow_count = gpu_convex_hull(plan->shadow, n);
    for (int i = 0; i < plan->shadow_count; i++)
        gpu_plan_grow_bounds(plan, plan->shadow[i]);
    return CX_OK;
}

/* ---- the plan ------------------------------------------------------------------------- */

static vec3 choose_anchor(const scene *s, const trace_result *tr)
{
    if (s->caster_count > 0) {
        vec3 lo = s->casters[0].poly.bounds_min, hi = s->casters[0].poly.bounds_max;
        for (int k = 1; k < s->caster_count; k++) {
            lo = vec3_min(lo, s->casters[k].poly.bounds_min);
            hi = vec3_max(hi, s->casters[k].poly.bounds_max);
        }
        vec3 c = vec3_lerp(lo, hi, 0.5);
        if (vec3_is_finite(c))
            return c;
    }
    if (tr->batch_vertex_count > 0 && vec3_is_finite(tr->batch_vertices[0]))
        return tr->batch_vertices[0];
    return vec3_make(0, 0, 0);
}

static void plan_geometry(const gpu_frame_desc *desc, gpu_plan *plan)
{
    const scene *s = desc->scene;
    plan->anchor = choose_anchor(s, desc->trace);
    plan->n = vec3_normalize(s->plane.normal);
    scene_plane_basis(&s->plane, &plan->u, &plan->v);
    plan->plane_offset = s->plane.d - vec3_dot(plan->n, plan->anchor);
    plan->anchor_uv[0] = vec3_dot(plan->anchor, plan->u);
    plan->anchor_uv[1] = vec3_dot(plan->anchor, plan->v);
    plan->mode = desc->integrate == GPU_INTEGRATE_DISCRETE ? GPU_MODE_DISCRETE
                 : desc->integrate == GPU_INTEGRATE_BLEND  ? GPU_MODE_BLEND
                                                           : GPU_MODE_ANALYTIC;
    plan->blend_k = desc->blend_k > 0 ? desc->blend_k : GPU_DEFAULT_BLEND_K;
}

cx_status gpu_plan_make(const gpu_frame_desc *desc, gpu_plan *plan, cx_diag *d)
{
    *plan = (gpu_plan){0};
    if (!desc->scene || !desc->trace)
        return diag_fail(d, CX_INPUT, "render: no scene or no trace result");
    if (!vec3_is_finite(desc->scene->plane.normal) || !(vec3_length(desc->scene->plane.normal) > 0))
        return diag_fail(d, CX_INPUT, "render: the plane has no valid normal");
    if (desc->blend_k < 0 || desc->blend_k > GPU_MAX_BLEND_K)
        return diag_fail(d, CX_INPUT, "blend:K: K = %d is outside 1..%d", desc->blend_k,
                         GPU_MAX_BLEND_K);
    plan_geometry(desc, plan);
    const trace_result *tr = desc->trace;
    int batch = 0, next = 0, first, count;
    while (gpu_next_run(tr, &batch, &next, &first, &count)) {
        const trace_batch *b = &tr->batches[batch];
        long v = b->vertex_count, records = records_per_run(plan->mode, count, (int)v);
        plan->vertex_count += count * v;
        plan->beam_count += count;
        plan->batch_count++;
        plan->plane_count += (count + 2) * v;
        plan->sweep_count += records;
        plan->hull_count += records * hull_slots(b->vertex_count);
    }
    long biggest = plan->mode == GPU_MODE_BLEND ? plan->sweep_count * plan->blend_k
                                                : plan->plane_count + plan->hull_count;
    if (biggest > INT32_MAX / 4 || plan->plane_count > INT32_MAX / 4)
        return diag_fail(d, CX_RUNTIME, "render: %ld beams are too many for one frame",
                         plan->beam_count);
    return plan_direct(desc, plan, d);
}

void gpu_plan_free(gpu_plan *plan)
{
    free(plan->shadow);
    *plan = (gpu_plan){0};
}

/* ---- upload records ------------------------------------------------------------------- */

/* rgb_k / luminance_k: the sample's colour per unit of luminous flux (luminance 1). */
static void beam_colour(const optics_samples *samples, int k, float out[4])
{
    out[0] = out[1] = out[2] = 1.0f;
    if (!samples || k < 0 || k >= samples->count)
        return;
    double lum = samples->luminance[k];
    for (int c = 0; c < 3; c++)
        out[c] = lum > 0.0 ? (float)(samples->rgb[k][c] / lum) : 0.0f;
}

static void fill_run(const gpu_frame_desc *desc, const gpu_plan *plan, const trace_batch *b,
                     int first, int count, gpu_vertex *vertices, gpu_beam *beams,
                     gpu_batch *batch)
{
    const trace_result *tr = desc->trace;
    uint32_t v = (uint32_t)b->vertex_count;
    for (int s = 0; s < count; s++) {
        const trace_beam *tb = &tr->beams[b->beam_first + first + s];
        gpu_beam *gb = &beams[batch->beam_first + s];
        beam_colour(desc->samples, tb->sample, gb->colour);
        gb->colour[3] = (float)tb->flux;
        vec3 dir = vec3_normalize(tb->dir);
        gb->dir[0] = (float)dir.x, gb->dir[1] = (float)dir.y, gb->dir[2] = (float)dir.z;
        gb->dir[3] = 0.0f;
        const vec3 *p = &tr->batch_vertices[b->vertex_first + (long)(first + s) * v];
        for (uint32_t i = 0; i < v; i++) {
            vec3 o = vec3_sub(p[i], plan->anchor);
            gpu_vertex *gv = &vertices[batch->vertex_first + s * v + i];
            gv->origin[0] = (float)o.x, gv->origin[1] = (float)o.y, gv->origin[2] = (float)o.z;
        }
    }
}

void gpu_plan_fill(const gpu_frame_desc *desc, const gpu_plan *plan, gpu_vertex *vertices,
                   gpu_beam *beams, gpu_batch *batches, float (*shadow)[2])
{
    const trace_result *tr = desc->trace;
    gpu_batch next_batch = {0};
    int batch = 0, next = 0, first, count;
    for (uint32_t k = 0; gpu_next_run(tr, &batch, &next, &first, &count); k++) {
        const trace_batch *b = &tr->batches[batch];
        gpu_batch *gb = &batches[k];
        *gb = next_batch;
        gb->vertex_count = (uint32_t)b->vertex_count;
        gb->sample_count = (uint32_t)count;
        gb->sweep_count = (uint32_t)records_per_run(plan->mode, count, b->vertex_count);
        fill_run(desc, plan, b, first, count, vertices, beams, gb);
        for (uint32_t i = 0; i < gb->sample_count * gb->vertex_count; i++)
            vertices[gb->vertex_first + i].batch = k;
        next_batch.vertex_first += gb->sample_count * gb->vertex_count;
        next_batch.beam_first += gb->sample_count;
        next_batch.plane_first += (gb->sample_count + 2) * gb->vertex_count;
        next_batch.sweep_first += gb->sweep_count;
        next_batch.hull_first += gb->sweep_count * (uint32_t)hull_slots(b->vertex_count);
    }
    for (int i = 0; i < plan->shadow_count; i++) {
        shadow[i][0] = (float)(plan->shadow[i][0] - plan->anchor_uv[0]);
        shadow[i][1] = (float)(plan->shadow[i][1] - plan->anchor_uv[1]);
    }
}
