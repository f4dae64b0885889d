/* One view frame: acquire, record plane, gem, edges and overlay, submit, present (at once,
 * or just before the next frame's submission); and the screenshot copy of the presented
 * image. */
#include <stdlib.h>
#include <string.h>

#include "view/view_internal.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-prototypes"
#pragma GCC diagnostic ignored "-Wsign-compare"
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

/* The depth image is cleared each frame: its old contents need not be kept. */
static void depth_barrier(VkCommandBuffer cmd, VkImage image)
{
    vk_image_barrier_aspect(cmd, image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                            VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                            VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                            VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                            VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT |
                                VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                            VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
}

static void begin_rendering(VkCommandBuffer cmd, const vk_swapchain *sc, uint32_t index)
{
    vk_image_barrier(cmd, sc->images[index], VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, 0,
                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT);
    depth_barrier(cmd, sc->depth);
    VkRenderingAttachmentInfo colour = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO,
                                        .imageView = sc->views[index],
                                        .imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                        .loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR,
                                        .storeOp = VK_ATTACHMENT_STORE_OP_STORE,
                                        .clearValue.color = {{0.012f, 0.014f, 0.018f, 1.0f}}};
    VkRenderingAttachmentInfo depth = {.sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO,
                                       .imageView = sc->depth_view,
                                       .imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                       .loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR,
                                       .storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE,
                                       .clearValue.depthStencil = {1.0f, 0}};
    VkRect2D area = {{0, 0}, sc->extent};
    VkRenderingInfo info = {.sType = VK_STRUCTURE_TYPE_RENDERING_INFO,
                            .renderArea = area,
                            .layerCount = 1,
                            .colorAttachmentCount = 1,
                            .pColorAttachments = &colour,
                            .pDepthAttachment = &depth};
    vkCmdBeginRendering(cmd, &info);
    VkViewport viewport = {0, 0, (float)sc->extent.width, (float)sc->extent.height, 0, 1};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &area);
}

static void record_scene(VkCommandBuffer cmd, const view_gpu *g, const vk_swapchain *sc,
                         const view_draw *desc)
{
    const view_slot *slot = &g->slots[g->slot];
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, g->layout, 0, 1, &slot->set,
                            0, NULL);
    /* The plane's 3 × 3 cells (view_plane.vert): the eight around the extent, then the
     * extent with the caustic, or with the direct light alone before there is one. */
    bool caustic = desc->frame->quad[3] > 0.5f;
    VkPipeline plane[2] = {g->plane_direct, caustic ? g->plane : g->plane_direct};
    for (int k = 0; k < 2; k++) {
        if (k == 0 || caustic)
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, plane[k]);
        vkCmdSetDepthTestEnable(cmd, desc->plane_depth ? VK_TRUE : VK_FALSE);
        vkCmdSetDepthWriteEnable(cmd, desc->plane_depth ? VK_TRUE : VK_FALSE);
        if (k == 0) {
            vkCmdDraw(cmd, 24, 1, 0, 0);
            vkCmdDraw(cmd, 24, 1, 30, 0);
        } else {
            vkCmdDraw(cmd, 6, 1, 24, 0);
        }
    }
    VkDeviceSize offset = 0;
    if (desc->gem && g->mesh.buffer && g->triangle_vertices > 0) {
        vkCmdBindVertexBuffers(cmd, 0, 1, &g->mesh.buffer, &offset);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, g->gem_back);
        vkCmdDraw(cmd, (uint32_t)g->triangle_vertices, 1, 0, 0);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, g->gem_front);
        vkCmdDraw(cmd, (uint32_t)g->triangle_vertices, 1, 0, 0);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, g->edges);
        vkCmdDraw(cmd, (uint32_t)g->edge_vertices, 1, (uint32_t)g->triangle_vertices, 0);
    }
    if (slot->text_vertices > 0) {
        float size[2] = {(float)sc->extent.width, (float)sc->extent.height};
        vkCmdBindVertexBuffers(cmd, 0, 1, &slot->text.buffer, &offset);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, g->overlay);
        vkCmdPushConstants(cmd, g->layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof size, size);
        vkCmdDraw(cmd, (uint32_t)slot->text_vertices, 1, 0, 0);
    }
}

