// Instance, device and compute queue. A Context either owns its Vulkan objects
// or borrows an application's (then it never destroys them).
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace vk {

struct ContextOptions {
    // Device choice: "" picks the first discrete GPU, else the first device;
    // an index ("1") or a case-insensitive substring of the device name.
    // The VKSHADE_DEVICE environment variable overrides it.
    std::string device;
    // The Khronos validation layer (with synchronization validation) and a
    // debug messenger that records every message. VKSHADE_VALIDATION=1 forces it.
    bool validation = false;
    // Never map device memory: every upload and readback goes through a
    // staging buffer, as on a discrete GPU. VKSHADE_FORCE_STAGING=1 forces it.
    bool forceStaging = false;
};

// Test hook: make the N-th device memory allocation (Allocate) or queue
// submission (Submit) of one Context fail, as a driver out of memory or a lost
// device would. Read from VKSHADE_FAULT ("alloc:N" or "lost:N") when the
// Context is created or adopted; off otherwise.
struct FaultPlan {
    enum class Kind { None, Allocate, Submit } kind = Kind::None;
    std::uint64_t countdown = 0; // calls of that kind left before the failing one
};

struct Context {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    std::uint32_t queueFamily = 0;
    bool ownsInstance = false;
    bool ownsDevice = false;
    bool forceStaging = false;
    // fragmentStoresAndAtomics is enabled (the raster backend's transparency
    // needs it): vkshade's own device enables it where the device has it; an
    // application's device is taken to have it enabled where it exists.
    bool fragmentStores = false;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceMemoryProperties memoryProperties{};
    std::string driverName; // VkPhysicalDeviceDriverProperties::driverInfo
    VkDeviceSize maxAllocationSize = 0; // VkPhysicalDeviceMaintenance3Properties (Vulkan 1.1)
    mutable FaultPlan fault; // consumed by injectedFault (a Context is used by one thread)

    // Validation messages recorded by the debug messenger (the library never prints).
    std::mutex messagesMutex;
    std::vector<std::string> validationMessages;
};

// Creates an instance, picks a device and creates it with one compute (and
// graphics, where available) queue. Throws VulkanError or std::runtime_error
// with a message that says what to install when there is no Vulkan driver.
void createContext(Context& ctx, const ContextOptions& options);

// Borrows an application's handles: they must outlive the Context; vkshade
// never destroys them. The device must have been created with the features
// returned by requiredFeatures().
void adoptContext(Context& ctx, VkInstance instance, VkPhysicalDevice physicalDevice, VkDevice device,
                  std::uint32_t queueFamily, std::uint32_t queueIndex, bool forceStaging);

// Destroys what the Context owns, after waiting for the device to go idle.
void destroyContext(Context& ctx);

// Names of the device features vkshade needs, for messages and adoptContext.
bool deviceSupportsVkshade(VkPhysicalDevice physicalDevice, std::string* missing);

// Takes and clears the recorded validation messages.
std::vector<std::string> takeValidationMessages(Context& ctx);

// The memory type index for a buffer's requirements and preferred properties;
// falls back to any allowed type. Throws when none fits.
std::uint32_t findMemoryType(const Context& ctx, std::uint32_t typeBits, VkMemoryPropertyFlags preferred);

std::string deviceTypeName(VkPhysicalDeviceType type);

// The fault hook at a call site: VK_SUCCESS, or the injected failure when the
// plan's countdown for `kind` runs out at this call
// (VK_ERROR_OUT_OF_DEVICE_MEMORY for Allocate, VK_ERROR_DEVICE_LOST for Submit).
VkResult injectedFault(const Context& ctx, FaultPlan::Kind kind);

// Parses VKSHADE_FAULT's value; throws std::invalid_argument when malformed.
FaultPlan parseFaultPlan(const char* value);

} // namespace vk
