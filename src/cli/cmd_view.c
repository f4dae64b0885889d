/* caustics view [SCENE]: the interactive viewer (src/view), when it was built. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "caustics_config.h"
#include "cli/cli.h"

#if CAUSTICS_HAVE_VIEWER
#include "gpu/gpu_render.h"
#include "view/view.h"
#endif

static void print_help(FILE *out)
{
    fprintf(out,
            "usage: caustics view [SCENE] [OPTIONS]\n\n"
            "Opens a window on SCENE (default %s): the plane with its caustic, direct light\n"
            "and shadow, and the gem. Press H in the window for the keys.\n\n"
            "  --size WxH           window size (default 1280x720)\n"
            "  --no-vsync           present as fast as possible\n"
            "  --plane-size N       caustic texture texels per side (default 512)\n"
            "  --wavelengths N      wavelength samples (default 3)\n"
            "  --depth D            interactions per path (default 8)\n"
            "  --integrate MODE     analytic (default), discrete or blend\n"
            "  --direct on|off      direct light and shadow (default on)\n"
            "  --gem on|off         draw the gem mesh (default on)\n"
            "  --overlay on|off     the readout (default on)\n"
            "  --top                look straight down on the caustic's extent\n"
            "  --frames N           render N frames, then exit\n"
            "  --screenshot FILE    PNG of the last frame (with --frames)\n"
            "  --script FILE        replay timed actions (see src/view/view_script.c)\n"
            "  --timings FILE.json  per-frame timings at exit\n"
            "  --bench              orbit, light motion, idle: median frame times as JSON\n"
            "  --device N           Vulkan device index\n%s",
            CLI_DEFAULT_SCENE, cli_scene_options_help());
}

#if CAUSTICS_HAVE_VIEWER

typedef struct view_opts {
    cli_scene_opts scene;
    view_desc view;
} view_opts;

/* Loads with the command line's overrides (light, plane, material), also for drops. */
static cx_status load_scene(const char *path, void *user, scene *out, optics_ior_model **iors,
                            cx_diag *d)
{
    cli_scene_opts o = *(const cli_scene_opts *)user;
    o.scene_path = path;
    if (cli_load_scene(&o, out, d) != CX_OK)
        return d->status;
    int n = out->caster_count;
    *iors = calloc(n > 0 ? (size_t)n : 1, sizeof **iors);
    if (!*iors) {
        scene_free(out);
        return diag_fail(d, CX_RUNTIME, "out of memory");
    }
    for (int k = 0; k < n; k++)
        (*iors)[k] = cli_caster_ior(&o, &out->casters[k]);
    return CX_OK;
}

static cx_status parse_size(const char *v, view_desc *o, cx_diag *d)
{
    char *x = strchr(v, 'x');
    char w[32];
    long width, height;
    if (!x || (size_t)(x - v) >= sizeof w)
        return diag_fail(d, CX_INPUT, "--size: '%s' is not WxH", v);
    memcpy(w, v, (size_t)(x - v));
    w[x - v] = '\0';
    if (cli_parse_int(w, 1, 16384, "--size W", &width, d) != CX_OK ||
        cli_parse_int(x + 1, 1, 16384, "--size H", &height, d) != CX_OK)
        return d->status;
    o->width = (int)width, o->height = (int)height;
    return CX_OK;
}

static cx_status parse_mode(const char *v, view_desc *o, cx_diag *d)
{
    gpu_integrate mode;
    int blend_k;
    if (cli_parse_integrate(v, "--integrate", &mode, &blend_k, d) != CX_OK)
        return d->status;
    o->integrate = (int)mode;
    return CX_OK;
}

static cx_status parse_count(const char *v, const char *what, long lo, long hi, int *out,
                             cx_diag *d)
{
    long k;
    if (cli_parse_int(v, lo, hi, what, &k, d) != CX_OK)
        return d->status;
    *out = (int)k;
    return CX_OK;
}

