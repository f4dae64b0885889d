/* caustics bench trace: median CPU tracing time and beams per second for the default cases
 * (N = 3 and 20 wavelength samples, depth 8 and 16), one core. Timings are printed only. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "trace/trace.h"

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void print_help(void)
{
    printf("usage: caustics bench trace [SCENE] [OPTIONS]\n\n"
           "Times the CPU beam tracer on SCENE (default: the round brilliant) for N = 3 and\n"
           "20 wavelength samples at depth 8 and 16, and prints a table: beams, batches, the\n"
           "median trace time over the runs and beams per second; then the median time of the\n"
           "same trace keeping only the beams that reach the plane, as render and view do, on\n"
           "one core and on all of them (render and view trace on all). A second table trades\n"
           "error against time: N = 3, depth 8, one core, at flux cut-offs (--min-flux) around\n"
           "the default, with the share of the incident flux each leaves out.\n\n"
           "  --runs N             timed runs per case, 1..1000 (default 21)\n"
           "%s",
           cli_scene_options_help());
}

/* Median trace_ms over `runs` runs reusing one result, as the viewer does; min_flux 0 is the
 * default cut-off. */
static cx_status time_case(const scene *s, const optics_ior_model *iors, int count, int depth,
                           double min_flux, bool plane_only, int threads, int runs,
                           trace_result *r, double *median_ms, cx_diag *d)
{
    optics_samples sm;
    int traced = trace_needs_dispersion(s, iors) ? count : 1;
    if (optics_samples_init(&sm, &(optics_samples_desc){.count = traced}, d) != CX_OK)
        return d->status;
    double *ms = malloc(sizeof *ms * (size_t)runs);
    trace_desc desc = {.scene = s,
                       .samples = &sm,
                       .ior = iors,
                       .depth = depth,
                       .min_flux = min_flux,
                       .plane_only = plane_only,
                       .threads = threads};
    cx_status st = ms ? CX_OK : diag_fail(d, CX_RUNTIME, "out of memory");
    for (int i = 0; i < runs && st == CX_OK; i++) {
        st = trace_run(&desc, r, d);
        if (st == CX_OK)
            ms[i] = r->stats.trace_ms;
    }
    if (st == CX_OK) {
        qsort(ms, (size_t)runs, sizeof *ms, compare_doubles);
        *median_ms = ms[runs / 2];
    }
    free(ms);
    optics_samples_deinit(&sm);
    return st;
}

static cx_status run_table(const scene *s, const optics_ior_model *iors, int runs, cx_diag *d)
{
    int cores = trace_cpu_count();
    printf("scene: %s, %d runs per case, one core but for the last column (%d)\n\n", s->path,
           runs, cores);
    printf("| samples | traced | depth |    beams | batches | median ms |   beams/s | plane-only ms "
           "| plane-only ms, %2d cores |\n", cores);
    printf("|--------:|-------:|------:|---------:|--------:|----------:|----------:|--------------:"
           "|------------------------:|\n");
    const int counts[2] = {3, 20}, depths[2] = {8, 16};
    trace_result r = {0};
    cx_status st = CX_OK;
    for (int i = 0; i < 4 && st == CX_OK; i++) {
        double ms = 0.0, plane_ms = 0.0, cores_ms = 0.0;
        int n = counts[i / 2], depth = depths[i % 2];
        st = time_case(s, iors, n, depth, 0.0, false, 1, runs, &r, &ms, d);
        trace_stats all = r.stats;
        if (st == CX_OK)
            st = time_case(s, iors, n, depth, 0.0, true, 1, runs, &r, &plane_ms, d);
        if (st == CX_OK)
            st = time_case(s, iors, n, depth, 0.0, true, cores, runs, &r, &cores_ms, d);
        if (st == CX_OK)
            printf("| %7d | %6d | %5d | %8ld | %7ld | %9.3f | %9.3g | %13.3f | %23.3f |\n", n,
                   all.traced_samples, depth, all.beams, all.batches, ms,
                   ms > 0.0 ? (double)all.beams / (ms * 1e-3) : 0.0, plane_ms, cores_ms);
    }
    trace_result_free(&r);
    return st;
}

/* The flux cut-off's trade: for N = 3 at depth 8 on one core, each cut-off's median time, the
 * flux it leaves out (dim_flux; the depth's cut comes on top) and the plane flux, as shares of
 * the incident flux. */
static cx_status run_cutoff_table(const scene *s, const optics_ior_model *iors, int runs,
                                  cx_diag *d)
{
    printf("\nflux cut-off against time: N = 3, depth 8, one core (default --min-flux %g)\n\n",
           TRACE_DEFAULT_MIN_FLUX);
    printf("| --min-flux |    beams | cut off by it, of incident | plane flux, of incident | "
           "median ms |\n");
    printf("|-----------:|---------:|---------------------------:|------------------------:|"
           "----------:|\n");
    const double cutoffs[] = {1e-6, TRACE_DEFAULT_MIN_FLUX, 1e-5, 3e-5, 1e-4};
    trace_result r = {0};
    cx_status st = CX_OK;
    for (size_t i = 0; i < sizeof cutoffs / sizeof cutoffs[0] && st == CX_OK; i++) {
        double ms = 0.0;
        st = time_case(s, iors, 3, 8, cutoffs[i], false, 1, runs, &r, &ms, d);
        const trace_stats *t = &r.stats;
        double in = t->incident_flux > 0.0 ? t->incident_flux : 1.0;
        if (st == CX_OK)
            printf("| %10.0e | %8ld | %25.4f%% | %22.4f%% | %9.3f |\n", cutoffs[i], t->beams,
                   100.0 * t->dim_flux / in, 100.0 * t->plane_flux / in, ms);
    }
    trace_result_free(&r);
    return st;
}

int cli_bench_trace(int argc, char **argv)
{
    cli_scene_opts o = {0};
    cx_diag d = {0};
    long runs = 21;
    for (int i = 1; i < argc; i++) {
        const char *v = NULL;
        if (cli_is_help(argv[i])) {
            print_help();
            return 0;
        }
        int shared = cli_scene_option(&o, argc, argv, &i, &d);
        if (shared < 0)
            goto fail;
        if (shared > 0)
            continue;
        if (strcmp(argv[i], "--runs") == 0) {
            if (cli_option_value(argc, argv, &i, &v, &d) ||
                cli_parse_int(v, 1, 1000, "--runs", &runs, &d))
                goto fail;
        } else {
            diag_fail(&d, CX_INPUT, "bench trace: unexpected argument '%s'", argv[i]);
            goto fail;
        }
    }
    scene s;
    if (cli_load_scene(&o, &s, &d) != CX_OK)
        goto fail;
    optics_ior_model *iors;
    if (cli_caster_iors(&o, &s, &iors, &d) == CX_OK &&
        run_table(&s, iors, (int)runs, &d) == CX_OK)
        run_cutoff_table(&s, iors, (int)runs, &d);
    free(iors);
    scene_free(&s);
    if (d.status == CX_OK)
        return 0;
fail:
    diag_print(&d);
    return d.status;
}
