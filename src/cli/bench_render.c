/* caustics bench render [SCENE]: median GPU time per frame of every integration mode at the
 * paper's 528×491 (Fig. 13), the fill-rate floor (the same analytic hulls with a constant
 * fragment shader), their ratio from alternating frames, and the light-moving frame (trace +
 * upload + GPU) with the image kept on the device, as the viewer has it, and read back, as a
 * headless render has it. Timings are printed, never asserted. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "gpu/gpu_render.h"
#include "trace/trace.h"

#define BENCH_DEFAULT_FRAMES 9
#define BENCH_MAX_FRAMES 1000

typedef struct bench_opts {
    cli_scene_opts scene;
    int frames, width, height;
    bool has_device;
    int device;
    bool single_sample; /* one point per pixel, as the viewer's preview while things move */
    const char *only;   /* NULL: every part; else "table", "ratio" or "moving" */
} bench_opts;

typedef struct bench_case {
    const char *name;
    int wavelengths;
    gpu_integrate integrate;
    int blend_k;
    bool fill_only;
} bench_case;

static const bench_case cases[] = {
    {"analytic", 3, GPU_INTEGRATE_ANALYTIC, 0, false},
    {"analytic", 20, GPU_INTEGRATE_ANALYTIC, 0, false},
    {"discrete", 3, GPU_INTEGRATE_DISCRETE, 0, false},
    {"discrete", 20, GPU_INTEGRATE_DISCRETE, 0, false},
    {"blend:4", 3, GPU_INTEGRATE_BLEND, 4, false},
    {"blend:16", 3, GPU_INTEGRATE_BLEND, 16, false},
    {"blend:64", 3, GPU_INTEGRATE_BLEND, 64, false},
    {"fill floor", 3, GPU_INTEGRATE_ANALYTIC, 0, true},
};

typedef struct bench_state {
    scene scene;
    optics_ior_model *iors;
    optics_samples samples;
    trace_result trace;
    vk_context ctx;
    gpu_renderer renderer;
    bool dispersive;
} bench_state;

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The q-quantile of v[0..n), sorted (as median leaves it), interpolated between ranks. */
static double sorted_quantile(const double *v, int n, double q)
{
    double at = q * (n - 1);
    int k = (int)at;
    return k + 1 < n ? v[k] + (at - k) * (v[k + 1] - v[k]) : v[n - 1];
}

/* Sorts v and returns its median. */
static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof v[0], compare_doubles);
    return sorted_quantile(v, n, 0.5);
}

static cx_status parse_args(int argc, char **argv, bench_opts *o, cx_diag *d)
{
    *o = (bench_opts){.frames = BENCH_DEFAULT_FRAMES};
    for (int i = 1; i < argc; i++) {
        int r = cli_scene_option(&o->scene, argc, argv, &i, d);
        if (r < 0)
            return d->status;
        if (r > 0)
            continue;
        const char *arg = argv[i], *v = NULL;
        long k = 0;
        if (!strcmp(arg, "--single-sample")) {
            o->single_sample = true;
            continue;
        }
        if (!strcmp(arg, "--only")) {
            if (cli_option_value(argc, argv, &i, &v, d) != CX_OK)
                return d->status;
            if (strcmp(v, "table") && strcmp(v, "ratio") && strcmp(v, "moving"))
                return diag_fail(d, CX_INPUT,
                                 "bench render: --only takes table, ratio or moving, not '%s'", v);
            o->only = v;
            continue;
        }
        int *slot = !strcmp(arg, "--frames")   ? &o->frames
                    : !strcmp(arg, "--width")  ? &o->width
                    : !strcmp(arg, "--height") ? &o->height
                    : !strcmp(arg, "--device") ? &o->device
                                               : NULL;
        if (!slot)
            return diag_fail(d, CX_INPUT, "bench render: unknown option '%s'", arg);
        long hi = slot == &o->frames ? BENCH_MAX_FRAMES : GPU_MAX_IMAGE_SIZE;
        if (cli_option_value(argc, argv, &i, &v, d) != CX_OK ||
            cli_parse_int(v, slot == &o->device ? 0 : 1, hi, arg, &k, d) != CX_OK)
            return d->status;
        *slot = (int)k;
        o->has_device = o->has_device || slot == &o->device;
    }
    return CX_OK;
}

