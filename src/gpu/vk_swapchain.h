/* A presentation swapchain for the context's surface, with a depth buffer of the same size.
 *
 *     vk_swapchain sc = {0};
 *     vk_swapchain_create(&ctx, &(vk_swapchain_desc){.width = w, .height = h, .vsync = true},
 *                         &sc, &d);
 *     ... acquire sc.swapchain's image k, render into sc.views[k] (+ sc.depth_view), present ...
 *     // window resized, or VK_ERROR_OUT_OF_DATE_KHR / VK_SUBOPTIMAL_KHR:
 *     vk_swapchain_create(&ctx, &desc, &sc, &d);   // waits for the device, rebuilds in place
 *     vk_swapchain_destroy(&ctx, &sc);
 *
 * The size is the surface's current extent when the surface fixes one, else desc's size
 * clamped to the surface's limits. A zero-sized surface (a minimised window) cannot have a
 * swapchain: create then fails with CX_INPUT and the caller waits for a non-zero size.
 * vsync picks FIFO (always present); without it MAILBOX, else IMMEDIATE, else FIFO. The
 * colour format is an sRGB one (B8G8R8A8 or R8G8B8A8) when the surface offers it, so shaders
 * write linear colour. Images also allow transfer reads where the surface permits
 * (can_copy), for screenshots. */
#ifndef CAUSTICS_VK_SWAPCHAIN_H
#define CAUSTICS_VK_SWAPCHAIN_H

#include <stdbool.h>
#include <stdint.h>

#include "gpu/vk_context.h"

#define VK_SWAPCHAIN_MAX_IMAGES 8

typedef struct vk_swapchain_desc {
    int width, height; /* the window's framebuffer size in pixels */
    bool vsync;
} vk_swapchain_desc;

typedef struct vk_swapchain {
    VkSwapchainKHR swapchain;
    VkFormat format;
    VkColorSpaceKHR colour_space;
    VkPresentModeKHR present_mode;
    VkExtent2D extent;
    uint32_t image_count;
    VkImage images[VK_SWAPCHAIN_MAX_IMAGES];
    VkImageView views[VK_SWAPCHAIN_MAX_IMAGES];
    bool can_copy; /* images have VK_IMAGE_USAGE_TRANSFER_SRC_BIT */
    VkFormat depth_format;
    VkImage depth;
    VkDeviceMemory depth_memory;
    VkImageView depth_view;
} vk_swapchain;

/* Creates the swapchain, or rebuilds an existing one (after vkDeviceWaitIdle). */
cx_status vk_swapchain_create(const vk_context *ctx, const vk_swapchain_desc *desc,
                              vk_swapchain *sc, cx_diag *d);
void vk_swapchain_destroy(const vk_context *ctx, vk_swapchain *sc);

#endif
