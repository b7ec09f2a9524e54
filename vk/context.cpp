#include "context.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "check.h"

namespace vk {
namespace {

bool envFlag(const char* name) {
    const char* v = std::getenv(name);
    return v && *v && std::strcmp(v, "0") != 0;
}

VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                             VkDebugUtilsMessageTypeFlagsEXT,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* ctx = static_cast<Context*>(user);
    std::string text = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error: " : "warning: ";
    text += data->pMessage ? data->pMessage : "(no message)";
    std::lock_guard lock(ctx->messagesMutex);
    ctx->validationMessages.push_back(std::move(text));
    return VK_FALSE;
}

bool hasLayer(const char* name) {
    std::uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    return std::any_of(layers.begin(), layers.end(),
                       [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

VkPhysicalDevice chooseDevice(VkInstance instance, const std::string& selector) {
    std::uint32_t count = 0;
    VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
    std::vector<VkPhysicalDevice> devices(count);
    VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
    if (devices.empty())
        throw std::runtime_error("no Vulkan device found: install a Vulkan driver (on Debian: apt install "
                                 "mesa-vulkan-drivers for the lavapipe CPU device)");

    std::string names;
    for (std::size_t i = 0; i < devices.size(); ++i) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(devices[i], &p);
        names += (i ? ", " : "") + std::to_string(i) + ": " + p.deviceName;
    }

    if (!selector.empty()) {
        bool numeric = std::all_of(selector.begin(), selector.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
        for (std::size_t i = 0; i < devices.size(); ++i) {
            VkPhysicalDeviceProperties p;
            vkGetPhysicalDeviceProperties(devices[i], &p);
            bool match = numeric ? std::to_string(i) == selector
                                 : lower(p.deviceName).find(lower(selector)) != std::string::npos;
            if (match) return devices[i];
        }
        throw std::runtime_error("no Vulkan device matches '" + selector + "' (devices: " + names + ")");
    }

    for (VkPhysicalDevice d : devices) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(d, &p);
        if (p.deviceType == VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU && deviceSupportsVkshade(d, nullptr)) return d;
    }
    for (VkPhysicalDevice d : devices)
        if (deviceSupportsVkshade(d, nullptr)) return d;
    return devices[0]; // createContext reports what it lacks
}

std::uint32_t chooseQueueFamily(VkPhysicalDevice pd) {
    std::uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &count, families.data());
    // Prefer a family with graphics too: the raster backend shares the queue.
    for (std::uint32_t i = 0; i < count; ++i)
        if ((families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) && (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) &&
            families[i].timestampValidBits > 0)
            return i;
    for (std::uint32_t i = 0; i < count; ++i)
        if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) return i;
    throw std::runtime_error("the Vulkan device has no compute queue");
}

void readDeviceInfo(Context& ctx) {
    vkGetPhysicalDeviceProperties(ctx.physicalDevice, &ctx.properties);
    vkGetPhysicalDeviceMemoryProperties(ctx.physicalDevice, &ctx.memoryProperties);
    VkPhysicalDeviceMaintenance3Properties maintenance3 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
    VkPhysicalDeviceDriverProperties driver = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES, &maintenance3};
    VkPhysicalDeviceProperties2 props2 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver};
    vkGetPhysicalDeviceProperties2(ctx.physicalDevice, &props2);
    ctx.driverName = std::string(driver.driverName) + " " + driver.driverInfo;
    ctx.maxAllocationSize = maintenance3.maxMemoryAllocationSize;
}

void readFaultPlan(Context& ctx) {
    if (const char* fault = std::getenv("VKSHADE_FAULT"); fault && *fault) ctx.fault = parseFaultPlan(fault);
}

} // namespace

