/* caustics report [SCENE]: error against run time (DESIGN §8). A converged beam reference
 * (analytic, many samples), the Monte Carlo reference at several photon counts, and a sweep of
 * integration modes × wavelength counts × depths, each timed (medians per stage) and compared
 * with the reference. Writes report.csv as it goes, then report.md, error_vs_time.png, the
 * contact sheet and the paper's figures 8–11. Ctrl-C stops after the current step and writes
 * what is finished. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli.h"
#include "io/image.h"
#include "mc/mc.h"
#include "report/report.h"

#define LIST_MAX 16
#define THUMB_WIDTH 176
#define REF_DEFAULT_WAVELENGTHS 256
#define REF_MAX_BEAMS 4000000L
#define REF_CONVERGED 0.02 /* rel. L2 change from N/2 to N that counts as converged */
#define MC_MAX_REPEATS 3

typedef struct mode_spec {
    gpu_integrate integrate;
    int blend_k;
    char name[16];
} mode_spec;

typedef struct report_opts {
    cli_scene_opts scene;
    const char *out_dir, *reference;
    mode_spec modes[LIST_MAX];
    int mode_count, count_count, depth_count, photon_count;
    long counts[LIST_MAX], depths[LIST_MAX];
    double photons[LIST_MAX];
    int repeats, width, height;
    bool has_extent;
    double extent[4];
    long ref_wavelengths, ref_depth;
    double tolerance;
    bool has_device;
    int device;
} report_opts;

typedef struct report_row {
    char kind[12], mode[16];
    int wavelengths, depth;
    long long photons;
    long beams;
    double trace_ms, upload_ms, gpu_ms, readback_ms, total_ms;
    report_errors err;
} report_row;

typedef struct report_state {
    report_opts o;
    scene scene;
    optics_ior_model *iors;
    vk_context ctx;
    gpu_renderer renderer;
    float *ref;
    double extent[4], tone_scale, tone_white;
    int ref_n, ref_depth, plot_depth;
    long ref_beams;
    double ref_ms, ref_change, ref_change_de, ref_plane_flux;
    report_row rows[1024];
    int row_count;
    FILE *csv;
    report_tile tiles[LIST_MAX * (LIST_MAX + 1)];
    char labels[LIST_MAX * (LIST_MAX + 1)][48];
    int step, steps;
    report_auto_result autoc;
    double mc_plane_flux, mc_plane_flux_stderr;
} report_state;

static volatile sig_atomic_t interrupted;

/* The first Ctrl-C stops after the step in progress (what is finished gets written); the
 * handler is reset, so a second one ends the program at once (report.csv is still on disk). */
static void on_sigint(int sig)
{
    (void)sig;
    static const char msg[] = "\ncaustics: stopping after this step (Ctrl-C again to quit now)\n";
    interrupted = 1;
    ssize_t ignored = write(STDERR_FILENO, msg, sizeof msg - 1);
    (void)ignored;
}

static void print_help(void)
{
    printf("usage: caustics report [SCENE] [OPTIONS]\n\n"
           "Error against run time of every integration mode (DESIGN §8) on SCENE (default\n"
           "%s): writes report.md, report.csv, error_vs_time.png, contact_sheet.png,\n"
           "the paper's figures 8-11 (fig08..fig11*.png) and the reference into DIR.\n\n"
           "  --out DIR            output folder (default report)\n"
           "  --reference auto|FILE.pfm  auto (default): analytic, many samples; a file needs\n"
           "                       --extent and its size as --width/--height\n"
           "  --reference-wavelengths N  samples of the auto reference (default %d)\n"
           "  --reference-depth D  its depth (default: the largest of --depths)\n"
           "  --modes LIST         default discrete,blend:4,blend:16,analytic\n"
           "  --counts LIST        wavelength counts (default 1,3,5,8,12,20,40)\n"
           "  --depths LIST        tracer depths (default 4,8,16)\n"
           "  --photons LIST       Monte Carlo photon counts (default 1e5,1e6,1e7; 0 = none)\n"
           "  --repeats R          timed runs per point, medians reported (default 5)\n"
           "  --width W --height H image size (default %dx%d, the paper's)\n"
           "  --extent X0,Z0,X1,Z1 plane region (default: fitted to the reference)\n"
           "  --tolerance T        for the automatic wavelength count, pixels (default %g)\n"
           "  --device N           Vulkan device index\n%s",
           CLI_DEFAULT_SCENE, REF_DEFAULT_WAVELENGTHS, GPU_DEFAULT_WIDTH, GPU_DEFAULT_HEIGHT,
           REPORT_AUTO_DEFAULT_TOLERANCE, cli_scene_options_help());
}

/* ---- options --------------------------------------------------------------------------- */

static cx_status parse_mode(const char *v, mode_spec *m, cx_diag *d)
{
    *m = (mode_spec){0};
    snprintf(m->name, sizeof m->name, "%.*s", (int)sizeof m->name - 1, v);
    gpu_integrate mode;
    if (cli_parse_integrate(v, "--modes", &mode, &m->blend_k, d) != CX_OK)
        return d->status;
    m->integrate = mode;
    return CX_OK;
}

