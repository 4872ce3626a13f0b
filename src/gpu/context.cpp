#include "gpu/context.h"

#include <GLFW/glfw3.h>
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/log.h"
#include "shaders/shared/bindings.h"

namespace hybrid {

std::atomic<int> Context::validationMessages{0};

const char* vkResultName(VkResult r) {
  switch (r) {
#define NAME(x) case x: return #x;
    NAME(VK_SUCCESS) NAME(VK_NOT_READY) NAME(VK_TIMEOUT) NAME(VK_INCOMPLETE) NAME(VK_SUBOPTIMAL_KHR)
    NAME(VK_ERROR_OUT_OF_HOST_MEMORY) NAME(VK_ERROR_OUT_OF_DEVICE_MEMORY) NAME(VK_ERROR_INITIALIZATION_FAILED)
    NAME(VK_ERROR_DEVICE_LOST) NAME(VK_ERROR_MEMORY_MAP_FAILED) NAME(VK_ERROR_LAYER_NOT_PRESENT)
    NAME(VK_ERROR_EXTENSION_NOT_PRESENT) NAME(VK_ERROR_FEATURE_NOT_PRESENT) NAME(VK_ERROR_INCOMPATIBLE_DRIVER)
    NAME(VK_ERROR_TOO_MANY_OBJECTS) NAME(VK_ERROR_FORMAT_NOT_SUPPORTED) NAME(VK_ERROR_SURFACE_LOST_KHR)
    NAME(VK_ERROR_OUT_OF_DATE_KHR) NAME(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
#undef NAME
    default: return "VkResult(?)";
  }
}

void vkFailed(const char* file, int line, const char* call, VkResult result) {
  std::fprintf(stderr, "fatal: %s:%d: %s returned %s\n", file, line, call, vkResultName(result));
  std::abort();
}

bool validationRequestedByEnvironment() {
  const char* v = std::getenv("HYBRID_VALIDATION");
  return v && std::strcmp(v, "0") != 0;
}

static VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                          VkDebugUtilsMessageTypeFlagsEXT,
                                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
  if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    ++Context::validationMessages;
    std::fprintf(stderr, "validation: %s\n", data->pMessage);
  }
  return VK_FALSE;
}

