/* Internal to src/gpu: the CPU side of a frame (plan and upload records) and the pipelines.
 * Not part of the module's public API (gpu_render.h is). */
#ifndef CAUSTICS_GPU_INTERNAL_H
#define CAUSTICS_GPU_INTERNAL_H

#include "gpu/gpu_layout.h"
#include "gpu/gpu_render.h"

/* What a frame needs, counted before anything is uploaded. */
typedef struct gpu_plan {
    vec3 anchor;               /* world point subtracted from every position */
    vec3 n, u, v;              /* plane normal and in-plane axes */
    double plane_offset;       /* n · x of the plane, relative to the anchor */
    double anchor_uv[2];       /* the anchor's plane coordinates */
    int mode, blend_k;
    long vertex_count, beam_count, batch_count, plane_count, sweep_count, hull_count;
    int shadow_count;
    double (*shadow)[2];       /* convex, counter-clockwise in (u, v), absolute coordinates */
    double direct_irradiance;  /* E |cos θ| */
    double direct_rgb[3];      /* its colour times that */
    double bounds[4];          /* plane bounds of everything drawn (absolute), min x, z, max x, z */
    bool has_bounds;
} gpu_plan;

/* Counts the frame's records and computes the shadow; fails on inconsistent input. */
cx_status gpu_plan_make(const gpu_frame_desc *desc, gpu_plan *plan, cx_diag *d);
void gpu_plan_free(gpu_plan *plan);
/* Writes the upload records (arrays sized by the plan's counts). */
void gpu_plan_fill(const gpu_frame_desc *desc, const gpu_plan *plan, gpu_vertex *vertices,
                   gpu_beam *beams, gpu_batch *batches, float (*shadow)[2]);
/* The next run: consecutive samples [first, first + count) of one batch that all reach the
 * plane (the samples either side become virtual black ends). Start with *batch = *next = 0. */
bool gpu_next_run(const trace_result *tr, int *batch, int *next, int *first, int *count);
/* Plane coordinates (absolute) of the ray origin + t dir, t ≥ 0, meeting the plane. */
bool gpu_project_uv(const gpu_plan *plan, vec3 origin, vec3 dir, double uv[2]);
void gpu_plan_grow_bounds(gpu_plan *plan, const double uv[2]);

/* The default extent (gpu_extent.c): around the shadow and the core of the caustic (the box of
 * the central GPU_EXTENT_FLUX_SHARE of the plane flux along each axis, grown by the runs of
 * beams centred in it), with a margin, aspect matched to width / height. */
#define GPU_EXTENT_FLUX_SHARE 0.5
cx_status gpu_plan_fit_extent(const gpu_frame_desc *desc, gpu_plan *plan, int width, int height,
                              double extent[4], cx_diag *d);
/* Plane flux of the runs lying wholly inside the extent, and of those partly inside. */
void gpu_plan_extent_flux(const gpu_frame_desc *desc, const gpu_plan *plan,
                          const double extent[4], double *inside, double *partial);
/* Convex hull (Andrew's monotone chain) of n points in place; returns the hull's size,
 * counter-clockwise, collinear points dropped. */
int gpu_convex_hull(double (*points)[2], int n);

/* Pipelines and their layouts (gpu_pipelines.c). */
typedef struct gpu_pipelines {
    VkDescriptorSetLayout set_layout;
    VkPipelineLayout layout;
    VkDescriptorPool pool;
    VkDescriptorSet set;
    VkPipeline project, ends, sweeps, compact; /* compute */
    VkPipeline caustic, caustic_flip, caustic_pixel, fill, direct; /* graphics */
} gpu_pipelines;

#define GPU_TARGET_FORMAT VK_FORMAT_R32G32B32A32_SFLOAT
/* Points per pixel at which the caustic shader evaluates the integral, one in each quarter of
 * the pixel (sweep_jitter), and averages: every pixel is area-sampled at this many points
 * instead of point-sampled at its centre. The target has one sample per pixel; the shader runs
 * once per pixel and evaluates the points together (caustic.frag). */
#define GPU_POINTS_PER_PIXEL 4

/* points_per_pixel: what caustic.frag evaluates the integral at, 4 or 1 (a preview). */
cx_status gpu_pipelines_create(const vk_context *ctx, gpu_pipelines *p, int points_per_pixel,
                               cx_diag *d);
void gpu_pipelines_destroy(const vk_context *ctx, gpu_pipelines *p);
/* Points the descriptor set at the storage buffers, one per GPU_BINDING_* below
 * GPU_BUFFER_COUNT, and at the texel views, one per GPU_BINDING_*_TEXELS. */
void gpu_pipelines_bind(const vk_context *ctx, gpu_pipelines *p, const VkBuffer *buffers,
                        const VkBufferView *texel_views);

#endif