/* Splits a comma-separated list into at most LIST_MAX items of at most 31 characters. */
static cx_status split_list(const char *v, const char *what, char items[LIST_MAX][32], int *n,
                            cx_diag *d)
{
    *n = 0;
    for (const char *p = v;; p++) {
        const char *end = strchr(p, ',');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        if (*n >= LIST_MAX || len == 0 || len >= 32)
            return diag_fail(d, CX_INPUT, "%s: '%s' is not a list of up to %d items", what, v,
                             LIST_MAX);
        memcpy(items[*n], p, len);
        items[(*n)++][len] = '\0';
        if (!end)
            return CX_OK;
        p = end;
    }
}

static cx_status parse_list(const char *opt, const char *v, report_opts *o, cx_diag *d)
{
    char items[LIST_MAX][32];
    int n;
    if (split_list(v, opt, items, &n, d) != CX_OK)
        return d->status;
    for (int k = 0; k < n; k++) {
        cx_status s;
        if (strcmp(opt, "--modes") == 0)
            s = parse_mode(items[k], &o->modes[k], d);
        else if (strcmp(opt, "--counts") == 0)
            s = cli_parse_int(items[k], 1, REPORT_AUTO_MAX_SAMPLES, opt, &o->counts[k], d);
        else if (strcmp(opt, "--depths") == 0)
            s = cli_parse_int(items[k], 1, TRACE_MAX_DEPTH, opt, &o->depths[k], d);
        else
            s = cli_parse_double(items[k], 0, 1e10, opt, &o->photons[k], d);
        if (s != CX_OK)
            return s;
    }
    int *count = strcmp(opt, "--modes") == 0    ? &o->mode_count
                 : strcmp(opt, "--counts") == 0 ? &o->count_count
                 : strcmp(opt, "--depths") == 0 ? &o->depth_count
                                                : &o->photon_count;
    *count = n;
    if (count == &o->photon_count && n == 1 && o->photons[0] == 0.0)
        *count = 0;
    return CX_OK;
}

static cx_status parse_number(const char *opt, const char *v, report_opts *o, cx_diag *d)
{
    long k = 0;
    cx_status s = CX_OK;
    if (strcmp(opt, "--repeats") == 0 && (s = cli_parse_int(v, 1, 100, opt, &k, d)) == CX_OK)
        o->repeats = (int)k;
    else if (strcmp(opt, "--width") == 0 &&
             (s = cli_parse_int(v, 1, GPU_MAX_IMAGE_SIZE, opt, &k, d)) == CX_OK)
        o->width = (int)k;
    else if (strcmp(opt, "--height") == 0 &&
             (s = cli_parse_int(v, 1, GPU_MAX_IMAGE_SIZE, opt, &k, d)) == CX_OK)
        o->height = (int)k;
    else if (strcmp(opt, "--device") == 0 && (s = cli_parse_int(v, 0, 63, opt, &k, d)) == CX_OK)
        o->device = (int)k, o->has_device = true;
    else if (strcmp(opt, "--reference-wavelengths") == 0)
        s = cli_parse_int(v, 2, REPORT_AUTO_MAX_SAMPLES * 4, opt, &o->ref_wavelengths, d);
    else if (strcmp(opt, "--reference-depth") == 0)
        s = cli_parse_int(v, 1, TRACE_MAX_DEPTH, opt, &o->ref_depth, d);
    else if (strcmp(opt, "--tolerance") == 0)
        s = cli_parse_double(v, 1e-3, 1e3, opt, &o->tolerance, d);
    else if (strcmp(opt, "--extent") == 0) {
        s = cli_parse_doubles(v, 4, opt, o->extent, d);
        if (s == CX_OK && !(o->extent[2] > o->extent[0] && o->extent[3] > o->extent[1]))
            s = diag_fail(d, CX_INPUT, "--extent: '%s' is not X0,Z0,X1,Z1 with X1>X0, Z1>Z0", v);
        o->has_extent = true;
    } else
        s = diag_fail(d, CX_INPUT, "report: unknown option '%s' (try --help)", opt);
    return s;
}

static void default_opts(report_opts *o)
{
    static const char *modes[] = {"discrete", "blend:4", "blend:16", "analytic"};
    static const long counts[] = {1, 3, 5, 8, 12, 20, 40}, depths[] = {4, 8, 16};
    static const double photons[] = {1e5, 1e6, 1e7};
    *o = (report_opts){.out_dir = "report",
                       .repeats = 5,
                       .width = GPU_DEFAULT_WIDTH,
                       .height = GPU_DEFAULT_HEIGHT,
                       .ref_wavelengths = REF_DEFAULT_WAVELENGTHS,
                       .mode_count = 4,
                       .count_count = 7,
                       .depth_count = 3,
                       .photon_count = 3};
    cx_diag d = {0};
    for (int k = 0; k < 4; k++)
        parse_mode(modes[k], &o->modes[k], &d);
    memcpy(o->counts, counts, sizeof counts);
    memcpy(o->depths, depths, sizeof depths);
    memcpy(o->photons, photons, sizeof photons);
}

