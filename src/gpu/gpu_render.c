/* The renderer: resources, one frame's command buffer, read-back. */
#include "gpu/gpu_render.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "gpu/gpu_internal.h"

#define QUERY_START 0
#define QUERY_COMPUTED 1
#define QUERY_RASTERISED 2
#define QUERY_COPIED 3
#define QUERY_COUNT 4

typedef struct gpu_targets {
    vk_buffer buffers[GPU_BUFFER_COUNT];
    vk_buffer readback;
    VkImage image;              /* the target, one sample per pixel: what is read back */
    VkDeviceMemory image_memory;
    VkImageView view;
    VkBufferView texel_views[GPU_TEXEL_VIEW_COUNT]; /* GPU_BINDING_*_TEXELS, in order */
    VkQueryPool queries;
    bool bound; /* the descriptor set points at the current buffers */
} gpu_targets;

static const char *const buffer_names[GPU_BUFFER_COUNT] = {
    "vertices", "beams", "batches", "plane vertices", "sweeps", "hulls", "draws", "shadow",
    "draws per pixel", "counters", "edges", "draw order"};

/* The texel views (GPU_BINDING_*_TEXELS): the buffer each shows, and its texel format. */
static const struct {
    int buffer;
    VkFormat format;
    VkDeviceSize texel_bytes;
} texel_views[GPU_TEXEL_VIEW_COUNT] = {
    [GPU_BINDING_EDGE_TEXELS - GPU_BUFFER_COUNT] = {GPU_BINDING_EDGES,
                                                    VK_FORMAT_R32G32B32A32_SFLOAT, 16},
    [GPU_BINDING_PLANE_TEXELS - GPU_BUFFER_COUNT] = {GPU_BINDING_PLANE, VK_FORMAT_R32G32_SFLOAT,
                                                     8},
    [GPU_BINDING_HULL_TEXELS - GPU_BUFFER_COUNT] = {GPU_BINDING_HULLS, VK_FORMAT_R32G32_SFLOAT, 8},
    [GPU_BINDING_SWEEP_TEXELS - GPU_BUFFER_COUNT] = {GPU_BINDING_SWEEPS,
                                                     VK_FORMAT_R32G32B32A32_UINT, 16},
    [GPU_BINDING_BATCH_TEXELS - GPU_BUFFER_COUNT] = {GPU_BINDING_BATCHES,
                                                     VK_FORMAT_R32G32B32A32_UINT, 16},
    [GPU_BINDING_BEAM_TEXELS - GPU_BUFFER_COUNT] = {GPU_BINDING_BEAMS,
                                                    VK_FORMAT_R32G32B32A32_SFLOAT, 16},
    [GPU_BINDING_VERTEX_TEXELS - GPU_BUFFER_COUNT] = {GPU_BINDING_VERTICES,
                                                      VK_FORMAT_R32G32B32A32_UINT, 16},
    [GPU_BINDING_ORDER_TEXELS - GPU_BUFFER_COUNT] = {GPU_BINDING_DRAW_ORDER, VK_FORMAT_R32_UINT,
                                                     4},
    [GPU_BINDING_DRAW_TEXELS - GPU_BUFFER_COUNT] = {GPU_BINDING_DRAWS, VK_FORMAT_R32G32B32A32_UINT,
                                                    16},
};

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

/* ---- resources ------------------------------------------------------------------------ */

static bool uploaded(int binding)
{
    return binding == GPU_BINDING_VERTICES || binding == GPU_BINDING_BEAMS ||
           binding == GPU_BINDING_BATCHES || binding == GPU_BINDING_SHADOW ||
           binding == GPU_BINDING_COUNTERS;
}

/* Grows buffer `binding` to hold size_bytes (never shrinks; the GPU is idle between frames). */
static cx_status ensure_buffer(gpu_renderer *r, int binding, VkDeviceSize size_bytes, cx_diag *d)
{
    vk_buffer *b = &r->targets->buffers[binding];
    if (b->buffer && b->size_bytes >= size_bytes)
        return CX_OK;
    vk_buffer_destroy(r->ctx, b);
    r->targets->bound = false;
    VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    if (binding == GPU_BINDING_DRAWS || binding == GPU_BINDING_DRAWS_PIXEL ||
        binding == GPU_BINDING_COUNTERS)
        usage |= VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT;
    for (int k = 0; k < GPU_TEXEL_VIEW_COUNT; k++)
        if (binding == texel_views[k].buffer)
            usage |= VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
    vk_buffer_desc desc = {.size_bytes = size_bytes + size_bytes / 2,
                           .usage = usage,
                           .host_visible = uploaded(binding),
                           .name = buffer_names[binding]};
    return vk_buffer_create(r->ctx, &desc, b, d);
}

