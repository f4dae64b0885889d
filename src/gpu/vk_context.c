#include "gpu/vk_context.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define VK_VALIDATION_LAYER "VK_LAYER_KHRONOS_validation"
#define VK_NO_DEVICE_HINT "install mesa-vulkan-drivers for the lavapipe CPU device"

const char *vk_result_name(VkResult r)
{
    switch (r) {
#define VK_NAME(x) \
    case x:        \
        return #x
        VK_NAME(VK_SUCCESS);
        VK_NAME(VK_NOT_READY);
        VK_NAME(VK_TIMEOUT);
        VK_NAME(VK_EVENT_SET);
        VK_NAME(VK_EVENT_RESET);
        VK_NAME(VK_INCOMPLETE);
        VK_NAME(VK_ERROR_OUT_OF_HOST_MEMORY);
        VK_NAME(VK_ERROR_OUT_OF_DEVICE_MEMORY);
        VK_NAME(VK_ERROR_INITIALIZATION_FAILED);
        VK_NAME(VK_ERROR_DEVICE_LOST);
        VK_NAME(VK_ERROR_MEMORY_MAP_FAILED);
        VK_NAME(VK_ERROR_LAYER_NOT_PRESENT);
        VK_NAME(VK_ERROR_EXTENSION_NOT_PRESENT);
        VK_NAME(VK_ERROR_FEATURE_NOT_PRESENT);
        VK_NAME(VK_ERROR_INCOMPATIBLE_DRIVER);
        VK_NAME(VK_ERROR_TOO_MANY_OBJECTS);
        VK_NAME(VK_ERROR_FORMAT_NOT_SUPPORTED);
        VK_NAME(VK_ERROR_FRAGMENTED_POOL);
        VK_NAME(VK_ERROR_UNKNOWN);
        VK_NAME(VK_ERROR_OUT_OF_POOL_MEMORY);
        VK_NAME(VK_ERROR_INVALID_EXTERNAL_HANDLE);
        VK_NAME(VK_ERROR_FRAGMENTATION);
        VK_NAME(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS);
        VK_NAME(VK_PIPELINE_COMPILE_REQUIRED);
        VK_NAME(VK_ERROR_SURFACE_LOST_KHR);
        VK_NAME(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR);
        VK_NAME(VK_SUBOPTIMAL_KHR);
        VK_NAME(VK_ERROR_OUT_OF_DATE_KHR);
        VK_NAME(VK_ERROR_VALIDATION_FAILED_EXT);
#undef VK_NAME
    default:
        break;
    }
    static _Thread_local char unknown[32];
    snprintf(unknown, sizeof unknown, "VkResult(%d)", (int)r);
    return unknown;
}

cx_status vk_check(VkResult r, const char *call, cx_diag *d)
{
    if (r == VK_SUCCESS)
        return CX_OK;
    return diag_fail(d, CX_RUNTIME, "%s failed: %s", call, vk_result_name(r));
}

void vk_set_name(const vk_context *ctx, VkObjectType type, uint64_t handle, const char *name)
{
    if (!ctx->set_object_name || handle == 0 || name == NULL)
        return;
    VkDebugUtilsObjectNameInfoEXT info = {
        .sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT,
        .objectType = type,
        .objectHandle = handle,
        .pObjectName = name,
    };
    ctx->set_object_name(ctx->device, &info);
}

/* ---- instance ------------------------------------------------------------------------- */

static VKAPI_ATTR VkBool32 VKAPI_CALL on_debug_message(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
    const VkDebugUtilsMessengerCallbackDataEXT *data, void *user)
{
    vk_context *ctx = user;
    const char *level = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error"
                                                                                 : "warning";
    ctx->message_count++;
    fprintf(stderr, "caustics: vulkan %s: %s\n", level,
            data && data->pMessage ? data->pMessage : "(no message)");
    return VK_FALSE;
}

static VkDebugUtilsMessengerCreateInfoEXT messenger_info(vk_context *ctx)
{
    return (VkDebugUtilsMessengerCreateInfoEXT){
        .sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT,
        .messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                           VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT,
        .messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT,
        .pfnUserCallback = on_debug_message,
        .pUserData = ctx,
    };
}

