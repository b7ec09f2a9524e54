#include "buffer.h"

#include <cstring>

#include "check.h"

namespace vk {

void createBuffer(Buffer& b, const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use) {
    VkBufferCreateInfo info = {VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size;
    info.usage = usage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VK_CHECK(vkCreateBuffer(ctx.device, &info, nullptr, &b.buffer));
    b.size = size;
    try {
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(ctx.device, b.buffer, &req);
        VkMemoryPropertyFlags want =
            use == MemoryUse::Device   ? VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT
            : use == MemoryUse::Upload ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                       : VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
        std::uint32_t type = findMemoryType(ctx, req.memoryTypeBits, want);
        // Host access needs host-visible memory, even where the preferred (cached) kind is missing.
        if (use != MemoryUse::Device &&
            !(ctx.memoryProperties.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT))
            type = findMemoryType(ctx, req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT);
        VkMemoryPropertyFlags flags = ctx.memoryProperties.memoryTypes[type].propertyFlags;

        VkMemoryAllocateInfo alloc = {VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        alloc.allocationSize = req.size;
        alloc.memoryTypeIndex = type;
        VK_CHECK(injectedFault(ctx, FaultPlan::Kind::Allocate));
        VK_CHECK(vkAllocateMemory(ctx.device, &alloc, nullptr, &b.memory));
        VK_CHECK(vkBindBufferMemory(ctx.device, b.buffer, b.memory, 0));
        bool hostVisible = flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
        if (hostVisible && (use != MemoryUse::Device || !ctx.forceStaging)) {
            VK_CHECK(vkMapMemory(ctx.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
            b.coherent = flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        }
    } catch (...) {
        destroyBuffer(b, ctx); // nothing half-made survives a failure
        throw;
    }
}

void destroyBuffer(Buffer& b, const Context& ctx) {
    if (b.buffer) vkDestroyBuffer(ctx.device, b.buffer, nullptr);
    if (b.memory) vkFreeMemory(ctx.device, b.memory, nullptr);
    b = {};
}

VkCommandBuffer beginOnce(const Context& ctx, VkCommandPool pool) {
    VkCommandBufferAllocateInfo alloc = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd;
    VK_CHECK(vkAllocateCommandBuffers(ctx.device, &alloc, &cmd));
    VkCommandBufferBeginInfo begin = {VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    return cmd;
}

void endOnce(const Context& ctx, VkCommandPool pool, VkCommandBuffer cmd) {
    VK_CHECK(vkEndCommandBuffer(cmd));
    VkFenceCreateInfo fenceInfo = {VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence;
    VK_CHECK(vkCreateFence(ctx.device, &fenceInfo, nullptr, &fence));
    VkSubmitInfo submit = {VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    VkResult r = injectedFault(ctx, FaultPlan::Kind::Submit);
    if (r == VK_SUCCESS) r = vkQueueSubmit(ctx.queue, 1, &submit, fence);
    if (r == VK_SUCCESS) r = vkWaitForFences(ctx.device, 1, &fence, VK_TRUE, UINT64_MAX);
    vkDestroyFence(ctx.device, fence, nullptr);
    vkFreeCommandBuffers(ctx.device, pool, 1, &cmd);
    VK_CHECK(r);
}

void uploadBuffer(const Context& ctx, VkCommandPool pool, Buffer& dst, const void* data, std::size_t size) {
    if (size == 0) return;
    if (dst.mapped) {
        std::memcpy(dst.mapped, data, size);
        if (!dst.coherent) {
            VkMappedMemoryRange range = {VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, dst.memory, 0, VK_WHOLE_SIZE};
            VK_CHECK(vkFlushMappedMemoryRanges(ctx.device, 1, &range));
        }
        return;
    }
    Buffer staging;
    createBuffer(staging, ctx, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload);
    try {
        std::memcpy(staging.mapped, data, size);
        if (!staging.coherent) {
            VkMappedMemoryRange range = {VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, staging.memory, 0, VK_WHOLE_SIZE};
            VK_CHECK(vkFlushMappedMemoryRanges(ctx.device, 1, &range));
        }
        submitOnce(ctx, pool, [&](VkCommandBuffer cmd) {
            VkBufferCopy copy = {0, 0, size};
            vkCmdCopyBuffer(cmd, staging.buffer, dst.buffer, 1, &copy);
        });
    } catch (...) {
        destroyBuffer(staging, ctx);
        throw;
    }
    destroyBuffer(staging, ctx);
}

void readBuffer(const Context& ctx, VkCommandPool pool, const Buffer& src, void* data, std::size_t size) {
    if (size == 0) return;
    if (src.mapped) {
        if (!src.coherent) {
            VkMappedMemoryRange range = {VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, src.memory, 0, VK_WHOLE_SIZE};
            VK_CHECK(vkInvalidateMappedMemoryRanges(ctx.device, 1, &range));
        }
        std::memcpy(data, src.mapped, size);
        return;
    }
    Buffer readback;
    createBuffer(readback, ctx, size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback);
    try {
        submitOnce(ctx, pool, [&](VkCommandBuffer cmd) {
            VkBufferCopy copy = {0, 0, size};
            vkCmdCopyBuffer(cmd, src.buffer, readback.buffer, 1, &copy);
            // Make the transfer's writes visible to the host before the fence signals.
            VkMemoryBarrier barrier = {VK_STRUCTURE_TYPE_MEMORY_BARRIER};
            barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
            barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
            vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier,
                                 0, nullptr, 0, nullptr);
        });
        if (!readback.coherent) {
            VkMappedMemoryRange range = {VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, readback.memory, 0, VK_WHOLE_SIZE};
            VK_CHECK(vkInvalidateMappedMemoryRanges(ctx.device, 1, &range));
        }
        std::memcpy(data, readback.mapped, size);
    } catch (...) {
        destroyBuffer(readback, ctx);
        throw;
    }
    destroyBuffer(readback, ctx);
}

} // namespace vk