static cx_status check_texel_formats(const vk_context *ctx, cx_diag *d)
{
    for (int k = 0; k < GPU_TEXEL_VIEW_COUNT; k++) {
        VkFormatProperties props;
        vkGetPhysicalDeviceFormatProperties(ctx->physical, texel_views[k].format, &props);
        if (!(props.bufferFeatures & VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT))
            return diag_fail(d, CX_RUNTIME,
                             "Vulkan device '%s' cannot read format %d from texel buffers",
                             ctx->properties.deviceName, (int)texel_views[k].format);
    }
    return CX_OK;
}

/* The texel views over the whole of their buffers, made again whenever a buffer is (sizes: the
 * bytes the frame needs of each buffer). */
static cx_status ensure_texel_views(gpu_renderer *r, const VkDeviceSize *sizes, cx_diag *d)
{
    const vk_context *ctx = r->ctx;
    gpu_targets *t = r->targets;
    if (t->bound)
        return CX_OK;
    for (int k = 0; k < GPU_TEXEL_VIEW_COUNT; k++) {
        if (t->texel_views[k])
            vkDestroyBufferView(ctx->device, t->texel_views[k], NULL);
        t->texel_views[k] = VK_NULL_HANDLE;
        const vk_buffer *b = &t->buffers[texel_views[k].buffer];
        VkDeviceSize texel = texel_views[k].texel_bytes;
        VkDeviceSize most = (VkDeviceSize)ctx->properties.limits.maxTexelBufferElements * texel;
        if (sizes[texel_views[k].buffer] > most)
            return diag_fail(d, CX_RUNTIME,
                             "the frame's %s need %llu texels, over the device's texel buffer "
                             "limit of %u",
                             buffer_names[texel_views[k].buffer],
                             (unsigned long long)(sizes[texel_views[k].buffer] / texel),
                             ctx->properties.limits.maxTexelBufferElements);
        VkDeviceSize range = b->size_bytes / texel * texel;
        VkBufferViewCreateInfo info = {.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO,
                                       .buffer = b->buffer,
                                       .format = texel_views[k].format,
                                       .range = range < most ? range : most};
        if (vk_check(vkCreateBufferView(ctx->device, &info, NULL, &t->texel_views[k]),
                     "vkCreateBufferView", d) != CX_OK)
            return d->status;
    }
    return CX_OK;
}

static cx_status check_target_format(const vk_context *ctx, cx_diag *d)
{
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(ctx->physical, GPU_TARGET_FORMAT, &props);
    VkFormatFeatureFlags need = VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT |
                                VK_FORMAT_FEATURE_TRANSFER_SRC_BIT;
    if ((props.optimalTilingFeatures & need) != need)
        return diag_fail(d, CX_RUNTIME, "Vulkan device '%s' cannot blend into RGBA32F targets",
                         ctx->properties.deviceName);
    return CX_OK;
}

/* The target image: one sample per pixel, drawn into, copied out and sampled by the viewer. */
static cx_status create_target_image(gpu_renderer *r, cx_diag *d)
{
    const vk_context *ctx = r->ctx;
    gpu_targets *t = r->targets;
    VkImageCreateInfo info = {.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO,
                              .imageType = VK_IMAGE_TYPE_2D,
                              .format = GPU_TARGET_FORMAT,
                              .extent = {(uint32_t)r->width, (uint32_t)r->height, 1},
                              .mipLevels = 1,
                              .arrayLayers = 1,
                              .samples = VK_SAMPLE_COUNT_1_BIT,
                              .tiling = VK_IMAGE_TILING_OPTIMAL,
                              .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                                       VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                                       VK_IMAGE_USAGE_SAMPLED_BIT};
    if (vk_check(vkCreateImage(ctx->device, &info, NULL, &t->image), "vkCreateImage", d) != CX_OK)
        return d->status;
    vk_set_name(ctx, VK_OBJECT_TYPE_IMAGE, (uint64_t)t->image, "plane irradiance");
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx->device, t->image, &req);
    int type = vk_memory_type(ctx, req.memoryTypeBits, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    if (type < 0)
        return diag_fail(d, CX_RUNTIME, "no memory type for the %dx%d target", r->width,
                         r->height);
    VkMemoryAllocateInfo alloc = {.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO,
                                  .allocationSize = req.size,
                                  .memoryTypeIndex = (uint32_t)type};
    cx_diag why = {0};
    if (vk_memory_allocate(ctx, &alloc, &t->image_memory, &why) != CX_OK ||
        vk_check(vkBindImageMemory(ctx->device, t->image, t->image_memory, 0),
                 "vkBindImageMemory", &why) != CX_OK)
        return diag_fail(d, why.status, "the %dx%d target (%.0f MiB) does not fit the device (%s)",
                         r->width, r->height, (double)req.size / 1048576.0, why.message);
    VkImageViewCreateInfo view = {.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO,
                                  .image = t->image,
                                  .viewType = VK_IMAGE_VIEW_TYPE_2D,
                                  .format = GPU_TARGET_FORMAT,
                                  .subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1}};
    return vk_check(vkCreateImageView(ctx->device, &view, NULL, &t->view), "vkCreateImageView",
                    d);
}

