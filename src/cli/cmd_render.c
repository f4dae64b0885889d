/* caustics render [SCENE] -o out.png: trace the scene, render the plane headless, write the
 * images and the stats. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "gpu/gpu_render.h"
#include "io/image.h"
#include "io/json.h"
#include "trace/trace.h"

/* Written to the working directory when no output is named. */
#define RENDER_DEFAULT_PNG "caustics.png"

typedef struct render_opts {
    cli_scene_opts scene;
    const char *png, *pfm, *exr, *stats;
    int width, height;
    bool has_extent;
    double extent[4];
    gpu_integrate integrate;
    int blend_k;
    cli_trace_opts trace;
    bool direct_off;
    io_tonemap tonemap;
    bool has_device;
    int device;
} render_opts;

static void print_help(FILE *out)
{
    fprintf(out,
            "usage: caustics render [SCENE] [-o OUT.png] [OPTIONS]\n\n"
            "Traces SCENE (default %s) and renders the caustic on its plane, headless.\n\n"
            "  -o FILE              tone-mapped sRGB PNG (default %s when no output is given)\n"
            "  --pfm FILE           linear float image, Portable Float Map\n"
            "  --exr FILE           linear float image, OpenEXR (uncompressed)\n"
            "  --stats FILE.json    energy balance, extent and stage times\n"
            "  --width W --height H image size, 1..16384 (default %dx%d)\n"
            "  --extent X0,Z0,X1,Z1 plane region (default: fitted to the caustic and shadow)\n"
            "  --integrate MODE     analytic (default), discrete, or blend:K\n"
            "  --direct on|off      direct light and the casters' shadow (default on)\n"
            "  --exposure EV|auto   PNG exposure in stops, or auto (default: the median\n"
            "                       luminance to mid grey, highlights rolled off)\n"
            "  --device N           Vulkan device index (default: first discrete GPU)\n%s%s",
            CLI_DEFAULT_SCENE, RENDER_DEFAULT_PNG, GPU_DEFAULT_WIDTH, GPU_DEFAULT_HEIGHT,
            cli_trace_options_help(),
            cli_scene_options_help());
}

/* ---- options -------------------------------------------------------------------------- */

static cx_status parse_extent(const char *v, render_opts *o, cx_diag *d)
{
    if (cli_parse_doubles(v, 4, "--extent X0,Z0,X1,Z1", o->extent, d) != CX_OK)
        return d->status;
    if (o->extent[0] == o->extent[2] || o->extent[1] == o->extent[3])
        return diag_fail(d, CX_INPUT, "--extent: '%s' is empty", v);
    /* the GPU works in floats relative to the casters: keep corners and spans finite there */
    for (int k = 0; k < 4; k++)
        if (!(fabs(o->extent[k]) <= 1e12))
            return diag_fail(d, CX_INPUT, "--extent: '%s' is not within 1e12 of the origin", v);
    o->has_extent = true;
    return CX_OK;
}

static cx_status parse_exposure(const char *v, render_opts *o, cx_diag *d)
{
    o->tonemap.auto_exposure = strcmp(v, "auto") == 0;
    if (o->tonemap.auto_exposure)
        return CX_OK;
    return cli_parse_double(v, -64, 64, "--exposure", &o->tonemap.exposure_ev, d);
}

static cx_status parse_int_option(const char *v, const char *what, long lo, long hi, int *out,
                                  cx_diag *d)
{
    long k;
    if (cli_parse_int(v, lo, hi, what, &k, d) != CX_OK)
        return d->status;
    *out = (int)k;
    return CX_OK;
}

static const char *const valued_options[] = {
    "-o", "--pfm", "--exr", "--stats", "--width", "--height", "--extent", "--integrate",
    "--direct", "--exposure", "--device",
};

static bool is_valued_option(const char *arg)
{
    for (size_t k = 0; k < sizeof valued_options / sizeof valued_options[0]; k++)
        if (strcmp(arg, valued_options[k]) == 0)
            return true;
    return false;
}

/* Output files: the option's slot, or NULL when arg names none. */
static const char **output_slot(const char *arg, render_opts *o)
{
    return !strcmp(arg, "-o")        ? &o->png
           : !strcmp(arg, "--pfm")   ? &o->pfm
           : !strcmp(arg, "--exr")   ? &o->exr
           : !strcmp(arg, "--stats") ? &o->stats
                                     : NULL;
}

