// GPU timestamps around passes: query 0 marks the frame's start, query k the
// end of pass k. Times come back in milliseconds from the device's period.
// With `passes` off a frame writes two timestamps, its start and its end:
// each timestamp costs the frame it measures (on lavapipe about 30 us, a
// flush of the queue's work), which in a frame of a dozen short passes is
// more than a tenth of it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>
#include <vulkan/vulkan.h>

#include "context.h"

namespace vk {

struct Timer {
    VkQueryPool pool = VK_NULL_HANDLE;
    std::uint32_t capacity = 0;
    std::uint32_t used = 0;
    std::vector<std::string> names; // names[k - 1] is the pass ending at query k
    bool supported = false;
    bool overflowed = false; // a mark found the pool full (the caller's count was short)
    bool passes = true;      // a timestamp after every pass; false: the frame's start and end only
    bool marking = true;     // `passes` when timerBegin recorded this frame's start
    bool unmarked = false;   // with marking off: a pass ended after the last timestamp
    double periodNs = 1.0;
};

void createTimer(Timer& t, const Context& ctx, std::uint32_t capacity);
void destroyTimer(Timer& t, const Context& ctx);
// Grows the pool to hold at least `capacity` timestamps (the pool must be idle).
void timerReserve(Timer& t, const Context& ctx, std::uint32_t capacity);

// Resets the pool and writes the start timestamp.
void timerBegin(Timer& t, VkCommandBuffer cmd);
// Writes a timestamp after all previous work; names the pass that just ended.
// With t.passes off (at timerBegin) it writes none: timerEnd writes the frame's end.
void timerMark(Timer& t, VkCommandBuffer cmd, const char* name);
// Ends the frame's timing: with t.passes off, the timestamp after its last
// pass (none when no pass ended since timerBegin); nothing with them on.
void timerEnd(Timer& t, VkCommandBuffer cmd);

struct PassTime {
    std::string name;
    double ms = 0.0;
};

// Reads the timestamps of a completed submission: one entry per pass name
// (the sum over the passes of that name, in order of first appearance; none
// with t.passes off) and a final "frame" entry from the first to the last
// timestamp. Empty when the queue does not support timestamps, or when a
// mark found the pool full: the passes after it, and so the frame's end,
// went unmeasured, and a frame time that leaves them out would understate it.
std::vector<PassTime> timerRead(const Timer& t, const Context& ctx);

} // namespace vk
