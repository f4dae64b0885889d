/* The trace of a moving light on a worker thread, one frame ahead of the caustic on screen
 * (view_internal.h says why). */
#include <stdlib.h>
#include <string.h>

#include "view/view_internal.h"

static void *run(void *arg)
{
    view_ahead *a = arg;
    a->status = trace_run(&a->desc, &a->result, &a->diag);
    return NULL;
}

/* The world's scene with a light array of its own, light 0 along direction. */
static cx_status copy_scene(view_ahead *a, const scene *s, vec3 direction, cx_diag *d)
{
    if (s->light_count > a->light_capacity) {
        scene_light *more = realloc(a->lights, sizeof *more * (size_t)s->light_count);
        if (!more)
            return diag_fail(d, CX_RUNTIME, "out of memory");
        a->lights = more;
        a->light_capacity = s->light_count;
    }
    a->scene = *s; /* the casters and the plane are shared, and only read */
    if (s->light_count > 0) {
        memcpy(a->lights, s->lights, sizeof *a->lights * (size_t)s->light_count);
        a->lights[0].direction = direction;
    }
    a->scene.lights = s->light_count > 0 ? a->lights : NULL;
    return CX_OK;
}

cx_status view_ahead_start(view_ahead *a, const view_world *w, const view_settings *s,
                           vec3 direction, int threads, cx_diag *d)
{
    if (a->running)
        return diag_fail(d, CX_RUNTIME, "view: a trace is already running");
    if (copy_scene(a, &w->scene, direction, d) != CX_OK)
        return d->status;
    a->desc = view_world_trace_desc(w, &a->scene, s, threads);
    a->diag = (cx_diag){0};
    a->threaded = pthread_create(&a->thread, NULL, run, a) == 0;
    if (!a->threaded)
        run(a); /* no thread to be had: trace here, and the result is ready at once */
    a->running = true;
    return CX_OK;
}

bool view_ahead_take(view_ahead *a, view_world *w, cx_diag *d)
{
    if (!a->running)
        return false;
    if (a->threaded)
        pthread_join(a->thread, NULL);
    a->running = false;
    trace_result done = a->result; /* the world's old result keeps its storage for the next */
    a->result = w->trace;
    w->trace = done;
    w->trace_ok = a->status == CX_OK;
    w->trace_ms = w->trace.stats.trace_ms;
    if (a->scene.light_count > 0) /* the world's count: it has not changed meanwhile */
        w->scene.lights[0].direction = a->lights[0].direction;
    if (!w->trace_ok)
        *d = a->diag;
    return true;
}

void view_ahead_free(view_ahead *a)
{
    if (a->running && a->threaded)
        pthread_join(a->thread, NULL);
    trace_result_free(&a->result);
    free(a->lights);
    *a = (view_ahead){0};
}