bool deviceSupportsVkshade(VkPhysicalDevice pd, std::string* missing) {
    VkPhysicalDeviceVulkan12Features f12 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 f = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    vkGetPhysicalDeviceFeatures2(pd, &f);
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(pd, &p);
    std::string lack;
    if (VK_API_VERSION_MINOR(p.apiVersion) < 2 && VK_API_VERSION_MAJOR(p.apiVersion) == 1) lack += " Vulkan 1.2";
    if (!f.features.shaderInt64) lack += " shaderInt64";
    if (!f12.shaderBufferInt64Atomics) lack += " shaderBufferInt64Atomics";
    if (missing) *missing = lack;
    return lack.empty();
}

void createContext(Context& ctx, const ContextOptions& options) {
    readFaultPlan(ctx);
    bool validation = options.validation || envFlag("VKSHADE_VALIDATION");
    ctx.forceStaging = options.forceStaging || envFlag("VKSHADE_FORCE_STAGING");
    std::string selector = options.device;
    if (const char* env = std::getenv("VKSHADE_DEVICE"); env && *env) selector = env;

    std::uint32_t loaderVersion = 0;
    if (vkEnumerateInstanceVersion(&loaderVersion) != VK_SUCCESS || loaderVersion < VK_API_VERSION_1_2)
        throw std::runtime_error("the Vulkan loader is older than 1.2: install libvulkan1 >= 1.2");

    std::vector<const char*> layers, extensions;
    if (validation) {
        if (!hasLayer("VK_LAYER_KHRONOS_validation"))
            throw std::runtime_error("validation was requested but VK_LAYER_KHRONOS_validation is not "
                                     "installed (on Debian: apt install vulkan-validationlayers)");
        layers.push_back("VK_LAYER_KHRONOS_validation");
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }

    VkApplicationInfo app = {VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "vkshade";
    app.apiVersion = VK_API_VERSION_1_2;

    VkDebugUtilsMessengerCreateInfoEXT messengerInfo = {VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messengerInfo.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messengerInfo.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messengerInfo.pfnUserCallback = debugCallback;
    messengerInfo.pUserData = &ctx;

    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features = {VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    features.pNext = &messengerInfo;

    VkInstanceCreateInfo info = {VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pNext = validation ? &features : nullptr;
    info.pApplicationInfo = &app;
    info.enabledLayerCount = std::uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = std::uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    VkResult r = vkCreateInstance(&info, nullptr, &ctx.instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
        throw std::runtime_error("no Vulkan driver found: install one (on Debian: apt install mesa-vulkan-drivers)");
    VK_CHECK(r);
    ctx.ownsInstance = true;

    if (validation) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(ctx.instance, "vkCreateDebugUtilsMessengerEXT"));
        VK_CHECK(create(ctx.instance, &messengerInfo, nullptr, &ctx.messenger));
    }

    ctx.physicalDevice = chooseDevice(ctx.instance, selector);
    readDeviceInfo(ctx);
    std::string missing;
    if (!deviceSupportsVkshade(ctx.physicalDevice, &missing))
        throw std::runtime_error(std::string("the Vulkan device '") + ctx.properties.deviceName +
                                 "' lacks what vkshade needs:" + missing);
    ctx.queueFamily = chooseQueueFamily(ctx.physicalDevice);

    float priority = 1.0f;
    VkDeviceQueueCreateInfo queueInfo = {VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queueInfo.queueFamilyIndex = ctx.queueFamily;
    queueInfo.queueCount = 1;
    queueInfo.pQueuePriorities = &priority;

    VkPhysicalDeviceVulkan12Features f12 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.shaderBufferInt64Atomics = VK_TRUE;
    VkPhysicalDeviceFeatures2 f = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    f.features.shaderInt64 = VK_TRUE;
    VkPhysicalDeviceFeatures available;
    vkGetPhysicalDeviceFeatures(ctx.physicalDevice, &available);
    f.features.fragmentStoresAndAtomics = available.fragmentStoresAndAtomics;
    ctx.fragmentStores = available.fragmentStoresAndAtomics == VK_TRUE;

    VkDeviceCreateInfo deviceInfo = {VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f};
    deviceInfo.queueCreateInfoCount = 1;
    deviceInfo.pQueueCreateInfos = &queueInfo;
    VK_CHECK(vkCreateDevice(ctx.physicalDevice, &deviceInfo, nullptr, &ctx.device));
    ctx.ownsDevice = true;
    vkGetDeviceQueue(ctx.device, ctx.queueFamily, 0, &ctx.queue);
}

void adoptContext(Context& ctx, VkInstance instance, VkPhysicalDevice physicalDevice, VkDevice device,
                  std::uint32_t queueFamily, std::uint32_t queueIndex, bool forceStaging) {
    readFaultPlan(ctx);
    ctx.instance = instance;
    ctx.physicalDevice = physicalDevice;
    ctx.device = device;
    ctx.queueFamily = queueFamily;
    ctx.ownsInstance = ctx.ownsDevice = false;
    ctx.forceStaging = forceStaging || envFlag("VKSHADE_FORCE_STAGING");
    readDeviceInfo(ctx);
    std::string missing;
    if (!deviceSupportsVkshade(physicalDevice, &missing))
        throw std::runtime_error(std::string("the Vulkan device '") + ctx.properties.deviceName +
                                 "' lacks what vkshade needs:" + missing);
    VkPhysicalDeviceFeatures available;
    vkGetPhysicalDeviceFeatures(physicalDevice, &available);
    ctx.fragmentStores = available.fragmentStoresAndAtomics == VK_TRUE;
    vkGetDeviceQueue(device, queueFamily, queueIndex, &ctx.queue);
}

void destroyContext(Context& ctx) {
    if (ctx.device && ctx.ownsDevice) {
        vkDeviceWaitIdle(ctx.device);
        vkDestroyDevice(ctx.device, nullptr);
    }
    if (ctx.messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(ctx.instance, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(ctx.instance, ctx.messenger, nullptr);
    }
    if (ctx.instance && ctx.ownsInstance) vkDestroyInstance(ctx.instance, nullptr);
    ctx.device = VK_NULL_HANDLE;
    ctx.instance = VK_NULL_HANDLE;
    ctx.messenger = VK_NULL_HANDLE;
}

std::vector<std::string> takeValidationMessages(Context& ctx) {
    std::lock_guard lock(ctx.messagesMutex);
    return std::exchange(ctx.validationMessages, {});
}

std::uint32_t findMemoryType(const Context& ctx, std::uint32_t typeBits, VkMemoryPropertyFlags preferred) {
    const auto& mp = ctx.memoryProperties;
    for (std::uint32_t i = 0; i < mp.memoryTypeCount; ++i)
        if ((typeBits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & preferred) == preferred) return i;
    for (std::uint32_t i = 0; i < mp.memoryTypeCount; ++i)
        if (typeBits & (1u << i)) return i;
    throw std::runtime_error("no Vulkan memory type fits the buffer");
}

std::string deviceTypeName(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
    }
}

FaultPlan parseFaultPlan(const char* value) {
    std::string v = value;
    FaultPlan plan;
    std::size_t colon = v.find(':');
    std::string kind = v.substr(0, colon);
    if (kind == "alloc")
        plan.kind = FaultPlan::Kind::Allocate;
    else if (kind == "lost")
        plan.kind = FaultPlan::Kind::Submit;
    char* end = nullptr;
    unsigned long long n = colon == std::string::npos ? 0 : std::strtoull(v.c_str() + colon + 1, &end, 10);
    if (plan.kind == FaultPlan::Kind::None || n == 0 || !end || *end)
        throw std::invalid_argument("VKSHADE_FAULT='" + v + "': expected alloc:N or lost:N with N >= 1");
    plan.countdown = n - 1;
    return plan;
}

VkResult injectedFault(const Context& ctx, FaultPlan::Kind kind) {
    if (ctx.fault.kind != kind) return VK_SUCCESS;
    if (ctx.fault.countdown > 0) {
        --ctx.fault.countdown;
        return VK_SUCCESS;
    }
    ctx.fault = {};
    return kind == FaultPlan::Kind::Allocate ? VK_ERROR_OUT_OF_DEVICE_MEMORY : VK_ERROR_DEVICE_LOST;
}

} // namespace vk