static cx_status ensure_screenshot_buffer(const vk_context *ctx, view_gpu *g,
                                          const vk_swapchain *sc, cx_diag *d)
{
    VkDeviceSize size = (VkDeviceSize)sc->extent.width * sc->extent.height * 4;
    if (g->screenshot.buffer && g->screenshot.size_bytes >= size)
        return CX_OK;
    vk_buffer_destroy(ctx, &g->screenshot);
    vk_buffer_desc desc = {.size_bytes = size,
                           .usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                           .host_visible = true,
                           .name = "view screenshot"};
    return vk_buffer_create(ctx, &desc, &g->screenshot, d);
}

/* The presented image, copied out on its way to the present layout. */
static void record_finish(VkCommandBuffer cmd, const view_gpu *g, const vk_swapchain *sc,
                          uint32_t index, bool copy)
{
    VkImage image = sc->images[index];
    if (copy) {
        vk_image_barrier(cmd, image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                         VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                         VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                         VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                         VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferImageCopy region = {.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                                    .imageExtent = {sc->extent.width, sc->extent.height, 1}};
        vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               g->screenshot.buffer, 1, &region);
        vk_barrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
        vk_image_barrier(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                         VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_PIPELINE_STAGE_2_COPY_BIT, 0,
                         VK_PIPELINE_STAGE_2_NONE, 0);
        return;
    }
    vk_image_barrier(cmd, image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_NONE, 0);
}

static cx_status record(const vk_context *ctx, view_gpu *g, const vk_swapchain *sc,
                        const view_draw *desc, uint32_t index, bool copy, cx_diag *d)
{
    view_slot *slot = &g->slots[g->slot];
    VkCommandBuffer cmd = slot->cmd;
    uint32_t query = 2u * (uint32_t)g->slot;
    VkCommandBufferBeginInfo begin = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                      .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
    if (vk_check(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer", d) != CX_OK ||
        vk_check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer", d) != CX_OK)
        return d->status;
    slot->queries_written = ctx->timestamp_valid_bits != 0;
    if (slot->queries_written) {
        vkCmdResetQueryPool(cmd, g->queries, query, 2);
        vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, g->queries, query);
    }
    begin_rendering(cmd, sc, index);
    record_scene(cmd, g, sc, desc);
    vkCmdEndRendering(cmd);
    if (slot->queries_written)
        vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, g->queries,
                             query + 1);
    record_finish(cmd, g, sc, index, copy);
    if (slot->queries_written) {
        vkCmdCopyQueryPoolResults(cmd, g->queries, query, 2, slot->times.buffer, 0,
                                  sizeof(uint64_t), VK_QUERY_RESULT_64_BIT |
                                  VK_QUERY_RESULT_WAIT_BIT);
        vk_barrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    }
    return vk_check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer", d);
}

static cx_status submit(const vk_context *ctx, view_gpu *g, uint32_t index, cx_diag *d)
{
    view_slot *slot = &g->slots[g->slot];
    VkSemaphoreSubmitInfo wait = {.sType = VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO,
                                  .semaphore = slot->acquired,
                                  .stageMask = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT};
    VkSemaphoreSubmitInfo signal = {.sType = VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO,
                                    .semaphore = g->rendered[index],
                                    .stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT};
    VkCommandBufferSubmitInfo cmd = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO,
                                     .commandBuffer = slot->cmd};
    VkSubmitInfo2 info = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO_2,
                          .waitSemaphoreInfoCount = 1,
                          .pWaitSemaphoreInfos = &wait,
                          .commandBufferInfoCount = 1,
                          .pCommandBufferInfos = &cmd,
                          .signalSemaphoreInfoCount = 1,
                          .pSignalSemaphoreInfos = &signal};
    if (vk_check(vkQueueSubmit2(ctx->queue, 1, &info, slot->fence), "vkQueueSubmit2", d) !=
        CX_OK)
        return d->status;
    slot->fence_pending = true;
    return CX_OK;
}

