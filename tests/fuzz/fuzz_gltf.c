/* libFuzzer target: glTF bytes → scene build → a bounded trace. Whatever the bytes, the
 * loader must return CX_OK or CX_INPUT with a one-line message, within bounded time and
 * memory, with no sanitizer report; a scene that loads is traced (depth 4, at most 2000 exit
 * beams, 3 wavelengths), which must succeed or refuse with one line (non-convex casters,
 * point lights), and a trace that succeeds must be finite and close its energy balance. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "optics/optics.h"
#include "scene/scene.h"
#include "trace/trace.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static bool one_line(const cx_diag *d)
{
    return d->message[0] != '\0' && strchr(d->message, '\n') == NULL;
}

static void check_scene(const scene *s)
{
    /* A loaded scene is whole: every caster closed, every number finite. */
    for (int c = 0; c < s->caster_count; c++) {
        const scene_polyhedron *p = &s->casters[c].poly;
        if (!p->closed || p->face_count < 4)
            abort();
        for (int v = 0; v < p->vertex_count; v++)
            if (!vec3_is_finite(p->vertices[v]))
                abort();
    }
}

static void check_trace(const scene *s, const optics_samples *sm)
{
    trace_desc desc = {.scene = s, .samples = sm, .depth = 4, .max_beams = 2000};
    trace_result r = {0};
    cx_diag d = {0};
    cx_status st = trace_run(&desc, &r, &d);
    if (st == CX_OK) {
        const trace_stats *t = &r.stats;
        if (!isfinite(t->incident_flux) || !isfinite(t->exit_flux) || !isfinite(t->plane_flux) ||
            !(t->energy_error <= 1e-9) || r.beam_count > 2000)
            abort();
        for (int i = 0; i < r.beam_count; i++)
            if (!isfinite(r.beams[i].flux) || !vec3_is_finite(r.beams[i].dir))
                abort();
        for (int i = 0; i < r.vertex_count; i++)
            if (!vec3_is_finite(r.vertices[i]))
                abort();
    } else if (st != CX_INPUT || !one_line(&d)) {
        abort();
    }
    trace_result_free(&r);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    diag_set_quiet(1);
    scene s;
    cx_diag d = {0};
    cx_status st = scene_load_memory(data, size, "fuzz input", &(scene_load_desc){0}, &s, &d);
    if (st == CX_OK) {
        check_scene(&s);
        optics_samples sm;
        cx_diag sd = {0};
        if (optics_samples_init(&sm, &(optics_samples_desc){.count = 3}, &sd) != CX_OK)
            abort();
        check_trace(&s, &sm);
        optics_samples_deinit(&sm);
        scene_free(&s);
    } else if (st != CX_INPUT || !one_line(&d)) {
        abort();
    }
    return 0;
}
