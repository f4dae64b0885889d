/* The renderer's descriptor set, pipeline layout and pipelines. The SPIR-V is embedded at
 * build time (shaders/meson.build). */
#include <pthread.h>
#include <stdint.h>

#include "gpu/gpu_internal.h"

#include "caustic.frag.h"
#include "caustic_flip.frag.h"
#include "caustic_pixel.frag.h"
#include "caustic.vert.h"
#include "direct.frag.h"
#include "direct.vert.h"
#include "fill.frag.h"
#include "project.comp.h"
#include "ends.comp.h"
#include "compact.comp.h"
#include "sweeps.comp.h"

#define ALL_STAGES \
    (VK_SHADER_STAGE_COMPUTE_BIT | VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT)

static cx_status create_set_layout(const vk_context *ctx, gpu_pipelines *p, cx_diag *d)
{
    VkDescriptorSetLayoutBinding bindings[GPU_BINDING_COUNT];
    for (uint32_t k = 0; k < GPU_BUFFER_COUNT; k++)
        bindings[k] = (VkDescriptorSetLayoutBinding){.binding = k,
                                                     .descriptorType =
                                                         VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                                     .descriptorCount = 1,
                                                     .stageFlags = ALL_STAGES};
    for (uint32_t k = GPU_BUFFER_COUNT; k < GPU_BINDING_COUNT; k++)
        bindings[k] = (VkDescriptorSetLayoutBinding){.binding = k,
                                                     .descriptorType =
                                                         VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                                                     .descriptorCount = 1,
                                                     .stageFlags = ALL_STAGES};
    VkDescriptorSetLayoutCreateInfo info = {
        .sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO,
        .bindingCount = GPU_BINDING_COUNT,
        .pBindings = bindings};
    if (vk_check(vkCreateDescriptorSetLayout(ctx->device, &info, NULL, &p->set_layout),
                 "vkCreateDescriptorSetLayout", d) != CX_OK)
        return d->status;
    VkPushConstantRange push = {.stageFlags = ALL_STAGES, .size = sizeof(gpu_push)};
    VkPipelineLayoutCreateInfo layout = {.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO,
                                         .setLayoutCount = 1,
                                         .pSetLayouts = &p->set_layout,
                                         .pushConstantRangeCount = 1,
                                         .pPushConstantRanges = &push};
    return vk_check(vkCreatePipelineLayout(ctx->device, &layout, NULL, &p->layout),
                    "vkCreatePipelineLayout", d);
}

static cx_status create_set(const vk_context *ctx, gpu_pipelines *p, cx_diag *d)
{
    VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, GPU_BUFFER_COUNT},
                                    {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                                     GPU_TEXEL_VIEW_COUNT}};
    VkDescriptorPoolCreateInfo pool = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO,
                                       .maxSets = 1,
                                       .poolSizeCount = 2,
                                       .pPoolSizes = sizes};
    if (vk_check(vkCreateDescriptorPool(ctx->device, &pool, NULL, &p->pool),
                 "vkCreateDescriptorPool", d) != CX_OK)
        return d->status;
    VkDescriptorSetAllocateInfo alloc = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO,
                                         .descriptorPool = p->pool,
                                         .descriptorSetCount = 1,
                                         .pSetLayouts = &p->set_layout};
    return vk_check(vkAllocateDescriptorSets(ctx->device, &alloc, &p->set),
                    "vkAllocateDescriptorSets", d);
}

static cx_status create_compute(const vk_context *ctx, gpu_pipelines *p, const uint32_t *code,
                                size_t size_bytes, const char *name, VkPipeline *pipeline,
                                cx_diag *d)
{
    VkShaderModule module = VK_NULL_HANDLE;
    if (vk_shader_module_create(ctx, (vk_shader_code){code, size_bytes}, name, &module, d) != CX_OK)
        return d->status;
    VkComputePipelineCreateInfo info = {
        .sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO,
        .stage = {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
                  .stage = VK_SHADER_STAGE_COMPUTE_BIT,
                  .module = module,
                  .pName = "main"},
        .layout = p->layout};
    cx_status s = vk_check(vkCreateComputePipelines(ctx->device, VK_NULL_HANDLE, 1, &info, NULL,
                                                    pipeline),
                           "vkCreateComputePipelines", d);
    vkDestroyShaderModule(ctx->device, module, NULL);
    if (s == CX_OK)
        vk_set_name(ctx, VK_OBJECT_TYPE_PIPELINE, (uint64_t)*pipeline, name);
    return s;
}

/* Fixed-function state of every graphics pipeline: no culling (polygons of either
 * orientation), additive blending into the float target, dynamic viewport. The records are
 * triangle fans, one vertex per hull corner; the direct light is one triangle. */