static cx_status parse_args(int argc, char **argv, report_opts *o, cx_diag *d)
{
    default_opts(o);
    for (int i = 1; i < argc; i++) {
        int r = cli_scene_option(&o->scene, argc, argv, &i, d);
        if (r < 0)
            return d->status;
        if (r > 0)
            continue;
        const char *a = argv[i], *v = NULL;
        if (cli_option_value(argc, argv, &i, &v, d) != CX_OK)
            return d->status;
        cx_status s;
        if (strcmp(a, "--out") == 0)
            o->out_dir = v, s = CX_OK;
        else if (strcmp(a, "--reference") == 0)
            o->reference = strcmp(v, "auto") == 0 ? NULL : v, s = CX_OK;
        else if (!strcmp(a, "--modes") || !strcmp(a, "--counts") || !strcmp(a, "--depths") ||
                 !strcmp(a, "--photons"))
            s = parse_list(a, v, o, d);
        else
            s = parse_number(a, v, o, d);
        if (s != CX_OK)
            return s;
    }
    if (o->reference && !o->has_extent)
        return diag_fail(d, CX_INPUT,
                         "report: --reference %s needs --extent (the plane region "
                         "that image covers)",
                         o->reference);
    return CX_OK;
}

/* ---- progress and rows ----------------------------------------------------------------- */

static void progress(report_state *st, const char *what)
{
    st->step++;
    int width = 30, done = st->steps ? width * st->step / st->steps : width;
    char bar[64];
    for (int k = 0; k < width; k++)
        bar[k] = k < done ? '#' : '.';
    bar[width] = '\0';
    bool tty = isatty(fileno(stderr));
    fprintf(stderr, "%s[%s] %3d/%d %-40s%s", tty ? "\r" : "", bar, st->step, st->steps, what,
            tty ? "" : "\n");
    fflush(stderr);
}

static const char *const csv_header =
    "kind,mode,wavelengths,depth,photons,beams,trace_ms,upload_ms,gpu_ms,readback_ms,"
    "total_ms,rel_l2,mean_de2000,energy_error\n";

static void add_row(report_state *st, const report_row *r)
{
    if (st->row_count < (int)(sizeof st->rows / sizeof st->rows[0]))
        st->rows[st->row_count++] = *r;
    if (!st->csv)
        return;
    fprintf(st->csv, "%s,%s,%d,%d,%lld,%ld,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", r->kind,
            r->mode, r->wavelengths, r->depth, r->photons, r->beams, r->trace_ms, r->upload_ms,
            r->gpu_ms, r->readback_ms, r->total_ms, r->err.rel_l2, r->err.mean_de2000,
            r->err.energy_error);
    fflush(st->csv); /* what is finished is on disk, whatever happens next */
}

/* A thumbnail of img for the contact sheet, in slot k. */
static void keep_tile(report_state *st, int k, const float *img, const char *label)
{
    int w = st->renderer.width, h = st->renderer.height, f = w > THUMB_WIDTH ? w / THUMB_WIDTH : 1;
    report_tile *t = &st->tiles[k];
    free((void *)t->rgb);
    t->rgb = report_downsample(w, h, img, f, false, &t->width, &t->height);
    snprintf(st->labels[k], sizeof st->labels[k], "%s", label);
    t->label = st->labels[k];
}

static report_row frame_row(const char *kind, const char *mode, const report_frame_desc *fd,
                            const report_frame *f, const report_state *st)
{
    report_row r = {.wavelengths = f->samples.count,
                    .depth = fd->depth,
                    .beams = f->trace.stats.beams,
                    .trace_ms = f->trace_ms,
                    .upload_ms = f->upload_ms,
                    .gpu_ms = f->gpu_ms,
                    .readback_ms = f->readback_ms,
                    .total_ms = f->total_ms};
    snprintf(r.kind, sizeof r.kind, "%s", kind);
    snprintf(r.mode, sizeof r.mode, "%s", mode);
    r.err = report_compare(st->renderer.width, st->renderer.height, st->ref, f->image.rgb);
    return r;
}

/* ---- the steps ------------------------------------------------------------------------- */

static report_frame_desc frame_desc(const report_state *st, int n, int depth, const mode_spec *m)
{
    return (report_frame_desc){.scene = &st->scene,
                               .ior = st->iors,
                               .wavelengths = n,
                               .depth = depth,
                               .min_flux = TRACE_DEFAULT_MIN_FLUX,
                               .integrate = m ? m->integrate : 0,
                               .blend_k = m ? m->blend_k : 0,
                               .extent = st->extent,
                               .repeats = st->o.repeats};
}

static cx_status file_reference(report_state *st, cx_diag *d)
{
    int w, h;
    if (report_pfm_load(st->o.reference, &w, &h, &st->ref, d) != CX_OK)
        return d->status;
    if (w != st->renderer.width || h != st->renderer.height)
        return diag_fail(d, CX_INPUT,
                         "%s: %dx%d, but the report renders %dx%d (give --width "
                         "and --height)",
                         st->o.reference, w, h, st->renderer.width, st->renderer.height);
    memcpy(st->extent, st->o.extent, sizeof st->extent);
    return CX_OK;
}

/* The analytic reference at n samples, with the default cut-off (of each sample's own flux). */
static cx_status reference_frame(report_state *st, int n, report_frame *f, cx_diag *d)
{
    mode_spec analytic = {.integrate = GPU_INTEGRATE_ANALYTIC};
    report_frame_desc fd = frame_desc(st, n, st->ref_depth, &analytic);
    fd.max_beams = REF_MAX_BEAMS;
    fd.repeats = 1;
    fd.extent = st->ref ? st->extent : st->o.has_extent ? st->o.extent : NULL;
    if (report_frame_trace(&fd, f, d) != CX_OK || report_frame_render(&st->renderer, &fd, f, d))
        return d->status;
    if (f->trace.stats.cut_by_budget > 0)
        diag_warn("the reference at N=%d ran out of its %ld-beam budget", n, REF_MAX_BEAMS);
    return CX_OK;
}

