/* The viewer's Vulkan objects: descriptor set (frame uniforms, plane sampler), pipelines for
 * the plane, the gem, its edges and the overlay, buffers and per-frame synchronisation. */
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "view/view_internal.h"

#include "view_edge.frag.h"
#include "view_gem.frag.h"
#include "view_gem.vert.h"
#include "view_plane.frag.h"
#include "view_plane_direct.frag.h"
#include "view_plane.vert.h"
#include "view_text.frag.h"
#include "view_text.vert.h"

#define QUERY_COUNT 2


#define CODE(array) VK_SHADER_CODE(array)

typedef enum vertex_kind { VERTICES_NONE, VERTICES_MESH, VERTICES_TEXT } vertex_kind;

typedef struct pipeline_desc {
    vk_shader_code vert, frag;
    VkPrimitiveTopology topology;
    VkCullModeFlags cull;
    bool depth_write, blend;
    vertex_kind vertices;
    const char *name;
} pipeline_desc;

static cx_status create_set_layout(const vk_context *ctx, view_gpu *g, cx_diag *d)
{
    VkDescriptorSetLayoutBinding bindings[2] = {
        {.binding = VIEW_BINDING_FRAME,
         .descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
         .descriptorCount = 1,
         .stageFlags = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT},
        {.binding = VIEW_BINDING_PLANE,
         .descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
         .descriptorCount = 1,
         .stageFlags = VK_SHADER_STAGE_FRAGMENT_BIT}};
    VkDescriptorSetLayoutCreateInfo info = {
        .sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO,
        .bindingCount = 2,
        .pBindings = bindings};
    if (vk_check(vkCreateDescriptorSetLayout(ctx->device, &info, NULL, &g->set_layout),
                 "vkCreateDescriptorSetLayout", d) != CX_OK)
        return d->status;
    VkPushConstantRange push = {.stageFlags = VK_SHADER_STAGE_VERTEX_BIT, .size = 2 * sizeof(float)};
    VkPipelineLayoutCreateInfo layout = {.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO,
                                         .setLayoutCount = 1,
                                         .pSetLayouts = &g->set_layout,
                                         .pushConstantRangeCount = 1,
                                         .pPushConstantRanges = &push};
    return vk_check(vkCreatePipelineLayout(ctx->device, &layout, NULL, &g->layout),
                    "vkCreatePipelineLayout", d);
}

static cx_status create_sets(const vk_context *ctx, view_gpu *g, cx_diag *d)
{
    VkDescriptorPoolSize sizes[2] = {
        {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VIEW_FRAMES_IN_FLIGHT},
        {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VIEW_FRAMES_IN_FLIGHT}};
    VkDescriptorPoolCreateInfo pool = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO,
                                       .maxSets = VIEW_FRAMES_IN_FLIGHT,
                                       .poolSizeCount = 2,
                                       .pPoolSizes = sizes};
    if (vk_check(vkCreateDescriptorPool(ctx->device, &pool, NULL, &g->pool),
                 "vkCreateDescriptorPool", d) != CX_OK)
        return d->status;
    for (int k = 0; k < VIEW_FRAMES_IN_FLIGHT; k++) {
        view_slot *s = &g->slots[k];
        VkDescriptorSetAllocateInfo alloc = {
            .sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO,
            .descriptorPool = g->pool,
            .descriptorSetCount = 1,
            .pSetLayouts = &g->set_layout};
        if (vk_check(vkAllocateDescriptorSets(ctx->device, &alloc, &s->set),
                     "vkAllocateDescriptorSets", d) != CX_OK)
            return d->status;
        VkDescriptorBufferInfo frame = {s->frame.buffer, 0, sizeof(view_frame)};
        VkWriteDescriptorSet write = {.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET,
                                      .dstSet = s->set,
                                      .dstBinding = VIEW_BINDING_FRAME,
                                      .descriptorCount = 1,
                                      .descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                                      .pBufferInfo = &frame};
        vkUpdateDescriptorSets(ctx->device, 1, &write, 0, NULL);
    }
    return CX_OK;
}

/* Linear filtering of the float caustic where the device offers it, else nearest. */
static cx_status create_sampler(const vk_context *ctx, view_gpu *g, cx_diag *d)
{
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(ctx->physical, VK_FORMAT_R32G32B32A32_SFLOAT, &props);
    bool linear = props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
    VkFilter filter = linear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
    VkSamplerCreateInfo info = {.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO,
                                .magFilter = filter,
                                .minFilter = filter,
                                .mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST,
                                .addressModeU = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                                .addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                                .addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
                                .maxLod = 0.0f};
    return vk_check(vkCreateSampler(ctx->device, &info, NULL, &g->sampler), "vkCreateSampler", d);
}

