/* The on-screen readout and help, per-frame timings as JSON, and the benchmark. */
#include <stdio.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "io/json.h"
#include "view/view_internal.h"

#define TEXT_SCALE 2.0f
#define WHITE 0xffffffffu
#define RED 0xff5050ffu /* R in byte 0: 0xff, G 0x50, B 0x50, A 0xff */
#define YELLOW 0xff60e0ffu

static const char help_text[] =
    "mouse: left drag orbit, middle drag pan, wheel zoom, right drag light\n"
    "drop a .gltf / .glb on the window to load it\n"
    "H / F1     this help\n"
    "LEFT RIGHT rotate the gem\n"
    "= -        wavelength count N up / down\n"
    "M          integration: analytic, discrete, blend\n"
    "] [        depth up / down\n"
    ". ,        dispersion scale up / down\n"
    "UP DOWN    exposure +/- 0.5 EV\n"
    "A          auto exposure (as caustics render)\n"
    "P          polarisation on / off\n"
    "D          direct light and shadow on / off\n"
    "G          gem mesh on / off\n"
    "O          readout on / off\n"
    "T          view from above / perspective\n"
    "C          reset the camera\n"
    "S          screenshot to PNG\n"
    "R          reload the file\n"
    "ESC Q      quit";

const char *view_mode_name(gpu_integrate mode)
{
    return mode == GPU_INTEGRATE_DISCRETE ? "discrete"
           : mode == GPU_INTEGRATE_BLEND  ? "blend"
                                          : "analytic";
}

void view_overlay(view_app *app)
{
    const view_settings *s = &app->set;
    char line[1400], gpu[32] = "-"; /* "-" until a frame in flight has been timed */
    if (app->view_gpu_ms > 0.0)
        snprintf(gpu, sizeof gpu, "%.1f", app->view_gpu_ms);
    snprintf(line, sizeof line,
             "fps %.1f  trace %.1f ms  GPU %s ms (caustic %.1f ms)  beams on plane %ld  N %d  %s\n"
             "depth %d  dispersion x%.2f  polarisation %s  EV %+.1f  H: help",
             app->fps, app->world.trace_ms, gpu, app->plane_stats.gpu_ms,
             app->world.trace_ok ? app->world.trace.stats.beams : 0L,
             app->world.has_samples ? app->world.samples.count : s->wavelengths,
             view_mode_name(s->integrate), s->depth, s->dispersion_scale,
             s->polarization_off ? "off" : "on", s->exposure_ev);
    view_slot *slot = &app->g.slots[app->g.slot]; /* view_gpu_next has freed it */
    view_text_vertex *v = slot->text.mapped;
    long n = s->overlay_off ? 0
                            : view_text_panel(v, VIEW_TEXT_MAX_VERTICES, 10, 10, TEXT_SCALE, line,
                                              WHITE);
    if (app->message[0])
        n += view_text_panel(v + n, VIEW_TEXT_MAX_VERTICES - n, 10, 60, TEXT_SCALE, app->message,
                             app->message_error ? RED : YELLOW);
    if (s->help)
        n += view_text_panel(v + n, VIEW_TEXT_MAX_VERTICES - n, 10, 100, TEXT_SCALE, help_text,
                             WHITE);
    slot->text_vertices = n;
}

cx_status view_timing_add(view_app *app, const view_timing *t, cx_diag *d)
{
    if (app->timing_count == app->timing_capacity) {
        long grown = app->timing_capacity ? 2 * app->timing_capacity : 256;
        view_timing *more = realloc(app->timings, sizeof *more * (size_t)grown);
        if (!more)
            return diag_fail(d, CX_RUNTIME, "out of memory for the timings");
        app->timings = more;
        app->timing_capacity = grown;
    }
    app->timings[app->timing_count++] = *t;
    return CX_OK;
}

static void write_frame(json_writer *w, const view_timing *t)
{
    json_object_begin(w);
    json_kv_int(w, "frame", t->frame);
    json_kv_number(w, "frame_ms", t->frame_ms);
    json_kv_bool(w, "drawn", t->drawn);
    json_kv_bool(w, "retraced", t->retraced);
    json_kv_bool(w, "reintegrated", t->reintegrated);
    json_kv_number(w, "trace_ms", t->trace_ms);
    json_kv_number(w, "plane_ms", t->plane_ms);
    json_kv_number(w, "plane_gpu_ms", t->plane_gpu_ms);
    json_kv_number(w, "view_gpu_ms", t->view_gpu_ms);
    json_kv_number(w, "cpu_ms", t->cpu_ms);
    json_kv_int(w, "wavelengths", t->wavelengths);
    json_kv_int(w, "depth", t->depth);
    json_kv_string(w, "mode", view_mode_name(t->integrate));
    json_kv_int(w, "beams", t->beams);
    json_object_end(w);
}

cx_status view_write_timings(const view_app *app, const char *path, cx_diag *d)
{
    json_writer w;
    if (json_file_begin(&w, path, d) != CX_OK)
        return d->status;
    json_object_begin(&w);
    json_kv_string(&w, "device", app->ctx.properties.deviceName);
    json_kv_string(&w, "scene", app->world.scene.path);
    json_kv_int(&w, "width", app->sc.extent.width);
    json_kv_int(&w, "height", app->sc.extent.height);
    json_kv_int(&w, "plane_size", app->plane.width);
    json_kv_bool(&w, "error_shown", app->message_error);
    json_kv_string(&w, "message", app->message);
    json_key(&w, "frames");
    json_array_begin(&w);
    for (long k = 0; k < app->timing_count; k++)
        write_frame(&w, &app->timings[k]);
    json_array_end(&w);
    json_object_end(&w);
    return json_file_end(&w, path, d);
}