static bool has_layer(const char *name)
{
    uint32_t count = 0;
    if (vkEnumerateInstanceLayerProperties(&count, NULL) != VK_SUCCESS || count == 0)
        return false;
    VkLayerProperties *layers = calloc(count, sizeof *layers);
    bool found = false;
    if (layers && vkEnumerateInstanceLayerProperties(&count, layers) == VK_SUCCESS)
        for (uint32_t k = 0; k < count && !found; k++)
            found = strcmp(layers[k].layerName, name) == 0;
    free(layers);
    return found;
}

/* Whether layer `layer` provides instance extension `name`. */
static bool layer_has_extension(const char *layer, const char *name)
{
    uint32_t count = 0;
    if (vkEnumerateInstanceExtensionProperties(layer, &count, NULL) != VK_SUCCESS || count == 0)
        return false;
    VkExtensionProperties *ext = calloc(count, sizeof *ext);
    bool found = false;
    if (ext && vkEnumerateInstanceExtensionProperties(layer, &count, ext) == VK_SUCCESS)
        for (uint32_t k = 0; k < count && !found; k++)
            found = strcmp(ext[k].extensionName, name) == 0;
    free(ext);
    return found;
}

static bool validation_wanted(const vk_context_desc *desc)
{
    const char *env = getenv("CAUSTICS_VALIDATION");
    return desc->validation || (env && strcmp(env, "1") == 0);
}

cx_status vk_shader_module_create(const vk_context *ctx, vk_shader_code code, const char *name,
                                  VkShaderModule *module, cx_diag *d)
{
    VkShaderModuleCreateInfo info = {.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO,
                                     .codeSize = code.size_bytes,
                                     .pCode = code.code};
    if (vk_check(vkCreateShaderModule(ctx->device, &info, NULL, module), "vkCreateShaderModule",
                 d) != CX_OK)
        return d->status;
    vk_set_name(ctx, VK_OBJECT_TYPE_SHADER_MODULE, (uint64_t)*module, name);
    return CX_OK;
}

cx_status vk_graphics_stages_create(const vk_context *ctx, vk_shader_code vert,
                                    vk_shader_code frag, const char *name,
                                    VkShaderModule modules[2],
                                    VkPipelineShaderStageCreateInfo stages[2], cx_diag *d)
{
    modules[0] = modules[1] = VK_NULL_HANDLE;
    if (vk_shader_module_create(ctx, vert, name, &modules[0], d) != CX_OK ||
        vk_shader_module_create(ctx, frag, name, &modules[1], d) != CX_OK) {
        vk_shader_modules_destroy(ctx, modules, 2);
        return d->status;
    }
    for (int k = 0; k < 2; k++)
        stages[k] = (VkPipelineShaderStageCreateInfo){
            .sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
            .stage = k == 0 ? VK_SHADER_STAGE_VERTEX_BIT : VK_SHADER_STAGE_FRAGMENT_BIT,
            .module = modules[k],
            .pName = "main"};
    return CX_OK;
}

void vk_shader_modules_destroy(const vk_context *ctx, VkShaderModule *modules, int count)
{
    for (int k = 0; k < count; k++)
        if (modules[k]) {
            vkDestroyShaderModule(ctx->device, modules[k], NULL);
            modules[k] = VK_NULL_HANDLE;
        }
}

cx_status vk_memory_allocate(const vk_context *ctx, const VkMemoryAllocateInfo *info,
                             VkDeviceMemory *memory, cx_diag *d)
{
    if (ctx->allocation_limit > 0 && info->allocationSize > ctx->allocation_limit)
        return diag_fail(d, CX_RUNTIME,
                         "vkAllocateMemory failed: VK_ERROR_OUT_OF_DEVICE_MEMORY (an allocation of "
                         "%llu bytes, over CAUSTICS_GPU_ALLOCATION_LIMIT=%llu)",
                         (unsigned long long)info->allocationSize,
                         (unsigned long long)ctx->allocation_limit);
    return vk_check(vkAllocateMemory(ctx->device, info, NULL, memory), "vkAllocateMemory", d);
}