/* The reference at N and, to check that it has converged, at N / 2 on the same extent. */
static cx_status auto_reference(report_state *st, cx_diag *d)
{
    report_frame full = {0}, half = {0};
    int n = (int)st->o.ref_wavelengths;
    char what[64];
    snprintf(what, sizeof what, "reference analytic N=%d depth %d", n, st->ref_depth);
    progress(st, what);
    cx_status s = reference_frame(st, n, &full, d);
    if (s == CX_OK) {
        memcpy(st->extent, full.stats.extent, sizeof st->extent);
        st->ref = full.image.rgb;
        full.image.rgb = NULL;
        st->ref_n = full.samples.count;
        st->ref_beams = full.trace.stats.beams;
        st->ref_ms = full.total_ms;
        st->ref_plane_flux = full.trace.stats.plane_flux;
        snprintf(what, sizeof what, "reference check N=%d", n / 2);
        progress(st, what);
        s = reference_frame(st, n / 2, &half, d);
    }
    if (s == CX_OK) {
        report_errors e =
            report_compare(st->renderer.width, st->renderer.height, st->ref, half.image.rgb);
        st->ref_change = e.rel_l2;
        st->ref_change_de = e.mean_de2000;
        if (e.rel_l2 > REF_CONVERGED)
            diag_warn("the reference changed by %.3g (relative L2) from N=%d to N=%d; raise "
                      "--reference-wavelengths",
                      e.rel_l2, n / 2, n);
    }
    report_frame_free(&full);
    report_frame_free(&half);
    return s;
}

static cx_status write_reference(report_state *st, cx_diag *d)
{
    char path[1200];
    int w = st->renderer.width, h = st->renderer.height;
    st->tone_scale =
        io_tonemap_scale(w, h, st->ref, &(io_tonemap){.auto_exposure = true}, &st->tone_white);
    keep_tile(st, 0, st->ref, "reference");
    snprintf(path, sizeof path, "%s/reference.pfm", st->o.out_dir);
    if (io_write_pfm(path, w, h, st->ref, d) != CX_OK)
        return d->status;
    snprintf(path, sizeof path, "%s/reference.png", st->o.out_dir);
    return io_write_png(path, w, h, st->ref, &(io_tonemap){.auto_exposure = true}, d);
}

/* One traced configuration rendered in every mode. */
static cx_status sweep_point(report_state *st, int ci, int depth, cx_diag *d)
{
    int n = (int)st->o.counts[ci];
    report_frame f = {0};
    report_frame_desc fd = frame_desc(st, n, depth, NULL);
    char what[64];
    snprintf(what, sizeof what, "trace N=%d depth %d", n, depth);
    progress(st, what);
    cx_status s = report_frame_trace(&fd, &f, d);
    for (int m = 0; s == CX_OK && m < st->o.mode_count && !interrupted; m++) {
        const mode_spec *ms = &st->o.modes[m];
        fd = frame_desc(st, n, depth, ms);
        snprintf(what, sizeof what, "%s N=%d depth %d", ms->name, n, depth);
        progress(st, what);
        if ((s = report_frame_render(&st->renderer, &fd, &f, d)) != CX_OK)
            break;
        report_row r = frame_row("beam", ms->name, &fd, &f, st);
        r.wavelengths = n; /* as asked: the tracer traces one when nothing disperses */
        add_row(st, &r);
        if (depth == st->plot_depth) {
            char label[48];
            snprintf(label, sizeof label, "%s N=%d  L2 %.3g", ms->name, n, r.err.rel_l2);
            keep_tile(st, 3 + m * st->o.count_count + ci, f.image.rgb, label);
        }
    }
    report_frame_free(&f);
    return s;
}

static cx_status mc_point(report_state *st, long long photons, cx_diag *d)
{
    int repeats = st->o.repeats < MC_MAX_REPEATS ? st->o.repeats : MC_MAX_REPEATS;
    mc_desc md = {.scene = &st->scene,
                  .ior = st->iors,
                  .photons = photons,
                  .seed = 1,
                  .depth = st->ref_depth,
                  .width = st->renderer.width,
                  .height = st->renderer.height};
    memcpy(md.extent, st->extent, sizeof md.extent);
    double ms[MC_MAX_REPEATS];
    mc_image img = {0};
    char what[64];
    snprintf(what, sizeof what, "monte carlo %.3g photons", (double)photons);
    progress(st, what);
    cx_status s = CX_OK;
    int runs = 0;
    for (; s == CX_OK && runs < repeats && !(interrupted && runs > 0); runs++) {
        mc_image_free(&img);
        s = mc_run(&md, &img, d);
        ms[runs] = img.ms;
    }
    if (s == CX_OK) {
        report_row r = {.kind = "mc",
                        .mode = "mc",
                        .depth = st->ref_depth,
                        .photons = photons,
                        .trace_ms = report_median(ms, runs)};
        r.total_ms = r.trace_ms;
        r.err = report_compare(img.width, img.height, st->ref, img.rgb);
        add_row(st, &r);
        snprintf(what, sizeof what, "mc %.3g photons  L2 %.3g", (double)photons, r.err.rel_l2);
        keep_tile(st, 1, img.rgb, what);
        st->mc_plane_flux = img.plane_flux;
        st->mc_plane_flux_stderr = img.plane_flux_stderr;
    }
    mc_image_free(&img);
    return s;
}

