// Buffers and their memory: one allocation per buffer (vkshade makes few,
// large buffers), mapped when the memory is host-visible and staging is not forced.
#pragma once

#include <cstddef>
#include <vulkan/vulkan.h>

#include "context.h"

namespace vk {

enum class MemoryUse {
    Device,   // GPU-side data; mapped only where device memory is host-visible (lavapipe) and staging is off
    Upload,   // host writes, GPU reads (staging)
    Readback, // GPU writes, host reads
};

struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr;
    bool coherent = true;
};

// size must be > 0. Throws VulkanError on allocation failure.
void createBuffer(Buffer& b, const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use);
void destroyBuffer(Buffer& b, const Context& ctx);

// Copies size bytes from data into dst at offset 0, through a staging buffer
// when dst is not mapped (records and waits on its own submission).
void uploadBuffer(const Context& ctx, VkCommandPool pool, Buffer& dst, const void* data, std::size_t size);

// Copies size bytes from src at offset 0 into data, through a readback buffer
// when src is not mapped. The GPU work that wrote src must have completed.
void readBuffer(const Context& ctx, VkCommandPool pool, const Buffer& src, void* data, std::size_t size);

// Records a one-time command buffer, submits it and waits for it.
template <typename Record> void submitOnce(const Context& ctx, VkCommandPool pool, Record&& record);

VkCommandBuffer beginOnce(const Context& ctx, VkCommandPool pool);
void endOnce(const Context& ctx, VkCommandPool pool, VkCommandBuffer cmd);

template <typename Record> void submitOnce(const Context& ctx, VkCommandPool pool, Record&& record) {
    VkCommandBuffer cmd = beginOnce(ctx, pool);
    record(cmd);
    endOnce(ctx, pool, cmd);
}

} // namespace vk
