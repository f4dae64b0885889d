#include "cli/cli.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "caustics_config.h"
#include "io/json.h"
#include "report/report.h"

bool cli_is_help(const char *arg) { return strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0; }

cx_status cli_parse_off(const char *v, const char *what, bool *off, cx_diag *d)
{
    if (strcmp(v, "on") != 0 && strcmp(v, "off") != 0)
        return diag_fail(d, CX_INPUT, "%s: '%s' is neither on nor off", what, v);
    *off = strcmp(v, "off") == 0;
    return CX_OK;
}

cx_status cli_parse_integrate(const char *v, const char *what, gpu_integrate *mode, int *blend_k,
                              cx_diag *d)
{
    *blend_k = 0;
    if (strcmp(v, "analytic") == 0) {
        *mode = GPU_INTEGRATE_ANALYTIC;
    } else if (strcmp(v, "discrete") == 0) {
        *mode = GPU_INTEGRATE_DISCRETE;
    } else if (strcmp(v, "blend") == 0) {
        *mode = GPU_INTEGRATE_BLEND;
    } else if (strncmp(v, "blend:", 6) == 0) {
        long k;
        char what_k[64];
        snprintf(what_k, sizeof what_k, "%s blend:K", what);
        if (cli_parse_int(v + 6, 1, GPU_MAX_BLEND_K, what_k, &k, d) != CX_OK)
            return d->status;
        *mode = GPU_INTEGRATE_BLEND;
        *blend_k = (int)k;
    } else {
        return diag_fail(d, CX_INPUT, "%s: '%s' is not analytic, discrete or blend:K", what, v);
    }
    return CX_OK;
}

cx_status cli_option_value(int argc, char **argv, int *i, const char **value, cx_diag *d)
{
    if (*i + 1 >= argc)
        return diag_fail(d, CX_INPUT, "option %s needs a value", argv[*i]);
    *i += 1;
    *value = argv[*i];
    return CX_OK;
}

double cli_now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

cx_status cli_check_output(const char *path, const char *what, cx_diag *d)
{
    struct stat st;
    if (path[0] == '\0')
        return diag_fail(d, CX_INPUT, "%s: the file name is empty", what);
    bool exists = stat(path, &st) == 0;
    if (exists && S_ISDIR(st.st_mode))
        return diag_fail(d, CX_INPUT, "%s: '%s' is a folder", what, path);
    if (exists && access(path, W_OK) != 0)
        return diag_fail(d, CX_INPUT, "%s: cannot write '%s': %s", what, path, strerror(errno));
    const char *slash = strrchr(path, '/');
    char folder[4096];
    int n = !slash          ? snprintf(folder, sizeof folder, ".")
            : slash == path ? snprintf(folder, sizeof folder, "/")
                            : snprintf(folder, sizeof folder, "%.*s", (int)(slash - path), path);
    if (n < 0 || (size_t)n >= sizeof folder)
        return diag_fail(d, CX_INPUT, "%s: the path is too long", what);
    if (access(folder, W_OK | X_OK) != 0)
        return diag_fail(d, CX_INPUT, "%s: cannot create '%s': %s", what, path, strerror(errno));
    return CX_OK;
}

cx_status cli_parse_double(const char *s, double lo, double hi, const char *what, double *out,
                           cx_diag *d)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v))
        return diag_fail(d, CX_INPUT, "%s: '%s' is not a finite number", what, s);
    if (v < lo || v > hi)
        return diag_fail(d, CX_INPUT, "%s: %g is outside [%g, %g]", what, v, lo, hi);
    *out = v;
    return CX_OK;
}

cx_status cli_parse_int(const char *s, long lo, long hi, const char *what, long *out, cx_diag *d)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE)
        return diag_fail(d, CX_INPUT, "%s: '%s' is not an integer", what, s);
    if (v < lo || v > hi)
        return diag_fail(d, CX_INPUT, "%s: %ld is outside [%ld, %ld]", what, v, lo, hi);
    *out = v;
    return CX_OK;
}

