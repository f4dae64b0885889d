/* caustics trace: the CPU beam tracer alone, its beam counts and energy balance. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "io/json.h"
#include "trace/trace.h"

typedef struct trace_opts {
    cli_scene_opts scene;
    cli_trace_opts trace;
    bool json;
    const char *beams_path;
} trace_opts;

static void print_help(void)
{
    printf("usage: caustics trace [SCENE] [OPTIONS]\n\n"
           "Runs the exact CPU beam tracer (directional light, convex casters) and prints its\n"
           "beam counts and energy balance: incident = exit + absorbed + cut off.\n\n"
           "  --json               one JSON object on stdout instead of the summary\n"
           "  --beams FILE         write every exit beam as a JSON array to FILE\n"
           "%s%s",
           cli_trace_options_help(), cli_scene_options_help());
}

/* One option of trace's own at argv[*i] (with its value); CX_INPUT for an unknown one. */
static cx_status parse_option(trace_opts *o, int argc, char **argv, int *i, cx_diag *d)
{
    const char *a = argv[*i];
    if (strcmp(a, "--json") == 0) {
        o->json = true;
        return CX_OK;
    }
    if (strcmp(a, "--beams") != 0)
        return diag_fail(d, CX_INPUT, "trace: unknown option '%s' (try caustics trace --help)", a);
    if (cli_option_value(argc, argv, i, &o->beams_path, d) != CX_OK)
        return d->status;
    return cli_check_output(o->beams_path, a, d);
}

/* Returns 1 when --help was asked, 0 to go on, -1 on a bad argument (d filled). */
static int parse_args(trace_opts *o, int argc, char **argv, cx_diag *d)
{
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i]))
            return 1;
        int shared = cli_scene_option(&o->scene, argc, argv, &i, d);
        if (shared == 0)
            shared = cli_trace_option(&o->trace, argc, argv, &i, d);
        if (shared < 0)
            return -1;
        if (shared > 0)
            continue;
        if (parse_option(o, argc, argv, &i, d) != CX_OK)
            return -1;
    }
    return 0;
}

static void write_json(const trace_opts *o, const scene *s, const optics_samples *sm,
                       const trace_result *r)
{
    json_writer w;
    json_init(&w, stdout);
    json_object_begin(&w);
    cli_json_trace_stats(&w, &o->trace, sm, r, &s->plane);
    json_object_end(&w);
    json_finish(&w);
}

static void print_summary(const trace_opts *o, const scene *s, const optics_samples *sm,
                          const trace_result *r, int requested)
{
    const trace_stats *st = &r->stats;
    printf("scene: %s (%d caster%s)\n", s->path, s->caster_count, s->caster_count == 1 ? "" : "s");
    printf("wavelengths: %d traced of %d requested:", st->traced_samples, requested);
    for (int k = 0; k < sm->count && k < 8; k++)
        printf(" %.1f", sm->lambda_nm[k]);
    printf("%s nm\n", sm->count > 8 ? " ..." : "");
    printf("beams: %ld in %ld batches (depth %ld, min-flux %g", st->beams, st->batches,
           o->trace.depth > 0 ? o->trace.depth : TRACE_DEFAULT_DEPTH, st->min_flux);
    if (o->trace.min_flux_auto)
        printf(" found in %d passes", st->min_flux_passes);
    if (st->min_flux_raised)
        printf(" raised to fit the budget in %d passes", st->min_flux_passes);
    printf(", polarization %s)\n", o->trace.polarization_off ? "off" : "on");
    printf("flux: incident %.9g = exit %.9g (plane %.9g) + absorbed %.9g + cut off %.9g\n",
           st->incident_flux, st->exit_flux, st->plane_flux, st->absorbed_flux, st->cutoff_flux);
    printf("energy error: %.3g (relative)\n", st->energy_error);
    double percent = st->incident_flux > 0.0 ? 100.0 / st->incident_flux : 0.0;
    printf("cut: %ld by depth (%.3g %% of the incident flux), %ld by flux (%.3g %%), %ld by "
           "budget (%.3g %%), %ld slivers (%.3g %%), uncovered %.3g %%; %ld beams miss the plane\n",
           st->cut_by_depth, percent * st->depth_flux, st->cut_by_flux, percent * st->dim_flux,
           st->cut_by_budget, percent * st->budget_flux, st->cut_by_sliver,
           percent * st->sliver_flux, percent * st->uncovered_flux, st->missed_plane);
    printf("trace: %.3f ms\n", st->trace_ms);
}