static cx_status create_targets(gpu_renderer *r, cx_diag *d)
{
    const vk_context *ctx = r->ctx;
    gpu_targets *t = r->targets;
    if (check_target_format(ctx, d) != CX_OK || check_texel_formats(ctx, d) != CX_OK ||
        create_target_image(r, d) != CX_OK)
        return d->status;
    vk_buffer_desc readback = {.size_bytes = (VkDeviceSize)r->width * (VkDeviceSize)r->height *
                                             4 * sizeof(float),
                               .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                               .host_visible = true,
                               .name = "read-back"};
    if (vk_buffer_create(ctx, &readback, &t->readback, d) != CX_OK)
        return d->status;
    VkQueryPoolCreateInfo queries = {.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO,
                                     .queryType = VK_QUERY_TYPE_TIMESTAMP,
                                     .queryCount = QUERY_COUNT};
    if (vk_check(vkCreateQueryPool(ctx->device, &queries, NULL, &t->queries),
                 "vkCreateQueryPool", d) != CX_OK)
        return d->status;
    for (int k = 0; k < GPU_BUFFER_COUNT; k++)
        if (ensure_buffer(r, k, 16, d) != CX_OK)
            return d->status;
    return CX_OK;
}

static cx_status check_size(const vk_context *ctx, int width, int height, cx_diag *d)
{
    if (width < 1 || height < 1 || width > GPU_MAX_IMAGE_SIZE || height > GPU_MAX_IMAGE_SIZE)
        return diag_fail(d, CX_INPUT, "image size %dx%d is outside 1..%d", width, height,
                         GPU_MAX_IMAGE_SIZE);
    const VkPhysicalDeviceLimits *l = &ctx->properties.limits;
    uint32_t most = l->maxImageDimension2D;
    most = l->maxFramebufferWidth < most ? l->maxFramebufferWidth : most;
    most = l->maxFramebufferHeight < most ? l->maxFramebufferHeight : most;
    most = l->maxViewportDimensions[0] < most ? l->maxViewportDimensions[0] : most;
    most = l->maxViewportDimensions[1] < most ? l->maxViewportDimensions[1] : most;
    if ((uint32_t)width > most || (uint32_t)height > most)
        return diag_fail(d, CX_RUNTIME, "image size %dx%d exceeds the device's limit of %u",
                         width, height, most);
    return CX_OK;
}

cx_status gpu_renderer_create(const vk_context *ctx, const gpu_renderer_desc *desc,
                              gpu_renderer *r, cx_diag *d)
{
    static const gpu_renderer_desc zero;
    desc = desc ? desc : &zero;
    *r = (gpu_renderer){.ctx = ctx,
                        .width = desc->width ? desc->width : GPU_DEFAULT_WIDTH,
                        .height = desc->height ? desc->height : GPU_DEFAULT_HEIGHT};
    if (check_size(ctx, r->width, r->height, d) != CX_OK)
        return d->status;
    r->pipelines = calloc(1, sizeof *r->pipelines);
    r->targets = calloc(1, sizeof *r->targets);
    if (!r->pipelines || !r->targets) {
        gpu_renderer_destroy(r);
        return diag_fail(d, CX_RUNTIME, "out of memory");
    }
    r->samples = desc->single_sample ? 1 : GPU_POINTS_PER_PIXEL;
    if (gpu_pipelines_create(ctx, r->pipelines, r->samples, d) != CX_OK ||
        create_targets(r, d) != CX_OK) {
        gpu_renderer_destroy(r);
        return d->status;
    }
    return CX_OK;
}

void gpu_renderer_destroy(gpu_renderer *r)
{
    const vk_context *ctx = r->ctx;
    if (ctx && ctx->device)
        vkDeviceWaitIdle(ctx->device);
    gpu_targets *t = r->targets;
    if (t && ctx) {
        if (t->queries)
            vkDestroyQueryPool(ctx->device, t->queries, NULL);
        vk_buffer_destroy(ctx, &t->readback);
        for (int k = 0; k < GPU_TEXEL_VIEW_COUNT; k++)
            if (t->texel_views[k])
                vkDestroyBufferView(ctx->device, t->texel_views[k], NULL);
        for (int k = GPU_BUFFER_COUNT - 1; k >= 0; k--)
            vk_buffer_destroy(ctx, &t->buffers[k]);
        if (t->view)
            vkDestroyImageView(ctx->device, t->view, NULL);
        if (t->image)
            vkDestroyImage(ctx->device, t->image, NULL);
        if (t->image_memory)
            vkFreeMemory(ctx->device, t->image_memory, NULL);
    }
    if (r->pipelines && ctx)
        gpu_pipelines_destroy(ctx, r->pipelines);
    free(r->targets);
    free(r->pipelines);
    *r = (gpu_renderer){0};
}