/* The automatic wavelength count for this image's pixels, and the analytic frame at it. */
static cx_status auto_point(report_state *st, cx_diag *d)
{
    progress(st, "automatic wavelength count");
    double px = fmax((st->extent[2] - st->extent[0]) / st->renderer.width,
                     (st->extent[3] - st->extent[1]) / st->renderer.height);
    report_auto_desc ad = {.scene = &st->scene,
                           .ior = st->iors,
                           .depth = st->plot_depth,
                           .tolerance_px = st->o.tolerance,
                           .pixel_size = px};
    if (report_choose_wavelengths(&ad, &st->autoc, d) != CX_OK)
        return d->status;
    mode_spec analytic = {.integrate = GPU_INTEGRATE_ANALYTIC};
    report_frame_desc fd = frame_desc(st, st->autoc.wavelengths, st->plot_depth, &analytic);
    report_frame f = {0};
    cx_status s = report_frame_trace(&fd, &f, d);
    if (s == CX_OK)
        s = report_frame_render(&st->renderer, &fd, &f, d);
    if (s == CX_OK) {
        report_row r = frame_row("auto", "analytic", &fd, &f, st);
        add_row(st, &r);
        char label[48];
        snprintf(label, sizeof label, "auto N=%d  L2 %.3g", r.wavelengths, r.err.rel_l2);
        keep_tile(st, 2, f.image.rgb, label);
    }
    report_frame_free(&f);
    return s;
}

typedef struct figure_spec {
    const char *file, *title;
    gpu_integrate integrate;
    int wavelengths;
} figure_spec;

static const figure_spec figures[] = {
    {"fig08_discrete_3.png", "Fig. 8: 3-ray discrete", GPU_INTEGRATE_DISCRETE, 3},
    {"fig09_discrete_20.png", "Fig. 9: 20-ray discrete", GPU_INTEGRATE_DISCRETE, 20},
    {"fig10_smooth_3.png", "Fig. 10: 3-ray smooth (analytic)", GPU_INTEGRATE_ANALYTIC, 3},
    {"fig11_smooth_20.png", "Fig. 11: 20-ray smooth (analytic)", GPU_INTEGRATE_ANALYTIC, 20},
};
#define FIGURE_COUNT ((int)(sizeof figures / sizeof figures[0]))

/* The paper's figures 8–11 at the default depth, tone mapped as the reference. */
static cx_status figure_point(report_state *st, const figure_spec *fs, cx_diag *d)
{
    progress(st, fs->title);
    mode_spec m = {.integrate = fs->integrate};
    snprintf(m.name, sizeof m.name, "%s",
             fs->integrate == GPU_INTEGRATE_DISCRETE ? "discrete" : "analytic");
    report_frame_desc fd = frame_desc(st, fs->wavelengths, TRACE_DEFAULT_DEPTH, &m);
    report_frame f = {0};
    cx_status s = report_frame_trace(&fd, &f, d);
    if (s == CX_OK)
        s = report_frame_render(&st->renderer, &fd, &f, d);
    if (s == CX_OK) {
        report_row r = frame_row("figure", m.name, &fd, &f, st);
        r.wavelengths = fs->wavelengths;
        add_row(st, &r);
        char label[160], path[1200];
        snprintf(label, sizeof label, "%s  %dx%d  rel. L2 %.3g  dE00 %.3g  %.1f ms", fs->title,
                 f.image.width, f.image.height, r.err.rel_l2, r.err.mean_de2000, r.total_ms);
        snprintf(path, sizeof path, "%s/%s", st->o.out_dir, fs->file);
        report_tile t = {label, f.image.width, f.image.height, f.image.rgb};
        s = report_sheet_write(path, &t, 1, 1, f.image.width, st->tone_scale, st->tone_white, d);
    }
    report_frame_free(&f);
    return s;
}

/* ---- outputs --------------------------------------------------------------------------- */

static const float palette[][3] = {
    {0.85f, 0.15f, 0.10f}, {0.95f, 0.60f, 0.05f}, {0.15f, 0.65f, 0.25f}, {0.10f, 0.35f, 0.90f},
    {0.60f, 0.20f, 0.75f}, {0.00f, 0.65f, 0.70f}, {0.55f, 0.40f, 0.20f}, {0.90f, 0.30f, 0.60f}};

static bool is_point(const report_row *r, const char *kind, const char *mode, int depth)
{
    return !strcmp(r->kind, kind) && (!mode || !strcmp(r->mode, mode)) &&
           (depth < 0 || r->depth == depth);
}

/* Times and errors of the rows that match, in row order. */
static int collect(const report_state *st, const char *kind, const char *mode, int depth, double *x,
                   double *y)
{
    int n = 0;
    for (int k = 0; k < st->row_count; k++)
        if (is_point(&st->rows[k], kind, mode, depth)) {
            x[n] = st->rows[k].total_ms;
            y[n++] = st->rows[k].err.rel_l2;
        }
    return n;
}

