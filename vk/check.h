// Error checking for Vulkan calls. Every VkResult is checked; a failure throws
// VulkanError carrying the call, the result's name, and the file and line, in
// release builds too. The library never aborts or prints on its own.
#pragma once

#include <stdexcept>
#include <string>

#include <vulkan/vulkan.h>

namespace vk {

struct VulkanError : std::runtime_error {
    VkResult result;
    VulkanError(VkResult r, const std::string& what) : std::runtime_error(what), result(r) {}
};

const char* resultName(VkResult r);

[[noreturn]] void throwVulkanError(VkResult r, const char* call, const char* file, int line);

} // namespace vk

#define VK_CHECK(call)                                                                                       \
    do {                                                                                                     \
        VkResult vkCheckResult_ = (call);                                                                    \
        if (vkCheckResult_ < 0) ::vk::throwVulkanError(vkCheckResult_, #call, __FILE__, __LINE__);           \
    } while (0)
