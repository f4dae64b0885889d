/* Error against run time (DESIGN §8, §9): image metrics, plots, contact sheets, timed frames
 * and the automatic choice of the wavelength count.
 *
 *     report_errors e = report_compare(w, h, reference_rgb, image_rgb);
 *     // e.rel_l2: relative L2 of linear RGB; e.mean_de2000: mean CIEDE2000 after the
 *     // reference's tone mapping; e.energy_error: (Σ Y − Σ Y_ref) / Σ Y_ref
 *
 *     report_frame f = {0};            // one traced and rendered configuration, timed
 *     report_frame_run(&ctx_renderer, &(report_frame_desc){...}, &f, &d);
 *     report_frame_free(&f);
 *
 *     report_plot_write("error_vs_time.png", &plot, &d);   // log–log, one curve per mode
 *
 * Images are linear RGB, 3 floats per pixel, rows top to bottom, as the renderer's. */
#ifndef CAUSTICS_REPORT_H
#define CAUSTICS_REPORT_H

#include <stdbool.h>

#include "common/diag.h"
#include "gpu/gpu_render.h"
#include "optics/optics.h"
#include "scene/scene.h"
#include "trace/trace.h"

/* ---- colour and image metrics ----------------------------------------------------------- */

/* CIEDE2000 colour difference (CIE 142-2001; Sharma, Wu, Dalal 2005), kL = kC = kH = 1. */
double report_ciede2000(const double lab1[3], const double lab2[3]);
/* Display sRGB in [0, 1] (IEC 61966-2-1) → CIELAB with the D65 white. */
void report_srgb_to_lab(const double srgb[3], double lab[3]);

/* The PNG tone mapping of io_write_png with a given scale and roll-off white (from
 * io_tonemap_scale), applied to one linear pixel: display sRGB in [0, 1]. */
void report_tonemap_pixel(const float rgb[3], double scale, double white, double srgb[3]);

typedef struct report_errors {
    double rel_l2; /* ‖img − ref‖₂ / ‖ref‖₂ over every pixel and channel, linear */
    double mean_de2000;  /* mean over pixels, both tone mapped with the reference's auto
                            exposure (io_tonemap_scale) */
    double energy_error; /* (Σ Y − Σ Y_ref) / Σ Y_ref, Y the Rec. 709 luminance */
} report_errors;

report_errors report_compare(int width, int height, const float *ref, const float *img);

/* Block means over factor × factor pixels (a partial last row or column of blocks is the mean
 * of the pixels it has). out: ceil(w / f) × ceil(h / f) × 3 floats, caller frees. With
 * stderr_mode the inputs are standard errors of independent pixels and the blocks get
 * √(Σ σ²) / n, the standard error of their mean. NULL on allocation failure. */
float *report_downsample(int width, int height, const float *rgb, int factor, bool stderr_mode,
                         int *out_width, int *out_height);

/* A Portable Float Map as io_write_pfm writes it (3 channels, either byte order); rgb rows
 * top to bottom, caller frees. CX_INPUT for a malformed file. */
cx_status report_pfm_load(const char *path, int *width, int *height, float **rgb, cx_diag *d);

/* ---- one timed frame -------------------------------------------------------------------- */

typedef struct report_frame_desc {
    const scene *scene;
    const optics_ior_model *ior; /* [caster_count] */
    int wavelengths;             /* N spread samples (1 when nothing depends on λ) */
    int depth;
    double min_flux; /* as trace_desc.min_flux */
    long max_beams;  /* as trace_desc.max_beams */
    gpu_integrate integrate;
    int blend_k;
    const double *extent; /* x0, z0, x1, z1; NULL → fitted by the renderer */
    int repeats;          /* timed runs of the trace and of the frame, 0 → 1 */
} report_frame_desc;