/* Options with a value; CX_INPUT with "unknown" when arg is none of them. */
static cx_status parse_valued(const char *arg, const char *v, view_desc *o, cx_diag *d)
{
    if (!strcmp(arg, "--size")) return parse_size(v, o, d);
    if (!strcmp(arg, "--plane-size")) return parse_count(v, arg, 16, 4096, &o->plane_size, d);
    if (!strcmp(arg, "--wavelengths")) return parse_count(v, arg, 1, VIEW_MAX_WAVELENGTHS, &o->wavelengths, d);
    if (!strcmp(arg, "--depth")) return parse_count(v, arg, 1, 64, &o->depth, d);
    if (!strcmp(arg, "--integrate")) return parse_mode(v, o, d);
    if (!strcmp(arg, "--direct")) return cli_parse_off(v, arg, &o->direct_off, d);
    if (!strcmp(arg, "--gem")) return cli_parse_off(v, arg, &o->gem_off, d);
    if (!strcmp(arg, "--overlay")) return cli_parse_off(v, arg, &o->overlay_off, d);
    if (!strcmp(arg, "--frames")) return parse_count(v, arg, 1, 1000000, &o->frames, d);
    if (!strcmp(arg, "--screenshot")) { o->screenshot = v; return cli_check_output(v, arg, d); }
    if (!strcmp(arg, "--script")) { o->script = v; return CX_OK; }
    if (!strcmp(arg, "--timings")) { o->timings = v; return cli_check_output(v, arg, d); }
    o->has_device = true; /* --device */
    return parse_count(v, arg, 0, 63, &o->device, d);
}

static const char *const valued[] = {"--size", "--plane-size", "--wavelengths", "--depth",
                                     "--integrate", "--direct", "--gem", "--overlay", "--frames",
                                     "--screenshot", "--script", "--timings", "--device"};

static bool is_valued(const char *arg)
{
    for (size_t k = 0; k < sizeof valued / sizeof valued[0]; k++)
        if (!strcmp(arg, valued[k]))
            return true;
    return false;
}

static cx_status parse_flag(const char *arg, view_desc *o, cx_diag *d)
{
    if (!strcmp(arg, "--no-vsync"))
        o->vsync = false;
    else if (!strcmp(arg, "--top"))
        o->top = true;
    else if (!strcmp(arg, "--bench"))
        o->bench = true, o->vsync = false;
    else
        return diag_fail(d, CX_INPUT, "view: unknown option '%s' (try --help)", arg);
    return CX_OK;
}

static cx_status parse_args(int argc, char **argv, view_opts *o, cx_diag *d)
{
    *o = (view_opts){.view = {.vsync = true}};
    for (int i = 1; i < argc; i++) {
        int r = cli_scene_option(&o->scene, argc, argv, &i, d);
        if (r < 0)
            return d->status;
        if (r > 0)
            continue;
        const char *arg = argv[i], *v = NULL;
        if (!is_valued(arg)) {
            if (parse_flag(arg, &o->view, d) != CX_OK)
                return d->status;
        } else if (cli_option_value(argc, argv, &i, &v, d) != CX_OK ||
                   parse_valued(arg, v, &o->view, d) != CX_OK) {
            return d->status;
        }
    }
    if (o->view.screenshot && o->view.frames <= 0)
        return diag_fail(d, CX_INPUT, "view: --screenshot needs --frames N");
    return CX_OK;
}

int cli_view(int argc, char **argv)
{
    if (argc >= 2 && cli_is_help(argv[1])) {
        print_help(stdout);
        return 0;
    }
    static view_opts o;
    cx_diag d = {0};
    if (parse_args(argc, argv, &o, &d) != CX_OK) {
        diag_print(&d);
        return d.status;
    }
    o.view.scene_path = o.scene.scene_path ? o.scene.scene_path : cli_default_scene_path();
    o.view.load = load_scene;
    o.view.load_user = &o.scene;
    return view_run(&o.view);
}

#else

int cli_view(int argc, char **argv)
{
    if (argc >= 2 && cli_is_help(argv[1])) {
        print_help(stdout);
        return 0;
    }
    fprintf(stderr, "caustics: the viewer was not built (GLFW 3 was not found when configuring)\n");
    return 1;
}

#endif
