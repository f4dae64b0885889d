/* The viewer's trace of a moving light on a worker thread (src/view/view_ahead.c), without a
 * window: it gives the beams that the viewer's own trace gives for the same light; the
 * world's current result, which the frame renders meanwhile, stays as it was until the
 * result is taken; taking it moves the world's light 0; its storage is exchanged with the
 * world's, not lost, over repeated runs; and a file dropped meanwhile waits for it. */
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "view/view_internal.h"

static view_settings settings(double azimuth, double zenith)
{
    return (view_settings){.wavelengths = 3,
                           .depth = 8,
                           .dispersion_scale = 1.0,
                           .light_azimuth = azimuth,
                           .light_zenith = zenith};
}

/* Beam for beam: the same batches, samples, fluxes and polygons (the worker traces on two
 * threads, the reference on one: the beams are the same, DESIGN §4). */
static bool same_beams(const trace_result *a, const trace_result *b)
{
    if (a->beam_count != b->beam_count || a->batch_count != b->batch_count ||
        a->batch_vertex_count != b->batch_vertex_count || a->beam_count == 0)
        return false;
    for (int k = 0; k < a->beam_count; k++) {
        const trace_beam *p = &a->beams[k], *q = &b->beams[k];
        if (p->sample != q->sample || p->batch != q->batch || p->vertex_count != q->vertex_count ||
            !(fabs(p->flux - q->flux) <= 1e-12 * fabs(q->flux)))
            return false;
        for (int i = 0; i < p->vertex_count; i++) {
            vec3 u = a->vertices[p->vertex_first + i], v = b->vertices[q->vertex_first + i];
            if (!(vec3_length(vec3_sub(u, v)) <= 1e-12))
                return false;
        }
    }
    return true;
}

static double flux_sum(const trace_result *r)
{
    double s = 0.0;
    for (int k = 0; k < r->beam_count; k++)
        s += r->beams[k].flux * (double)(k + 1);
    return s;
}

/* A world for the brilliant with the settings' light, traced as the viewer traces. */
static bool traced_world(const char *path, const view_settings *s, view_world *w)
{
    view_desc desc = {.wavelengths = 3, .depth = 8};
    cx_diag d = {0};
    if (view_world_load(w, &desc, path, &d) != CX_OK) {
        diag_print(&d);
        return false;
    }
    view_world_pose(w, s);
    if (view_world_trace(w, s, 1, &d) != CX_OK) {
        diag_print(&d);
        return false;
    }
    return true;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_view_ahead MODELS_DIR [BAD_GLTF]\n");
        return 2;
    }
    char path[1024];
    snprintf(path, sizeof path, "%s/brilliant.gltf", argv[1]);
    const double deg = 3.14159265358979323846 / 180.0;
    view_settings first = settings(30 * deg, 20 * deg);
    view_world w = {0}, ref = {0};
    CHECK(traced_world(path, &first, &w));
    CHECK(w.trace_ok && w.trace.beam_count > 0);

    view_ahead a = {0};
    for (int round = 0; round < 3; round++) {
        view_settings next = settings((30 + 10 * (round + 1)) * deg, (20 + 4 * round) * deg);
        vec3 dir = view_world_light_direction(&w, &next);
        vec3 before_dir = w.scene.lights[0].direction;
        double before = flux_sum(&w.trace);
        int before_beams = w.trace.beam_count;
        cx_diag d = {0};
        CHECK(view_ahead_start(&a, &w, &next, dir, 2, &d) == CX_OK);
        CHECK(a.running);
        /* What the frame renders meanwhile: the world as it was. */
        CHECK(w.trace.beam_count == before_beams && flux_sum(&w.trace) == before);
        CHECK(vec3_length(vec3_sub(w.scene.lights[0].direction, before_dir)) == 0.0);
        CHECK(view_ahead_start(&a, &w, &next, dir, 2, &d) == CX_RUNTIME); /* one at a time */

        d = (cx_diag){0};
        CHECK(view_ahead_take(&a, &w, &d));
        CHECK(!a.running && w.trace_ok && d.status == CX_OK);
        CHECK(vec3_length(vec3_sub(w.scene.lights[0].direction, dir)) == 0.0);
        CHECK(!view_ahead_take(&a, &w, &d)); /* nothing is running any more */

        view_world_free(&ref);
        CHECK(traced_world(path, &next, &ref));
        CHECK(same_beams(&w.trace, &ref.trace));
        /* The world's old result went to the worker, for its next run. */
        CHECK(a.result.beam_count == before_beams);
    }

    /* Freed while it runs: the worker is waited for first. */
    view_settings last = settings(80 * deg, 10 * deg);
    cx_diag d = {0};
    CHECK(view_ahead_start(&a, &w, &last, view_world_light_direction(&w, &last), 2, &d) ==
          CX_OK);
    view_ahead_free(&a);
    CHECK(!a.running && a.lights == NULL);

    view_world_free(&ref);
    view_world_free(&w);

    /* A file dropped while a trace runs ahead: the trace ends before the world changes. */
    static view_app app;
    char prism[1024];
    snprintf(prism, sizeof prism, "%s/prism.gltf", argv[1]);
    CHECK(traced_world(path, &first, &app.world));
    app.set = first;
    d = (cx_diag){0};
    CHECK(view_ahead_start(&app.ahead, &app.world, &last,
                           view_world_light_direction(&app.world, &last), 2, &d) == CX_OK);
    view_drop(&app, prism);
    CHECK(!app.ahead.running && app.need_trace && app.need_mesh);
    CHECK(strstr(app.world.scene.path, "prism.gltf") != NULL);
    /* ... and a bad one keeps the scene, with the trace taken all the same. */
    CHECK(view_world_trace(&app.world, &app.set, 1, &d) == CX_OK);
    CHECK(view_ahead_start(&app.ahead, &app.world, &last,
                           view_world_light_direction(&app.world, &last), 2, &d) == CX_OK);
    view_drop(&app, argc > 2 ? argv[2] : "missing.gltf");
    CHECK(!app.ahead.running && app.message_error);
    CHECK(strstr(app.world.scene.path, "prism.gltf") != NULL && app.world.trace_ok);
    /* A trace ahead that fails is reported when a drop takes it, as a frame would report it. */
    view_settings bad = last;
    bad.depth = -1;
    CHECK(view_ahead_start(&app.ahead, &app.world, &bad,
                           view_world_light_direction(&app.world, &bad), 2, &d) == CX_OK);
    FILE *err = tmpfile();
    int saved = dup(fileno(stderr));
    CHECK(err && saved >= 0 && dup2(fileno(err), fileno(stderr)) >= 0);
    view_drop(&app, argc > 2 ? argv[2] : "missing.gltf");
    fflush(stderr);
    dup2(saved, fileno(stderr));
    char said[4096] = {0};
    rewind(err);
    said[fread(said, 1, sizeof said - 1, err)] = 0;
    fclose(err);
    CHECK(!app.ahead.running && !app.world.trace_ok && app.message_error);
    CHECK(strstr(said, "depth -1") != NULL);
    view_ahead_free(&app.ahead);
    view_world_free(&app.world);
    return check_finish();
}