cx_status cli_parse_doubles(const char *s, int n, const char *what, double *out, cx_diag *d)
{
    const char *p = s;
    for (int k = 0; k < n; k++) {
        char *end = NULL;
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(v))
            return diag_fail(d, CX_INPUT, "%s: '%s' is not %d comma-separated finite numbers",
                             what, s, n);
        out[k] = v;
        p = end;
        if (k + 1 < n) {
            if (*p != ',')
                return diag_fail(d, CX_INPUT, "%s: '%s' is not %d comma-separated numbers", what,
                                 s, n);
            p++;
        }
    }
    if (*p != '\0')
        return diag_fail(d, CX_INPUT, "%s: '%s' has more than %d numbers", what, s, n);
    return CX_OK;
}

/* The unit vector along (x, y, z), found after scaling by the largest component so that
 * huge finite values (1e308) do not overflow the length; false for the zero vector. */
static bool unit_direction(const double p[3], vec3 *out)
{
    double m = fmax(fabs(p[0]), fmax(fabs(p[1]), fabs(p[2])));
    if (!(m > 0.0) || !isfinite(m))
        return false;
    vec3 s = vec3_make(p[0] / m, p[1] / m, p[2] / m);
    *out = vec3_scale(s, 1.0 / vec3_length(s));
    return true;
}

static cx_status parse_plane(cli_scene_opts *o, const char *v, cx_diag *d)
{
    if (strncmp(v, "y=", 2) == 0) {
        double h;
        if (cli_parse_double(v + 2, -1e12, 1e12, "--plane", &h, d) != CX_OK)
            return d->status;
        o->plane_normal = vec3_make(0, 1, 0);
        o->plane_d = h;
    } else {
        double p[4];
        if (cli_parse_doubles(v, 4, "--plane nx,ny,nz,d", p, d) != CX_OK)
            return d->status;
        double len = vec3_length(vec3_make(p[0], p[1], p[2]));
        if (!unit_direction(p, &o->plane_normal))
            return diag_fail(d, CX_INPUT, "--plane: the normal (%g, %g, %g) has no direction",
                             p[0], p[1], p[2]);
        /* D / |N|, by the unit normal's dot with N (no overflow of |N|) */
        o->plane_d = isfinite(len) ? p[3] / len
                                   : p[3] / vec3_dot(o->plane_normal, vec3_make(p[0], p[1], p[2]));
        if (!isfinite(o->plane_d) || fabs(o->plane_d) > 1e12)
            return diag_fail(d, CX_INPUT, "--plane: the distance %g is not within 1e12", o->plane_d);
    }
    o->has_plane = true;
    return CX_OK;
}

int cli_scene_option(cli_scene_opts *o, int argc, char **argv, int *i, cx_diag *d)
{
    const char *arg = argv[*i];
    const char *v = NULL;
    if (arg[0] != '-' || arg[1] == '\0') { /* the scene file; "-" too, which fails to load */
        if (o->scene_path) {
            diag_fail(d, CX_INPUT, "more than one scene ('%s' and '%s')", o->scene_path, arg);
            return -1;
        }
        o->scene_path = arg;
        return 1;
    }
    if (strcmp(arg, "--light-dir") == 0) {
        double p[3];
        if (cli_option_value(argc, argv, i, &v, d) || cli_parse_doubles(v, 3, arg, p, d))
            return -1;
        if (!unit_direction(p, &o->light_dir)) {
            diag_fail(d, CX_INPUT, "--light-dir: (%g, %g, %g) has no direction", p[0], p[1], p[2]);
            return -1;
        }
        o->has_light_dir = true;
        return 1;
    }
    if (strcmp(arg, "--plane") == 0)
        return cli_option_value(argc, argv, i, &v, d) || parse_plane(o, v, d) ? -1 : 1;
    if (strcmp(arg, "--material") == 0) {
        if (cli_option_value(argc, argv, i, &v, d))
            return -1;
        if (!optics_ior_preset(v, &o->material)) {
            diag_fail(d, CX_INPUT, "--material: unknown material '%s' (known: %s)", v,
                      optics_ior_preset_names());
            return -1;
        }
        o->has_material = true;
        return 1;
    }
    if (strcmp(arg, "--ior") == 0) {
        if (cli_option_value(argc, argv, i, &v, d) ||
            cli_parse_double(v, 1.0, 10.0, arg, &o->ior, d))
            return -1;
        o->has_ior = true;
        return 1;
    }
    if (strcmp(arg, "--dispersion") == 0) {
        if (cli_option_value(argc, argv, i, &v, d) ||
            cli_parse_double(v, 0.0, 100.0, arg, &o->dispersion, d))
            return -1;
        o->has_dispersion = true;
        return 1;
    }
    return 0;
}

