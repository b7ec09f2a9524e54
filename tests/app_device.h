// An application's own Vulkan instance and device with the validation layer
// and a messenger of its own, made the way an application would: for tests
// that lend a device to vkshade. Its TearDown destroys the device after the
// test, so the layer reports every object vkshade failed to destroy
// (VUID-vkDestroyDevice-device-05137) and any message fails the test.
#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <vulkan/vulkan.h>

namespace vkshade::test {

#define APP_CHECK(call) ASSERT_EQ((call), VK_SUCCESS) << #call

inline VKAPI_ATTR VkBool32 VKAPI_CALL appMessenger(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                            const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    static_cast<std::vector<std::string>*>(user)->push_back(data->pMessage);
    return VK_FALSE;
}

// The application's own Vulkan objects, made the way an application would.
class AppDevice : public ::testing::Test {
public: // the tests use the handles directly
    void SetUp() override {
        VkApplicationInfo app = {VK_STRUCTURE_TYPE_APPLICATION_INFO};
        app.apiVersion = VK_API_VERSION_1_2;
        const char* layers[] = {"VK_LAYER_KHRONOS_validation"};
        const char* extensions[] = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME};
        VkDebugUtilsMessengerCreateInfoEXT m = {VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        m.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        m.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
        m.pfnUserCallback = appMessenger;
        m.pUserData = &messages;
        VkInstanceCreateInfo ii = {VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, &m};
        ii.pApplicationInfo = &app;
        ii.enabledLayerCount = 1;
        ii.ppEnabledLayerNames = layers;
        ii.enabledExtensionCount = 1;
        ii.ppEnabledExtensionNames = extensions;
        APP_CHECK(vkCreateInstance(&ii, nullptr, &instance));
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
        APP_CHECK(create(instance, &m, nullptr, &messenger));

        std::uint32_t count = 1;
        vkEnumeratePhysicalDevices(instance, &count, &physical);
        ASSERT_GE(count, 1u);
        float priority = 1.0f;
        VkDeviceQueueCreateInfo qi = {VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
        qi.queueFamilyIndex = 0; // lavapipe and most GPUs: family 0 does graphics, compute and transfer
        qi.queueCount = 1;
        qi.pQueuePriorities = &priority;
        VkPhysicalDeviceVulkan12Features f12 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
        f12.shaderBufferInt64Atomics = VK_TRUE;
        VkPhysicalDeviceFeatures2 f = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
        f.features.shaderInt64 = VK_TRUE;
        VkDeviceCreateInfo di = {VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f};
        di.queueCreateInfoCount = 1;
        di.pQueueCreateInfos = &qi;
        APP_CHECK(vkCreateDevice(physical, &di, nullptr, &device));
        vkGetDeviceQueue(device, 0, 0, &queue);
        VkCommandPoolCreateInfo pi = {VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        APP_CHECK(vkCreateCommandPool(device, &pi, nullptr, &pool));
    }

    void TearDown() override {
        if (device) {
            vkDeviceWaitIdle(device);
            vkDestroyCommandPool(device, pool, nullptr);
            vkDestroyDevice(device, nullptr);
        }
        if (messenger) {
            auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
            destroy(instance, messenger, nullptr);
        }
        if (instance) vkDestroyInstance(instance, nullptr);
        for (const std::string& m : messages) ADD_FAILURE() << "validation: " << m;
    }

    std::uint32_t memoryType(std::uint32_t bits, VkMemoryPropertyFlags want) {
        VkPhysicalDeviceMemoryProperties mp;
        vkGetPhysicalDeviceMemoryProperties(physical, &mp);
        for (std::uint32_t i = 0; i < mp.memoryTypeCount; ++i)
            if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & want) == want) return i;
        return 0;
    }

    VkDeviceMemory allocate(VkMemoryRequirements req, VkMemoryPropertyFlags want) {
        VkMemoryAllocateInfo ai = {VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        ai.allocationSize = req.size;
        ai.memoryTypeIndex = memoryType(req.memoryTypeBits, want);
        VkDeviceMemory mem = VK_NULL_HANDLE;
        EXPECT_EQ(vkAllocateMemory(device, &ai, nullptr, &mem), VK_SUCCESS);
        return mem;
    }

    std::vector<std::string> messages;
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    VkCommandPool pool = VK_NULL_HANDLE;
};

} // namespace vkshade::test
