#include "timer.h"

#include <algorithm>

#include "check.h"

namespace vk {

void createTimer(Timer& t, const Context& ctx, std::uint32_t capacity) {
    std::uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physicalDevice, &count, families.data());
    t.supported = ctx.queueFamily < count && families[ctx.queueFamily].timestampValidBits > 0 &&
                  ctx.properties.limits.timestampPeriod > 0;
    t.periodNs = ctx.properties.limits.timestampPeriod;
    t.capacity = capacity;
    if (!t.supported) return;
    VkQueryPoolCreateInfo info = {VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = capacity;
    VK_CHECK(vkCreateQueryPool(ctx.device, &info, nullptr, &t.pool));
}

void destroyTimer(Timer& t, const Context& ctx) {
    if (t.pool) vkDestroyQueryPool(ctx.device, t.pool, nullptr);
    t = {};
}

void timerReserve(Timer& t, const Context& ctx, std::uint32_t capacity) {
    if (capacity <= t.capacity) return;
    destroyTimer(t, ctx);
    createTimer(t, ctx, capacity);
}

void timerBegin(Timer& t, VkCommandBuffer cmd) {
    t.used = 0;
    t.names.clear();
    t.overflowed = false;
    t.unmarked = false;
    t.marking = t.passes;
    if (!t.supported) return;
    vkCmdResetQueryPool(cmd, t.pool, 0, t.capacity);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, t.pool, t.used++);
}

void timerMark(Timer& t, VkCommandBuffer cmd, const char* name) {
    if (!t.supported) return;
    if (!t.marking) {
        t.unmarked = true;
        return;
    }
    if (t.used >= t.capacity) {
        t.overflowed = true;
        return;
    }
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, t.pool, t.used++);
    t.names.push_back(name);
}

void timerEnd(Timer& t, VkCommandBuffer cmd) {
    if (!t.supported || t.marking || !t.unmarked) return;
    t.unmarked = false;
    if (t.used >= t.capacity) {
        t.overflowed = true;
        return;
    }
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, t.pool, t.used++);
    t.names.push_back("frame end");
}

std::vector<PassTime> timerRead(const Timer& t, const Context& ctx) {
    std::vector<PassTime> out;
    if (!t.supported || t.overflowed || t.used < 2) return out;
    std::vector<std::uint64_t> ticks(t.used);
    VK_CHECK(vkGetQueryPoolResults(ctx.device, t.pool, 0, t.used, ticks.size() * sizeof(std::uint64_t),
                                   ticks.data(), sizeof(std::uint64_t),
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    for (std::uint32_t k = 1; t.marking && k < t.used; ++k) {
        double ms = double(ticks[k] - ticks[k - 1]) * t.periodNs * 1e-6;
        auto same = std::find_if(out.begin(), out.end(), [&](const PassTime& p) { return p.name == t.names[k - 1]; });
        if (same != out.end())
            same->ms += ms;
        else
            out.push_back({t.names[k - 1], ms});
    }
    out.push_back({"frame", double(ticks[t.used - 1] - ticks[0]) * t.periodNs * 1e-6});
    return out;
}

} // namespace vk