const char *cli_scene_options_help(void)
{
    return "  --light-dir X,Y,Z    direction the light travels (overrides the file's light)\n"
           "  --plane NX,NY,NZ,D   receiving plane: points with N.x = D\n"
           "  --plane y=H          horizontal receiving plane at height H\n"
           "  --material NAME      n(lambda) from a preset: diamond, n-bk7, fused-silica,\n"
           "                       sapphire, rutile, moissanite\n"
           "  --ior N              the casters' n_d (KHR_materials_ior), 1..10\n"
           "  --dispersion D       the casters' KHR_materials_dispersion (20 / Abbe number)\n";
}

const char *cli_default_scene_path(void)
{
    /* A source-tree checkout first (the build knows where it is), then the working directory. */
    static const char *candidates[] = {CAUSTICS_SOURCE_DIR "/" CLI_DEFAULT_SCENE, CLI_DEFAULT_SCENE};
    for (size_t k = 0; k < sizeof candidates / sizeof candidates[0]; k++)
        if (access(candidates[k], R_OK) == 0)
            return candidates[k];
    return candidates[0];
}

cx_status cli_load_scene(const cli_scene_opts *o, scene *s, cx_diag *d)
{
    const char *path = o->scene_path ? o->scene_path : cli_default_scene_path();
    if (scene_load(path, &(scene_load_desc){0}, s, d) != CX_OK)
        return d->status;
    if (o->has_light_dir && scene_set_light_direction(s, o->light_dir, d) != CX_OK)
        goto fail;
    if (o->has_plane && scene_set_plane(s, o->plane_normal, o->plane_d, d) != CX_OK)
        goto fail;
    return CX_OK;
fail:
    scene_free(s);
    return d->status;
}

optics_ior_model cli_caster_ior(const cli_scene_opts *o, const scene_caster *c)
{
    if (o->has_material) {
        optics_ior_model m = o->material;
        /* --ior / --dispersion on top of a preset turn it into the KHR law with those values. */
        if (o->has_ior || o->has_dispersion) {
            double n_d = o->has_ior ? o->ior : optics_ior(&m, OPTICS_LAMBDA_D_NM);
            double disp = o->has_dispersion ? o->dispersion : 20.0 / optics_abbe_number(&m);
            m = optics_make_khr_ior(n_d, disp);
        }
        return m;
    }
    double n_d = o->has_ior ? o->ior : c->material.ior;
    double disp = o->has_dispersion ? o->dispersion : c->material.dispersion;
    return optics_make_khr_ior(n_d, disp);
}

/* ---- tracer options -------------------------------------------------------------------- */