static VkDeviceSize allocation_limit(void)
{
    const char *env = getenv("CAUSTICS_GPU_ALLOCATION_LIMIT");
    char *end = NULL;
    unsigned long long v = env ? strtoull(env, &end, 10) : 0;
    return env && end != env && *end == '\0' ? (VkDeviceSize)v : 0;
}

static cx_status check_loader(cx_diag *d)
{
    uint32_t version = 0;
    if (vkEnumerateInstanceVersion(&version) != VK_SUCCESS ||
        version < VK_API_VERSION_1_3)
        return diag_fail(d, CX_RUNTIME,
                         "no Vulkan 1.3 loader (found %u.%u); " VK_NO_DEVICE_HINT,
                         VK_API_VERSION_MAJOR(version), VK_API_VERSION_MINOR(version));
    return CX_OK;
}

static cx_status create_instance(const vk_context_desc *desc, vk_context *ctx, cx_diag *d)
{
    if (check_loader(d) != CX_OK)
        return d->status;
    ctx->validation = validation_wanted(desc);
    if (ctx->validation && !has_layer(VK_VALIDATION_LAYER))
        return diag_fail(d, CX_RUNTIME, "validation requested but " VK_VALIDATION_LAYER
                                        " is not installed (apt-get install vulkan-validationlayers)");
    ctx->debug_utils = ctx->validation;
    const char *extensions[16];
    uint32_t count = 0;
    for (uint32_t k = 0; k < desc->instance_extension_count && count < 14; k++)
        extensions[count++] = desc->instance_extensions[k];
    if (ctx->debug_utils)
        extensions[count++] = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    /* Validation checks the synchronisation too (barriers between the passes), where the layer
     * can. */
    bool sync = ctx->validation &&
                layer_has_extension(VK_VALIDATION_LAYER, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
    if (sync)
        extensions[count++] = VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME;
    const char *layers[] = {VK_VALIDATION_LAYER};
    VkDebugUtilsMessengerCreateInfoEXT debug = messenger_info(ctx);
    const VkValidationFeatureEnableEXT sync_feature =
        VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkValidationFeaturesEXT features = {.sType = VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT,
                                        .pNext = &debug,
                                        .enabledValidationFeatureCount = 1,
                                        .pEnabledValidationFeatures = &sync_feature};
    VkApplicationInfo app = {.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO,
                             .pApplicationName = "caustics",
                             .apiVersion = VK_API_VERSION_1_3};
    VkInstanceCreateInfo info = {
        .sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO,
        .pNext = sync ? (const void *)&features : ctx->debug_utils ? (const void *)&debug : NULL,
        .pApplicationInfo = &app,
        .enabledLayerCount = ctx->validation ? 1u : 0u,
        .ppEnabledLayerNames = layers,
        .enabledExtensionCount = count,
        .ppEnabledExtensionNames = extensions,
    };
    VkResult r = vkCreateInstance(&info, NULL, &ctx->instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        return diag_fail(d, CX_RUNTIME, "no Vulkan 1.3 driver; " VK_NO_DEVICE_HINT);
    return vk_check(r, "vkCreateInstance", d);
}

static cx_status create_messenger(vk_context *ctx, cx_diag *d)
{
    if (!ctx->debug_utils)
        return CX_OK;
    PFN_vkCreateDebugUtilsMessengerEXT create = (PFN_vkCreateDebugUtilsMessengerEXT)
        vkGetInstanceProcAddr(ctx->instance, "vkCreateDebugUtilsMessengerEXT");
    if (!create)
        return diag_fail(d, CX_RUNTIME, "vkCreateDebugUtilsMessengerEXT is missing");
    VkDebugUtilsMessengerCreateInfoEXT info = messenger_info(ctx);
    return vk_check(create(ctx->instance, &info, NULL, &ctx->messenger),
                    "vkCreateDebugUtilsMessengerEXT", d);
}

/* ---- physical device and queue -------------------------------------------------------- */

static bool find_queue(const vk_context *ctx, VkPhysicalDevice pd, uint32_t *family)
{
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &count, NULL);
    VkQueueFamilyProperties props[32];
    if (count > 32)
        count = 32;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &count, props);
    VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    for (uint32_t k = 0; k < count; k++) {
        if ((props[k].queueFlags & need) != need)
            continue;
        VkBool32 present = VK_TRUE;
        if (ctx->surface &&
            vkGetPhysicalDeviceSurfaceSupportKHR(pd, k, ctx->surface, &present) != VK_SUCCESS)
            present = VK_FALSE;
        if (present) {
            *family = k;
            return true;
        }
    }
    return false;
}

