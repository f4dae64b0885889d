/* The viewer's scene: loading (and keeping the old scene when a load fails), the light and the
 * gem's pose from the settings, and the trace. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "view/view_internal.h"

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

static cx_status default_load(const char *path, scene *out, optics_ior_model **iors, cx_diag *d)
{
    if (scene_load(path, &(scene_load_desc){0}, out, d) != CX_OK)
        return d->status;
    int n = out->caster_count;
    *iors = calloc(n > 0 ? (size_t)n : 1, sizeof **iors);
    if (!*iors) {
        scene_free(out);
        return diag_fail(d, CX_RUNTIME, "out of memory");
    }
    for (int k = 0; k < n; k++)
        (*iors)[k] = optics_make_khr_ior(out->casters[k].material.ior,
                                         out->casters[k].material.dispersion);
    return CX_OK;
}

static void free_originals(view_world *w)
{
    for (int k = 0; w->original && k < w->scene.caster_count; k++)
        free(w->original[k]);
    for (int k = 0; w->original_planes && k < w->scene.caster_count; k++)
        free(w->original_planes[k]);
    free(w->original);
    free(w->original_planes);
    w->original = NULL;
    w->original_planes = NULL;
}

/* Copies of the loaded geometry, which every pose starts from. */
static cx_status keep_originals(view_world *w, cx_diag *d)
{
    int n = w->scene.caster_count;
    w->original = calloc(n > 0 ? (size_t)n : 1, sizeof *w->original);
    w->original_planes = calloc(n > 0 ? (size_t)n : 1, sizeof *w->original_planes);
    w->used_iors = calloc(n > 0 ? (size_t)n : 1, sizeof *w->used_iors);
    if (!w->original || !w->original_planes || !w->used_iors)
        return diag_fail(d, CX_RUNTIME, "out of memory");
    vec3 lo = vec3_make(0, 0, 0), hi = lo;
    for (int k = 0; k < n; k++) {
        const scene_polyhedron *p = &w->scene.casters[k].poly;
        w->original[k] = malloc(sizeof(vec3) * (size_t)(p->vertex_count + 1));
        w->original_planes[k] = malloc(sizeof(scene_plane) * (size_t)(p->face_count + 1));
        if (!w->original[k] || !w->original_planes[k])
            return diag_fail(d, CX_RUNTIME, "out of memory");
        memcpy(w->original[k], p->vertices, sizeof(vec3) * (size_t)p->vertex_count);
        memcpy(w->original_planes[k], p->face_planes, sizeof(scene_plane) * (size_t)p->face_count);
        lo = k ? vec3_min(lo, p->bounds_min) : p->bounds_min;
        hi = k ? vec3_max(hi, p->bounds_max) : p->bounds_max;
    }
    w->centre = vec3_lerp(lo, hi, 0.5);
    return CX_OK;
}

/* A scene the tracer would refuse (a caster that is not convex, a point light) is the file's
 * error, found before the scene replaces the current one. */
static cx_status check_traceable(const view_world *w, const view_desc *desc, cx_diag *d)
{
    optics_samples sm;
    optics_samples_desc sd = {.count = desc->wavelengths > 0 ? desc->wavelengths : 3};
    if (optics_samples_init(&sm, &sd, d) != CX_OK)
        return d->status;
    trace_desc td = {.scene = &w->scene, .samples = &sm, .ior = w->iors, .depth = desc->depth};
    cx_status s = trace_check(&td, d);
    optics_samples_deinit(&sm);
    return s;
}

cx_status view_world_load(view_world *w, const view_desc *desc, const char *path, cx_diag *d)
{
    view_world next = {0};
    cx_status s = desc->load ? desc->load(path, desc->load_user, &next.scene, &next.iors, d)
                             : default_load(path, &next.scene, &next.iors, d);
    if (s != CX_OK)
        return s;
    if (next.scene.light_count < 1)
        s = diag_fail(d, CX_INPUT, "%s: no light", next.scene.path);
    else if (next.scene.caster_count == 0)
        s = diag_fail(d, CX_INPUT, "%s: no caster (closed transparent mesh) to light",
                      next.scene.path);
    if (s == CX_OK)
        s = check_traceable(&next, desc, d);
    if (s == CX_OK)
        s = keep_originals(&next, d);
    if (s != CX_OK) {
        view_world_free(&next);
        return s;
    }
    view_world_free(w);
    *w = next;
    return CX_OK;
}

void view_world_free(view_world *w)
{
    free_originals(w);
    trace_result_free(&w->trace);
    if (w->has_samples)
        optics_samples_deinit(&w->samples);
    free(w->iors);
    free(w->used_iors);
    scene_free(&w->scene);
    *w = (view_world){0};
}