void gpu_image_free(gpu_image *img)
{
    free(img->rgb);
    *img = (gpu_image){0};
}

/* ---- one frame: upload ---------------------------------------------------------------- */

static cx_status upload(gpu_renderer *r, const gpu_frame_desc *desc, const gpu_plan *plan,
                        cx_diag *d)
{
    const VkDeviceSize sizes[GPU_BUFFER_COUNT] = {
        [GPU_BINDING_VERTICES] = (VkDeviceSize)plan->vertex_count * sizeof(gpu_vertex),
        [GPU_BINDING_BEAMS] = (VkDeviceSize)plan->beam_count * sizeof(gpu_beam),
        [GPU_BINDING_BATCHES] = (VkDeviceSize)plan->batch_count * sizeof(gpu_batch),
        [GPU_BINDING_PLANE] = (VkDeviceSize)plan->plane_count * 2 * sizeof(float),
        [GPU_BINDING_SWEEPS] = (VkDeviceSize)plan->sweep_count * sizeof(gpu_sweep),
        [GPU_BINDING_HULLS] = (VkDeviceSize)plan->hull_count * 2 * sizeof(float),
        [GPU_BINDING_DRAWS] = (VkDeviceSize)plan->sweep_count * 3 * sizeof(VkDrawIndirectCommand),
        [GPU_BINDING_SHADOW] = (VkDeviceSize)plan->shadow_count * 2 * sizeof(float),
        [GPU_BINDING_DRAWS_PIXEL] = (VkDeviceSize)plan->sweep_count * sizeof(VkDrawIndirectCommand),
        [GPU_BINDING_COUNTERS] = GPU_COUNTER_COUNT * sizeof(uint32_t),
        [GPU_BINDING_EDGES] = (VkDeviceSize)plan->hull_count * 4 * sizeof(float),
        [GPU_BINDING_DRAW_ORDER] = (VkDeviceSize)plan->sweep_count * sizeof(uint32_t),
    };
    uint32_t most_draws = r->ctx->properties.limits.maxDrawIndirectCount;
    if (plan->sweep_count > (long)most_draws)
        return diag_fail(d, CX_RUNTIME,
                         "the frame's %ld draw records exceed the device's limit of %u per "
                         "indirect draw",
                         plan->sweep_count, most_draws);
    for (int k = 0; k < GPU_BUFFER_COUNT; k++)
        if (ensure_buffer(r, k, sizes[k], d) != CX_OK)
            return d->status;
    gpu_targets *t = r->targets;
    if (ensure_texel_views(r, sizes, d) != CX_OK)
        return d->status;
    if (!t->bound) {
        VkBuffer handles[GPU_BUFFER_COUNT];
        for (int k = 0; k < GPU_BUFFER_COUNT; k++)
            handles[k] = t->buffers[k].buffer;
        gpu_pipelines_bind(r->ctx, r->pipelines, handles, t->texel_views);
        t->bound = true;
    }
    gpu_plan_fill(desc, plan, t->buffers[GPU_BINDING_VERTICES].mapped,
                  t->buffers[GPU_BINDING_BEAMS].mapped, t->buffers[GPU_BINDING_BATCHES].mapped,
                  t->buffers[GPU_BINDING_SHADOW].mapped);
    memset(t->buffers[GPU_BINDING_COUNTERS].mapped, 0, GPU_COUNTER_COUNT * sizeof(uint32_t));
    return CX_OK;
}

static void set_vec4(float out[4], vec3 v, double w)
{
    out[0] = (float)v.x, out[1] = (float)v.y, out[2] = (float)v.z, out[3] = (float)w;
}

/* How far (in pixels) a jittered record's hull must grow so that every pixel with a jittered
 * point in the sweep is shaded. A pixel is shaded when its centre is inside the grown hull,
 * and its points (sweep_jitter) lie anywhere in it, at most 0.71 px from the centre. */
#define JITTER_DILATE_PIXELS 0.75f