/* Option `arg` (one of valued_options) with its value v. */
static cx_status parse_valued(const char *arg, const char *v, render_opts *o, cx_diag *d)
{
    const char **slot = output_slot(arg, o);
    if (slot) {
        *slot = v;
        return cli_check_output(v, arg, d);
    }
    if (!strcmp(arg, "--width"))
        return parse_int_option(v, arg, 1, GPU_MAX_IMAGE_SIZE, &o->width, d);
    if (!strcmp(arg, "--height"))
        return parse_int_option(v, arg, 1, GPU_MAX_IMAGE_SIZE, &o->height, d);
    if (!strcmp(arg, "--extent"))
        return parse_extent(v, o, d);
    if (!strcmp(arg, "--integrate"))
        return cli_parse_integrate(v, arg, &o->integrate, &o->blend_k, d);
    if (!strcmp(arg, "--direct"))
        return cli_parse_off(v, arg, &o->direct_off, d);
    if (!strcmp(arg, "--exposure"))
        return parse_exposure(v, o, d);
    o->has_device = true; /* --device */
    return parse_int_option(v, arg, 0, 63, &o->device, d);
}

static cx_status parse_args(int argc, char **argv, render_opts *o, cx_diag *d)
{
    *o = (render_opts){.tonemap = {.auto_exposure = true}};
    for (int i = 1; i < argc; i++) {
        int r = cli_scene_option(&o->scene, argc, argv, &i, d);
        if (r == 0)
            r = cli_trace_option(&o->trace, argc, argv, &i, d);
        if (r < 0)
            return d->status;
        if (r > 0)
            continue;
        const char *arg = argv[i], *v = NULL;
        if (!is_valued_option(arg))
            return diag_fail(d, CX_INPUT, "render: unknown option '%s' (try --help)", arg);
        if (cli_option_value(argc, argv, &i, &v, d) != CX_OK ||
            parse_valued(arg, v, o, d) != CX_OK)
            return d->status;
    }
    if (!o->png && !o->pfm && !o->exr && !o->stats) {
        o->png = RENDER_DEFAULT_PNG;
        return cli_check_output(o->png, "render", d);
    }
    return CX_OK;
}

/* ---- the work ------------------------------------------------------------------------- */

typedef struct render_run {
    scene scene;
    optics_ior_model *iors;
    optics_samples samples;
    trace_result trace;
    vk_context ctx;
    gpu_renderer renderer;
    gpu_image image;
    gpu_frame_stats frame;
    double trace_ms, total_ms;
} render_run;

static cx_status trace_scene(const render_opts *o, render_run *r, cx_diag *d)
{
    trace_desc desc;
    if (cli_load_scene(&o->scene, &r->scene, d) != CX_OK ||
        cli_caster_iors(&o->scene, &r->scene, &r->iors, d) != CX_OK ||
        cli_trace_prepare(&o->trace, &r->scene, r->iors, &r->samples, &desc, d) != CX_OK)
        return d->status;
    desc.plane_only = true; /* a beam that misses the plane adds nothing to the image */
    desc.threads = trace_cpu_count();
    double t0 = cli_now_ms();
    cli_trace_bar bar;
    cli_trace_bar_begin(&bar, &desc);
    cx_status s = trace_run(&desc, &r->trace, d);
    cli_progress_end(&bar.bar);
    r->trace_ms = cli_now_ms() - t0;
    if (s == CX_OK)
        cli_warn_cutoff(&r->trace.stats);
    return s;
}

static void render_progress(void *user, double done)
{
    cli_progress_update(user, done);
}

static cx_status render_scene(const render_opts *o, render_run *r, cx_diag *d)
{
    vk_context_desc vk = {.has_device_index = o->has_device, .device_index = o->device};
    if (vk_context_create(&vk, &r->ctx, d) != CX_OK)
        return d->status;
    gpu_renderer_desc rd = {.width = o->width, .height = o->height};
    if (gpu_renderer_create(&r->ctx, &rd, &r->renderer, d) != CX_OK)
        return d->status;
    gpu_frame_desc f = {.scene = &r->scene, .trace = &r->trace, .samples = &r->samples,
                        .integrate = o->integrate, .blend_k = o->blend_k,
                        .direct_off = o->direct_off, .has_extent = o->has_extent};
    memcpy(f.extent, o->extent, sizeof f.extent);
    /* In steps, for a bar, only where one can be drawn: elsewhere in one submission. */
    cli_progress bar;
    cli_progress_begin(&bar, "render");
    if (bar.tty) {
        f.progress = render_progress;
        f.progress_user = &bar;
    }
    cx_status s = gpu_render_frame(&r->renderer, &f, &r->image, &r->frame, d);
    cli_progress_end(&bar);
    return s;
}