void view_world_light_angles(const view_world *w, double *azimuth, double *zenith)
{
    vec3 u, v, n = w->scene.plane.normal;
    scene_plane_basis(&w->scene.plane, &u, &v);
    vec3 towards = vec3_neg(vec3_normalize(w->scene.lights[0].direction)); /* to the light */
    *zenith = acos(fmax(-1.0, fmin(1.0, vec3_dot(towards, n))));
    *azimuth = atan2(vec3_dot(towards, v), vec3_dot(towards, u));
}

/* Rotation by angle about the unit axis (Rodrigues' formula). */
static vec3 rotate(vec3 p, vec3 axis, double angle)
{
    double c = cos(angle), s = sin(angle);
    vec3 r = vec3_scale(p, c);
    r = vec3_madd(r, vec3_cross(axis, p), s);
    return vec3_madd(r, axis, vec3_dot(axis, p) * (1.0 - c));
}

/* Turns every caster about the plane normal through the casters' centre: x' = R(x − c) + c,
 * so each face plane n·x = d becomes (Rn)·x = d − n·c + (Rn)·c. */
static void pose_gem(view_world *w, double angle)
{
    vec3 axis = w->scene.plane.normal, c = w->centre;
    for (int k = 0; k < w->scene.caster_count; k++) {
        scene_polyhedron *p = &w->scene.casters[k].poly;
        for (int i = 0; i < p->vertex_count; i++) {
            p->vertices[i] = vec3_add(rotate(vec3_sub(w->original[k][i], c), axis, angle), c);
            p->bounds_min = i ? vec3_min(p->bounds_min, p->vertices[i]) : p->vertices[i];
            p->bounds_max = i ? vec3_max(p->bounds_max, p->vertices[i]) : p->vertices[i];
        }
        for (int f = 0; f < p->face_count; f++) {
            scene_plane o = w->original_planes[k][f];
            vec3 n = rotate(o.normal, axis, angle);
            p->face_planes[f] = (scene_plane){n, o.d - vec3_dot(o.normal, c) + vec3_dot(n, c)};
        }
    }
}

vec3 view_world_light_direction(const view_world *w, const view_settings *s)
{
    vec3 u, v, n = w->scene.plane.normal;
    scene_plane_basis(&w->scene.plane, &u, &v);
    double sz = sin(s->light_zenith);
    vec3 towards = vec3_scale(n, cos(s->light_zenith));
    towards = vec3_madd(towards, u, sz * cos(s->light_azimuth));
    towards = vec3_madd(towards, v, sz * sin(s->light_azimuth));
    return vec3_neg(vec3_normalize(towards));
}

void view_world_pose(view_world *w, const view_settings *s)
{
    if (w->scene.light_count > 0)
        w->scene.lights[0].direction = view_world_light_direction(w, s);
    pose_gem(w, s->gem_angle);
}

/* n(λ) with its dispersion scaled: the KHR law through the same n_d and V_d / scale. */
static optics_ior_model scaled_ior(const optics_ior_model *m, double scale)
{
    if (scale == 1.0 || optics_ior_is_constant(m))
        return *m;
    double n_d = optics_ior(m, OPTICS_LAMBDA_D_NM);
    return optics_make_khr_ior(n_d, scale * 20.0 / optics_abbe_number(m));
}

static cx_status make_samples(view_world *w, const view_settings *s, cx_diag *d)
{
    if (w->has_samples)
        optics_samples_deinit(&w->samples);
    w->has_samples = false;
    for (int k = 0; k < w->scene.caster_count; k++)
        w->used_iors[k] = scaled_ior(&w->iors[k], s->dispersion_scale);
    bool dispersive = trace_needs_dispersion(&w->scene, w->used_iors);
    optics_samples_desc desc = {.count = dispersive ? s->wavelengths : 1};
    if (optics_samples_init(&w->samples, &desc, d) != CX_OK)
        return d->status;
    w->has_samples = true;
    return CX_OK;
}

trace_desc view_world_trace_desc(const view_world *w, const scene *sc, const view_settings *s,
                                 int threads)
{
    return (trace_desc){.scene = sc,
                        .samples = &w->samples,
                        .ior = w->used_iors,
                        .depth = s->depth,
                        .polarization_off = s->polarization_off,
                        .plane_only = true, /* the view shows the plane's caustic only */
                        .threads = threads};
}

cx_status view_world_trace(view_world *w, const view_settings *s, int threads, cx_diag *d)
{
    w->trace_ok = false;
    if (make_samples(w, s, d) != CX_OK)
        return d->status;
    trace_desc desc = view_world_trace_desc(w, &w->scene, s, threads);
    double t0 = now_ms();
    cx_status st = trace_run(&desc, &w->trace, d);
    w->trace_ms = now_ms() - t0;
    w->trace_ok = st == CX_OK;
    return st;
}
