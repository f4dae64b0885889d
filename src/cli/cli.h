/* Command-line front end: one function per sub-command, and the option parsing they share.
 *
 * Every sub-command returns the process exit code (DESIGN §10): 0, 1 (runtime failure) or
 * 2 (bad input), and prints one line on stderr on failure. Options shared by the commands
 * that load a scene (--light-dir, --plane, --material, --ior, --dispersion) go through
 * cli_scene_option(); numbers through the cli_parse_* helpers, which reject trailing
 * garbage, NaN, infinities and values out of range. */
#ifndef CAUSTICS_CLI_H
#define CAUSTICS_CLI_H

#include <stdbool.h>

#include "common/diag.h"
#include "common/vec3.h"
#include "gpu/gpu_render.h"
#include "io/json.h"
#include "optics/optics.h"
#include "scene/scene.h"
#include "trace/trace.h"

#define CLI_DEFAULT_SCENE "models/brilliant.gltf"

int cli_info(int argc, char **argv);
int cli_trace(int argc, char **argv);
int cli_render(int argc, char **argv);
int cli_bench(int argc, char **argv);
int cli_view(int argc, char **argv);
int cli_bench_trace(int argc, char **argv);
int cli_bench_render(int argc, char **argv);
int cli_mc(int argc, char **argv);
int cli_report(int argc, char **argv);

/* Scene overrides given on the command line; zero = none. */
typedef struct cli_scene_opts {
    const char *scene_path;       /* NULL → the default scene */
    bool has_light_dir;
    vec3 light_dir;
    bool has_plane;
    vec3 plane_normal;
    double plane_d;
    bool has_material;
    optics_ior_model material;    /* --material NAME */
    bool has_ior;
    double ior;                   /* --ior */
    bool has_dispersion;
    double dispersion;            /* --dispersion */
} cli_scene_opts;

/* If argv[*i] is the scene file (any argument not starting with '-') or one of the shared
 * scene options, consumes it (and its value), advances *i past it and returns 1; returns 0
 * when it is neither; -1 with d filled on a bad value or a second scene. */
int cli_scene_option(cli_scene_opts *o, int argc, char **argv, int *i, cx_diag *d);
/* Help text lines for the shared scene options. */
const char *cli_scene_options_help(void);
/* Loads the scene (default scene when none given) and applies the overrides. */
cx_status cli_load_scene(const cli_scene_opts *o, scene *s, cx_diag *d);
/* The n(λ) model for caster `c` after the overrides. */
optics_ior_model cli_caster_ior(const cli_scene_opts *o, const scene_caster *c);
/* Path of the default scene: next to the executable's source tree, or the installed copy. */
const char *cli_default_scene_path(void);

/* Tracer options shared by every command that traces (--wavelengths, --lambdas, --depth,
 * --min-flux, --polarization, --max-beams); zero = defaults. */
typedef struct cli_trace_opts {
    long wavelengths;      /* 0 → 3 */
    int lambda_count;
    double *lambdas;       /* --lambdas, owned: cli_trace_opts_free */
    long depth;            /* 0 → TRACE_DEFAULT_DEPTH */
    bool has_min_flux;
    double min_flux;       /* 0 = no cut-off */
    bool min_flux_auto;    /* --min-flux auto: trace_desc.min_flux_auto from the default */
    bool polarization_off;
    long max_beams;        /* 0 → TRACE_DEFAULT_MAX_BEAMS */
    bool wavelengths_auto; /* --wavelengths auto: report_choose_wavelengths picks N */
    double tolerance;      /* --tolerance, pixels; 0 → REPORT_AUTO_DEFAULT_TOLERANCE */
} cli_trace_opts;

/* As cli_scene_option, for the tracer options. */
int cli_trace_option(cli_trace_opts *o, int argc, char **argv, int *i, cx_diag *d);
const char *cli_trace_options_help(void);
void cli_trace_opts_free(cli_trace_opts *o);
/* The per-caster n(λ) models after the overrides ([caster_count], caller frees). */
cx_status cli_caster_iors(const cli_scene_opts *o, const scene *s, optics_ior_model **iors,
                          cx_diag *d);