static void mode_name(const render_opts *o, char *buf, size_t size)
{
    if (o->integrate == GPU_INTEGRATE_BLEND)
        snprintf(buf, size, "blend:%d", o->blend_k ? o->blend_k : GPU_DEFAULT_BLEND_K);
    else
        snprintf(buf, size, "%s", o->integrate == GPU_INTEGRATE_DISCRETE ? "discrete" : "analytic");
}

static void write_stats_fields(json_writer *w, const render_opts *o, const render_run *r)
{
    char mode[32];
    mode_name(o, mode, sizeof mode);
    json_kv_string(w, "scene", r->scene.path);
    json_kv_string(w, "device", r->ctx.properties.deviceName);
    json_kv_string(w, "mode", mode);
    json_kv_int(w, "width", r->renderer.width);
    json_kv_int(w, "height", r->renderer.height);
    json_kv_vec(w, "extent", r->frame.extent, 4);
    cli_json_trace_stats(w, &o->trace, &r->samples, &r->trace, &r->scene.plane);
    json_kv_bool(w, "direct", !o->direct_off);
    json_kv_number(w, "direct_irradiance", r->frame.direct_irradiance);
    json_kv_number(w, "image_flux", r->frame.image_flux);
    json_kv_number(w, "extent_flux", r->frame.extent_flux);
    json_kv_number(w, "partial_flux", r->frame.partial_flux);
    json_kv_int(w, "draws", r->frame.draws);
    json_kv_int(w, "draw_commands", r->frame.draw_commands);
    json_kv_int(w, "nonfinite_pixels", r->frame.nonfinite_pixels);
    json_kv_int(w, "focus_records", r->frame.focus_records);
    json_kv_number(w, "trace_wall_ms", r->trace_ms);
    json_kv_number(w, "upload_ms", r->frame.upload_ms);
    json_kv_number(w, "compute_ms", r->frame.compute_ms);
    json_kv_number(w, "raster_ms", r->frame.raster_ms);
    json_kv_number(w, "gpu_ms", r->frame.gpu_ms);
    json_kv_number(w, "readback_ms", r->frame.readback_ms);
    json_kv_number(w, "total_ms", r->total_ms);
}

static cx_status write_stats(const char *path, const render_opts *o, const render_run *r,
                             cx_diag *d)
{
    json_writer w;
    if (json_file_begin(&w, path, d) != CX_OK)
        return d->status;
    json_object_begin(&w);
    write_stats_fields(&w, o, r);
    json_object_end(&w);
    return json_file_end(&w, path, d);
}

static cx_status write_outputs(const render_opts *o, render_run *r, cx_diag *d)
{
    const gpu_image *img = &r->image;
    if (o->png && io_write_png(o->png, img->width, img->height, img->rgb, &o->tonemap, d))
        return d->status;
    if (o->pfm && io_write_pfm(o->pfm, img->width, img->height, img->rgb, d) != CX_OK)
        return d->status;
    if (o->exr && io_write_exr(o->exr, img->width, img->height, img->rgb, d) != CX_OK)
        return d->status;
    return CX_OK;
}

static void run_free(render_run *r)
{
    gpu_image_free(&r->image);
    gpu_renderer_destroy(&r->renderer);
    vk_context_destroy(&r->ctx);
    trace_result_free(&r->trace);
    optics_samples_deinit(&r->samples);
    free(r->iors);
    scene_free(&r->scene);
}

int cli_render(int argc, char **argv)
{
    if (argc >= 2 && cli_is_help(argv[1])) {
        print_help(stdout);
        return 0;
    }
    render_opts o;
    cx_diag d = {0};
    if (parse_args(argc, argv, &o, &d) != CX_OK) {
        cli_trace_opts_free(&o.trace);
        diag_print(&d);
        return d.status;
    }
    double t0 = cli_now_ms();
    static render_run r;
    memset(&r, 0, sizeof r);
    cx_status s = trace_scene(&o, &r, &d);
    if (s == CX_OK)
        s = render_scene(&o, &r, &d);
    r.total_ms = cli_now_ms() - t0;
    if (s == CX_OK)
        s = write_outputs(&o, &r, &d);
    if (s == CX_OK && o.stats)
        s = write_stats(o.stats, &o, &r, &d);
    run_free(&r);
    cli_trace_opts_free(&o.trace);
    if (s != CX_OK) {
        diag_print(&d);
        return s;
    }
    if (r.ctx.validation && r.ctx.message_count > 0) {
        fprintf(stderr, "caustics: %d Vulkan validation message(s)\n", r.ctx.message_count);
        return CX_RUNTIME;
    }
    return 0;
}