static void write_beam(json_writer *w, const trace_result *r, const optics_samples *sm,
                       const trace_beam *b)
{
    char path[1024];
    json_object_begin(w);
    json_kv_number(w, "lambda_nm", sm->lambda_nm[b->sample]);
    json_kv_int(w, "caster", b->caster);
    json_kv_int(w, "batch", b->batch);
    json_kv_number(w, "flux", b->flux);
    json_kv_vec(w, "dir", (const double[3]){b->dir.x, b->dir.y, b->dir.z}, 3);
    json_key(w, "vertices");
    json_array_begin(w);
    for (int i = 0; i < b->vertex_count; i++) {
        vec3 v = r->vertices[b->vertex_first + i];
        json_array_begin(w);
        json_number(w, v.x), json_number(w, v.y), json_number(w, v.z);
        json_array_end(w);
    }
    json_array_end(w);
    json_kv_string(w, "path", trace_path_string(r, b, path, sizeof path));
    json_kv_bool(w, "reaches_plane", b->reaches_plane);
    json_object_end(w);
}

static cx_status write_beams(const char *file, const trace_result *r, const optics_samples *sm,
                             cx_diag *d)
{
    json_writer w;
    if (json_file_begin(&w, file, d) != CX_OK)
        return d->status;
    json_array_begin(&w);
    for (int i = 0; i < r->beam_count; i++)
        write_beam(&w, r, sm, &r->beams[i]);
    json_array_end(&w);
    return json_file_end(&w, file, d);
}

static cx_status run_trace(const trace_opts *o, const scene *s, cx_diag *d)
{
    optics_ior_model *iors = NULL;
    optics_samples sm = {0};
    trace_result r = {0};
    trace_desc desc;
    const cli_trace_opts *t = &o->trace;
    int requested = t->lambda_count ? t->lambda_count : t->wavelengths ? (int)t->wavelengths : 3;
    cli_trace_bar bar;
    bool traced = false;
    if (cli_caster_iors(&o->scene, s, &iors, d) == CX_OK &&
        cli_trace_prepare(t, s, iors, &sm, &desc, d) == CX_OK) {
        cli_trace_bar_begin(&bar, &desc);
        traced = trace_run(&desc, &r, d) == CX_OK;
        cli_progress_end(&bar.bar);
    }
    if (traced) {
        cli_warn_cutoff(&r.stats);
        if (o->json)
            write_json(o, s, &sm, &r);
        else
            print_summary(o, s, &sm, &r, requested);
        if (o->beams_path)
            write_beams(o->beams_path, &r, &sm, d);
    }
    trace_result_free(&r);
    optics_samples_deinit(&sm);
    free(iors);
    return d->status;
}

int cli_trace(int argc, char **argv)
{
    trace_opts o = {0};
    cx_diag d = {0};
    int parsed = parse_args(&o, argc, argv, &d);
    if (parsed != 0) {
        cli_trace_opts_free(&o.trace);
        if (parsed > 0) {
            print_help();
            return 0;
        }
        diag_print(&d);
        return d.status;
    }
    scene s;
    if (cli_load_scene(&o.scene, &s, &d) == CX_OK) {
        run_trace(&o, &s, &d);
        scene_free(&s);
    }
    cli_trace_opts_free(&o.trace);
    if (d.status != CX_OK)
        diag_print(&d);
    return d.status;
}