/* ---- benchmark ------------------------------------------------------------------------ */

/* Phases by frame: warm-up, camera orbit (a step per frame), light motion (a step per
 * frame), idle (nothing changes: nothing is drawn), redraw (nothing changes, drawn anyway). */
#define BENCH_WARMUP 5
#define BENCH_ORBIT 60
#define BENCH_LIGHT 30
#define BENCH_IDLE 60
#define BENCH_REDRAW 60
#define ORBIT_START BENCH_WARMUP
#define LIGHT_START (ORBIT_START + BENCH_ORBIT)
#define IDLE_START (LIGHT_START + BENCH_LIGHT)
#define REDRAW_START (IDLE_START + BENCH_IDLE)
#define BENCH_END (REDRAW_START + BENCH_REDRAW)

cx_status view_bench_script(view_script *s, cx_diag *d)
{
    *s = (view_script){0};
    for (long f = ORBIT_START; f < BENCH_END; f++) {
        view_action a = {.frame = f, .kind = VIEW_ACTION_REDRAW};
        if (f < LIGHT_START)
            a = (view_action){.frame = f, .kind = VIEW_ACTION_ORBIT, .a = 1.0};
        else if (f < IDLE_START)
            a = (view_action){.frame = f, .kind = VIEW_ACTION_LIGHT, .a = 1.0};
        if ((f < IDLE_START || f >= REDRAW_START) && view_script_add(s, &a, d) != CX_OK)
            return d->status;
    }
    view_action quit = {.frame = BENCH_END, .kind = VIEW_ACTION_QUIT};
    return view_script_add(s, &quit, d);
}

static int compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median over frames [first, end) of the timing field at byte offset `field`. */
static double median_ms(const view_app *app, long first, long end, size_t field)
{
    double v[256];
    int n = 0;
    for (long k = 0; k < app->timing_count && n < 256; k++)
        if (app->timings[k].frame >= first && app->timings[k].frame < end)
            memcpy(&v[n++], (const char *)&app->timings[k] + field, sizeof v[0]);
    if (n == 0)
        return 0.0;
    qsort(v, (size_t)n, sizeof v[0], compare_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void view_bench_report(const view_app *app)
{
    json_writer w;
    json_init(&w, stdout);
    json_object_begin(&w);
    json_kv_string(&w, "device", app->ctx.properties.deviceName);
    json_kv_string(&w, "scene", app->world.scene.path);
    json_kv_int(&w, "width", app->sc.extent.width);
    json_kv_int(&w, "height", app->sc.extent.height);
    json_kv_int(&w, "plane_size", app->plane.width);
    json_kv_int(&w, "wavelengths", app->set.wavelengths);
    json_kv_int(&w, "depth", app->set.depth);
    json_kv_string(&w, "mode", view_mode_name(app->set.integrate));
    json_kv_bool(&w, "vsync", app->desc.vsync);
    /* The frames where each phase's actions apply, first and last + 1. */
    json_kv_int(&w, "orbit_first_frame", ORBIT_START);
    json_kv_int(&w, "light_first_frame", LIGHT_START);
    json_kv_int(&w, "idle_first_frame", IDLE_START);
    json_kv_int(&w, "redraw_first_frame", REDRAW_START);
    json_kv_int(&w, "end_frame", BENCH_END);
    size_t frame = offsetof(view_timing, frame_ms), cpu = offsetof(view_timing, cpu_ms);
    json_kv_number(&w, "orbit_median_ms", median_ms(app, ORBIT_START, LIGHT_START, frame));
    json_kv_number(&w, "orbit_view_gpu_median_ms",
                   median_ms(app, ORBIT_START, LIGHT_START, offsetof(view_timing, view_gpu_ms)));
    json_kv_number(&w, "orbit_cpu_median_ms", median_ms(app, ORBIT_START, LIGHT_START, cpu));
    /* The frames that show a new light direction: the trace runs a frame ahead (view_ahead.c),
     * so the first light frame only starts it, and the first idle frame shows the last. */
    long light = LIGHT_START + 1, idle = IDLE_START + 1;
    json_kv_number(&w, "light_median_ms", median_ms(app, light, idle, frame));
    /* what a light frame is made of: the trace, the preview's integration (wall and GPU
     * time), and the view pass's GPU time; and the CPU time of all this process's threads
     * (the tracer's, the Vulkan driver's), which the host's other load does not inflate as
     * it does wall times */
    json_kv_number(&w, "light_trace_median_ms",
                   median_ms(app, light, idle, offsetof(view_timing, trace_ms)));
    json_kv_number(&w, "light_plane_median_ms",
                   median_ms(app, light, idle, offsetof(view_timing, plane_ms)));
    json_kv_number(&w, "light_plane_gpu_median_ms",
                   median_ms(app, light, idle, offsetof(view_timing, plane_gpu_ms)));
    json_kv_number(&w, "light_view_gpu_median_ms",
                   median_ms(app, light, idle, offsetof(view_timing, view_gpu_ms)));
    json_kv_number(&w, "light_cpu_median_ms", median_ms(app, light, idle, cpu));
    json_kv_number(&w, "idle_median_ms", median_ms(app, idle, REDRAW_START, frame));
    json_kv_number(&w, "redraw_median_ms", median_ms(app, REDRAW_START, BENCH_END, frame));
    json_object_end(&w);
    json_finish(&w);
    fputc('\n', stdout);
}