static cx_status write_plot(const report_state *st, cx_diag *d)
{
    static double xs[LIST_MAX + 2][1024], ys[LIST_MAX + 2][1024];
    report_curve curves[LIST_MAX + 2];
    int c = 0;
    for (int m = 0; m < st->o.mode_count; m++, c++) {
        int n = collect(st, "beam", st->o.modes[m].name, st->plot_depth, xs[c], ys[c]);
        curves[c] = (report_curve){
            .label = st->o.modes[m].name, .count = n, .x = xs[c], .y = ys[c], .line = true};
        memcpy(curves[c].rgb, palette[m % 8], sizeof curves[c].rgb);
    }
    int n = collect(st, "mc", NULL, -1, xs[c], ys[c]);
    curves[c] = (report_curve){.label = "monte carlo",
                               .count = n,
                               .x = xs[c],
                               .y = ys[c],
                               .line = true,
                               .rgb = {0.1f, 0.1f, 0.1f}};
    c++;
    n = collect(st, "auto", NULL, -1, xs[c], ys[c]);
    curves[c] = (report_curve){.label = "auto N",
                               .count = n,
                               .x = xs[c],
                               .y = ys[c],
                               .ring = true,
                               .rgb = {0.6f, 0.2f, 0.75f}};
    c++;
    char title[200], path[1200];
    snprintf(title, sizeof title, "relative L2 error against time, depth %d, %dx%d", st->plot_depth,
             st->renderer.width, st->renderer.height);
    report_plot_desc p = {.title = title,
                          .x_label = "time per frame, ms (trace+upload+gpu+"
                                     "readback; mc: wall)",
                          .y_label = "relative L2 (linear RGB)",
                          .curve_count = c,
                          .curves = curves};
    snprintf(path, sizeof path, "%s/error_vs_time.png", st->o.out_dir);
    return report_plot_write(path, &p, d);
}

static cx_status write_sheet(const report_state *st, cx_diag *d)
{
    int columns = st->o.count_count > 3 ? st->o.count_count : 3;
    report_tile tiles[LIST_MAX * (LIST_MAX + 1)];
    int count = 0;
    for (int k = 0; k < 3 + st->o.mode_count * st->o.count_count; k++) {
        if (k == 3)
            for (; count % columns; count++) /* each mode on its own row */
                tiles[count] = (report_tile){.label = ""};
        tiles[count++] = st->tiles[k];
    }
    char path[1200];
    snprintf(path, sizeof path, "%s/contact_sheet.png", st->o.out_dir);
    return report_sheet_write(path, tiles, count, columns, st->tiles[0].width, st->tone_scale,
                              st->tone_white, d);
}

static bool on_plot(const report_row *r)
{
    return !strcmp(r->kind, "beam") || !strcmp(r->kind, "mc");
}

static void point_name(const report_row *r, char *buf, size_t size)
{
    if (!strcmp(r->kind, "mc"))
        snprintf(buf, size, "monte carlo %.3g photons", (double)r->photons);
    else
        snprintf(buf, size, "%s N=%d depth %d", r->mode, r->wavelengths, r->depth);
}

/* The most accurate sweep or Monte Carlo point within time t, optionally of one mode. */
static int best_within(const report_state *st, double t, const char *mode)
{
    int best = -1;
    for (int k = 0; k < st->row_count; k++) {
        const report_row *r = &st->rows[k];
        if (r->total_ms > t || !on_plot(r) || (mode && strcmp(r->mode, mode)))
            continue;
        if (best < 0 || r->err.rel_l2 < st->rows[best].err.rel_l2)
            best = k;
    }
    return best;
}

static int by_time(const void *a, const void *b)
{
    double x = ((const report_row *)a)->total_ms, y = ((const report_row *)b)->total_ms;
    return (x > y) - (x < y);
}

/* Is the analytic mode the most accurate choice at every time budget from its fastest point
 * on? The budgets are the measured times, in order (the best error only changes there); one
 * line each time the most accurate point changes. */
static void write_pareto(FILE *f, const report_state *st)
{
    static report_row sorted[1024];
    memcpy(sorted, st->rows, sizeof st->rows[0] * (size_t)st->row_count);
    qsort(sorted, (size_t)st->row_count, sizeof sorted[0], by_time);
    double amin = INFINITY;
    for (int k = 0; k < st->row_count; k++)
        if (on_plot(&st->rows[k]) && !strcmp(st->rows[k].mode, "analytic"))
            amin = fmin(amin, st->rows[k].total_ms);
    int budgets = 0, lost = 0, last = -1;
    for (int b = 0; isfinite(amin) && b < st->row_count; b++) {
        double t = sorted[b].total_ms;
        if (t < amin || !on_plot(&sorted[b]))
            continue;
        int best = best_within(st, t, NULL), best_an = best_within(st, t, "analytic");
        bool analytic = st->rows[best_an].err.rel_l2 <= st->rows[best].err.rel_l2;
        budgets++;
        lost += !analytic;
        if (best == last)
            continue;
        char name[64], an[64] = "";
        point_name(&st->rows[best], name, sizeof name);
        if (!analytic)
            point_name(&st->rows[best_an], an, sizeof an);
        fprintf(f, "- from %.1f ms: most accurate %s (%.4g)", t, name, st->rows[best].err.rel_l2);
        fprintf(f, analytic ? "\n" : "; best analytic %s (%.4g)\n", an,
                st->rows[best_an].err.rel_l2);
        last = best;
    }
    fprintf(f,
            "\nAnalytic is the most accurate choice at %d of the %d time budgets from its "
            "fastest point (%.1f ms) on%s.\n\n",
            budgets - lost, budgets, amin,
            lost ? "" : ": it is on the Pareto front at every budget above its minimum");
}

