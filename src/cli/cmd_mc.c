/* caustics mc: the spectral Monte Carlo reference image of the caustic (DESIGN §8). */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "io/image.h"
#include "io/json.h"
#include "mc/mc.h"

typedef struct mc_cli {
    cli_scene_opts scene;
    mc_desc desc;
    const char *pfm, *stderr_pfm, *exr, *png, *stats;
    bool has_extent;
} mc_cli;

static void print_help(void)
{
    printf("usage: caustics mc [SCENE] [OPTIONS]\n\n"
           "Spectral Monte Carlo light tracing of the caustic on the plane: the independent\n"
           "reference for the renderer with --direct off. Prints the plane flux and its\n"
           "standard error; the image is linear sRGB, luminance = irradiance (lux).\n\n"
           "  --photons N          photons to trace (default %lld)\n"
           "  --seed S             random seed (default 0); same seed, same image\n"
           "  --threads T          worker threads (default %d); the image does not depend on it\n"
           "  --width W            image width in pixels (default %d)\n"
           "  --height H           image height (default: from the extent's aspect)\n"
           "  --extent U0,V0,U1,V1 image rectangle in plane coordinates (default: the bounds\n"
           "                       of a quick pilot run, with a margin)\n"
           "  --depth D            interactions inside per path (default %d)\n"
           "  --polarization on|off  Stokes-vector Fresnel (on, default) or unpolarised means\n"
           "  --batches B          batches for the noise estimate (default %d)\n"
           "  --lambda NM          a single wavelength (laser line) instead of the spectrum\n"
           "  --spectrum d65|equal the light's spectrum (default d65)\n"
           "  --pfm FILE           write the image as a Portable Float Map\n"
           "  --exr FILE           write the image as OpenEXR (linear float)\n"
           "  --png FILE           write the image tone mapped (auto exposure) to 8-bit sRGB\n"
           "  --stderr-pfm FILE    write the per-pixel standard error as a PFM\n"
           "  --stats FILE.json    write the fluxes, noise and timings as JSON\n%s",
           MC_DEFAULT_PHOTONS, MC_DEFAULT_THREADS, MC_DEFAULT_SIZE, MC_DEFAULT_DEPTH,
           MC_DEFAULT_BATCHES, cli_scene_options_help());
}

static cx_status parse_int_option(int argc, char **argv, int *i, long lo, long hi, long *out,
                                  cx_diag *d)
{
    const char *v;
    const char *name = argv[*i];
    if (cli_option_value(argc, argv, i, &v, d) != CX_OK)
        return d->status;
    return cli_parse_int(v, lo, hi, name, out, d);
}

static cx_status parse_seed(const char *v, unsigned long long *seed, cx_diag *d)
{
    char *end = NULL;
    errno = 0;
    unsigned long long x = strtoull(v, &end, 0);
    /* JSON stats print the seed as a signed 64-bit integer: keep it below 2^63. */
    if (v[0] == '-' || v[0] == '\0' || *end != '\0' || errno == ERANGE ||
        x > (unsigned long long)LLONG_MAX)
        return diag_fail(d, CX_INPUT, "--seed: '%s' is not an integer in [0, 2^63)", v);
    *seed = x;
    return CX_OK;
}

/* Output files: the option's slot, or NULL when opt names none. */
static const char **output_slot(mc_cli *c, const char *opt)
{
    return !strcmp(opt, "--pfm")          ? &c->pfm
           : !strcmp(opt, "--exr")        ? &c->exr
           : !strcmp(opt, "--png")        ? &c->png
           : !strcmp(opt, "--stderr-pfm") ? &c->stderr_pfm
           : !strcmp(opt, "--stats")      ? &c->stats
                                          : NULL;
}