static gpu_push make_push(const gpu_renderer *r, const gpu_plan *plan, const double extent[4])
{
    gpu_push p = {0};
    set_vec4(p.plane_normal, plan->n, plan->plane_offset);
    set_vec4(p.plane_u, plan->u, 0.0);
    set_vec4(p.plane_v, plan->v, 0.0);
    for (int k = 0; k < 4; k++)
        p.extent[k] = (float)(extent[k] - plan->anchor_uv[k % 2]);
    for (int c = 0; c < 3; c++)
        p.direct[c] = (float)plan->direct_rgb[c];
    p.vertex_count = (uint32_t)plan->vertex_count;
    p.batch_count = (uint32_t)plan->batch_count;
    p.sweep_count = (uint32_t)plan->sweep_count;
    p.mode = (uint32_t)plan->mode;
    p.blend_k = (uint32_t)plan->blend_k;
    p.width = (uint32_t)r->width;
    p.height = (uint32_t)r->height;
    p.shadow_count = (uint32_t)plan->shadow_count;
    p.dilate = JITTER_DILATE_PIXELS;
    return p;
}

/* ---- one frame: commands -------------------------------------------------------------- */

static void dispatch(const gpu_renderer *r, VkCommandBuffer cmd, VkPipeline pipeline, long n)
{
    if (n <= 0)
        return;
    uint32_t groups = (uint32_t)((n + GPU_WORKGROUP_SIZE - 1) / GPU_WORKGROUP_SIZE);
    uint32_t most = r->ctx->properties.limits.maxComputeWorkGroupCount[0];
    uint32_t x = groups < most ? groups : most, y = (groups + x - 1) / x;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    vkCmdDispatch(cmd, x, y, 1);
}

static void timestamp(const gpu_renderer *r, VkCommandBuffer cmd, VkPipelineStageFlags2 stage,
                      uint32_t query)
{
    if (r->ctx->timestamp_valid_bits)
        vkCmdWriteTimestamp2(cmd, stage, r->targets->queries, query);
}

/* The frame's constants, for every stage: each command buffer needs them anew. */
static void push_constants(const gpu_renderer *r, VkCommandBuffer cmd, const gpu_push *push)
{
    vkCmdPushConstants(cmd, r->pipelines->layout,
                       VK_SHADER_STAGE_COMPUTE_BIT | VK_SHADER_STAGE_VERTEX_BIT |
                           VK_SHADER_STAGE_FRAGMENT_BIT,
                       0, sizeof *push, push);
}

static void record_compute(const gpu_renderer *r, VkCommandBuffer cmd, const gpu_plan *plan,
                           const gpu_push *push)
{
    const gpu_pipelines *p = r->pipelines;
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p->layout, 0, 1, &p->set, 0,
                            NULL);
    push_constants(r, cmd, push);
    /* Later passes read what earlier ones wrote as storage, and some of it as texels. */
    const VkAccessFlags2 reads = VK_ACCESS_2_SHADER_STORAGE_READ_BIT |
                                 VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
    dispatch(r, cmd, p->project, plan->vertex_count);
    vk_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
               VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
               reads | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    dispatch(r, cmd, p->ends, plan->batch_count); /* the black ends that extrapolation spoils */
    vk_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
               VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, reads);
    dispatch(r, cmd, p->sweeps, plan->sweep_count);
    vk_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
               VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
               reads | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    if (plan->sweep_count > 0) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p->compact);
        vkCmdDispatch(cmd, 1, 1, 1);
    }
    /* The host reads the counters after the frame (gpu_frame_stats). */
    vk_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
               VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                   VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT,
               VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | reads | VK_ACCESS_2_HOST_READ_BIT);
}

static void to_attachment(VkCommandBuffer cmd, VkImage image)
{
    vk_image_barrier(cmd, image, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT);
}

/* Renders into the target image, cleared first, or (a later step of a frame, run_steps) kept
 * as the earlier steps left it. */
static void begin_rendering(const gpu_renderer *r, VkCommandBuffer cmd, bool clear)
{
    const gpu_targets *t = r->targets;
    if (clear)
        to_attachment(cmd, t->image);
    else /* the earlier steps' blending is done before this one's reads and writes */
        vk_image_barrier(cmd, t->image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                         VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                         VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                         VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                         VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                             VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT);
    VkRenderingAttachmentInfo colour = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO,
                                        .imageView = t->view,
                                        .imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                        .loadOp = clear ? VK_ATTACHMENT_LOAD_OP_CLEAR
                                                        : VK_ATTACHMENT_LOAD_OP_LOAD,
                                        .storeOp = VK_ATTACHMENT_STORE_OP_STORE};
    VkRect2D area = {{0, 0}, {(uint32_t)r->width, (uint32_t)r->height}};
    VkRenderingInfo info = {.sType = VK_STRUCTURE_TYPE_RENDERING_INFO,
                            .renderArea = area,
                            .layerCount = 1,
                            .colorAttachmentCount = 1,
                            .pColorAttachments = &colour};
    vkCmdBeginRendering(cmd, &info);
    VkViewport viewport = {0, 0, (float)r->width, (float)r->height, 0, 1};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &area);
}