static VkPipelineVertexInputStateCreateInfo vertex_input(vertex_kind kind,
                                                         VkVertexInputBindingDescription *binding,
                                                         VkVertexInputAttributeDescription attr[2])
{
    VkPipelineVertexInputStateCreateInfo input = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    if (kind == VERTICES_NONE)
        return input;
    bool mesh = kind == VERTICES_MESH;
    *binding = (VkVertexInputBindingDescription){
        0, mesh ? sizeof(view_vertex) : sizeof(view_text_vertex), VK_VERTEX_INPUT_RATE_VERTEX};
    attr[0] = (VkVertexInputAttributeDescription){
        0, 0, mesh ? VK_FORMAT_R32G32B32_SFLOAT : VK_FORMAT_R32G32_SFLOAT, 0};
    attr[1] = (VkVertexInputAttributeDescription){
        1, 0, mesh ? VK_FORMAT_R32G32B32_SFLOAT : VK_FORMAT_R8G8B8A8_UNORM,
        mesh ? (uint32_t)offsetof(view_vertex, normal) : (uint32_t)offsetof(view_text_vertex, rgba)};
    input.vertexBindingDescriptionCount = 1;
    input.pVertexBindingDescriptions = binding;
    input.vertexAttributeDescriptionCount = 2;
    input.pVertexAttributeDescriptions = attr;
    return input;
}

static VkPipeline build_pipeline(const vk_context *ctx, const view_gpu *g, VkFormat depth,
                                 const pipeline_desc *p,
                                 const VkPipelineShaderStageCreateInfo stages[2], VkResult *r)
{
    VkVertexInputBindingDescription binding;
    VkVertexInputAttributeDescription attr[2];
    VkPipelineVertexInputStateCreateInfo input = vertex_input(p->vertices, &binding, attr);
    VkPipelineInputAssemblyStateCreateInfo assembly = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO,
        .topology = p->topology};
    VkPipelineViewportStateCreateInfo viewport = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO,
        .viewportCount = 1,
        .scissorCount = 1};
    /* The projection flips y, so faces counter-clockwise seen from outside come out
     * clockwise in framebuffer coordinates. */
    VkPipelineRasterizationStateCreateInfo raster = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO,
        .polygonMode = VK_POLYGON_MODE_FILL,
        .cullMode = p->cull,
        .frontFace = VK_FRONT_FACE_CLOCKWISE,
        .lineWidth = 1.0f};
    VkPipelineMultisampleStateCreateInfo multisample = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO,
        .rasterizationSamples = VK_SAMPLE_COUNT_1_BIT};
    bool overlay = p->vertices == VERTICES_TEXT;
    VkPipelineDepthStencilStateCreateInfo depth_state = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO,
        .depthTestEnable = overlay ? VK_FALSE : VK_TRUE,
        .depthWriteEnable = p->depth_write ? VK_TRUE : VK_FALSE,
        .depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL};
    VkPipelineColorBlendAttachmentState blend = {
        .blendEnable = p->blend ? VK_TRUE : VK_FALSE,
        .srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA,
        .dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA,
        .colorBlendOp = VK_BLEND_OP_ADD,
        .srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE,
        .dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA,
        .alphaBlendOp = VK_BLEND_OP_ADD,
        .colorWriteMask = 0xf};
    VkPipelineColorBlendStateCreateInfo blend_state = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO,
        .attachmentCount = 1,
        .pAttachments = &blend};
    /* The plane's depth test is set per frame (view_draw.plane_depth). */
    VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR,
                                       VK_DYNAMIC_STATE_DEPTH_TEST_ENABLE,
                                       VK_DYNAMIC_STATE_DEPTH_WRITE_ENABLE};
    VkPipelineDynamicStateCreateInfo dynamic = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO,
        .dynamicStateCount = p->vertices == VERTICES_NONE ? 4u : 2u,
        .pDynamicStates = dynamic_states};
    VkPipelineRenderingCreateInfo rendering = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO,
        .colorAttachmentCount = 1,
        .pColorAttachmentFormats = &g->colour_format,
        .depthAttachmentFormat = depth};
    VkGraphicsPipelineCreateInfo info = {.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO,
                                         .pNext = &rendering,
                                         .stageCount = 2,
                                         .pStages = stages,
                                         .pVertexInputState = &input,
                                         .pInputAssemblyState = &assembly,
                                         .pViewportState = &viewport,
                                         .pRasterizationState = &raster,
                                         .pMultisampleState = &multisample,
                                         .pDepthStencilState = &depth_state,
                                         .pColorBlendState = &blend_state,
                                         .pDynamicState = &dynamic,
                                         .layout = g->layout};
    VkPipeline pipeline = VK_NULL_HANDLE;
    *r = vkCreateGraphicsPipelines(ctx->device, VK_NULL_HANDLE, 1, &info, NULL, &pipeline);
    return pipeline;
}

