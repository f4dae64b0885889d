/* shaders/sweep_test.comp on the Vulkan device against the double C twin (src/gpu/sweep.c),
 * on the same float-rounded inputs, over the seeded random sweeps of tests/sweep.
 *
 * Float tolerances (the shader works in float): coverage |Δ| <= 5e-5 (1e-4 of its range 1/2)
 * for 99 % of the points, and <= 2e-3 for every point (near-tangent edges give a double root
 * whose float error is ~√ε). Validation is on; any validation message fails the test. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gpu/sweep.h"
#include "gpu/sweep_test_layout.h"
#include "gpu/vk_context.h"
#include "sweep_test.comp.h"
#include "sweep_test_both.comp.h"
#include "tests/check.h"
#include "tests/sweep/sweep_cases.h"

#define CASES_PER_KIND 60
#define POINTS_PER_CASE 24
#define CASE_COUNT (KIND_COUNT * CASES_PER_KIND * POINTS_PER_CASE)

typedef struct sweep_gpu {
    vk_buffer buffers[4];
    VkDescriptorSetLayout set_layout;
    VkPipelineLayout layout;
    VkDescriptorPool pool;
    VkDescriptorSet set;
    VkPipeline pipeline, pipeline_both; /* the latter's four-point form tests both orientations */
} sweep_gpu;

static cx_status make_layouts(const vk_context *ctx, sweep_gpu *g, cx_diag *d)
{
    VkDescriptorSetLayoutBinding b[4];
    for (uint32_t k = 0; k < 4; k++)
        b[k] = (VkDescriptorSetLayoutBinding){k, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                                              VK_SHADER_STAGE_COMPUTE_BIT, NULL};
    VkDescriptorSetLayoutCreateInfo set = {VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO,
                                           NULL, 0, 4, b};
    if (vk_check(vkCreateDescriptorSetLayout(ctx->device, &set, NULL, &g->set_layout),
                 "vkCreateDescriptorSetLayout", d) != CX_OK)
        return d->status;
    VkPushConstantRange push = {VK_SHADER_STAGE_COMPUTE_BIT, 0, SWEEP_TEST_PUSH_CONSTANT_BYTES};
    VkPipelineLayoutCreateInfo layout = {.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO,
                                         .setLayoutCount = 1,
                                         .pSetLayouts = &g->set_layout,
                                         .pushConstantRangeCount = 1,
                                         .pPushConstantRanges = &push};
    if (vk_check(vkCreatePipelineLayout(ctx->device, &layout, NULL, &g->layout),
                 "vkCreatePipelineLayout", d) != CX_OK)
        return d->status;
    VkDescriptorPoolSize size = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 4};
    VkDescriptorPoolCreateInfo pool = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO,
                                       .maxSets = 1,
                                       .poolSizeCount = 1,
                                       .pPoolSizes = &size};
    if (vk_check(vkCreateDescriptorPool(ctx->device, &pool, NULL, &g->pool),
                 "vkCreateDescriptorPool", d) != CX_OK)
        return d->status;
    VkDescriptorSetAllocateInfo alloc = {.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO,
                                         .descriptorPool = g->pool,
                                         .descriptorSetCount = 1,
                                         .pSetLayouts = &g->set_layout};
    return vk_check(vkAllocateDescriptorSets(ctx->device, &alloc, &g->set),
                    "vkAllocateDescriptorSets", d);
}

static cx_status make_pipeline(const vk_context *ctx, sweep_gpu *g, const uint32_t *code,
                               size_t size_bytes, VkPipeline *pipeline, cx_diag *d)
{
    VkShaderModuleCreateInfo info = {.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO,
                                     .codeSize = size_bytes,
                                     .pCode = code};
    VkShaderModule module;
    if (vk_check(vkCreateShaderModule(ctx->device, &info, NULL, &module), "vkCreateShaderModule",
                 d) != CX_OK)
        return d->status;
    VkComputePipelineCreateInfo pipe = {
        .sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO,
        .stage = {.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
                  .stage = VK_SHADER_STAGE_COMPUTE_BIT,
                  .module = module,
                  .pName = "main"},
        .layout = g->layout};
    cx_status s = vk_check(vkCreateComputePipelines(ctx->device, VK_NULL_HANDLE, 1, &pipe, NULL,
                                                    pipeline),
                           "vkCreateComputePipelines", d);
    vkDestroyShaderModule(ctx->device, module, NULL);
    return s;
}