/* The three packed lists (compact.comp), each as long as its counter says: the records shaded
 * at points of the pixel, those whose polygon flips, those shaded per pixel. List l's command
 * k lies at list_offset(plan, l, k) in list_buffer(r, l) and is drawn by list_pipeline. */
#define LIST_COUNT 3

static VkBuffer list_buffer(const gpu_renderer *r, int l)
{
    return r->targets->buffers[l < 2 ? GPU_BINDING_DRAWS : GPU_BINDING_DRAWS_PIXEL].buffer;
}

static VkDeviceSize list_offset(const gpu_plan *plan, int l, long command)
{
    long first = l == 0 ? plan->sweep_count : l == 1 ? 2 * plan->sweep_count : 0;
    return (VkDeviceSize)(first + command) * sizeof(VkDrawIndirectCommand);
}

static VkPipeline list_pipeline(const gpu_renderer *r, const gpu_frame_desc *desc, int l)
{
    const gpu_pipelines *p = r->pipelines;
    return desc->fill_only ? p->fill : l == 0 ? p->caustic : l == 1 ? p->caustic_flip
                                                                    : p->caustic_pixel;
}

/* Begins rendering (cleared, or kept from the step before), with the direct light when
 * cleared. */
static void begin_raster(const gpu_renderer *r, VkCommandBuffer cmd, const gpu_plan *plan,
                         bool clear)
{
    const gpu_pipelines *p = r->pipelines;
    begin_rendering(r, cmd, clear);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p->layout, 0, 1, &p->set, 0,
                            NULL);
    if (clear && plan->direct_irradiance > 0.0) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p->direct);
        vkCmdDraw(cmd, 3, 1, 0, 0);
    }
}

static void record_raster(const gpu_renderer *r, VkCommandBuffer cmd, const gpu_frame_desc *desc,
                          const gpu_plan *plan)
{
    begin_raster(r, cmd, plan, true);
    VkBuffer counters = r->targets->buffers[GPU_BINDING_COUNTERS].buffer;
    for (int l = 0; l < LIST_COUNT && plan->sweep_count > 0; l++) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, list_pipeline(r, desc, l));
        vkCmdDrawIndirectCount(cmd, list_buffer(r, l), list_offset(plan, l, 0), counters,
                               (VkDeviceSize)(GPU_COUNTER_DRAWS + l) * sizeof(uint32_t),
                               (uint32_t)plan->sweep_count, sizeof(VkDrawIndirectCommand));
    }
    vkCmdEndRendering(cmd);
}

static void record_readback(const gpu_renderer *r, VkCommandBuffer cmd)
{
    vk_image_barrier(cmd, r->targets->image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                     VK_ACCESS_2_TRANSFER_READ_BIT);
    VkBufferImageCopy region = {.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                                .imageExtent = {(uint32_t)r->width, (uint32_t)r->height, 1}};
    vkCmdCopyImageToBuffer(cmd, r->targets->image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           r->targets->readback.buffer, 1, &region);
    vk_barrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
               VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
}