static bool device_usable(const vk_context *ctx, VkPhysicalDevice pd, uint32_t *family)
{
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(pd, &p);
    return p.apiVersion >= VK_API_VERSION_1_3 && find_queue(ctx, pd, family);
}

/* The requested device, else the first usable discrete GPU, else the first usable device. */
static int choose_device(const vk_context_desc *desc, const vk_context *ctx,
                         const VkPhysicalDevice *pds, uint32_t count, cx_diag *d)
{
    uint32_t family;
    if (desc->has_device_index) {
        if (desc->device_index < 0 || (uint32_t)desc->device_index >= count) {
            if (count == 1)
                diag_fail(d, CX_INPUT, "--device %d: there is one Vulkan device, 0",
                          desc->device_index);
            else
                diag_fail(d, CX_INPUT, "--device %d: there are %u Vulkan devices, 0 to %u",
                          desc->device_index, count, count - 1);
            return -1;
        }
        if (!device_usable(ctx, pds[desc->device_index], &family)) {
            diag_fail(d, CX_RUNTIME, "Vulkan device %d lacks Vulkan 1.3 or a graphics+compute "
                                     "queue", desc->device_index);
            return -1;
        }
        return desc->device_index;
    }
    int first = -1;
    for (uint32_t k = 0; k < count; k++) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(pds[k], &p);
        if (!device_usable(ctx, pds[k], &family))
            continue;
        if (p.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU)
            return (int)k;
        if (first < 0)
            first = (int)k;
    }
    if (first < 0)
        diag_fail(d, CX_RUNTIME, "no Vulkan 1.3 device with a graphics+compute queue; "
                                 VK_NO_DEVICE_HINT);
    return first;
}

static cx_status pick_physical(const vk_context_desc *desc, vk_context *ctx, cx_diag *d)
{
    uint32_t count = 0;
    VkResult r = vkEnumeratePhysicalDevices(ctx->instance, &count, NULL);
    if (r != VK_SUCCESS)
        return vk_check(r, "vkEnumeratePhysicalDevices", d);
    if (count == 0)
        return diag_fail(d, CX_RUNTIME, "no Vulkan device found; " VK_NO_DEVICE_HINT);
    VkPhysicalDevice pds[16];
    if (count > 16)
        count = 16;
    r = vkEnumeratePhysicalDevices(ctx->instance, &count, pds);
    if (r != VK_SUCCESS && r != VK_INCOMPLETE)
        return vk_check(r, "vkEnumeratePhysicalDevices", d);
    int k = choose_device(desc, ctx, pds, count, d);
    if (k < 0)
        return d->status;
    ctx->physical = pds[k];
    vkGetPhysicalDeviceProperties(ctx->physical, &ctx->properties);
    vkGetPhysicalDeviceMemoryProperties(ctx->physical, &ctx->memory);
    find_queue(ctx, ctx->physical, &ctx->queue_family);
    return CX_OK;
}

/* ---- logical device ------------------------------------------------------------------- */