static cx_status setup(const bench_opts *o, bench_state *b, cx_diag *d)
{
    if (cli_load_scene(&o->scene, &b->scene, d) != CX_OK)
        return d->status;
    if (cli_caster_iors(&o->scene, &b->scene, &b->iors, d) != CX_OK)
        return d->status;
    b->dispersive = trace_needs_dispersion(&b->scene, b->iors);
    vk_context_desc vk = {.has_device_index = o->has_device, .device_index = o->device};
    if (vk_context_create(&vk, &b->ctx, d) != CX_OK)
        return d->status;
    gpu_renderer_desc rd = {.width = o->width, .height = o->height,
                            .single_sample = o->single_sample};
    return gpu_renderer_create(&b->ctx, &rd, &b->renderer, d);
}

static cx_status retrace(bench_state *b, int wavelengths, cx_diag *d)
{
    optics_samples_deinit(&b->samples);
    optics_samples_desc sd = {.count = b->dispersive ? wavelengths : 1};
    if (optics_samples_init(&b->samples, &sd, d) != CX_OK)
        return d->status;
    trace_desc td = {.scene = &b->scene,
                     .samples = &b->samples,
                     .ior = b->iors,
                     .plane_only = true,
                     .threads = trace_cpu_count()}; /* as render traces */
    return trace_run(&td, &b->trace, d);
}

static gpu_frame_desc frame_desc(const bench_state *b, const bench_case *c)
{
    return (gpu_frame_desc){.scene = &b->scene, .trace = &b->trace, .samples = &b->samples,
                            .integrate = c->integrate, .blend_k = c->blend_k,
                            .fill_only = c->fill_only, .direct_off = true};
}

static cx_status bench_one(const bench_opts *o, bench_state *b, const bench_case *c, cx_diag *d)
{
    if (retrace(b, c->wavelengths, d) != CX_OK)
        return d->status;
    gpu_frame_desc f = frame_desc(b, c);
    gpu_frame_stats st;
    /* per frame: GPU, its compute and raster parts, and upload + GPU + read-back */
    double *ms = calloc(4 * (size_t)o->frames, sizeof *ms);
    double *gpu = ms, *compute = ms + o->frames, *raster = ms + 2 * o->frames;
    double *frame = ms + 3 * o->frames;
    cx_status s = ms ? gpu_render_frame(&b->renderer, &f, NULL, &st, d) /* warm-up */
                     : diag_fail(d, CX_RUNTIME, "out of memory");
    for (int k = 0; s == CX_OK && k < o->frames; k++) {
        s = gpu_render_frame(&b->renderer, &f, NULL, &st, d);
        gpu[k] = st.gpu_ms;
        compute[k] = st.compute_ms;
        raster[k] = st.raster_ms;
        frame[k] = st.upload_ms + st.gpu_ms + st.readback_ms;
    }
    if (s == CX_OK)
        printf("%-11s N=%-3d %5ld draws %5ld cmds  gpu %8.3f ms (compute %6.3f, raster %7.3f)  "
               "upload+gpu+readback %9.3f ms\n",
               c->name, b->samples.count, st.draws, st.draw_commands, median(gpu, o->frames),
               median(compute, o->frames), median(raster, o->frames), median(frame, o->frames));
    free(ms);
    return s;
}

/* The target ratio, analytic N = 3 over the fill floor, measured as a shared machine allows:
 * the two kinds of frame alternate, so a slow minute slows both, and each pair's ratio is taken
 * before the median. The pairs' quartiles say how far it can be trusted; the two kinds' own
 * medians, printed after them, come from different pairs, so their quotient need not be the
 * ratio. */
