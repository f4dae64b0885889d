/* The caustic renderer (DESIGN §5, §6): traced exit beams in, a linear float image of the
 * receiving plane out.
 *
 *     gpu_renderer r = {0};
 *     gpu_renderer_create(&ctx, &(gpu_renderer_desc){.width = 528, .height = 491}, &r, &d);
 *     gpu_frame_desc f = {.scene = &s, .trace = &tr, .samples = &samples};  // zero = defaults
 *     gpu_image img = {0};
 *     gpu_frame_stats st;
 *     gpu_render_frame(&r, &f, &img, &st, &d);    // img.rgb: W × H × 3 floats, top row first
 *     gpu_image_free(&img);
 *     gpu_renderer_destroy(&r);
 *
 * One frame: the CPU converts the beams to floats relative to an anchor near the casters and
 * uploads them; a compute pass projects every vertex ray onto the plane and builds one draw
 * record per sweep (or flat polygon) with its hull and indirect draw arguments; a graphics
 * pass adds the direct light outside the casters' shadow and rasterises every record once,
 * additively, into an RGBA32F target, which is read back.
 *
 * Pixel (i, j), top row j = 0, is the plane point x = x0 + (i + ½)(x1 − x0)/W,
 * z = z0 + (j + ½)(z1 − z0)/H, in the plane coordinates of scene_plane_basis. The caustic is
 * evaluated at 4 points per pixel, one in each quarter at a position hashed from the pixel
 * (sweep_jitter), and averaged; a polygon smaller than a pixel in both directions is deposited
 * whole into the pixel holding its centre. image_flux = Σ Y · pixel area converges to the
 * plane flux as the pixels shrink against the caustic's polygons. Values are irradiance (lux for a sun in lux) times the light's colour. */
#ifndef CAUSTICS_GPU_RENDER_H
#define CAUSTICS_GPU_RENDER_H

#include <stdbool.h>

#include "common/diag.h"
#include "common/vec3.h"
#include "gpu/vk_context.h"
#include "optics/optics.h"
#include "scene/scene.h"
#include "trace/trace.h"

#define GPU_DEFAULT_WIDTH 528
#define GPU_DEFAULT_HEIGHT 491
#define GPU_DEFAULT_BLEND_K 8
#define GPU_MAX_IMAGE_SIZE 16384
#define GPU_MAX_BLEND_K 1024

typedef enum gpu_integrate {
    GPU_INTEGRATE_ANALYTIC, /* exact integral over the wavelength parameter per pixel */
    GPU_INTEGRATE_DISCRETE, /* each sample's polygon flat (paper Fig. 8, 9) */
    GPU_INTEGRATE_BLEND,    /* K interpolated flat polygons per sweep (paper §5.1) */
} gpu_integrate;

typedef struct gpu_renderer_desc {
    int width, height; /* 0 → GPU_DEFAULT_WIDTH × GPU_DEFAULT_HEIGHT */
    bool single_sample; /* one point per pixel (a fast preview) instead of four */
} gpu_renderer_desc;

typedef struct gpu_frame_desc {
    const scene *scene;            /* plane, light 0, casters (their shadow) */
    const trace_result *trace;
    const optics_samples *samples; /* the samples the trace ran with */
    gpu_integrate integrate;
    int blend_k;                   /* 0 → GPU_DEFAULT_BLEND_K */
    bool direct_off;               /* no direct light on the plane */
    bool fill_only;                /* a constant fragment shader on the same draws (benchmark) */
    bool has_extent;
    double extent[4];              /* x0, z0, x1, z1; otherwise fitted to the visible caustic
                                      and the shadow (gpu_extent.c) */
    /* Non-NULL: the frame is run in steps of about 50 ms (the same image, a round trip more
     * per step, which raster_ms then includes), and this is called on the calling thread after
     * each with the share of the draw commands done. For a progress bar on long frames; NULL:
     * one submission. */
    void (*progress)(void *user, double done);
    void *progress_user;
} gpu_frame_desc;

typedef struct gpu_frame_stats {
    double extent[4];         /* the extent rendered */
    double image_flux;        /* Σ_pixels luminance × pixel area */
    double extent_flux;       /* plane flux of the runs of beams wholly inside the extent */
    double partial_flux;      /* ... and of those partly inside (energy checks bracket) */
    double direct_irradiance; /* E |cos θ| outside the shadow, 0 when off */
    long draws;               /* draw records (sweeps and flat polygons) */
    long draw_commands;       /* indirect commands that drew them (runs instanced together) */
    long gpu_batches;         /* runs of samples reaching the plane */
    long nonfinite_pixels;    /* NaN or Inf found on read-back (set to 0 in the image) */
    long focus_records;       /* draws with a zero-area side, its flux spread flat (DESIGN §7) */
    double upload_ms, compute_ms, raster_ms, gpu_ms, readback_ms;
    double direct_rgb[3];     /* the direct light's linear RGB outside the shadow (0 when off) */
} gpu_frame_stats;

/* Linear RGB, 3 floats per pixel, rows top to bottom. */
typedef struct gpu_image {
    int width, height;
    float *rgb;
} gpu_image;

typedef struct gpu_renderer {
    const vk_context *ctx;
    int width, height;
    int samples; /* points per pixel the caustic is evaluated at: 4, or 1 for a preview */
    struct gpu_pipelines *pipelines;
    struct gpu_targets *targets;
} gpu_renderer;

/* Fails with CX_INPUT for a size outside 1..GPU_MAX_IMAGE_SIZE, CX_RUNTIME beyond the
 * device's limits. */
cx_status gpu_renderer_create(const vk_context *ctx, const gpu_renderer_desc *desc,
                              gpu_renderer *r, cx_diag *d);
void gpu_renderer_destroy(gpu_renderer *r);
/* out may be NULL (no host copy; benchmarks). */
cx_status gpu_render_frame(gpu_renderer *r, const gpu_frame_desc *desc, gpu_image *out,
                           gpu_frame_stats *stats, cx_diag *d);
void gpu_image_free(gpu_image *img);

/* The same frame, left on the GPU for a viewer to sample: no read-back and no flux sums
 * (image_flux, extent_flux and partial_flux stay 0). On return the GPU is idle and the plane
 * image, gpu_renderer_plane_view, is in VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, its texel
 * (i, j) covering the plane region stats.extent maps it to, as for gpu_render_frame. The
 * caller must not call this while its own commands may still sample the image. */
cx_status gpu_render_plane(gpu_renderer *r, const gpu_frame_desc *desc, gpu_frame_stats *stats,
                           cx_diag *d);
/* The plane image's view (RGBA32F, single sample); VK_NULL_HANDLE before creation. */
VkImageView gpu_renderer_plane_view(const gpu_renderer *r);

#endif