static VkResult present_image(const vk_context *ctx, const view_gpu *g, const vk_swapchain *sc,
                              uint32_t index)
{
    VkPresentInfoKHR info = {.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR,
                             .waitSemaphoreCount = 1,
                             .pWaitSemaphores = &g->rendered[index],
                             .swapchainCount = 1,
                             .pSwapchains = &sc->swapchain,
                             .pImageIndices = &index};
    return vkQueuePresentKHR(ctx->queue, &info);
}

void view_gpu_present(const vk_context *ctx, view_gpu *g, const vk_swapchain *sc,
                      VkResult *present)
{
    *present = VK_SUCCESS;
    if (!g->present_pending)
        return;
    g->present_pending = false;
    *present = present_image(ctx, g, sc, g->pending_image);
}

cx_status view_draw_frame(const vk_context *ctx, view_gpu *g, const vk_swapchain *sc,
                          const view_draw *desc, VkResult *present, cx_diag *d)
{
    *present = VK_SUCCESS;
    uint32_t index = 0;
    VkResult r = vkAcquireNextImageKHR(ctx->device, sc->swapchain, UINT64_MAX,
                                       g->slots[g->slot].acquired, VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
        *present = r;
        return CX_OK;
    }
    if (r != VK_SUBOPTIMAL_KHR && vk_check(r, "vkAcquireNextImageKHR", d) != CX_OK)
        return d->status;
    bool copy = desc->screenshot && sc->can_copy;
    if (!copy && desc->screenshot)
        return diag_fail(d, CX_RUNTIME, "the surface does not allow reading its images back");
    if (copy && ensure_screenshot_buffer(ctx, g, sc, d) != CX_OK)
        return d->status;
    memcpy(g->slots[g->slot].frame.mapped, desc->frame, sizeof *desc->frame);
    if (record(ctx, g, sc, desc, index, copy, d) != CX_OK)
        return d->status;
    /* Deferred, the frame before this one goes out before this one is submitted: a CPU
     * device's present waits for everything submitted before it, so presenting after the
     * submission would wait for this frame too. This frame then renders while the window
     * system digests the copy (the next acquire waits for that). */
    VkResult p = VK_SUCCESS;
    if (g->defer_present)
        view_gpu_present(ctx, g, sc, &p);
    if (submit(ctx, g, index, d) != CX_OK)
        return d->status;
    if (!g->defer_present)
        p = present_image(ctx, g, sc, index);
    g->present_pending = g->defer_present;
    g->pending_image = index;
    if (p == VK_ERROR_OUT_OF_DATE_KHR || p == VK_SUBOPTIMAL_KHR || r == VK_SUBOPTIMAL_KHR) {
        *present = p == VK_SUCCESS ? r : p;
        return CX_OK;
    }
    return vk_check(p, "vkQueuePresentKHR", d);
}

cx_status view_write_screenshot(const view_gpu *g, const vk_swapchain *sc, const char *path,
                                cx_diag *d)
{
    int w = (int)sc->extent.width, h = (int)sc->extent.height;
    if (!g->screenshot.mapped)
        return diag_fail(d, CX_RUNTIME, "%s: no frame was copied for the screenshot", path);
    unsigned char *rgb = malloc((size_t)w * (size_t)h * 3);
    if (!rgb)
        return diag_fail(d, CX_RUNTIME, "out of memory for a %dx%d screenshot", w, h);
    const unsigned char *src = g->screenshot.mapped;
    bool bgr = sc->format == VK_FORMAT_B8G8R8A8_SRGB || sc->format == VK_FORMAT_B8G8R8A8_UNORM;
    for (long k = 0; k < (long)w * h; k++)
        for (int c = 0; c < 3; c++)
            rgb[3 * k + c] = src[4 * k + (bgr ? 2 - c : c)];
    int ok = stbi_write_png(path, w, h, 3, rgb, w * 3);
    free(rgb);
    return ok ? CX_OK : diag_fail(d, CX_RUNTIME, "%s: cannot write the PNG", path);
}