static cx_status bench_ratio(const bench_opts *o, bench_state *b, cx_diag *d)
{
    bench_case analytic = cases[0], fill = cases[sizeof cases / sizeof cases[0] - 1];
    if (retrace(b, analytic.wavelengths, d) != CX_OK)
        return d->status;
    gpu_frame_desc fa = frame_desc(b, &analytic), ff = frame_desc(b, &fill);
    double *ms = calloc(3 * (size_t)o->frames, sizeof *ms);
    double *ratio = ms, *a = ms + o->frames, *f = ms + 2 * o->frames;
    gpu_frame_stats st;
    cx_status s = ms ? gpu_render_frame(&b->renderer, &ff, NULL, &st, d) /* warm-up */
                     : diag_fail(d, CX_RUNTIME, "out of memory");
    for (int k = 0; s == CX_OK && k < o->frames; k++) {
        s = gpu_render_frame(&b->renderer, &fa, NULL, &st, d);
        a[k] = st.gpu_ms;
        if (s == CX_OK)
            s = gpu_render_frame(&b->renderer, &ff, NULL, &st, d);
        f[k] = st.gpu_ms;
        ratio[k] = f[k] > 0.0 ? a[k] / f[k] : 0.0;
    }
    if (s == CX_OK) {
        double mid = median(ratio, o->frames); /* sorts ratio, which the quartiles read */
        printf("%-11s N=%-3d over the fill floor, frames alternating: %.2fx (quartiles of the "
               "pairs %.2fx-%.2fx; medians gpu %.3f ms over %.3f ms)\n",
               analytic.name, b->samples.count, mid, sorted_quantile(ratio, o->frames, 0.25),
               sorted_quantile(ratio, o->frames, 0.75), median(a, o->frames), median(f, o->frames));
    }
    free(ms);
    return s;
}

/* The light turns by a small angle each frame: everything is redone, trace included. Frames
 * alternate between the two ends a frame can have: the image kept on the device, where the
 * viewer draws it (gpu_render_plane), and read back to memory, as a headless render does.
 * Each frame's stages are kept too (trace, upload, GPU, read-back, and the rest: submission
 * and waits), so that the medians say where the frame's time goes. */
enum { STAGE_TOTAL, STAGE_TRACE, STAGE_UPLOAD, STAGE_GPU, STAGE_READBACK, STAGE_OTHER, STAGES };

static cx_status bench_moving_light(const bench_opts *o, bench_state *b, cx_diag *d)
{
    bench_case c = cases[0];
    gpu_frame_desc f = frame_desc(b, &c);
    vec3 dir0 = b->scene.light_count ? b->scene.lights[0].direction : vec3_make(0, -1, 0);
    /* [end][stage][frame], end 0 = kept, 1 = read back */
    size_t per_end = STAGES * (size_t)o->frames;
    double *ms = calloc(2 * per_end, sizeof *ms);
    cx_status s = ms ? CX_OK : diag_fail(d, CX_RUNTIME, "out of memory");
    gpu_frame_stats warm; /* each end once, untimed: the first use of pipelines and buffers */
    if (s == CX_OK)
        s = retrace(b, c.wavelengths, d);
    if (s == CX_OK)
        s = gpu_render_plane(&b->renderer, &f, &warm, d);
    if (s == CX_OK)
        s = gpu_render_frame(&b->renderer, &f, NULL, &warm, d);
    for (int k = 0; s == CX_OK && k < 2 * o->frames; k++) {
        double a = 0.01 * (k + 1), t0 = cli_now_ms();
        vec3 dir = vec3_make(dir0.x * cos(a) - dir0.z * sin(a), dir0.y,
                             dir0.x * sin(a) + dir0.z * cos(a));
        gpu_frame_stats st = {0};
        s = scene_set_light_direction(&b->scene, dir, d);
        if (s == CX_OK)
            s = retrace(b, c.wavelengths, d);
        double t1 = cli_now_ms();
        if (s == CX_OK)
            s = k % 2 ? gpu_render_frame(&b->renderer, &f, NULL, &st, d)
                      : gpu_render_plane(&b->renderer, &f, &st, d);
        double *end = ms + (size_t)(k % 2) * per_end, total = cli_now_ms() - t0;
        double stage[STAGES] = {total, t1 - t0, st.upload_ms, st.gpu_ms, st.readback_ms};
        stage[STAGE_OTHER] = total - stage[STAGE_TRACE] - st.upload_ms - st.gpu_ms - st.readback_ms;
        for (int i = 0; i < STAGES; i++)
            end[(size_t)i * (size_t)o->frames + (size_t)(k / 2)] = stage[i];
    }
    static const char *const ends[2] = {"trace+upload+gpu, image kept (viewer)",
                                        "trace+upload+gpu+readback"};
    for (int e = 0; s == CX_OK && e < 2; e++) {
        double med[STAGES];
        for (int i = 0; i < STAGES; i++)
            med[i] = median(ms + (size_t)e * per_end + (size_t)i * (size_t)o->frames, o->frames);
        printf("%-11s N=%-3d light moving: %s %9.3f ms\n", "analytic", b->samples.count, ends[e],
               med[STAGE_TOTAL]);
        printf("%-11s       stages (medians): trace %.3f, upload %.3f, gpu %.3f, readback %.3f, "
               "other %.3f ms\n",
               "", med[STAGE_TRACE], med[STAGE_UPLOAD], med[STAGE_GPU], med[STAGE_READBACK],
               med[STAGE_OTHER]);
    }
    free(ms);
    return s;
}