static cx_status check_features(vk_context *ctx, cx_diag *d)
{
    VkPhysicalDeviceVulkan12Features f12 = {
        .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceVulkan13Features f13 = {
        .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES, .pNext = &f12};
    VkPhysicalDeviceFeatures2 f = {.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2,
                                   .pNext = &f13};
    vkGetPhysicalDeviceFeatures2(ctx->physical, &f);
    const char *missing = !f13.dynamicRendering          ? "dynamicRendering"
                          : !f13.synchronization2        ? "synchronization2"
                          : !f13.maintenance4            ? "maintenance4"
                          : !f12.drawIndirectCount       ? "drawIndirectCount"
                          : !f.features.multiDrawIndirect ? "multiDrawIndirect"
                          : !f.features.drawIndirectFirstInstance ? "drawIndirectFirstInstance"
                                                                  : NULL;
    if (missing)
        return diag_fail(d, CX_RUNTIME, "Vulkan device '%s' lacks the %s feature",
                         ctx->properties.deviceName, missing);
    return CX_OK;
}

static cx_status create_device(vk_context *ctx, cx_diag *d)
{
    if (check_features(ctx, d) != CX_OK)
        return d->status;
    float priority = 1.0f;
    VkDeviceQueueCreateInfo queue = {.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO,
                                     .queueFamilyIndex = ctx->queue_family,
                                     .queueCount = 1,
                                     .pQueuePriorities = &priority};
    VkPhysicalDeviceVulkan12Features f12 = {
        .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES,
        .drawIndirectCount = VK_TRUE}; /* the packed draw lists (compact.comp) */
    VkPhysicalDeviceVulkan13Features f13 = {
        .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES,
        .pNext = &f12,
        .dynamicRendering = VK_TRUE,
        .synchronization2 = VK_TRUE,
        .maintenance4 = VK_TRUE}; /* glslang's SPIR-V 1.6 states workgroup sizes as ids */
    VkPhysicalDeviceFeatures2 features = {
        .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2,
        .pNext = &f13,
        .features = {.multiDrawIndirect = VK_TRUE, .drawIndirectFirstInstance = VK_TRUE}};
    const char *swapchain = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
    VkDeviceCreateInfo info = {.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO,
                               .pNext = &features,
                               .queueCreateInfoCount = 1,
                               .pQueueCreateInfos = &queue,
                               .enabledExtensionCount = ctx->surface ? 1u : 0u,
                               .ppEnabledExtensionNames = &swapchain};
    if (vk_check(vkCreateDevice(ctx->physical, &info, NULL, &ctx->device), "vkCreateDevice",
                 d) != CX_OK)
        return d->status;
    vkGetDeviceQueue(ctx->device, ctx->queue_family, 0, &ctx->queue);
    if (ctx->debug_utils)
        ctx->set_object_name = (PFN_vkSetDebugUtilsObjectNameEXT)vkGetDeviceProcAddr(
            ctx->device, "vkSetDebugUtilsObjectNameEXT");
    return CX_OK;
}

static cx_status create_pool(vk_context *ctx, cx_diag *d)
{
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx->physical, &count, NULL);
    VkQueueFamilyProperties props[32];
    count = count > 32 ? 32 : count;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx->physical, &count, props);
    ctx->timestamp_valid_bits = props[ctx->queue_family].timestampValidBits;
    VkCommandPoolCreateInfo info = {.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                    .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                    .queueFamilyIndex = ctx->queue_family};
    if (vk_check(vkCreateCommandPool(ctx->device, &info, NULL, &ctx->command_pool),
                 "vkCreateCommandPool", d) != CX_OK)
        return d->status;
    vk_set_name(ctx, VK_OBJECT_TYPE_COMMAND_POOL, (uint64_t)ctx->command_pool, "command pool");
    return CX_OK;
}

cx_status vk_context_create(const vk_context_desc *desc, vk_context *ctx, cx_diag *d)
{
    static const vk_context_desc zero;
    desc = desc ? desc : &zero;
    *ctx = (vk_context){.allocation_limit = allocation_limit()};
    if (create_instance(desc, ctx, d) != CX_OK || create_messenger(ctx, d) != CX_OK)
        goto fail;
    if (desc->create_surface &&
        vk_check(desc->create_surface(ctx->instance, desc->surface_user, &ctx->surface),
                 "create_surface", d) != CX_OK)
        goto fail;
    if (pick_physical(desc, ctx, d) != CX_OK || create_device(ctx, d) != CX_OK ||
        create_pool(ctx, d) != CX_OK)
        goto fail;
    return CX_OK;
fail:
    vk_context_destroy(ctx);
    return d->status;
}