/* A comma-separated list of increasing wavelengths within 380–780 nm, any length. */
static cx_status parse_lambdas(cli_trace_opts *o, const char *v, cx_diag *d)
{
    int n = 1;
    for (const char *p = v; *p; p++)
        n += *p == ',';
    if (n > OPTICS_MAX_SAMPLES)
        return diag_fail(d, CX_INPUT, "--lambdas: more than %d wavelengths", OPTICS_MAX_SAMPLES);
    free(o->lambdas);
    o->lambda_count = 0;
    o->lambdas = malloc(sizeof *o->lambdas * (size_t)n);
    if (!o->lambdas)
        return diag_fail(d, CX_RUNTIME, "out of memory");
    if (cli_parse_doubles(v, n, "--lambdas", o->lambdas, d) != CX_OK)
        return d->status;
    for (int k = 0; k < n; k++)
        if (o->lambdas[k] < OPTICS_LAMBDA_MIN_NM || o->lambdas[k] > OPTICS_LAMBDA_MAX_NM ||
            (k > 0 && !(o->lambdas[k] > o->lambdas[k - 1])))
            return diag_fail(d, CX_INPUT, "--lambdas: '%s' is not increasing within %g..%g nm",
                             v, OPTICS_LAMBDA_MIN_NM, OPTICS_LAMBDA_MAX_NM);
    o->lambda_count = n;
    return CX_OK;
}

static cx_status parse_trace_value(cli_trace_opts *o, const char *a, const char *v, cx_diag *d)
{
    if (strcmp(a, "--wavelengths") == 0) {
        o->wavelengths_auto = strcmp(v, "auto") == 0;
        return o->wavelengths_auto ? CX_OK
                                   : cli_parse_int(v, 1, OPTICS_MAX_SAMPLES, a, &o->wavelengths, d);
    }
    if (strcmp(a, "--tolerance") == 0)
        return cli_parse_double(v, 1e-3, 1e3, a, &o->tolerance, d);
    if (strcmp(a, "--lambdas") == 0)
        return parse_lambdas(o, v, d);
    if (strcmp(a, "--depth") == 0)
        return cli_parse_int(v, 1, TRACE_MAX_DEPTH, a, &o->depth, d);
    if (strcmp(a, "--min-flux") == 0) {
        o->min_flux_auto = strcmp(v, "auto") == 0;
        o->has_min_flux = !o->min_flux_auto;
        return o->min_flux_auto ? CX_OK : cli_parse_double(v, 0.0, 1.0, a, &o->min_flux, d);
    }
    if (strcmp(a, "--max-beams") == 0)
        return cli_parse_int(v, 1, 50000000, a, &o->max_beams, d);
    return cli_parse_off(v, a, &o->polarization_off, d); /* --polarization */
}

int cli_trace_option(cli_trace_opts *o, int argc, char **argv, int *i, cx_diag *d)
{
    static const char *const names[] = {"--wavelengths", "--lambdas",       "--depth",
                                        "--min-flux",    "--polarization", "--max-beams",
                                        "--tolerance"};
    const char *a = argv[*i], *v = NULL;
    bool known = false;
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
        known = known || strcmp(a, names[k]) == 0;
    if (!known)
        return 0;
    if (cli_option_value(argc, argv, i, &v, d) != CX_OK || parse_trace_value(o, a, v, d) != CX_OK)
        return -1;
    return 1;
}

