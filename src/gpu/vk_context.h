/* The Vulkan 1.3 context: instance, physical device, one queue, a command pool, and the
 * small helpers every pass uses (buffers, checked calls, debug names, one-shot submits).
 *
 *     vk_context ctx = {0};
 *     if (vk_context_create(&(vk_context_desc){0}, &ctx, &d) != CX_OK) ...   // headless
 *     vk_buffer b = {0};
 *     vk_buffer_create(&ctx, &(vk_buffer_desc){.size_bytes = n, .usage = ..., .host_visible =
 *                      true, .name = "beams"}, &b, &d);
 *     ...
 *     vk_buffer_destroy(&ctx, &b);
 *     int messages = ctx.message_count;   // validation warnings + errors seen
 *     vk_context_destroy(&ctx);
 *
 * Validation is on when desc.validation is set or the environment has CAUSTICS_VALIDATION=1;
 * every warning and error the layer reports is printed on stderr and counted, and callers turn
 * a non-zero count into a failing exit status. A viewer passes its window-system instance
 * extensions and a surface callback; the queue is then chosen to present to that surface too.
 * Every destroy function accepts a half-built (or zeroed) struct. */
#ifndef CAUSTICS_VK_CONTEXT_H
#define CAUSTICS_VK_CONTEXT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <vulkan/vulkan.h>

#include "common/diag.h"

typedef struct vk_context_desc {
    bool validation;          /* also on when CAUSTICS_VALIDATION=1 */
    bool has_device_index;    /* false: the first discrete GPU, else device 0 */
    int device_index;         /* index into vkEnumeratePhysicalDevices' list */
    const char *const *instance_extensions; /* e.g. the window system's surface extensions */
    uint32_t instance_extension_count;
    /* Optional: creates the presentation surface once the instance exists. */
    VkResult (*create_surface)(VkInstance instance, void *user, VkSurfaceKHR *surface);
    void *surface_user;
} vk_context_desc;

typedef struct vk_context {
    VkInstance instance;
    VkDebugUtilsMessengerEXT messenger;
    VkSurfaceKHR surface;               /* VK_NULL_HANDLE when headless */
    VkPhysicalDevice physical;
    VkPhysicalDeviceProperties properties;
    VkPhysicalDeviceMemoryProperties memory;
    VkDevice device;
    uint32_t queue_family;
    VkQueue queue;
    VkCommandPool command_pool;
    bool validation;
    bool debug_utils;                   /* VK_EXT_debug_utils is enabled: names, messenger */
    uint32_t timestamp_valid_bits;      /* 0: the queue has no timestamps */
    int message_count;                  /* validation warnings + errors */
    VkDeviceSize allocation_limit;      /* 0: none; else no allocation above it (tests) */
    PFN_vkSetDebugUtilsObjectNameEXT set_object_name;
} vk_context;

cx_status vk_context_create(const vk_context_desc *desc, vk_context *ctx, cx_diag *d);
void vk_context_destroy(vk_context *ctx);

/* "VK_ERROR_DEVICE_LOST" and so on; "VkResult(n)" for values it does not know. */
const char *vk_result_name(VkResult r);
/* CX_OK on VK_SUCCESS; otherwise fills d with "<call> failed: <VkResult name>". */
cx_status vk_check(VkResult r, const char *call, cx_diag *d);
/* Gives an object a name in validation messages and debuggers (no-op without debug utils). */
void vk_set_name(const vk_context *ctx, VkObjectType type, uint64_t handle, const char *name);

/* SPIR-V embedded in the program; VK_SHADER_CODE(array) of a uint32_t array. */
typedef struct vk_shader_code {
    const uint32_t *code;
    size_t size_bytes;
} vk_shader_code;
#define VK_SHADER_CODE(array) ((vk_shader_code){array, sizeof array})

cx_status vk_shader_module_create(const vk_context *ctx, vk_shader_code code, const char *name,
                                  VkShaderModule *module, cx_diag *d);
/* The vertex and fragment modules of a graphics pipeline and their stage infos (entry point
 * main). The modules are the caller's to destroy (vk_shader_modules_destroy) once the pipeline
 * exists; on failure nothing is left. */
cx_status vk_graphics_stages_create(const vk_context *ctx, vk_shader_code vert,
                                    vk_shader_code frag, const char *name,
                                    VkShaderModule modules[2],
                                    VkPipelineShaderStageCreateInfo stages[2], cx_diag *d);
void vk_shader_modules_destroy(const vk_context *ctx, VkShaderModule *modules, int count);

/* A buffer with its own memory. Host-visible buffers are coherent and stay mapped. */
typedef struct vk_buffer_desc {
    VkDeviceSize size_bytes;   /* 0 is rounded up to a minimal buffer */
    VkBufferUsageFlags usage;
    bool host_visible;
    const char *name;
} vk_buffer_desc;

typedef struct vk_buffer {
    VkBuffer buffer;
    VkDeviceMemory memory;
    VkDeviceSize size_bytes;
    void *mapped;              /* host-visible buffers only */
} vk_buffer;

cx_status vk_buffer_create(const vk_context *ctx, const vk_buffer_desc *desc, vk_buffer *b,
                           cx_diag *d);
void vk_buffer_destroy(const vk_context *ctx, vk_buffer *b);

/* vkAllocateMemory, checked. Tests make it fail: with the environment variable
 * CAUSTICS_GPU_ALLOCATION_LIMIT=BYTES, every allocation larger than BYTES fails as the device
 * would when out of memory, so the out-of-memory paths (exit 1, one line, nothing leaked) are
 * exercised on any device. */
cx_status vk_memory_allocate(const vk_context *ctx, const VkMemoryAllocateInfo *info,
                             VkDeviceMemory *memory, cx_diag *d);

/* A memory type index with all of `required` among those allowed by type_bits, preferring
 * one that also has `preferred`; -1 when none fits. */
int vk_memory_type(const vk_context *ctx, uint32_t type_bits, VkMemoryPropertyFlags required,
                   VkMemoryPropertyFlags preferred);

/* One primary command buffer from the context's pool, begun for one submission. */
cx_status vk_commands_begin(const vk_context *ctx, VkCommandBuffer *cmd, cx_diag *d);
/* Ends, submits and waits for it, then frees it (also on failure). */
cx_status vk_commands_submit_wait(const vk_context *ctx, VkCommandBuffer cmd, cx_diag *d);

/* A sync2 global memory barrier between two stage/access pairs. */
void vk_barrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);
/* A sync2 layout transition of a whole single-mip colour image. */
void vk_image_barrier(VkCommandBuffer cmd, VkImage image, VkImageLayout old_layout,
                      VkImageLayout new_layout, VkPipelineStageFlags2 src_stage,
                      VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                      VkAccessFlags2 dst_access);
/* The same for the given aspect (a depth image: VK_IMAGE_ASPECT_DEPTH_BIT). */
void vk_image_barrier_aspect(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                             VkImageLayout old_layout, VkImageLayout new_layout,
                             VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                             VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);

#endif