void vk_context_destroy(vk_context *ctx)
{
    if (ctx->device) {
        vkDeviceWaitIdle(ctx->device);
        if (ctx->command_pool)
            vkDestroyCommandPool(ctx->device, ctx->command_pool, NULL);
        vkDestroyDevice(ctx->device, NULL);
    }
    if (ctx->surface)
        vkDestroySurfaceKHR(ctx->instance, ctx->surface, NULL);
    if (ctx->messenger) {
        PFN_vkDestroyDebugUtilsMessengerEXT destroy = (PFN_vkDestroyDebugUtilsMessengerEXT)
            vkGetInstanceProcAddr(ctx->instance, "vkDestroyDebugUtilsMessengerEXT");
        if (destroy)
            destroy(ctx->instance, ctx->messenger, NULL);
    }
    if (ctx->instance)
        vkDestroyInstance(ctx->instance, NULL);
    int messages = ctx->message_count;
    bool validation = ctx->validation;
    *ctx = (vk_context){0};
    ctx->message_count = messages; /* callers read the count after tear-down */
    ctx->validation = validation;
}

/* ---- memory and buffers --------------------------------------------------------------- */

int vk_memory_type(const vk_context *ctx, uint32_t type_bits, VkMemoryPropertyFlags required,
                   VkMemoryPropertyFlags preferred)
{
    int fallback = -1;
    for (uint32_t k = 0; k < ctx->memory.memoryTypeCount; k++) {
        VkMemoryPropertyFlags f = ctx->memory.memoryTypes[k].propertyFlags;
        if (!(type_bits & (1u << k)) || (f & required) != required)
            continue;
        if ((f & preferred) == preferred)
            return (int)k;
        if (fallback < 0)
            fallback = (int)k;
    }
    return fallback;
}

static cx_status allocate_buffer_memory(const vk_context *ctx, const vk_buffer_desc *desc,
                                        vk_buffer *b, cx_diag *d)
{
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx->device, b->buffer, &req);
    VkMemoryPropertyFlags required =
        desc->host_visible
            ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
            : 0;
    VkMemoryPropertyFlags preferred =
        desc->host_visible ? VK_MEMORY_PROPERTY_HOST_CACHED_BIT
                           : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
    int type = vk_memory_type(ctx, req.memoryTypeBits, required, preferred);
    if (type < 0)
        return diag_fail(d, CX_RUNTIME, "no memory type for buffer '%s'", desc->name);
    VkMemoryAllocateInfo info = {.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO,
                                 .allocationSize = req.size,
                                 .memoryTypeIndex = (uint32_t)type};
    if (vk_memory_allocate(ctx, &info, &b->memory, d) != CX_OK ||
        vk_check(vkBindBufferMemory(ctx->device, b->buffer, b->memory, 0),
                 "vkBindBufferMemory", d) != CX_OK)
        return d->status;
    if (desc->host_visible)
        return vk_check(vkMapMemory(ctx->device, b->memory, 0, VK_WHOLE_SIZE, 0, &b->mapped),
                        "vkMapMemory", d);
    return CX_OK;
}

cx_status vk_buffer_create(const vk_context *ctx, const vk_buffer_desc *desc, vk_buffer *b,
                           cx_diag *d)
{
    *b = (vk_buffer){0};
    VkDeviceSize size = desc->size_bytes < 16 ? 16 : desc->size_bytes;
    VkBufferCreateInfo info = {.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO,
                               .size = size,
                               .usage = desc->usage,
                               .sharingMode = VK_SHARING_MODE_EXCLUSIVE};
    if (vk_check(vkCreateBuffer(ctx->device, &info, NULL, &b->buffer), "vkCreateBuffer", d) !=
            CX_OK ||
        allocate_buffer_memory(ctx, desc, b, d) != CX_OK) {
        vk_buffer_destroy(ctx, b);
        return d->status;
    }
    b->size_bytes = size;
    vk_set_name(ctx, VK_OBJECT_TYPE_BUFFER, (uint64_t)b->buffer, desc->name);
    return CX_OK;
}