static VkPipeline build_graphics(const vk_context *ctx, const gpu_pipelines *p,
                                 const VkPipelineShaderStageCreateInfo stages[2],
                                 VkPrimitiveTopology topology, VkResult *r)
{
    VkPipelineMultisampleStateCreateInfo multisample = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO,
        .rasterizationSamples = VK_SAMPLE_COUNT_1_BIT};
    VkPipelineVertexInputStateCreateInfo input = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo assembly = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO,
        .topology = topology};
    VkPipelineViewportStateCreateInfo viewport = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO,
        .viewportCount = 1,
        .scissorCount = 1};
    VkPipelineRasterizationStateCreateInfo raster = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO,
        .polygonMode = VK_POLYGON_MODE_FILL,
        .cullMode = VK_CULL_MODE_NONE,
        .lineWidth = 1.0f};
    VkPipelineColorBlendAttachmentState add = {
        .blendEnable = VK_TRUE,
        .srcColorBlendFactor = VK_BLEND_FACTOR_ONE,
        .dstColorBlendFactor = VK_BLEND_FACTOR_ONE,
        .colorBlendOp = VK_BLEND_OP_ADD,
        .srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE,
        .dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE,
        .alphaBlendOp = VK_BLEND_OP_ADD,
        .colorWriteMask = 0xf};
    VkPipelineColorBlendStateCreateInfo blend = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO,
        .attachmentCount = 1,
        .pAttachments = &add};
    VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dynamic = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO,
        .dynamicStateCount = 2,
        .pDynamicStates = dynamic_states};
    VkFormat format = GPU_TARGET_FORMAT;
    VkPipelineRenderingCreateInfo rendering = {
        .sType = VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO,
        .colorAttachmentCount = 1,
        .pColorAttachmentFormats = &format};
    VkGraphicsPipelineCreateInfo info = {.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO,
                                         .pNext = &rendering,
                                         .stageCount = 2,
                                         .pStages = stages,
                                         .pVertexInputState = &input,
                                         .pInputAssemblyState = &assembly,
                                         .pViewportState = &viewport,
                                         .pRasterizationState = &raster,
                                         .pMultisampleState = &multisample,
                                         .pColorBlendState = &blend,
                                         .pDynamicState = &dynamic,
                                         .layout = p->layout};
    VkPipeline pipeline = VK_NULL_HANDLE;
    *r = vkCreateGraphicsPipelines(ctx->device, VK_NULL_HANDLE, 1, &info, NULL, &pipeline);
    return pipeline;
}


/* spec: the fragment stage's specialisation constants, or NULL. */
static cx_status create_graphics(const vk_context *ctx, gpu_pipelines *p, vk_shader_code vert,
                                 vk_shader_code frag, const VkSpecializationInfo *spec,
                                 VkPrimitiveTopology topology, const char *name,
                                 VkPipeline *pipeline, cx_diag *d)
{
    VkShaderModule modules[2];
    VkPipelineShaderStageCreateInfo stages[2];
    if (vk_graphics_stages_create(ctx, vert, frag, name, modules, stages, d) != CX_OK)
        return d->status;
    stages[1].pSpecializationInfo = spec;
    VkResult r;
    *pipeline = build_graphics(ctx, p, stages, topology, &r);
    cx_status s = vk_check(r, "vkCreateGraphicsPipelines", d);
    vk_shader_modules_destroy(ctx, modules, 2);
    if (s == CX_OK)
        vk_set_name(ctx, VK_OBJECT_TYPE_PIPELINE, (uint64_t)*pipeline, name);
    return s;
}

#define CODE(array) VK_SHADER_CODE(array)
#define FAN VK_PRIMITIVE_TOPOLOGY_TRIANGLE_FAN

/* sweeps.comp's pipeline, built on a thread of its own while the calling thread builds the
 * others: on lavapipe it takes about 80 ms of the 120 that all eight take, each built on one
 * core, so on two cores the renderer is ready about 40 ms sooner. */
typedef struct sweeps_build {
    const vk_context *ctx;
    gpu_pipelines *p;
    cx_status status;
    cx_diag d;
} sweeps_build;

static void *build_sweeps(void *arg)
{
    sweeps_build *b = arg;
    b->status = create_compute(b->ctx, b->p, sweeps_comp_spv, sizeof sweeps_comp_spv,
                               "sweeps.comp", &b->p->sweeps, &b->d);
    return NULL;
}