static cx_status create_pipeline(const vk_context *ctx, const view_gpu *g, VkFormat depth,
                                 const pipeline_desc *p, VkPipeline *out, cx_diag *d)
{
    VkShaderModule modules[2];
    VkPipelineShaderStageCreateInfo stages[2];
    if (vk_graphics_stages_create(ctx, p->vert, p->frag, p->name, modules, stages, d) != CX_OK)
        return d->status;
    VkResult r;
    *out = build_pipeline(ctx, g, depth, p, stages, &r);
    cx_status s = vk_check(r, "vkCreateGraphicsPipelines", d);
    vk_shader_modules_destroy(ctx, modules, 2);
    if (s == CX_OK)
        vk_set_name(ctx, VK_OBJECT_TYPE_PIPELINE, (uint64_t)*out, p->name);
    return s;
}

static cx_status create_pipelines(const vk_context *ctx, view_gpu *g, VkFormat depth, cx_diag *d)
{
    const VkPrimitiveTopology tris = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    const pipeline_desc descs[] = {
        {CODE(view_plane_vert_spv), CODE(view_plane_frag_spv), tris, VK_CULL_MODE_NONE, true,
         false, VERTICES_NONE, "view plane, caustic"},
        {CODE(view_plane_vert_spv), CODE(view_plane_direct_frag_spv), tris, VK_CULL_MODE_NONE,
         true, false, VERTICES_NONE, "view plane, direct light"},
        {CODE(view_gem_vert_spv), CODE(view_gem_frag_spv), tris, VK_CULL_MODE_FRONT_BIT, false,
         true, VERTICES_MESH, "view gem, back faces"},
        {CODE(view_gem_vert_spv), CODE(view_gem_frag_spv), tris, VK_CULL_MODE_BACK_BIT, false,
         true, VERTICES_MESH, "view gem, front faces"},
        {CODE(view_gem_vert_spv), CODE(view_edge_frag_spv), VK_PRIMITIVE_TOPOLOGY_LINE_LIST,
         VK_CULL_MODE_NONE, false, true, VERTICES_MESH, "view edges"},
        {CODE(view_text_vert_spv), CODE(view_text_frag_spv), tris, VK_CULL_MODE_NONE, false,
         true, VERTICES_TEXT, "view overlay"},
    };
    VkPipeline *outs[] = {&g->plane,     &g->plane_direct, &g->gem_back,
                          &g->gem_front, &g->edges,        &g->overlay};
    for (size_t k = 0; k < sizeof descs / sizeof descs[0]; k++)
        if (create_pipeline(ctx, g, depth, &descs[k], outs[k], d) != CX_OK)
            return d->status;
    return CX_OK;
}