/* The samples to trace: --lambdas as given, else N spread ones, or one when nothing in the
 * scene depends on the wavelength (DESIGN §9); and the trace_desc for them. */
cx_status cli_trace_prepare(const cli_trace_opts *o, const scene *s, const optics_ior_model *iors,
                            optics_samples *samples, trace_desc *desc, cx_diag *d);

/* The share of the incident flux, in %, that the flux cut-off may cut before it is warned of. */
#define CLI_WARN_DIM_PERCENT 1.0
/* Warns on stderr when the beam budget cut the trace short, with the share of the incident
 * flux it cut: the result is then not what the depth and cut-off asked for; and when the flux
 * cut-off cut more than CLI_WARN_DIM_PERCENT of it: on casters of many small faces every beam
 * is dim, and at a high depth beams split into many dim pieces. */
void cli_warn_cutoff(const trace_stats *st);
/* The tracer's stats as JSON members of the object being written: fluxes, energy error,
 * beams, batches, wavelengths (nm), requested and traced samples, options, cut-off counts,
 * the non-convex blends of r's batches on `plane` (trace_nonconvex_blends), trace_ms. Every
 * command that traces prints them (DESIGN §10). */
void cli_json_trace_stats(json_writer *w, const cli_trace_opts *o,
                          const optics_samples *samples, const trace_result *r,
                          const scene_plane *plane);

/* Strict number parsing: the whole string, finite, within [lo, hi]. `what` names the option. */
cx_status cli_parse_double(const char *s, double lo, double hi, const char *what, double *out,
                           cx_diag *d);
cx_status cli_parse_int(const char *s, long lo, long hi, const char *what, long *out, cx_diag *d);
/* Exactly `n` comma-separated finite numbers. */
cx_status cli_parse_doubles(const char *s, int n, const char *what, double *out, cx_diag *d);
/* The value of option argv[*i]: advances *i, or fails when it is missing. */
cx_status cli_option_value(int argc, char **argv, int *i, const char **value, cx_diag *d);
/* An output file named by option `what`, checked before any work is done: it is not a folder,
 * and its folder exists and can be written to (the file too, where it exists). CX_INPUT
 * otherwise; a write that fails later still fails as a runtime error. */
cx_status cli_check_output(const char *path, const char *what, cx_diag *d);
/* "on" or "off" (*off set accordingly); anything else is CX_INPUT naming the option. */
cx_status cli_parse_off(const char *v, const char *what, bool *off, cx_diag *d);
/* analytic | discrete | blend:K (K in 1..GPU_MAX_BLEND_K) | blend (the default K: *blend_k 0). */
cx_status cli_parse_integrate(const char *v, const char *what, gpu_integrate *mode, int *blend_k,
                              cx_diag *d);
/* 1 when arg is -h or --help. */
bool cli_is_help(const char *arg);
/* A monotonic clock in milliseconds, for the commands' stage times. */
double cli_now_ms(void);

/* A progress bar on stderr for long work: drawn only where stderr is a terminal, from half a
 * second into the work, at most ten times a second, with the time left; erased by
 * cli_progress_end, so that what follows starts on a clean line. */
typedef struct cli_progress {
    const char *what;
    double begin, t0, last; /* the work's start, its stage's, the last redraw's (s) */
    bool tty, shown;
} cli_progress;
void cli_progress_begin(cli_progress *p, const char *what);
void cli_progress_update(cli_progress *p, double fraction); /* fraction of the work done */
/* A new stage of the work under a new name: the time left is estimated from here on. */
void cli_progress_restart(cli_progress *p, const char *what);
void cli_progress_end(cli_progress *p);

/* The progress of a trace (trace_desc.progress): a bar named "trace", renamed for each pass
 * of --min-flux auto after the first and for the batching. End it with
 * cli_progress_end(&b->bar). */
typedef struct cli_trace_bar {
    cli_progress bar;
    char label[64];
    int pass;
} cli_trace_bar;
void cli_trace_bar_begin(cli_trace_bar *b, trace_desc *desc);

#endif