static cx_status make_buffers(const vk_context *ctx, sweep_gpu *g, const VkDeviceSize *sizes,
                              cx_diag *d)
{
    VkDescriptorBufferInfo infos[4];
    VkWriteDescriptorSet writes[4];
    for (uint32_t k = 0; k < 4; k++) {
        vk_buffer_desc desc = {.size_bytes = sizes[k],
                               .usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                               .host_visible = true,
                               .name = "sweep test"};
        if (vk_buffer_create(ctx, &desc, &g->buffers[k], d) != CX_OK)
            return d->status;
        infos[k] = (VkDescriptorBufferInfo){g->buffers[k].buffer, 0, VK_WHOLE_SIZE};
        writes[k] = (VkWriteDescriptorSet){.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET,
                                           .dstSet = g->set,
                                           .dstBinding = k,
                                           .descriptorCount = 1,
                                           .descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                           .pBufferInfo = &infos[k]};
    }
    vkUpdateDescriptorSets(ctx->device, 4, writes, 0, NULL);
    return CX_OK;
}

static void destroy(const vk_context *ctx, sweep_gpu *g)
{
    if (g->pipeline)
        vkDestroyPipeline(ctx->device, g->pipeline, NULL);
    if (g->pipeline_both)
        vkDestroyPipeline(ctx->device, g->pipeline_both, NULL);
    if (g->pool)
        vkDestroyDescriptorPool(ctx->device, g->pool, NULL);
    if (g->layout)
        vkDestroyPipelineLayout(ctx->device, g->layout, NULL);
    if (g->set_layout)
        vkDestroyDescriptorSetLayout(ctx->device, g->set_layout, NULL);
    for (int k = 3; k >= 0; k--)
        vk_buffer_destroy(ctx, &g->buffers[k]);
}

/* Every case's vertices go in float; the double reference sees the same rounded values. */
static int fill_cases(float (*verts)[2], uint32_t (*cases)[4], float (*points)[2],
                      sweep_case *rounded)
{
    int count = 0;
    uint32_t first = 0;
    for (int kind = 0; kind < KIND_COUNT; kind++)
        for (int c = 0; c < CASES_PER_KIND; c++) {
            sweep_case s;
            make_case(&s, (sweep_kind)kind);
            sweep_case r = {.n = s.n};
            for (int i = 0; i < s.n; i++)
                for (int k = 0; k < 2; k++) {
                    verts[first + i][k] = (float)s.a[i][k];
                    verts[first + s.n + i][k] = (float)s.b[i][k];
                    r.a[i][k] = verts[first + i][k];
                    r.b[i][k] = verts[first + s.n + i][k];
                }
            for (int p = 0; p < POINTS_PER_CASE; p++, count++) {
                double x[2];
                pick_point(&s, p, x);
                points[count][0] = (float)x[0], points[count][1] = (float)x[1];
                cases[count][0] = first, cases[count][1] = (uint32_t)s.n;
                cases[count][2] = cases[count][3] = 0;
                rounded[count] = r;
            }
            first += 2u * (uint32_t)s.n;
        }
    return count;
}

static cx_status run(const vk_context *ctx, sweep_gpu *g, VkPipeline pipeline, uint32_t count,
                     uint32_t four, cx_diag *d)
{
    uint32_t push[2] = {count, four};
    VkCommandBuffer cmd;
    if (vk_commands_begin(ctx, &cmd, d) != CX_OK)
        return d->status;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, g->layout, 0, 1, &g->set, 0,
                            NULL);
    vkCmdPushConstants(cmd, g->layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, push);
    vkCmdDispatch(cmd, (count + SWEEP_TEST_WORKGROUP_SIZE - 1) / SWEEP_TEST_WORKGROUP_SIZE, 1, 1);
    vk_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
               VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    return vk_commands_submit_wait(ctx, cmd, d);
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* How far apart two results (split moments) for one point are. */
static double apart(const float a[4], const float b[4])
{
    double most = 0.0;
    for (int c = 0; c < 4; c++)
        most = fmax(most, fabs(a[c] - b[c]));
    return most;
}

static void compare(const char *what, int count, const float (*points)[2],
                    const float (*results)[4], const sweep_case *rounded)
{
    double *err = malloc(sizeof(double) * (size_t)count);
    for (int k = 0; k < count; k++) {
        double x[2] = {points[k][0], points[k][1]}, m[4];
        sweep_coverage_split(x, CONST2(rounded[k].a), CONST2(rounded[k].b), rounded[k].n, m);
        err[k] = 0.0;
        for (int c = 0; c < 4; c++) {
            err[k] = fmax(err[k], fabs(m[c] - results[k][c]));
            CHECK(isfinite(results[k][c]));
        }
    }
    qsort(err, (size_t)count, sizeof err[0], compare_doubles);
    printf("%s on the GPU vs the C twin over %d points: median %.3g, 99%% %.3g, max %.3g\n",
           what, count, err[count / 2], err[(long)(0.99 * (count - 1))], err[count - 1]);
    CHECK(err[(long)(0.99 * (count - 1))] <= 5e-5);
    CHECK(err[count - 1] <= 2e-3);
    free(err);
}