const char *cli_trace_options_help(void)
{
    static char help[2048];
    if (!help[0])
        snprintf(help, sizeof help,
                 "  --wavelengths N      N wavelength samples spread over 380-780 nm (default 3);\n"
                 "                       one is traced when nothing depends on the wavelength\n"
                 "  --wavelengths auto   the smallest N whose neighbouring samples' polygons\n"
                 "                       move at most --tolerance T pixels (default %g) on the\n"
                 "                       plane, from a 16-sample pilot trace\n"
                 "  --lambdas L1,L2,...  explicit wavelengths in nm, increasing, 380..780\n"
                 "  --depth D            interactions inside per path, 1..%d (default %d)\n"
                 "  --min-flux F         cut beams under F x the incident flux of their\n"
                 "                       wavelength sample, or under %g F x the flux their\n"
                 "                       face let in where that is less; 0..1 (default %g;\n"
                 "                       0 = no cut-off)\n"
                 "  --min-flux auto      from the default, ten times lower and traced again\n"
                 "                       until the cut-off takes at most %g %% of the incident\n"
                 "                       flux (or the budget binds)\n"
                 "  --polarization on|off  track Stokes vectors (on, default) or use unpolarised\n"
                 "                       Fresnel averages\n"
                 "  --max-beams N        budget: at most N exit beams (default %ld), in\n"
                 "                       N x %ld bytes of results, which long paths fill\n"
                 "                       first; what it cuts is counted and warned of (the\n"
                 "                       default --min-flux is first raised to fit it)\n",
                 REPORT_AUTO_DEFAULT_TOLERANCE, TRACE_MAX_DEPTH, TRACE_DEFAULT_DEPTH,
                 TRACE_FACE_WEIGHT, TRACE_DEFAULT_MIN_FLUX, 100.0 * TRACE_AUTO_DIM_SHARE,
                 (long)TRACE_DEFAULT_MAX_BEAMS, TRACE_BYTES_PER_BEAM);
    return help;
}

void cli_trace_opts_free(cli_trace_opts *o)
{
    free(o->lambdas);
    *o = (cli_trace_opts){0};
}

cx_status cli_caster_iors(const cli_scene_opts *o, const scene *s, optics_ior_model **iors,
                          cx_diag *d)
{
    *iors = calloc(s->caster_count > 0 ? (size_t)s->caster_count : 1, sizeof **iors);
    if (!*iors)
        return diag_fail(d, CX_RUNTIME, "out of memory");
    for (int k = 0; k < s->caster_count; k++)
        (*iors)[k] = cli_caster_ior(o, &s->casters[k]);
    return CX_OK;
}

/* --wavelengths auto (DESIGN §9): the count from a pilot trace with the same options. */
static cx_status choose_wavelengths(const cli_trace_opts *o, const scene *s,
                                    const optics_ior_model *iors, int *count, cx_diag *d)
{
    double min_flux = !o->has_min_flux ? 0.0 : o->min_flux > 0.0 ? o->min_flux : -1.0;
    report_auto_desc ad = {.scene = s, .ior = iors, .depth = (int)o->depth, .min_flux = min_flux,
                           .polarization_off = o->polarization_off, .tolerance_px = o->tolerance};
    report_auto_result r;
    if (report_choose_wavelengths(&ad, &r, d) != CX_OK)
        return d->status;
    *count = r.wavelengths;
    return CX_OK;
}

cx_status cli_trace_prepare(const cli_trace_opts *o, const scene *s, const optics_ior_model *iors,
                            optics_samples *samples, trace_desc *desc, cx_diag *d)
{
    optics_samples_desc sd = {.count = o->wavelengths ? (int)o->wavelengths : 3};
    if (o->wavelengths_auto && o->lambda_count == 0 &&
        choose_wavelengths(o, s, iors, &sd.count, d) != CX_OK)
        return d->status;
    if (o->lambda_count > 0)
        sd = (optics_samples_desc){.count = o->lambda_count, .lambdas = o->lambdas};
    else if (!trace_needs_dispersion(s, iors))
        sd = (optics_samples_desc){.count = 1};
    if (optics_samples_init(samples, &sd, d) != CX_OK)
        return d->status;
    *desc = (trace_desc){
        .scene = s,
        .samples = samples,
        .ior = iors,
        .depth = (int)o->depth,
        .min_flux = !o->has_min_flux ? 0.0 : o->min_flux > 0.0 ? o->min_flux : -1.0,
        .min_flux_auto = o->min_flux_auto,
        .polarization_off = o->polarization_off,
        .max_beams = o->max_beams,
    };
    return CX_OK;
}