typedef struct report_frame {
    optics_samples samples;
    trace_result trace;
    gpu_image image;       /* the last frame */
    gpu_frame_stats stats; /* the last frame's */
    /* medians over the repeats, milliseconds */
    double trace_ms, upload_ms, gpu_ms, readback_ms, total_ms;
} report_frame;

/* report_frame_trace traces `repeats` times (the last result is kept, the median time
 * recorded); report_frame_render then renders f's trace in `repeats` timed frames after an
 * untimed warm-up, keeping the last image, and sums the stage medians into total_ms. One trace
 * serves every integration mode. The direct light is off: the caustic alone. */
cx_status report_frame_trace(const report_frame_desc *desc, report_frame *f, cx_diag *d);
cx_status report_frame_render(gpu_renderer *r, const report_frame_desc *desc, report_frame *f,
                              cx_diag *d);
void report_frame_free(report_frame *f);
double report_median(double *v, int n); /* sorts v */
/* on_front[i]: no other point is at least as fast and strictly more accurate, or strictly
 * faster and at least as accurate (the Pareto front of error against time). */
void report_pareto(const double *time_ms, const double *error, int n, bool *on_front);

/* ---- automatic wavelength count (DESIGN §9) --------------------------------------------- */

#define REPORT_AUTO_DEFAULT_TOLERANCE 1.0 /* pixels */
#define REPORT_AUTO_PILOT_SAMPLES 16
#define REPORT_AUTO_PIXELS 528 /* pixels across the caustic, the default width */
#define REPORT_AUTO_MAX_SAMPLES 256

typedef struct report_auto_desc {
    const scene *scene;
    const optics_ior_model *ior;
    int depth; /* as trace_desc */
    double min_flux;
    bool polarization_off;
    double tolerance_px; /* 0 → REPORT_AUTO_DEFAULT_TOLERANCE */
    double pixel_size;   /* plane units; 0 → the caustic's core span / REPORT_AUTO_PIXELS */
} report_auto_desc;

typedef struct report_auto_result {
    int wavelengths;          /* the choice */
    double pilot_move_px;     /* flux-weighted 90 % quantile of the neighbour move at the pilot */
    double predicted_move_px; /* ... scaled to the choice */
    double pixel_size;
    int pilot_samples;
} report_auto_result;

/* The smallest N whose predicted move between neighbouring samples' polygons on the plane,
 * in pixels, is at most the tolerance. A pilot trace at REPORT_AUTO_PILOT_SAMPLES measures,
 * for every pair of neighbours in a batch, the largest move of a matched vertex; the move
 * shrinks as 1 / N with the sample spacing (dispersion is smooth over 380–780 nm). Without
 * dispersion the answer is 1. */
cx_status report_choose_wavelengths(const report_auto_desc *desc, report_auto_result *out,
                                    cx_diag *d);

/* ---- plot and contact sheet ------------------------------------------------------------- */

typedef struct report_curve {
    const char *label;
    int count;
    const double *x, *y; /* points, in order along the line; non-positive ones skipped */
    float rgb[3];        /* display sRGB, 0..1 */
    bool line;           /* join the points */
    bool ring;           /* draw open rings instead of filled squares */
} report_curve;

typedef struct report_plot_desc {
    int width, height; /* 0 → 960 × 640 */
    const char *title, *x_label, *y_label;
    int curve_count;
    const report_curve *curves;
} report_plot_desc;

/* A log–log plot with decade grid lines, tick labels and a legend, written as a PNG. */
cx_status report_plot_write(const char *path, const report_plot_desc *desc, cx_diag *d);

typedef struct report_tile {
    const char *label;
    int width, height;
    const float *rgb; /* linear */
} report_tile;

/* The tiles side by side in `columns` columns, each scaled to tile_width pixels wide and tone
 * mapped with one scale and white (from io_tonemap_scale of the reference), a label under
 * each. */
cx_status report_sheet_write(const char *path, const report_tile *tiles, int count, int columns,
                             int tile_width, double scale, double white, cx_diag *d);

#endif
