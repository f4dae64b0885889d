/* The swapchain and its depth buffer (see vk_swapchain.h). */
#include "gpu/vk_swapchain.h"

#include <stdlib.h>

static VkSurfaceFormatKHR choose_format(const vk_context *ctx)
{
    uint32_t n = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(ctx->physical, ctx->surface, &n, NULL);
    VkSurfaceFormatKHR formats[64];
    n = n < 64 ? n : 64;
    VkSurfaceFormatKHR best = {VK_FORMAT_B8G8R8A8_SRGB, VK_COLOR_SPACE_SRGB_NONLINEAR_KHR};
    if (n == 0 ||
        vkGetPhysicalDeviceSurfaceFormatsKHR(ctx->physical, ctx->surface, &n, formats) < 0)
        return best;
    for (uint32_t k = 0; k < n; k++)
        if ((formats[k].format == VK_FORMAT_B8G8R8A8_SRGB ||
             formats[k].format == VK_FORMAT_R8G8B8A8_SRGB) &&
            formats[k].colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR)
            return formats[k];
    return formats[0];
}

static VkPresentModeKHR choose_present_mode(const vk_context *ctx, bool vsync)
{
    if (vsync)
        return VK_PRESENT_MODE_FIFO_KHR; /* the one mode every surface has */
    uint32_t n = 0;
    VkPresentModeKHR modes[16];
    vkGetPhysicalDeviceSurfacePresentModesKHR(ctx->physical, ctx->surface, &n, NULL);
    n = n < 16 ? n : 16;
    if (vkGetPhysicalDeviceSurfacePresentModesKHR(ctx->physical, ctx->surface, &n, modes) < 0)
        return VK_PRESENT_MODE_FIFO_KHR;
    VkPresentModeKHR best = VK_PRESENT_MODE_FIFO_KHR;
    for (uint32_t k = 0; k < n; k++) {
        if (modes[k] == VK_PRESENT_MODE_MAILBOX_KHR)
            return modes[k];
        if (modes[k] == VK_PRESENT_MODE_IMMEDIATE_KHR)
            best = modes[k];
    }
    return best;
}

static uint32_t clamp_u32(uint32_t v, uint32_t lo, uint32_t hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

static VkExtent2D choose_extent(const VkSurfaceCapabilitiesKHR *caps, const vk_swapchain_desc *desc)
{
    if (caps->currentExtent.width != UINT32_MAX)
        return caps->currentExtent;
    uint32_t w = desc->width > 0 ? (uint32_t)desc->width : 0;
    uint32_t h = desc->height > 0 ? (uint32_t)desc->height : 0;
    return (VkExtent2D){clamp_u32(w, caps->minImageExtent.width, caps->maxImageExtent.width),
                        clamp_u32(h, caps->minImageExtent.height, caps->maxImageExtent.height)};
}

static cx_status create_depth(const vk_context *ctx, vk_swapchain *sc, cx_diag *d)
{
    sc->depth_format = VK_FORMAT_D32_SFLOAT; /* or D24: one of the two is always supported */
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(ctx->physical, sc->depth_format, &props);
    if (!(props.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT))
        sc->depth_format = VK_FORMAT_X8_D24_UNORM_PACK32;
    VkImageCreateInfo info = {.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO,
                              .imageType = VK_IMAGE_TYPE_2D,
                              .format = sc->depth_format,
                              .extent = {sc->extent.width, sc->extent.height, 1},
                              .mipLevels = 1,
                              .arrayLayers = 1,
                              .samples = VK_SAMPLE_COUNT_1_BIT,
                              .tiling = VK_IMAGE_TILING_OPTIMAL,
                              .usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT};
    if (vk_check(vkCreateImage(ctx->device, &info, NULL, &sc->depth), "vkCreateImage", d))
        return d->status;
    vk_set_name(ctx, VK_OBJECT_TYPE_IMAGE, (uint64_t)sc->depth, "view depth");
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx->device, sc->depth, &req);
    int type = vk_memory_type(ctx, req.memoryTypeBits, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    if (type < 0)
        return diag_fail(d, CX_RUNTIME, "no memory type for the depth buffer");
    VkMemoryAllocateInfo alloc = {.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO,
                                  .allocationSize = req.size,
                                  .memoryTypeIndex = (uint32_t)type};
    if (vk_memory_allocate(ctx, &alloc, &sc->depth_memory, d) != CX_OK ||
        vk_check(vkBindImageMemory(ctx->device, sc->depth, sc->depth_memory, 0),
                 "vkBindImageMemory", d) != CX_OK)
        return d->status;
    VkImageViewCreateInfo view = {.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO,
                                  .image = sc->depth,
                                  .viewType = VK_IMAGE_VIEW_TYPE_2D,
                                  .format = sc->depth_format,
                                  .subresourceRange = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1}};
    return vk_check(vkCreateImageView(ctx->device, &view, NULL, &sc->depth_view),
                    "vkCreateImageView", d);
}

