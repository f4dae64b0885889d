/* One configuration traced and rendered, with the median time of every stage over repeated
 * runs: what each point of the error-against-time report measures. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "report/report.h"

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

static int repeats_of(const report_frame_desc *desc)
{
    return desc->repeats > 0 ? desc->repeats : 1;
}

cx_status report_frame_trace(const report_frame_desc *desc, report_frame *f, cx_diag *d)
{
    optics_samples_deinit(&f->samples);
    int n = desc->wavelengths > 0 ? desc->wavelengths : 3;
    if (!trace_needs_dispersion(desc->scene, desc->ior))
        n = 1;
    if (optics_samples_init(&f->samples, &(optics_samples_desc){.count = n}, d) != CX_OK)
        return d->status;
    trace_desc td = {.scene = desc->scene,
                     .samples = &f->samples,
                     .ior = desc->ior,
                     .depth = desc->depth,
                     .min_flux = desc->min_flux,
                     .max_beams = desc->max_beams,
                     .plane_only = true};
    int repeats = repeats_of(desc);
    double *ms = calloc((size_t)repeats, sizeof *ms);
    if (!ms)
        return diag_fail(d, CX_RUNTIME, "out of memory");
    cx_status s = CX_OK;
    for (int k = 0; s == CX_OK && k < repeats; k++) {
        double t0 = now_ms();
        s = trace_run(&td, &f->trace, d);
        ms[k] = now_ms() - t0;
    }
    f->trace_ms = report_median(ms, repeats);
    free(ms);
    return s;
}

cx_status report_frame_render(gpu_renderer *r, const report_frame_desc *desc, report_frame *f,
                              cx_diag *d)
{
    gpu_frame_desc fd = {.scene = desc->scene,
                         .trace = &f->trace,
                         .samples = &f->samples,
                         .integrate = desc->integrate,
                         .blend_k = desc->blend_k,
                         .direct_off = true,
                         .has_extent = desc->extent != NULL};
    if (desc->extent)
        memcpy(fd.extent, desc->extent, sizeof fd.extent);
    int repeats = repeats_of(desc);
    double *ms = calloc(3 * (size_t)repeats, sizeof *ms);
    if (!ms)
        return diag_fail(d, CX_RUNTIME, "out of memory");
    /* An untimed warm-up frame first: pipelines and buffers settle before the timed ones. */
    cx_status s = gpu_render_frame(r, &fd, NULL, &f->stats, d);
    for (int k = 0; s == CX_OK && k < repeats; k++) {
        s = gpu_render_frame(r, &fd, &f->image, &f->stats, d);
        ms[k] = f->stats.upload_ms;
        ms[repeats + k] = f->stats.gpu_ms;
        ms[2 * repeats + k] = f->stats.readback_ms;
    }
    if (s == CX_OK) {
        f->upload_ms = report_median(ms, repeats);
        f->gpu_ms = report_median(ms + repeats, repeats);
        f->readback_ms = report_median(ms + 2 * repeats, repeats);
        f->total_ms = f->trace_ms + f->upload_ms + f->gpu_ms + f->readback_ms;
    }
    free(ms);
    return s;
}

void report_frame_free(report_frame *f)
{
    gpu_image_free(&f->image);
    trace_result_free(&f->trace);
    optics_samples_deinit(&f->samples);
    *f = (report_frame){0};
}

void report_pareto(const double *time_ms, const double *error, int n, bool *on_front)
{
    for (int i = 0; i < n; i++) {
        on_front[i] = true;
        for (int j = 0; j < n && on_front[i]; j++) {
            bool faster = time_ms[j] <= time_ms[i], better = error[j] <= error[i];
            bool strict = time_ms[j] < time_ms[i] || error[j] < error[i];
            if (j != i && faster && better && strict)
                on_front[i] = false;
        }
    }
}