/* The plane image stays on the GPU for a later pass to sample (gpu_render_plane). */
static void record_keep(const gpu_renderer *r, VkCommandBuffer cmd)
{
    vk_image_barrier(cmd, r->targets->image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

/* The compute pass between the first two timestamps. */
static void record_frame_start(const gpu_renderer *r, VkCommandBuffer cmd, const gpu_plan *plan,
                               const gpu_push *push)
{
    if (r->ctx->timestamp_valid_bits)
        vkCmdResetQueryPool(cmd, r->targets->queries, 0, QUERY_COUNT);
    timestamp(r, cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, QUERY_START);
    record_compute(r, cmd, plan, push);
    timestamp(r, cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, QUERY_COMPUTED);
}

/* After the raster: the image kept or copied out, between the last two timestamps. */
static void record_frame_end(const gpu_renderer *r, VkCommandBuffer cmd, bool keep)
{
    timestamp(r, cmd, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, QUERY_RASTERISED);
    if (keep)
        record_keep(r, cmd);
    else
        record_readback(r, cmd);
    timestamp(r, cmd, keep ? VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT : VK_PIPELINE_STAGE_2_COPY_BIT,
              QUERY_COPIED);
}

static cx_status run_commands(gpu_renderer *r, const gpu_frame_desc *desc, const gpu_plan *plan,
                              const gpu_push *push, bool keep, cx_diag *d)
{
    VkCommandBuffer cmd;
    if (vk_commands_begin(r->ctx, &cmd, d) != CX_OK)
        return d->status;
    record_frame_start(r, cmd, plan, push);
    record_raster(r, cmd, desc, plan);
    record_frame_end(r, cmd, keep);
    return vk_commands_submit_wait(r->ctx, cmd, d);
}

/* ---- one frame in steps, for a progress bar -------------------------------------------- */

/* Each step's submission takes about this long, once the first few have been timed. */
#define STEP_TARGET_MS 50.0

/* Records at most `most` draw commands into cmd, from command *command of list *list on
 * (counts: each list's command count), and moves that position past them. Returns how many it
 * recorded. */
static long record_step_draws(const gpu_renderer *r, VkCommandBuffer cmd,
                              const gpu_frame_desc *desc, const gpu_plan *plan,
                              const long *counts, int *list, long *command, long most)
{
    long recorded = 0;
    while (*list < LIST_COUNT && recorded < most) {
        long n = counts[*list] - *command;
        n = n < most - recorded ? n : most - recorded;
        if (n > 0) {
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, list_pipeline(r, desc, *list));
            vkCmdDrawIndirect(cmd, list_buffer(r, *list), list_offset(plan, *list, *command),
                              (uint32_t)n, sizeof(VkDrawIndirectCommand));
            *command += n;
            recorded += n;
        }
        if (*command >= counts[*list])
            (*list)++, *command = 0;
    }
    return recorded;
}

/* The same frame as run_commands in several submissions, for desc->progress: the compute
 * pass, whose counters then give each list's command count, and the raster in steps of draw
 * commands sized to take about STEP_TARGET_MS each, in the same order, so the image is the
 * same. Each step costs a round trip, which a fast frame does not need. */
static cx_status run_steps(gpu_renderer *r, const gpu_frame_desc *desc, const gpu_plan *plan,
                           const gpu_push *push, bool keep, cx_diag *d)
{
    VkCommandBuffer cmd;
    if (vk_commands_begin(r->ctx, &cmd, d) != CX_OK)
        return d->status;
    record_frame_start(r, cmd, plan, push);
    if (vk_commands_submit_wait(r->ctx, cmd, d) != CX_OK)
        return d->status;
    const uint32_t *counters = r->targets->buffers[GPU_BINDING_COUNTERS].mapped;
    long counts[LIST_COUNT], total = 0, done = 0, step = 16;
    for (int l = 0; l < LIST_COUNT; l++)
        total += counts[l] = counters[GPU_COUNTER_DRAWS + l] < (uint32_t)plan->sweep_count
                                 ? (long)counters[GPU_COUNTER_DRAWS + l]
                                 : plan->sweep_count; /* as vkCmdDrawIndirectCount's maximum */
    int list = 0;
    long command = 0;
    for (bool first = true;; first = false) {
        if (vk_commands_begin(r->ctx, &cmd, d) != CX_OK)
            return d->status;
        push_constants(r, cmd, push);
        begin_raster(r, cmd, plan, first);
        done += record_step_draws(r, cmd, desc, plan, counts, &list, &command, step);
        vkCmdEndRendering(cmd);
        bool last = list >= LIST_COUNT;
        if (last)
            record_frame_end(r, cmd, keep);
        double t0 = now_ms();
        if (vk_commands_submit_wait(r->ctx, cmd, d) != CX_OK)
            return d->status;
        double took = now_ms() - t0;
        desc->progress(desc->progress_user, total > 0 ? (double)done / (double)total : 1.0);
        if (last)
            return CX_OK;
        /* the next step scaled to the target, at most four times this one, at least half */
        double scale = took > 0.0 ? STEP_TARGET_MS / took : 4.0;
        scale = scale < 0.5 ? 0.5 : scale > 4.0 ? 4.0 : scale;
        step = (long)((double)step * scale);
        step = step > 0 ? step : 1;
    }
}

/* ---- one frame: results --------------------------------------------------------------- */

static cx_status read_timestamps(const gpu_renderer *r, gpu_frame_stats *st, double wall_ms,
                                 cx_diag *d)
{
    uint64_t t[QUERY_COUNT];
    if (!r->ctx->timestamp_valid_bits) {
        st->gpu_ms = wall_ms; /* no timestamps on this queue: submit-to-fence time */
        return CX_OK;
    }
    VkResult res = vkGetQueryPoolResults(r->ctx->device, r->targets->queries, 0, QUERY_COUNT,
                                         sizeof t, t, sizeof t[0],
                                         VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT);
    if (vk_check(res, "vkGetQueryPoolResults", d) != CX_OK)
        return d->status;
    double tick_ms = r->ctx->properties.limits.timestampPeriod * 1e-6;
    st->compute_ms = (double)(t[QUERY_COMPUTED] - t[QUERY_START]) * tick_ms;
    st->raster_ms = (double)(t[QUERY_RASTERISED] - t[QUERY_COMPUTED]) * tick_ms;
    st->gpu_ms = st->compute_ms + st->raster_ms;
    st->readback_ms = (double)(t[QUERY_COPIED] - t[QUERY_RASTERISED]) * tick_ms;
    return CX_OK;
}

/* Copies RGB out (when asked), sums the luminous flux, zeroes non-finite pixels. */
static cx_status read_image(const gpu_renderer *r, gpu_image *out, gpu_frame_stats *st,
                            cx_diag *d)
{
    long pixels = (long)r->width * r->height;
    if (out && (out->width != r->width || out->height != r->height || !out->rgb)) {
        float *rgb = realloc(out->rgb, sizeof(float) * 3 * (size_t)pixels);
        if (!rgb)
            return diag_fail(d, CX_RUNTIME, "out of memory for a %dx%d image", r->width,
                             r->height);
        *out = (gpu_image){r->width, r->height, rgb};
    }
    const float *src = r->targets->readback.mapped;
    double pixel_area = fabs((st->extent[2] - st->extent[0]) * (st->extent[3] - st->extent[1])) /
                        (double)pixels;
    double sum = 0.0;
    for (long k = 0; k < pixels; k++) {
        float c[3] = {src[4 * k], src[4 * k + 1], src[4 * k + 2]};
        if (!isfinite(c[0]) || !isfinite(c[1]) || !isfinite(c[2])) {
            st->nonfinite_pixels++;
            c[0] = c[1] = c[2] = 0.0f;
        }
        sum += 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; /* Rec. 709 luminance */
        if (out)
            memcpy(&out->rgb[3 * k], c, sizeof c);
    }
    st->image_flux = sum * pixel_area;
    return CX_OK;
}

/* Plans, uploads and runs one frame; with keep, the image stays on the GPU and no flux is
 * summed, otherwise it is read back (into out when given). */
static cx_status render(gpu_renderer *r, const gpu_frame_desc *desc, gpu_image *out, bool keep,
                        gpu_frame_stats *stats, cx_diag *d)
{
    gpu_frame_stats st = {0};
    gpu_plan plan;
    double t0 = now_ms();
    cx_status s = gpu_plan_make(desc, &plan, d);
    if (s == CX_OK && desc->has_extent)
        memcpy(st.extent, desc->extent, sizeof st.extent);
    else if (s == CX_OK)
        s = gpu_plan_fit_extent(desc, &plan, r->width, r->height, st.extent, d);
    if (s == CX_OK && !(st.extent[2] != st.extent[0] && st.extent[3] != st.extent[1]))
        s = diag_fail(d, CX_INPUT, "render: the extent %g,%g,%g,%g is empty", st.extent[0],
                      st.extent[1], st.extent[2], st.extent[3]);
    if (s == CX_OK && !keep)
        gpu_plan_extent_flux(desc, &plan, st.extent, &st.extent_flux, &st.partial_flux);
    if (s == CX_OK)
        s = upload(r, desc, &plan, d);
    st.upload_ms = now_ms() - t0;
    gpu_push push = make_push(r, &plan, st.extent);
    double t1 = now_ms();
    if (s == CX_OK)
        s = desc->progress ? run_steps(r, desc, &plan, &push, keep, d)
                           : run_commands(r, desc, &plan, &push, keep, d);
    double t2 = now_ms();
    if (s == CX_OK)
        s = read_timestamps(r, &st, t2 - t1, d);
    if (s == CX_OK) { /* coherent memory, and the fence has been waited for */
        const uint32_t *counters = r->targets->buffers[GPU_BINDING_COUNTERS].mapped;
        st.focus_records = counters[GPU_COUNTER_FOCUS];
        for (int l = GPU_LIST_POINTS; l < GPU_LIST_NONE; l++)
            st.draw_commands += counters[GPU_COUNTER_DRAWS + l];
    }
    if (s == CX_OK && !keep)
        s = read_image(r, out, &st, d);
    st.readback_ms += now_ms() - t2;
    st.draws = plan.sweep_count;
    st.gpu_batches = plan.batch_count;
    st.direct_irradiance = plan.direct_irradiance;
    memcpy(st.direct_rgb, plan.direct_rgb, sizeof st.direct_rgb);
    gpu_plan_free(&plan);
    if (stats)
        *stats = st;
    return s;
}

cx_status gpu_render_frame(gpu_renderer *r, const gpu_frame_desc *desc, gpu_image *out,
                           gpu_frame_stats *stats, cx_diag *d)
{
    return render(r, desc, out, false, stats, d);
}

cx_status gpu_render_plane(gpu_renderer *r, const gpu_frame_desc *desc, gpu_frame_stats *stats,
                           cx_diag *d)
{
    return render(r, desc, NULL, true, stats, d);
}

VkImageView gpu_renderer_plane_view(const gpu_renderer *r)
{
    return r->targets ? r->targets->view : VK_NULL_HANDLE;
}
