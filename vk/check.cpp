#include "check.h"

#include <filesystem>

namespace vk {

const char* resultName(VkResult r) {
    switch (r) {
#define VKSHADE_RESULT(name) case name: return #name;
        VKSHADE_RESULT(VK_SUCCESS)
        VKSHADE_RESULT(VK_NOT_READY)
        VKSHADE_RESULT(VK_TIMEOUT)
        VKSHADE_RESULT(VK_INCOMPLETE)
        VKSHADE_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
        VKSHADE_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        VKSHADE_RESULT(VK_ERROR_INITIALIZATION_FAILED)
        VKSHADE_RESULT(VK_ERROR_DEVICE_LOST)
        VKSHADE_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
        VKSHADE_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
        VKSHADE_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
        VKSHADE_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
        VKSHADE_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
        VKSHADE_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
        VKSHADE_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
        VKSHADE_RESULT(VK_ERROR_FRAGMENTED_POOL)
        VKSHADE_RESULT(VK_ERROR_UNKNOWN)
        VKSHADE_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
        VKSHADE_RESULT(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        VKSHADE_RESULT(VK_ERROR_FRAGMENTATION)
        VKSHADE_RESULT(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
#undef VKSHADE_RESULT
    default: return "VK_ERROR_(unrecognised)";
    }
}

void throwVulkanError(VkResult r, const char* call, const char* file, int line) {
    std::string what = std::string(call) + " failed with " + resultName(r) + " (" +
                       std::filesystem::path(file).filename().string() + ":" + std::to_string(line) + ")";
    if (r == VK_ERROR_DEVICE_LOST) what += "; the Vulkan device was lost";
    if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY) what += "; out of memory";
    throw VulkanError(r, what);
}

} // namespace vk