static cx_status create_slot(const vk_context *ctx, view_slot *s, cx_diag *d)
{
    VkCommandBufferAllocateInfo alloc = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
                                         .commandPool = ctx->command_pool,
                                         .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY,
                                         .commandBufferCount = 1};
    VkFenceCreateInfo fence = {.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkSemaphoreCreateInfo sem = {.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    vk_buffer_desc frame = {.size_bytes = sizeof(view_frame),
                            .usage = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                            .host_visible = true,
                            .name = "view frame"};
    vk_buffer_desc text = {.size_bytes = VIEW_TEXT_MAX_VERTICES * sizeof(view_text_vertex),
                           .usage = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                           .host_visible = true,
                           .name = "view overlay"};
    vk_buffer_desc times = {.size_bytes = QUERY_COUNT * sizeof(uint64_t),
                            .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                            .host_visible = true,
                            .name = "view timestamps"};
    if (vk_check(vkAllocateCommandBuffers(ctx->device, &alloc, &s->cmd),
                 "vkAllocateCommandBuffers", d) != CX_OK ||
        vk_check(vkCreateFence(ctx->device, &fence, NULL, &s->fence), "vkCreateFence", d) ||
        vk_check(vkCreateSemaphore(ctx->device, &sem, NULL, &s->acquired), "vkCreateSemaphore",
                 d) ||
        vk_buffer_create(ctx, &frame, &s->frame, d) != CX_OK ||
        vk_buffer_create(ctx, &text, &s->text, d) != CX_OK ||
        vk_buffer_create(ctx, &times, &s->times, d) != CX_OK)
        return d->status;
    return CX_OK;
}

static cx_status create_sync(const vk_context *ctx, view_gpu *g, cx_diag *d)
{
    VkSemaphoreCreateInfo sem = {.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkQueryPoolCreateInfo queries = {.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO,
                                     .queryType = VK_QUERY_TYPE_TIMESTAMP,
                                     .queryCount = QUERY_COUNT * VIEW_FRAMES_IN_FLIGHT};
    if (vk_check(vkCreateQueryPool(ctx->device, &queries, NULL, &g->queries),
                 "vkCreateQueryPool", d) != CX_OK)
        return d->status;
    for (int k = 0; k < VIEW_FRAMES_IN_FLIGHT; k++)
        if (create_slot(ctx, &g->slots[k], d) != CX_OK)
            return d->status;
    for (int k = 0; k < VK_SWAPCHAIN_MAX_IMAGES; k++)
        if (vk_check(vkCreateSemaphore(ctx->device, &sem, NULL, &g->rendered[k]),
                     "vkCreateSemaphore", d) != CX_OK)
            return d->status;
    return CX_OK;
}

/* A CPU device's window system (Mesa's X11 without MIT-SHM) copies the image to the server
 * inside vkQueuePresentKHR, on this thread, and the next acquire waits for the server to
 * take it in. Presenting each frame only when the next one is recorded, just before its
 * submission, lets the next frame render during that wait instead of after it. Elsewhere
 * the present returns at once and deferring it would only add a frame of latency. */
cx_status view_gpu_create(const vk_context *ctx, VkFormat colour, VkFormat depth, view_gpu *g,
                          cx_diag *d)
{
    *g = (view_gpu){.colour_format = colour,
                    .defer_present = ctx->properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU};
    if (create_sync(ctx, g, d) != CX_OK || create_set_layout(ctx, g, d) != CX_OK ||
        create_sets(ctx, g, d) != CX_OK || create_sampler(ctx, g, d) != CX_OK ||
        create_pipelines(ctx, g, depth, d) != CX_OK) {
        view_gpu_destroy(ctx, g);
        return d->status;
    }
    return CX_OK;
}

static void destroy_slot(const vk_context *ctx, view_slot *s)
{
    if (s->acquired)
        vkDestroySemaphore(ctx->device, s->acquired, NULL);
    if (s->fence)
        vkDestroyFence(ctx->device, s->fence, NULL);
    if (s->cmd)
        vkFreeCommandBuffers(ctx->device, ctx->command_pool, 1, &s->cmd);
    vk_buffer_destroy(ctx, &s->times);
    vk_buffer_destroy(ctx, &s->text);
    vk_buffer_destroy(ctx, &s->frame);
}

void view_gpu_destroy(const vk_context *ctx, view_gpu *g)
{
    if (!ctx->device)
        return;
    vkDeviceWaitIdle(ctx->device);
    VkPipeline pipelines[] = {g->overlay,  g->edges, g->gem_front,
                              g->gem_back, g->plane, g->plane_direct};
    for (size_t k = 0; k < sizeof pipelines / sizeof pipelines[0]; k++)
        if (pipelines[k])
            vkDestroyPipeline(ctx->device, pipelines[k], NULL);
    for (int k = 0; k < VK_SWAPCHAIN_MAX_IMAGES; k++)
        if (g->rendered[k])
            vkDestroySemaphore(ctx->device, g->rendered[k], NULL);
    if (g->queries)
        vkDestroyQueryPool(ctx->device, g->queries, NULL);
    for (int k = 0; k < VIEW_FRAMES_IN_FLIGHT; k++)
        destroy_slot(ctx, &g->slots[k]);
    if (g->sampler)
        vkDestroySampler(ctx->device, g->sampler, NULL);
    if (g->pool)
        vkDestroyDescriptorPool(ctx->device, g->pool, NULL);
    if (g->layout)
        vkDestroyPipelineLayout(ctx->device, g->layout, NULL);
    if (g->set_layout)
        vkDestroyDescriptorSetLayout(ctx->device, g->set_layout, NULL);
    vk_buffer_destroy(ctx, &g->screenshot);
    vk_buffer_destroy(ctx, &g->mesh);
    *g = (view_gpu){0};
}

void view_gpu_bind_plane(const vk_context *ctx, view_gpu *g, VkImageView plane)
{
    VkDescriptorImageInfo image = {g->sampler, plane, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    for (int k = 0; k < VIEW_FRAMES_IN_FLIGHT; k++) {
        VkWriteDescriptorSet write = {.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET,
                                      .dstSet = g->slots[k].set,
                                      .dstBinding = VIEW_BINDING_PLANE,
                                      .descriptorCount = 1,
                                      .descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                      .pImageInfo = &image};
        vkUpdateDescriptorSets(ctx->device, 1, &write, 0, NULL);
    }
}

static void set_vertex(view_vertex *v, vec3 p, vec3 n)
{
    *v = (view_vertex){{(float)p.x, (float)p.y, (float)p.z}, {(float)n.x, (float)n.y, (float)n.z}};
}

/* Each face as a fan of triangles, then each face's edges as line segments. */
static void fill_mesh(const scene *s, view_vertex *out, long triangle_vertices)
{
    long t = 0, e = triangle_vertices;
    for (int k = 0; k < s->caster_count; k++) {
        const scene_polyhedron *p = &s->casters[k].poly;
        for (int f = 0; f < p->face_count; f++) {
            const int *idx = &p->face_vertices[p->face_first[f]];
            int n = p->face_vertex_count[f];
            vec3 normal = p->face_planes[f].normal;
            for (int i = 1; i + 1 < n; i++) {
                set_vertex(&out[t++], p->vertices[idx[0]], normal);
                set_vertex(&out[t++], p->vertices[idx[i]], normal);
                set_vertex(&out[t++], p->vertices[idx[i + 1]], normal);
            }
            for (int i = 0; i < n; i++) {
                set_vertex(&out[e++], p->vertices[idx[i]], normal);
                set_vertex(&out[e++], p->vertices[idx[(i + 1) % n]], normal);
            }
        }
    }
}

cx_status view_gpu_mesh(const vk_context *ctx, view_gpu *g, const scene *s, cx_diag *d)
{
    long tris = 0, edges = 0;
    for (int k = 0; k < s->caster_count; k++) {
        const scene_polyhedron *p = &s->casters[k].poly;
        for (int f = 0; f < p->face_count; f++) {
            int n = p->face_vertex_count[f];
            tris += n >= 3 ? 3L * (n - 2) : 0;
            edges += 2L * n;
        }
    }
    VkDeviceSize size = (VkDeviceSize)(tris + edges) * sizeof(view_vertex);
    if (!g->mesh.buffer || g->mesh.size_bytes < size) {
        vk_buffer_destroy(ctx, &g->mesh);
        vk_buffer_desc desc = {.size_bytes = size,
                               .usage = VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                               .host_visible = true,
                               .name = "view gem mesh"};
        if (vk_buffer_create(ctx, &desc, &g->mesh, d) != CX_OK)
            return d->status;
    }
    fill_mesh(s, g->mesh.mapped, tris);
    g->triangle_vertices = tris;
    g->edge_vertices = edges;
    return CX_OK;
}

/* Waits for slot k's frame; its GPU time in ms, 0 without timestamps or frame. The
 * timestamps come from the slot's own copy: vkGetQueryPoolResults may wait for the whole
 * device (lavapipe's does), which would also wait for the frame behind this one. */
static double wait_slot(const vk_context *ctx, view_gpu *g, int k)
{
    view_slot *s = &g->slots[k];
    if (!s->fence_pending)
        return 0.0;
    vkWaitForFences(ctx->device, 1, &s->fence, VK_TRUE, UINT64_MAX);
    vkResetFences(ctx->device, 1, &s->fence);
    s->fence_pending = false;
    if (!s->queries_written || !ctx->timestamp_valid_bits)
        return 0.0;
    const uint64_t *t = s->times.mapped;
    return (double)(t[1] - t[0]) * ctx->properties.limits.timestampPeriod * 1e-6;
}

double view_gpu_wait(const vk_context *ctx, view_gpu *g)
{
    double ms = 0.0;
    for (int k = 1; k <= VIEW_FRAMES_IN_FLIGHT; k++) { /* oldest first, the current slot last */
        double t = wait_slot(ctx, g, (g->slot + k) % VIEW_FRAMES_IN_FLIGHT);
        ms = t > 0.0 ? t : ms;
    }
    return ms;
}

double view_gpu_next(const vk_context *ctx, view_gpu *g)
{
    g->slot = (g->slot + 1) % VIEW_FRAMES_IN_FLIGHT;
    return wait_slot(ctx, g, g->slot);
}