int main(void)
{
    vk_context ctx;
    cx_diag d = {0};
    if (vk_context_create(&(vk_context_desc){.validation = true}, &ctx, &d) != CX_OK) {
        diag_print(&d);
        return 1;
    }
    printf("device: %s\n", ctx.properties.deviceName);
    sweep_gpu g = {0};
    VkDeviceSize sizes[4] = {
        sizeof(float) * 2 * 2 * SWEEP_MAX_VERTICES * KIND_COUNT * CASES_PER_KIND, /* vertices */
        sizeof(uint32_t) * 4 * CASE_COUNT, sizeof(float) * 2 * CASE_COUNT,
        sizeof(float) * 4 * CASE_COUNT};
    sweep_case *rounded = malloc(sizeof *rounded * CASE_COUNT);
    CHECK(rounded != NULL);
    if (rounded && make_layouts(&ctx, &g, &d) == CX_OK &&
        make_pipeline(&ctx, &g, sweep_test_comp_spv, sizeof sweep_test_comp_spv, &g.pipeline,
                      &d) == CX_OK &&
        make_pipeline(&ctx, &g, sweep_test_both_comp_spv, sizeof sweep_test_both_comp_spv,
                      &g.pipeline_both, &d) == CX_OK &&
        make_buffers(&ctx, &g, sizes, &d) == CX_OK) {
        int count = fill_cases(g.buffers[0].mapped, g.buffers[1].mapped, g.buffers[2].mapped,
                               rounded);
        float(*one)[4] = malloc(sizeof *one * (size_t)count);
        CHECK(one != NULL);
        if (one && run(&ctx, &g, g.pipeline, (uint32_t)count, 0, &d) == CX_OK) {
            compare("sweep_coverage_split", count, g.buffers[2].mapped, g.buffers[3].mapped, rounded);
            memcpy(one, g.buffers[3].mapped, sizeof *one * (size_t)count);
        }
        /* The four-point form (the fragment shader's, caustic.frag) against the twin, and
         * against the one-point form. Sweeps that keep their orientation take the same
         * arithmetic, so the same floats but where a compiler fuses differently, or where float
         * rounding turns a degenerate end (a sweep to a point, whose area has a double root
         * at t = 1) the other way for a few 1e-6 of t; those that flip take the general walk. */
        if (one && d.status == CX_OK &&
            run(&ctx, &g, g.pipeline, (uint32_t)count, 1, &d) == CX_OK) {
            const float(*four)[4] = g.buffers[3].mapped;
            compare("sweep_coverage_edges4", count, g.buffers[2].mapped, four, rounded);
            double most[2] = {0.0, 0.0};
            int flipping = 0;
            for (int k = 0; k < count; k++) {
                double coef[3];
                sweep_area_quadratic(CONST2(rounded[k].a), CONST2(rounded[k].b), rounded[k].n,
                                     coef);
                int walk = sweep_orientation(coef) == 0;
                flipping += walk;
                most[walk] = fmax(most[walk], apart(four[k], one[k]));
            }
            printf("four-point vs one-point form: max %.3g where the orientation is kept, %.3g "
                   "at the %d points of flipping sweeps\n",
                   most[0], most[1], flipping);
            CHECK(most[0] <= 3e-5);
            CHECK(most[1] <= 1e-4);
            CHECK(flipping > 0);
        }
        /* The form that tests both orientations (for the sweeps that flip), on every sweep. */
        if (one && d.status == CX_OK &&
            run(&ctx, &g, g.pipeline_both, (uint32_t)count, 1, &d) == CX_OK) {
            const float(*both)[4] = g.buffers[3].mapped;
            compare("sweep_coverage_edges4, both orientations", count, g.buffers[2].mapped, both,
                    rounded);
            double most = 0.0;
            for (int k = 0; k < count; k++)
                most = fmax(most, apart(both[k], one[k]));
            printf("four-point form testing both orientations vs one-point form: max %.3g\n",
                   most);
            CHECK(most <= 3e-5);
        }
        free(one);
    }
    if (d.status != CX_OK) {
        diag_print(&d);
        CHECK(d.status == CX_OK);
    }
    destroy(&ctx, &g);
    free(rounded);
    vk_context_destroy(&ctx);
    CHECK(ctx.message_count == 0);
    return check_finish();
}