static cx_status create_views(const vk_context *ctx, vk_swapchain *sc, cx_diag *d)
{
    uint32_t n = 0;
    if (vk_check(vkGetSwapchainImagesKHR(ctx->device, sc->swapchain, &n, NULL),
                 "vkGetSwapchainImagesKHR", d) != CX_OK)
        return d->status;
    if (n > VK_SWAPCHAIN_MAX_IMAGES)
        return diag_fail(d, CX_RUNTIME, "the swapchain has %u images, more than %d", n,
                         VK_SWAPCHAIN_MAX_IMAGES);
    if (vk_check(vkGetSwapchainImagesKHR(ctx->device, sc->swapchain, &n, sc->images),
                 "vkGetSwapchainImagesKHR", d) != CX_OK)
        return d->status;
    sc->image_count = n;
    for (uint32_t k = 0; k < n; k++) {
        VkImageViewCreateInfo info = {.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO,
                                      .image = sc->images[k],
                                      .viewType = VK_IMAGE_VIEW_TYPE_2D,
                                      .format = sc->format,
                                      .subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1}};
        if (vk_check(vkCreateImageView(ctx->device, &info, NULL, &sc->views[k]),
                     "vkCreateImageView", d) != CX_OK)
            return d->status;
    }
    return CX_OK;
}

static VkSwapchainCreateInfoKHR make_info(const vk_context *ctx, const VkSurfaceCapabilitiesKHR *caps,
                                          vk_swapchain *sc, bool vsync)
{
    VkSurfaceFormatKHR format = choose_format(ctx);
    sc->format = format.format;
    sc->colour_space = format.colorSpace;
    sc->present_mode = choose_present_mode(ctx, vsync);
    sc->can_copy = (caps->supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
    uint32_t count = caps->minImageCount + 1;
    if (caps->maxImageCount > 0 && count > caps->maxImageCount)
        count = caps->maxImageCount;
    VkCompositeAlphaFlagBitsKHR alpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    if (!(caps->supportedCompositeAlpha & alpha))
        alpha = VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR;
    return (VkSwapchainCreateInfoKHR){
        .sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR,
        .surface = ctx->surface,
        .minImageCount = count,
        .imageFormat = format.format,
        .imageColorSpace = format.colorSpace,
        .imageExtent = sc->extent,
        .imageArrayLayers = 1,
        .imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                      (sc->can_copy ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0),
        .imageSharingMode = VK_SHARING_MODE_EXCLUSIVE,
        .preTransform = caps->currentTransform,
        .compositeAlpha = alpha,
        .presentMode = sc->present_mode,
        .clipped = VK_TRUE};
}

/* Everything but the swapchain handle itself, which a rebuild hands on as oldSwapchain. */
static void destroy_images(const vk_context *ctx, vk_swapchain *sc)
{
    for (uint32_t k = 0; k < sc->image_count; k++)
        if (sc->views[k])
            vkDestroyImageView(ctx->device, sc->views[k], NULL);
    if (sc->depth_view)
        vkDestroyImageView(ctx->device, sc->depth_view, NULL);
    if (sc->depth)
        vkDestroyImage(ctx->device, sc->depth, NULL);
    if (sc->depth_memory)
        vkFreeMemory(ctx->device, sc->depth_memory, NULL);
    VkSwapchainKHR keep = sc->swapchain;
    *sc = (vk_swapchain){.swapchain = keep};
}

cx_status vk_swapchain_create(const vk_context *ctx, const vk_swapchain_desc *desc,
                              vk_swapchain *sc, cx_diag *d)
{
    if (!ctx->surface)
        return diag_fail(d, CX_RUNTIME, "no surface to present to");
    vkDeviceWaitIdle(ctx->device);
    destroy_images(ctx, sc);
    VkSurfaceCapabilitiesKHR caps;
    if (vk_check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx->physical, ctx->surface, &caps),
                 "vkGetPhysicalDeviceSurfaceCapabilitiesKHR", d) != CX_OK)
        return d->status;
    sc->extent = choose_extent(&caps, desc);
    if (sc->extent.width == 0 || sc->extent.height == 0)
        return diag_fail(d, CX_INPUT, "the window has no area (minimised)");
    VkSwapchainCreateInfoKHR info = make_info(ctx, &caps, sc, desc->vsync);
    VkSwapchainKHR old = sc->swapchain;
    info.oldSwapchain = old;
    VkResult r = vkCreateSwapchainKHR(ctx->device, &info, NULL, &sc->swapchain);
    if (old)
        vkDestroySwapchainKHR(ctx->device, old, NULL);
    if (r != VK_SUCCESS)
        sc->swapchain = VK_NULL_HANDLE;
    if (vk_check(r, "vkCreateSwapchainKHR", d) != CX_OK)
        return d->status;
    if (create_views(ctx, sc, d) != CX_OK || create_depth(ctx, sc, d) != CX_OK)
        return d->status;
    return CX_OK;
}

void vk_swapchain_destroy(const vk_context *ctx, vk_swapchain *sc)
{
    if (!ctx->device)
        return;
    vkDeviceWaitIdle(ctx->device);
    destroy_images(ctx, sc);
    if (sc->swapchain)
        vkDestroySwapchainKHR(ctx->device, sc->swapchain, NULL);
    *sc = (vk_swapchain){0};
}