void cli_warn_cutoff(const trace_stats *st)
{
    double percent = st->incident_flux > 0.0 ? 100.0 / st->incident_flux : 0.0;
    if (st->min_flux_raised)
        diag_warn("at the default flux cut-off (%g) the beam budget (%ld beams) ran out before "
                  "the last faces, which would have stayed dark: the cut-off was raised to %g%s "
                  "(--max-beams raises the budget, --min-flux sets the cut-off)",
                  TRACE_DEFAULT_MIN_FLUX, st->max_beams, st->min_flux,
                  st->cut_by_budget > 0 ? ", where it still runs out" : "");
    if (st->cut_by_budget > 0)
        diag_warn("the beam budget (%ld beams, %.4g MB of results) ran out: %.3g %% of the "
                  "incident flux was cut off untraced (--max-beams raises it)",
                  st->max_beams, (double)st->max_bytes * 1e-6, percent * st->budget_flux);
    if (percent * st->dim_flux > CLI_WARN_DIM_PERCENT)
        diag_warn("the flux cut-off (%g of each sample's incident flux, or less for a face "
                  "that lets in little) cut off %.3g %% of the "
                  "incident flux, in %ld beams too dim for it (a lower --min-flux, or --min-flux "
                  "auto, traces them)",
                  st->min_flux, percent * st->dim_flux, st->cut_by_flux);
}

void cli_json_trace_stats(json_writer *w, const cli_trace_opts *o, const optics_samples *samples,
                          const trace_result *r, const scene_plane *plane)
{
    const trace_stats *st = &r->stats;
    int requested = o->lambda_count ? o->lambda_count : o->wavelengths ? (int)o->wavelengths : 3;
    json_kv_number(w, "incident_flux", st->incident_flux);
    json_kv_number(w, "entering_flux", st->incident_flux);
    json_kv_number(w, "exit_flux", st->exit_flux);
    json_kv_number(w, "plane_flux", st->plane_flux);
    json_kv_number(w, "absorbed_flux", st->absorbed_flux);
    json_kv_number(w, "cutoff_flux", st->cutoff_flux);
    json_kv_number(w, "energy_error", st->energy_error);
    json_kv_int(w, "beams", st->beams);
    json_kv_int(w, "batches", st->batches);
    json_kv_vec(w, "wavelengths", samples->lambda_nm, samples->count);
    json_kv_int(w, "requested_samples", requested);
    json_kv_int(w, "traced_samples", st->traced_samples);
    json_kv_int(w, "depth", o->depth > 0 ? o->depth : TRACE_DEFAULT_DEPTH);
    json_kv_number(w, "min_flux", st->min_flux);
    json_kv_bool(w, "min_flux_auto", o->min_flux_auto);
    json_kv_int(w, "min_flux_passes", st->min_flux_passes);
    json_kv_bool(w, "min_flux_raised", st->min_flux_raised);
    json_kv_string(w, "polarization", o->polarization_off ? "off" : "on");
    json_kv_int(w, "cut_by_depth", st->cut_by_depth);
    json_kv_int(w, "cut_by_flux", st->cut_by_flux);
    json_kv_int(w, "cut_by_budget", st->cut_by_budget);
    json_kv_number(w, "budget_flux", st->budget_flux);
    json_kv_number(w, "depth_flux", st->depth_flux);
    json_kv_number(w, "dim_flux", st->dim_flux);
    json_kv_number(w, "sliver_flux", st->sliver_flux);
    json_kv_int(w, "max_beams", st->max_beams);
    json_kv_int(w, "max_bytes", st->max_bytes);
    json_kv_int(w, "cut_by_sliver", st->cut_by_sliver);
    json_kv_int(w, "missed_plane", st->missed_plane);
    json_kv_int(w, "blend_nonconvex", trace_nonconvex_blends(r, plane));
    json_kv_int(w, "batch_splits", st->batch_splits);
    json_kv_number(w, "uncovered_flux", st->uncovered_flux);
    json_kv_number(w, "trace_ms", st->trace_ms);
}