/* Per mode at the plot depth: one cell per N, "error @ time". */
static void write_curves(FILE *f, const report_state *st)
{
    fprintf(f, "## Where each curve sits (depth %d; relative L2 / total ms)\n\n| mode |",
            st->plot_depth);
    for (int c = 0; c < st->o.count_count; c++)
        fprintf(f, " N=%ld |", st->o.counts[c]);
    fprintf(f, "\n|---|");
    for (int c = 0; c < st->o.count_count; c++)
        fprintf(f, "---|");
    for (int m = 0; m < st->o.mode_count; m++) {
        fprintf(f, "\n| %s |", st->o.modes[m].name);
        for (int c = 0; c < st->o.count_count; c++) {
            const report_row *hit = NULL;
            for (int k = 0; k < st->row_count; k++)
                if (is_point(&st->rows[k], "beam", st->o.modes[m].name, st->plot_depth) &&
                    st->rows[k].wavelengths == st->o.counts[c])
                    hit = &st->rows[k];
            if (hit)
                fprintf(f, " %.3g / %.1f |", hit->err.rel_l2, hit->total_ms);
            else
                fprintf(f, " |");
        }
    }
    fprintf(f, "\n| monte carlo |");
    for (int k = 0; k < st->row_count; k++)
        if (is_point(&st->rows[k], "mc", NULL, -1))
            fprintf(f, " %.3g photons: %.3g / %.1f |", (double)st->rows[k].photons,
                    st->rows[k].err.rel_l2, st->rows[k].total_ms);
    fprintf(f, "\n\n");
}

static void write_table(FILE *f, const report_state *st)
{
    fprintf(f, "## Every point\n\n| kind | mode | N | depth | photons | beams | trace ms | "
               "upload ms | GPU ms | read-back ms | total ms | rel. L2 | mean dE00 | energy |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int k = 0; k < st->row_count; k++) {
        const report_row *r = &st->rows[k];
        fprintf(f,
                "| %s | %s | %d | %d | %lld | %ld | %.2f | %.2f | %.2f | %.2f | %.2f | %.4g | "
                "%.3g | %+.2e |\n",
                r->kind, r->mode, r->wavelengths, r->depth, r->photons, r->beams, r->trace_ms,
                r->upload_ms, r->gpu_ms, r->readback_ms, r->total_ms, r->err.rel_l2,
                r->err.mean_de2000, r->err.energy_error);
    }
}

static void write_header(FILE *f, const report_state *st)
{
    const double *e = st->extent;
    fprintf(f,
            "# Error against run time: %s\n\nDevice %s, %dx%d pixels over the plane region "
            "%.6g,%.6g .. %.6g,%.6g, direct light off; times are medians of %d runs "
            "(Monte Carlo: %d). Every trace cuts beams under %.3g of the incident flux of "
            "their wavelength sample (the default cut-off).\n\n## Reference\n\n",
            st->scene.path, st->ctx.properties.deviceName, st->renderer.width, st->renderer.height,
            e[0], e[1], e[2], e[3], st->o.repeats,
            st->o.repeats < MC_MAX_REPEATS ? st->o.repeats : MC_MAX_REPEATS,
            TRACE_DEFAULT_MIN_FLUX);
    if (st->o.reference)
        fprintf(f, "From `%s`.\n\n", st->o.reference);
    else
        fprintf(f,
                "Analytic, N = %d, depth %d, per-beam cut-off %.3g, %ld beams, %.0f ms. "
                "Convergence: from N = %d to N = %d the image "
                "changes by %.3g relative L2 (mean dE00 %.3g)%s. Traced plane flux %.6g; Monte "
                "Carlo (largest count, same depth) %.6g +- %.2g.\n\n",
                st->ref_n, st->ref_depth, TRACE_DEFAULT_MIN_FLUX, st->ref_beams, st->ref_ms,
                st->ref_n / 2, st->ref_n, st->ref_change, st->ref_change_de,
                st->ref_change <= REF_CONVERGED ? ", below the 0.02 taken as converged"
                                                : " — NOT converged",
                st->ref_plane_flux, st->mc_plane_flux, st->mc_plane_flux_stderr);
}

static void write_auto(FILE *f, const report_state *st)
{
    const report_auto_result *a = &st->autoc;
    fprintf(f,
            "## Automatic wavelength count\n\n`--wavelengths auto` (tolerance %g px) chooses "
            "N = %d: at the %d-sample pilot neighbouring polygons move %.3g px (flux-weighted "
            "90 %% quantile), predicted %.3g px at N = %d (pixel %.3g). Its measured point "
            "(kind `auto` below) sits on the plot as a ring.\n\n",
            st->o.tolerance > 0 ? st->o.tolerance : REPORT_AUTO_DEFAULT_TOLERANCE, a->wavelengths,
            a->pilot_samples, a->pilot_move_px, a->predicted_move_px, a->wavelengths,
            a->pixel_size);
    fprintf(f, "## The paper's figures 8-11\n\n| figure | file | rel. L2 | mean dE00 | total ms |\n"
               "|---|---|---|---|---|\n");
    int fig = 0;
    for (int k = 0; k < st->row_count && fig < FIGURE_COUNT; k++)
        if (is_point(&st->rows[k], "figure", NULL, -1)) {
            fprintf(f, "| %s | %s | %.4g | %.3g | %.1f |\n", figures[fig].title, figures[fig].file,
                    st->rows[k].err.rel_l2, st->rows[k].err.mean_de2000, st->rows[k].total_ms);
            fig++;
        }
    fprintf(f, "\n");
}