static cx_status parse_word(mc_cli *c, const char *opt, const char *v, cx_diag *d)
{
    const char **slot = output_slot(c, opt);
    if (slot) {
        *slot = v;
        return cli_check_output(v, opt, d);
    }
    if (strcmp(opt, "--polarization") == 0) {
        if (cli_parse_off(v, opt, &c->desc.polarization_off, d) != CX_OK)
            return d->status;
    } else if (strcmp(opt, "--spectrum") == 0) {
        if (strcmp(v, "d65") != 0 && strcmp(v, "equal") != 0)
            return diag_fail(d, CX_INPUT, "--spectrum: '%s' is not d65 or equal", v);
        c->desc.spectrum = strcmp(v, "d65") == 0 ? OPTICS_SPECTRUM_D65 : OPTICS_SPECTRUM_EQUAL;
    } else if (strcmp(opt, "--extent") == 0) {
        if (cli_parse_doubles(v, 4, opt, c->desc.extent, d) != CX_OK)
            return d->status;
        c->has_extent = true;
    } else if (strcmp(opt, "--lambda") == 0) {
        return cli_parse_double(v, OPTICS_LAMBDA_MIN_NM, OPTICS_LAMBDA_MAX_NM, opt,
                                &c->desc.lambda_nm, d);
    } else if (strcmp(opt, "--seed") == 0) {
        return parse_seed(v, &c->desc.seed, d);
    } else {
        return diag_fail(d, CX_INPUT, "mc: unknown option '%s' (try caustics mc --help)", opt);
    }
    return CX_OK;
}

/* Integer options; returns 1 when argv[*i] was one, 0 when not, −1 on a bad value. */
static int parse_number(mc_cli *c, int argc, char **argv, int *i, cx_diag *d)
{
    static const struct {
        const char *name;
        long lo, hi;
    } opts[] = {{"--photons", 1, 0}, {"--threads", 1, MC_MAX_THREADS}, {"--width", 1, 16384},
                {"--height", 1, 16384}, {"--depth", 1, MC_MAX_DEPTH},
                {"--batches", 2, MC_MAX_BATCHES}};
    for (int k = 0; k < (int)(sizeof opts / sizeof opts[0]); k++) {
        if (strcmp(argv[*i], opts[k].name) != 0)
            continue;
        long v, hi = k == 0 ? (long)MC_MAX_PHOTONS : opts[k].hi;
        if (parse_int_option(argc, argv, i, opts[k].lo, hi, &v, d) != CX_OK)
            return -1;
        int *ints[] = {NULL, &c->desc.threads, &c->desc.width, &c->desc.height, &c->desc.depth,
                       &c->desc.batches};
        if (k == 0)
            c->desc.photons = v;
        else
            *ints[k] = (int)v;
        return 1;
    }
    return 0;
}

static cx_status parse_args(mc_cli *c, int argc, char **argv, cx_diag *d)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int r = cli_scene_option(&c->scene, argc, argv, &i, d);
        if (r == 0)
            r = parse_number(c, argc, argv, &i, d);
        if (r < 0)
            return d->status;
        if (r > 0)
            continue;
        const char *v;
        if (cli_option_value(argc, argv, &i, &v, d) != CX_OK ||
            parse_word(c, a, v, d) != CX_OK)
            return d->status;
    }
    return CX_OK;
}

/* ---- output ---------------------------------------------------------------------------- */

static cx_status write_stats_json(const char *path, const mc_cli *c, const mc_image *img,
                                  double total_ms, cx_diag *d)
{
    json_writer w;
    if (json_file_begin(&w, path, d) != CX_OK)
        return d->status;
    json_object_begin(&w);
    json_kv_string(&w, "mode", "mc");
    json_kv_int(&w, "photons", img->photons);
    json_kv_int(&w, "plane_photons", img->plane_photons);
    json_kv_int(&w, "seed", (long long)c->desc.seed);
    json_kv_int(&w, "threads", c->desc.threads ? c->desc.threads : MC_DEFAULT_THREADS);
    json_kv_int(&w, "depth", c->desc.depth ? c->desc.depth : MC_DEFAULT_DEPTH);
    json_kv_bool(&w, "polarization", !c->desc.polarization_off);
    json_kv_int(&w, "batches", img->batches);
    json_kv_int(&w, "width", img->width);
    json_kv_int(&w, "height", img->height);
    json_kv_vec(&w, "extent", img->extent, 4);
    json_kv_vec(&w, "hit_bounds", img->hit_bounds, 4);
    json_kv_number(&w, "entering_flux", img->incident_flux);
    json_kv_number(&w, "exit_flux", img->plane_flux + img->missed_flux);
    json_kv_number(&w, "plane_flux", img->plane_flux);
    json_kv_number(&w, "plane_flux_stderr", img->plane_flux_stderr);
    json_kv_number(&w, "image_flux", img->image_flux);
    json_kv_number(&w, "absorbed_flux", img->absorbed_flux);
    json_kv_number(&w, "cutoff_flux", img->cutoff_flux);
    json_kv_number(&w, "missed_flux", img->missed_flux);
    json_kv_number(&w, "mc_ms", img->ms);
    json_kv_number(&w, "total_ms", total_ms);
    json_kv_number(&w, "photons_per_second", img->ms > 0 ? img->photons / (img->ms * 1e-3) : 0);
    json_object_end(&w);
    return json_file_end(&w, path, d);
}