static bool hasLayer(const char* name) {
  uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  for (auto& l : layers)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

#ifdef HYBRID_SANITIZE
// The loader unloads the driver and layer at vkDestroyInstance, which leaves LeakSanitizer's
// reports of their leaks without module names; pinned, they can be suppressed by name
// (tools/lsan.supp) while leaks of ours still fail.
static void pinVulkanModules() {
  for (const char* lib : {"libvulkan_lvp.so", "libVkLayer_khronos_validation.so"}) dlopen(lib, RTLD_NOW | RTLD_NODELETE);
}
#endif

Expected<Context*> Context::create(const ContextOptions& options) {
#ifdef HYBRID_SANITIZE
  pinVulkanModules();
#endif
  auto ctx = new Context();
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "hybrid";
  app.apiVersion = VK_API_VERSION_1_3;

  std::vector<const char*> extensions, layers;
  if (options.window) {
    uint32_t n = 0;
    const char** glfwExt = glfwGetRequiredInstanceExtensions(&n);
    extensions.assign(glfwExt, glfwExt + n);
  }
  ctx->validation = options.validation;
  if (options.validation) {
    if (!hasLayer("VK_LAYER_KHRONOS_validation")) {
      delete ctx;
      return Error{"", "", "validation requested but VK_LAYER_KHRONOS_validation is not installed"};
    }
    layers.push_back("VK_LAYER_KHRONOS_validation");
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  ici.enabledExtensionCount = uint32_t(extensions.size());
  ici.ppEnabledExtensionNames = extensions.data();
  ici.enabledLayerCount = uint32_t(layers.size());
  ici.ppEnabledLayerNames = layers.data();
  if (VkResult r = vkCreateInstance(&ici, nullptr, &ctx->instance); r != VK_SUCCESS) {
    delete ctx;
    return Error{"", "", std::string("no Vulkan driver: vkCreateInstance returned ") + vkResultName(r)};
  }
  if (options.validation) {
    VkDebugUtilsMessengerCreateInfoEXT mci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                      VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    mci.pfnUserCallback = onValidationMessage;
    auto create = (PFN_vkCreateDebugUtilsMessengerEXT)vkGetInstanceProcAddr(ctx->instance, "vkCreateDebugUtilsMessengerEXT");
    VK_CHECK(create(ctx->instance, &mci, nullptr, &ctx->messenger));
  }

  // Prefer a discrete GPU, then an integrated one, then anything (lavapipe).
  uint32_t count = 0;
  vkEnumeratePhysicalDevices(ctx->instance, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  vkEnumeratePhysicalDevices(ctx->instance, &count, devices.data());
  int bestScore = -1;
  for (VkPhysicalDevice d : devices) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(d, &p);
    if (p.apiVersion < VK_API_VERSION_1_3) continue;
    int score = p.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU ? 3
                : p.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU ? 2 : 1;
    if (score > bestScore) bestScore = score, ctx->physical = d;
  }
  if (!ctx->physical) {
    delete ctx;
    return Error{"", "", "no Vulkan 1.3 device found (install mesa-vulkan-drivers for lavapipe)"};
  }
  vkGetPhysicalDeviceProperties(ctx->physical, &ctx->properties);
  vkGetPhysicalDeviceMemoryProperties(ctx->physical, &ctx->memory);
  ctx->deviceName = ctx->properties.deviceName;

  uint32_t qcount = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(ctx->physical, &qcount, nullptr);
  std::vector<VkQueueFamilyProperties> families(qcount);
  vkGetPhysicalDeviceQueueFamilyProperties(ctx->physical, &qcount, families.data());
  bool found = false;
  for (uint32_t i = 0; i < qcount && !found; ++i)
    if ((families[i].queueFlags & (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) ==
        (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT))
      ctx->queueFamily = i, found = true;
  if (!found) {
    delete ctx;
    return Error{"", "", "the Vulkan device has no graphics+compute queue"};
  }

  float priority = 1;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = ctx->queueFamily;
  qci.queueCount = 1;
  qci.pQueuePriorities = &priority;
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  f13.dynamicRendering = VK_TRUE;
  f13.synchronization2 = VK_TRUE;
  f13.maintenance4 = VK_TRUE;  // glslang emits LocalSizeId for Vulkan 1.3 targets
  std::vector<const char*> deviceExtensions;
  if (options.window) deviceExtensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  // The lighting pass stores to images from a fragment shader (render/gpu_scene.cpp says why).
  VkPhysicalDeviceFeatures supported;
  vkGetPhysicalDeviceFeatures(ctx->physical, &supported);
  if (!supported.fragmentStoresAndAtomics) {
    delete ctx;
    return Error{"", "", "the Vulkan device cannot store to images from fragment shaders (fragmentStoresAndAtomics)"};
  }
  // Splat mode's visibility buffer: 64-bit atomicMin of (depth, point) per pixel, where the device has it.
  VkPhysicalDeviceVulkan12Features s12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceFeatures2 query{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  query.pNext = &s12;
  vkGetPhysicalDeviceFeatures2(ctx->physical, &query);
  ctx->int64Atomics = query.features.shaderInt64 && s12.shaderBufferInt64Atomics;
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  f12.shaderBufferInt64Atomics = ctx->int64Atomics ? VK_TRUE : VK_FALSE;
  f12.pNext = &f13;
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  features.features.fragmentStoresAndAtomics = VK_TRUE;
  // The lighting's tiles: sorted with subgroup operations, drawn as points.
  VkPhysicalDeviceSubgroupProperties subgroups{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
  VkPhysicalDeviceProperties2 properties{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  properties.pNext = &subgroups;
  vkGetPhysicalDeviceProperties2(ctx->physical, &properties);
  const VkSubgroupFeatureFlags needed = VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_ARITHMETIC_BIT;
  ctx->lightingTiles = query.features.largePoints && ctx->properties.limits.pointSizeRange[1] >= float(LIGHTING_TILE) &&
                       (subgroups.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) &&
                       (subgroups.supportedOperations & needed) == needed;
  features.features.largePoints = ctx->lightingTiles ? VK_TRUE : VK_FALSE;
  features.features.shaderInt64 = ctx->int64Atomics ? VK_TRUE : VK_FALSE;
  features.pNext = &f12;
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.pNext = &features;
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.enabledExtensionCount = uint32_t(deviceExtensions.size());
  dci.ppEnabledExtensionNames = deviceExtensions.data();
  VK_CHECK(vkCreateDevice(ctx->physical, &dci, nullptr, &ctx->device));
  vkGetDeviceQueue(ctx->device, ctx->queueFamily, 0, &ctx->queue);

  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pci.queueFamilyIndex = ctx->queueFamily;
  VK_CHECK(vkCreateCommandPool(ctx->device, &pci, nullptr, &ctx->commandPool));
  return ctx;
}

Context::~Context() {
  if (device) {
    vkDeviceWaitIdle(device);
    vkDestroyCommandPool(device, commandPool, nullptr);
    vkDestroyDevice(device, nullptr);
  }
  if (messenger) {
    auto destroy = (PFN_vkDestroyDebugUtilsMessengerEXT)vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT");
    destroy(instance, messenger, nullptr);
  }
  if (instance) vkDestroyInstance(instance, nullptr);
}

uint32_t Context::memoryType(uint32_t bits, VkMemoryPropertyFlags flags) const {
  for (uint32_t i = 0; i < memory.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (memory.memoryTypes[i].propertyFlags & flags) == flags) return i;
  HYBRID_CHECK(false, "no Vulkan memory type with the needed properties");
}

VkCommandBuffer Context::beginOneTime() {
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = commandPool;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VkCommandBuffer cmd;
  VK_CHECK(vkAllocateCommandBuffers(device, &ai, &cmd));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
  return cmd;
}

void Context::endOneTime(VkCommandBuffer cmd) {
  VK_CHECK(vkEndCommandBuffer(cmd));
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  VK_CHECK(vkQueueSubmit(queue, 1, &si, VK_NULL_HANDLE));
  VK_CHECK(vkQueueWaitIdle(queue));
  vkFreeCommandBuffers(device, commandPool, 1, &cmd);
}

}  // namespace hybrid