static cx_status write_markdown(const report_state *st, cx_diag *d)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/report.md", st->o.out_dir);
    FILE *f = fopen(path, "w");
    if (!f)
        return diag_fail(d, CX_RUNTIME, "%s: cannot create", path);
    write_header(f, st);
    write_curves(f, st);
    fprintf(f, "## Pareto front\n\n");
    write_pareto(f, st);
    write_auto(f, st);
    fprintf(f, "![error against time](error_vs_time.png)\n\n![contact sheet](contact_sheet.png)"
               "\n\n");
    write_table(f, st);
    bool ok = !ferror(f);
    return fclose(f) == 0 && ok ? CX_OK : diag_fail(d, CX_RUNTIME, "%s: write failed", path);
}

/* ---- the command ----------------------------------------------------------------------- */

static cx_status setup(report_state *st, cx_diag *d)
{
    report_opts *o = &st->o;
    if (mkdir(o->out_dir, 0777) != 0 && errno != EEXIST)
        return diag_fail(d, CX_RUNTIME, "%s: cannot create the folder", o->out_dir);
    if (cli_load_scene(&o->scene, &st->scene, d) != CX_OK ||
        cli_caster_iors(&o->scene, &st->scene, &st->iors, d) != CX_OK)
        return d->status;
    vk_context_desc vk = {.has_device_index = o->has_device, .device_index = o->device};
    if (vk_context_create(&vk, &st->ctx, d) != CX_OK)
        return d->status;
    gpu_renderer_desc rd = {.width = o->width, .height = o->height};
    if (gpu_renderer_create(&st->ctx, &rd, &st->renderer, d) != CX_OK)
        return d->status;
    for (int k = 0; k < o->depth_count; k++)
        st->plot_depth = o->depths[k] > st->plot_depth ? (int)o->depths[k] : st->plot_depth;
    st->ref_depth = o->ref_depth ? (int)o->ref_depth : st->plot_depth;
    st->steps = (o->reference ? 0 : 2) + 1 + o->photon_count + FIGURE_COUNT +
                o->depth_count * o->count_count * (1 + o->mode_count);
    char path[1200];
    snprintf(path, sizeof path, "%s/report.csv", o->out_dir);
    if (!(st->csv = fopen(path, "w")))
        return diag_fail(d, CX_RUNTIME, "%s: cannot create", path);
    fputs(csv_header, st->csv);
    return CX_OK;
}

static cx_status run_steps(report_state *st, cx_diag *d)
{
    const report_opts *o = &st->o;
    cx_status s = o->reference ? file_reference(st, d) : auto_reference(st, d);
    if (s == CX_OK)
        s = write_reference(st, d);
    for (int k = 0; s == CX_OK && k < o->photon_count && !interrupted; k++)
        s = mc_point(st, (long long)o->photons[k], d);
    if (s == CX_OK && !interrupted)
        s = auto_point(st, d);
    for (int k = 0; s == CX_OK && k < FIGURE_COUNT && !interrupted; k++)
        s = figure_point(st, &figures[k], d);
    for (int di = 0; s == CX_OK && di < o->depth_count && !interrupted; di++)
        for (int ci = 0; s == CX_OK && ci < o->count_count && !interrupted; ci++)
            s = sweep_point(st, ci, (int)o->depths[di], d);
    fprintf(stderr, "\n");
    return s;
}

static void state_free(report_state *st)
{
    for (size_t k = 0; k < sizeof st->tiles / sizeof st->tiles[0]; k++)
        free((void *)st->tiles[k].rgb);
    if (st->csv)
        fclose(st->csv);
    free(st->ref);
    gpu_renderer_destroy(&st->renderer);
    vk_context_destroy(&st->ctx);
    free(st->iors);
    scene_free(&st->scene);
}

int cli_report(int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (cli_is_help(argv[i])) {
            print_help();
            return 0;
        }
    static report_state st;
    memset(&st, 0, sizeof st);
    cx_diag d = {0};
    struct sigaction sa = {.sa_handler = on_sigint, .sa_flags = SA_RESETHAND}, old;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old);
    cx_status s = parse_args(argc, argv, &st.o, &d);
    if (s == CX_OK)
        s = setup(&st, &d);
    if (s == CX_OK)
        s = run_steps(&st, &d);
    /* What is finished is written even after a failure or Ctrl-C. */
    cx_diag out = {0};
    if (st.ref &&
        (write_markdown(&st, &out) != CX_OK || write_plot(&st, &out) != CX_OK ||
         write_sheet(&st, &out) != CX_OK) &&
        s == CX_OK)
        s = out.status, d = out;
    bool validation = st.ctx.validation && st.ctx.message_count > 0;
    state_free(&st);
    sigaction(SIGINT, &old, NULL);
    if (s != CX_OK) {
        diag_print(&d);
        return s;
    }
    if (interrupted) {
        fprintf(stderr, "caustics: report interrupted; %d finished points are in %s\n",
                st.row_count, st.o.out_dir);
        return CX_RUNTIME;
    }
    if (validation) {
        fprintf(stderr, "caustics: %d Vulkan validation message(s)\n", st.ctx.message_count);
        return CX_RUNTIME;
    }
    printf("report: %d points in %s (report.md, report.csv, error_vs_time.png, "
           "contact_sheet.png)\n",
           st.row_count, st.o.out_dir);
    return 0;
}