int cli_bench_render(int argc, char **argv)
{
    if (argc >= 2 && cli_is_help(argv[1])) {
        printf("usage: caustics bench render [SCENE] [--frames N] [--width W] [--height H]\n"
               "                             [--single-sample] [--only PART] [--device N]\n"
               "                             [scene options]\n"
               "Median GPU ms per frame (GPU timestamps) at 528x491 by default, direct light "
               "off;\n"
               "then analytic N=3 over the fill floor from alternating frames (the median of\n"
               "the pairs' ratios, and their quartiles), and the light-moving frame (trace +\n"
               "upload + GPU), with the image kept on the device (as the viewer) and read\n"
               "back (as render), each with the medians of its stages: trace, upload (with\n"
               "the plan), GPU, read-back and the rest (submission and waits).\n"
               "  --single-sample      one point per pixel instead of 4 (the viewer's preview\n"
               "                       while the light moves: --single-sample --width 256\n"
               "                       --height 256)\n"
               "  --only PART          one part only: table (the modes), ratio or moving\n%s",
               cli_scene_options_help());
        return 0;
    }
    bench_opts o;
    cx_diag d = {0};
    static bench_state b;
    memset(&b, 0, sizeof b);
    cx_status s = parse_args(argc, argv, &o, &d);
    if (s == CX_OK)
        s = setup(&o, &b, &d);
    if (s == CX_OK)
        printf("device: %s, %dx%d, %d point%s per pixel, %d frames per case (median)\n",
               b.ctx.properties.deviceName, b.renderer.width, b.renderer.height,
               b.renderer.samples, b.renderer.samples == 1 ? "" : "s", o.frames);
    bool all = !o.only;
    for (size_t k = 0; s == CX_OK && (all || !strcmp(o.only, "table")) &&
                       k < sizeof cases / sizeof cases[0];
         k++)
        s = bench_one(&o, &b, &cases[k], &d);
    if (s == CX_OK && (all || !strcmp(o.only, "ratio")))
        s = bench_ratio(&o, &b, &d);
    if (s == CX_OK && (all || !strcmp(o.only, "moving")))
        s = bench_moving_light(&o, &b, &d);
    gpu_renderer_destroy(&b.renderer);
    vk_context_destroy(&b.ctx);
    trace_result_free(&b.trace);
    optics_samples_deinit(&b.samples);
    free(b.iors);
    scene_free(&b.scene);
    if (s != CX_OK) {
        diag_print(&d);
        return s;
    }
    return b.ctx.validation && b.ctx.message_count > 0 ? 1 : 0;
}