static cx_status write_outputs(const mc_cli *c, const mc_image *img, double total_ms,
                               cx_diag *d)
{
    int w = img->width, h = img->height;
    io_tonemap tone = {.auto_exposure = true};
    if ((c->pfm && io_write_pfm(c->pfm, w, h, img->rgb, d) != CX_OK) ||
        (c->exr && io_write_exr(c->exr, w, h, img->rgb, d) != CX_OK) ||
        (c->png && io_write_png(c->png, w, h, img->rgb, &tone, d) != CX_OK) ||
        (c->stderr_pfm && io_write_pfm(c->stderr_pfm, w, h, img->rgb_stderr, d) != CX_OK))
        return d->status;
    return c->stats ? write_stats_json(c->stats, c, img, total_ms, d) : CX_OK;
}

/* ---- the command ----------------------------------------------------------------------- */

/* The pilot's extent (mc_run with no extent) and, when no height was given, a height that
 * keeps the pixels square. */
static cx_status choose_extent(mc_cli *c, cx_diag *d)
{
    if (!c->has_extent) {
        mc_desc pilot = c->desc;
        pilot.photons = 2, pilot.batches = 2, pilot.width = 1, pilot.height = 1;
        mc_image img = {0};
        if (mc_run(&pilot, &img, d) != CX_OK)
            return d->status;
        memcpy(c->desc.extent, img.extent, sizeof img.extent);
        mc_image_free(&img);
    }
    if (!c->desc.width)
        c->desc.width = MC_DEFAULT_SIZE;
    if (!c->desc.height) {
        const double *e = c->desc.extent;
        double h = round(c->desc.width * (e[3] - e[1]) / (e[2] - e[0]));
        c->desc.height = (int)fmin(fmax(h, 1.0), 16384.0);
    }
    return CX_OK;
}

static void mc_progress(void *user, long long started, long long total)
{
    cli_progress_update(user, total > 0 ? (double)started / (double)total : 0.0);
}

static cx_status run_mc(mc_cli *c, scene *s, cx_diag *d)
{
    double t0 = cli_now_ms();
    optics_ior_model *ior;
    if (cli_caster_iors(&c->scene, s, &ior, d) != CX_OK)
        return d->status;
    c->desc.scene = s;
    c->desc.ior = ior;
    mc_image img = {0};
    cli_progress bar;
    cli_progress_begin(&bar, "mc");
    c->desc.progress = mc_progress;
    c->desc.progress_user = &bar;
    cx_status run = choose_extent(c, d) == CX_OK ? mc_run(&c->desc, &img, d) : d->status;
    cli_progress_end(&bar);
    if (run == CX_OK) {
        double total_ms = cli_now_ms() - t0;
        printf("mc: %lld photons, plane flux %.9g +- %.3g lm of %.9g entering, %.1f ms "
               "(%.3g photons/s)\n", img.photons, img.plane_flux, img.plane_flux_stderr,
               img.incident_flux, img.ms, img.ms > 0 ? img.photons / (img.ms * 1e-3) : 0.0);
        write_outputs(c, &img, total_ms, d);
    }
    mc_image_free(&img);
    free(ior);
    return d->status;
}

int cli_mc(int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (cli_is_help(argv[i])) {
            print_help();
            return 0;
        }
    mc_cli c = {0};
    cx_diag d = {0};
    scene s = {0};
    if (parse_args(&c, argc, argv, &d) != CX_OK || cli_load_scene(&c.scene, &s, &d) != CX_OK) {
        diag_print(&d);
        return d.status;
    }
    run_mc(&c, &s, &d);
    scene_free(&s);
    if (d.status != CX_OK)
        diag_print(&d);
    return d.status;
}