cx_status gpu_pipelines_create(const vk_context *ctx, gpu_pipelines *p, int points_per_pixel,
                               cx_diag *d)
{
    *p = (gpu_pipelines){0};
    uint32_t points = (uint32_t)points_per_pixel;
    VkSpecializationMapEntry entry = {GPU_SPEC_POINTS_PER_PIXEL, 0, sizeof points};
    VkSpecializationInfo spec = {
        .mapEntryCount = 1, .pMapEntries = &entry, .dataSize = sizeof points, .pData = &points};
    if (create_set_layout(ctx, p, d) != CX_OK || create_set(ctx, p, d) != CX_OK) {
        gpu_pipelines_destroy(ctx, p);
        return d->status;
    }
    /* The thread writes p->sweeps only, and the calling thread every other handle. */
    sweeps_build sweeps = {.ctx = ctx, .p = p};
    pthread_t thread;
    bool threaded = pthread_create(&thread, NULL, build_sweeps, &sweeps) == 0;
    cx_status s = CX_OK;
    if (create_compute(ctx, p, project_comp_spv, sizeof project_comp_spv, "project.comp",
                       &p->project, d) != CX_OK ||
        create_compute(ctx, p, ends_comp_spv, sizeof ends_comp_spv, "ends.comp", &p->ends, d) !=
            CX_OK ||
        create_compute(ctx, p, compact_comp_spv, sizeof compact_comp_spv, "compact.comp",
                       &p->compact, d) != CX_OK ||
        create_graphics(ctx, p, CODE(caustic_vert_spv), CODE(caustic_frag_spv), &spec, FAN,
                        "caustic", &p->caustic, d) != CX_OK ||
        create_graphics(ctx, p, CODE(caustic_vert_spv), CODE(caustic_flip_frag_spv), &spec, FAN,
                        "caustic, flipping sweeps", &p->caustic_flip, d) != CX_OK ||
        create_graphics(ctx, p, CODE(caustic_vert_spv), CODE(caustic_pixel_frag_spv), NULL, FAN,
                        "caustic per pixel", &p->caustic_pixel, d) != CX_OK ||
        create_graphics(ctx, p, CODE(caustic_vert_spv), CODE(fill_frag_spv), NULL, FAN, "fill",
                        &p->fill, d) != CX_OK ||
        create_graphics(ctx, p, CODE(direct_vert_spv), CODE(direct_frag_spv), NULL,
                        VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, "direct", &p->direct, d) != CX_OK)
        s = d->status;
    if (threaded)
        pthread_join(thread, NULL);
    else
        build_sweeps(&sweeps);
    if (s == CX_OK && sweeps.status != CX_OK)
        s = diag_fail(d, sweeps.status, "%s", sweeps.d.message);
    if (s != CX_OK)
        gpu_pipelines_destroy(ctx, p);
    return s;
}

void gpu_pipelines_destroy(const vk_context *ctx, gpu_pipelines *p)
{
    if (ctx->device) {
        VkPipeline pipelines[] = {p->direct,  p->fill,   p->caustic_pixel, p->caustic_flip,
                                  p->caustic, p->compact, p->sweeps, p->ends, p->project};
        for (size_t k = 0; k < sizeof pipelines / sizeof pipelines[0]; k++)
            if (pipelines[k])
                vkDestroyPipeline(ctx->device, pipelines[k], NULL);
        if (p->pool)
            vkDestroyDescriptorPool(ctx->device, p->pool, NULL); /* frees the set */
        if (p->layout)
            vkDestroyPipelineLayout(ctx->device, p->layout, NULL);
        if (p->set_layout)
            vkDestroyDescriptorSetLayout(ctx->device, p->set_layout, NULL);
    }
    *p = (gpu_pipelines){0};
}

void gpu_pipelines_bind(const vk_context *ctx, gpu_pipelines *p, const VkBuffer *buffers,
                        const VkBufferView *texel_views)
{
    VkDescriptorBufferInfo infos[GPU_BUFFER_COUNT];
    VkWriteDescriptorSet writes[GPU_BINDING_COUNT];
    for (uint32_t k = 0; k < GPU_BUFFER_COUNT; k++) {
        infos[k] = (VkDescriptorBufferInfo){buffers[k], 0, VK_WHOLE_SIZE};
        writes[k] = (VkWriteDescriptorSet){.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET,
                                           .dstSet = p->set,
                                           .dstBinding = k,
                                           .descriptorCount = 1,
                                           .descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                           .pBufferInfo = &infos[k]};
    }
    for (uint32_t k = GPU_BUFFER_COUNT; k < GPU_BINDING_COUNT; k++)
        writes[k] = (VkWriteDescriptorSet){.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET,
                                           .dstSet = p->set,
                                           .dstBinding = k,
                                           .descriptorCount = 1,
                                           .descriptorType =
                                               VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                                           .pTexelBufferView = &texel_views[k - GPU_BUFFER_COUNT]};
    vkUpdateDescriptorSets(ctx->device, GPU_BINDING_COUNT, writes, 0, NULL);
}