void vk_buffer_destroy(const vk_context *ctx, vk_buffer *b)
{
    if (ctx->device) {
        if (b->buffer)
            vkDestroyBuffer(ctx->device, b->buffer, NULL);
        if (b->memory)
            vkFreeMemory(ctx->device, b->memory, NULL); /* unmaps implicitly */
    }
    *b = (vk_buffer){0};
}

/* ---- commands and barriers ------------------------------------------------------------ */

cx_status vk_commands_begin(const vk_context *ctx, VkCommandBuffer *cmd, cx_diag *d)
{
    VkCommandBufferAllocateInfo alloc = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
                                         .commandPool = ctx->command_pool,
                                         .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY,
                                         .commandBufferCount = 1};
    *cmd = VK_NULL_HANDLE;
    if (vk_check(vkAllocateCommandBuffers(ctx->device, &alloc, cmd), "vkAllocateCommandBuffers",
                 d) != CX_OK)
        return d->status;
    VkCommandBufferBeginInfo begin = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                      .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
    if (vk_check(vkBeginCommandBuffer(*cmd, &begin), "vkBeginCommandBuffer", d) != CX_OK) {
        vkFreeCommandBuffers(ctx->device, ctx->command_pool, 1, cmd);
        *cmd = VK_NULL_HANDLE;
        return d->status;
    }
    return CX_OK;
}

cx_status vk_commands_submit_wait(const vk_context *ctx, VkCommandBuffer cmd, cx_diag *d)
{
    VkFence fence = VK_NULL_HANDLE;
    VkFenceCreateInfo fence_info = {.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkCommandBufferSubmitInfo cmd_info = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO,
                                          .commandBuffer = cmd};
    VkSubmitInfo2 submit = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO_2,
                            .commandBufferInfoCount = 1,
                            .pCommandBufferInfos = &cmd_info};
    cx_status s = vk_check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer", d);
    if (s == CX_OK)
        s = vk_check(vkCreateFence(ctx->device, &fence_info, NULL, &fence), "vkCreateFence", d);
    if (s == CX_OK)
        s = vk_check(vkQueueSubmit2(ctx->queue, 1, &submit, fence), "vkQueueSubmit2", d);
    if (s == CX_OK)
        s = vk_check(vkWaitForFences(ctx->device, 1, &fence, VK_TRUE, UINT64_MAX),
                     "vkWaitForFences", d);
    if (fence)
        vkDestroyFence(ctx->device, fence, NULL);
    vkFreeCommandBuffers(ctx->device, ctx->command_pool, 1, &cmd);
    return s;
}

void vk_barrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access)
{
    VkMemoryBarrier2 barrier = {.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER_2,
                                .srcStageMask = src_stage,
                                .srcAccessMask = src_access,
                                .dstStageMask = dst_stage,
                                .dstAccessMask = dst_access};
    VkDependencyInfo dep = {.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO,
                            .memoryBarrierCount = 1,
                            .pMemoryBarriers = &barrier};
    vkCmdPipelineBarrier2(cmd, &dep);
}

void vk_image_barrier(VkCommandBuffer cmd, VkImage image, VkImageLayout old_layout,
                      VkImageLayout new_layout, VkPipelineStageFlags2 src_stage,
                      VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                      VkAccessFlags2 dst_access)
{
    vk_image_barrier_aspect(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, old_layout, new_layout,
                            src_stage, src_access, dst_stage, dst_access);
}

void vk_image_barrier_aspect(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                             VkImageLayout old_layout, VkImageLayout new_layout,
                             VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                             VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access)
{
    VkImageMemoryBarrier2 barrier = {
        .sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2,
        .srcStageMask = src_stage,
        .srcAccessMask = src_access,
        .dstStageMask = dst_stage,
        .dstAccessMask = dst_access,
        .oldLayout = old_layout,
        .newLayout = new_layout,
        .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
        .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
        .image = image,
        .subresourceRange = {aspect, 0, 1, 0, 1}};
    VkDependencyInfo dep = {.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO,
                            .imageMemoryBarrierCount = 1,
                            .pImageMemoryBarriers = &barrier};
    vkCmdPipelineBarrier2(cmd, &dep);
}
