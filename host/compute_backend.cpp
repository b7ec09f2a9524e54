// The compute pipeline: vertex -> setup -> args -> raster -> shade, with a
// 64-bit visibility buffer in between (see shaders/ for each pass).
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

#include "backend.h"
#include "check.h"
#include "program.h"
#include "timer.h"

#include "args.comp.h"
#include "raster.comp.h"
#include "setup.comp.h"
#include "shade.comp.h"
#include "vertex.comp.h"

namespace vkshade {
namespace {

using namespace gpu;

struct Push {
    std::uint32_t count;
    std::uint32_t first;
    std::uint32_t stride;
};

constexpr std::array<VkDescriptorType, kBindingCount> kBindingTypes = [] {
    std::array<VkDescriptorType, kBindingCount> t{};
    t.fill(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    t[kBindingFrame] = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    return t;
}();

// Bytes of per-pixel intermediates: visibility (8) and linear colour (16).
constexpr std::size_t kBytesPerPixel = 8 + 16;
// The work list grows to fit a frame, up to this many items (8 bytes each).
constexpr std::size_t kMaxWorkItems = std::size_t(1) << 28;

void computeBarrier(VkCommandBuffer cmd, VkAccessFlags srcAccess, VkPipelineStageFlags srcStage,
                    VkAccessFlags dstAccess, VkPipelineStageFlags dstStage) {
    VkMemoryBarrier b = {VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    b.srcAccessMask = srcAccess;
    b.dstAccessMask = dstAccess;
    vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 1, &b, 0, nullptr, 0, nullptr);
}

void passBarrier(VkCommandBuffer cmd) {
    computeBarrier(cmd, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
}

class ComputeBackend final : public BackendImpl {
public:
    explicit ComputeBackend(vk::Context& ctx) : ctx_(ctx) {
        VkCommandPoolCreateInfo poolInfo = {VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        poolInfo.queueFamilyIndex = ctx.queueFamily;
        VK_CHECK(vkCreateCommandPool(ctx.device, &poolInfo, nullptr, &pool_));
        vk::createPipelineLayout(layout_, ctx, kBindingTypes, VK_SHADER_STAGE_COMPUTE_BIT, sizeof(Push));
        vk::createComputeProgram(vertex_, ctx, layout_, kSpv_vertex_comp, kGroupSize1D, 1);
        vk::createComputeProgram(setup_, ctx, layout_, kSpv_setup_comp, kGroupSize1D, 1);
        vk::createComputeProgram(args_, ctx, layout_, kSpv_args_comp, 1, 1);
        vk::createComputeProgram(raster_, ctx, layout_, kSpv_raster_comp, kGroupSize1D, 1);
        vk::createComputeProgram(shade_, ctx, layout_, kSpv_shade_comp, kGroupSize2D, kGroupSize2D);
        vk::createTimer(timer_, ctx, 16);
        vk::createBuffer(frame_, ctx, sizeof(FrameGpu), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::MemoryUse::Device);
        vk::createBuffer(counters_, ctx, sizeof(Counters),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
                         vk::MemoryUse::Device);
    }

    ~ComputeBackend() override {
        vkDeviceWaitIdle(ctx_.device);
        for (vk::Buffer* b : {&frame_, &counters_, &items_, &lights_, &vertexOut_, &faceColor_, &visibility_,
                              &work_, &color_})
            vk::destroyBuffer(*b, ctx_);
        destroyGeometry(geometry_, ctx_);
        vk::destroyTimer(timer_, ctx_);
        for (vk::Program* p : {&vertex_, &setup_, &args_, &raster_, &shade_}) vk::destroyProgram(*p, ctx_);
        vk::destroyPipelineLayout(layout_, ctx_);
        vkDestroyCommandPool(ctx_.device, pool_, nullptr);
    }

    void upload(const Geometry& geometry) override {
        vkDeviceWaitIdle(ctx_.device);
        destroyGeometry(geometry_, ctx_);
        for (vk::Buffer* b : {&items_, &vertexOut_, &faceColor_}) vk::destroyBuffer(*b, ctx_);
        uploadGeometry(geometry_, ctx_, pool_, geometry);
        const std::size_t vertices = std::max<std::size_t>(geometry_.vertexCount, 1);
        const std::size_t triangles = std::max<std::size_t>(geometry_.triangleCount, 1);
        vk::createBuffer(vertexOut_, ctx_, vertices * sizeof(VertexOut), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                         vk::MemoryUse::Device);
        vk::createBuffer(faceColor_, ctx_, triangles * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                         vk::MemoryUse::Device);
        vk::createBuffer(items_, ctx_, std::max<std::size_t>(geometry_.itemCount, 1) * sizeof(ItemGpu),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
        descriptorsDirty_ = true;
    }

    const vk::Buffer& renderToDevice(const FrameParams& f, FrameStats& stats) override {
        checkImageSize(ctx_, f.width, f.height, kBytesPerPixel);
        resizeFrame(f.width, f.height);
        setLights(f);

        FrameGpu frame = makeFrameGpu(f, geometry_.vertexCount, geometry_.triangleCount);
        std::vector<ItemGpu> items = makeItemsGpu(f, geometry_.itemCount);
        vk::uploadBuffer(ctx_, pool_, items_, items.data(), items.size() * sizeof(ItemGpu));
        stats.uploadedBytes = items.size() * sizeof(ItemGpu) + lightBytes_;

        // The work list must hold every (triangle, tile) item of the frame:
        // when a frame overflows it, grow it to the count and render again.
        Counters counters{};
        for (stats.attempts = 1;; ++stats.attempts) {
            frame.counts.w = std::uint32_t(workCapacity_);
            vk::uploadBuffer(ctx_, pool_, frame_, &frame, sizeof frame);
            stats.uploadedBytes += sizeof frame;
            if (descriptorsDirty_) writeDescriptors();
            vk::submitOnce(ctx_, pool_, [&](VkCommandBuffer cmd) { record(cmd); });
            vk::readBuffer(ctx_, pool_, counters_, &counters, sizeof counters);
            if (counters.workCount <= workCapacity_) break;
            if (counters.workCount > kMaxWorkItems)
                throw RenderError("a frame needs " + std::to_string(counters.workCount) +
                                  " raster work items, beyond the limit of " + std::to_string(kMaxWorkItems));
            growWork(counters.workCount);
        }

        for (const vk::PassTime& p : vk::timerRead(timer_, ctx_)) stats.passes.push_back({p.name, p.ms});
        stats.workItems = counters.workCount;
        stats.geometryBytes = geometry_.bytes;
        stats.intermediateBytes = vertexOut_.size + faceColor_.size + visibility_.size + work_.size + color_.size +
                                  counters_.size + frame_.size + items_.size + lights_.size;
        stats.deviceBytes = stats.geometryBytes + stats.intermediateBytes;
        return color_;
    }

private:
    void record(VkCommandBuffer cmd) {
        vk::timerBegin(timer_, cmd);
        // Empty visibility is all ones: depth bits 0xffffffff exceed every depth in [0, 1).
        vkCmdFillBuffer(cmd, visibility_.buffer, 0, VK_WHOLE_SIZE, 0xffffffffu);
        vkCmdFillBuffer(cmd, counters_.buffer, 0, VK_WHOLE_SIZE, 0u);
        computeBarrier(cmd, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
        vk::timerMark(timer_, cmd, "clear");

        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.layout, 0, 1, &layout_.set, 0, nullptr);
        // count elements, handled by `invocations` invocations.
        auto run1D = [&](const vk::Program& p, std::uint32_t count, std::uint32_t first, std::uint64_t invocations) {
            vk::Groups1D groups = vk::groups1D(ctx_, p, invocations);
            Push push = {count, first, groups.stride};
            vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
            vk::dispatch1D(cmd, groups);
        };

        run1D(vertex_, geometry_.vertexCount, 0, geometry_.vertexCount);
        passBarrier(cmd);
        vk::timerMark(timer_, cmd, "vertex");

        run1D(setup_, geometry_.triangleCount, 0, (std::uint64_t(geometry_.triangleCount) + kSetupBatch - 1) / kSetupBatch);
        passBarrier(cmd);
        vk::timerMark(timer_, cmd, "setup");

        // args: push.count is the x limit; the raster pass's row stride follows from it.
        const std::uint32_t maxGroupsX = ctx_.properties.limits.maxComputeWorkGroupCount[0];
        Push push = {maxGroupsX, 0, maxGroupsX * kGroupSize1D};
        vkCmdPushConstants(cmd, layout_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, args_.pipeline);
        vkCmdDispatch(cmd, 1, 1, 1);
        computeBarrier(cmd, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_SHADER_READ_BIT,
                       VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
        vk::timerMark(timer_, cmd, "args");

        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, raster_.pipeline);
        vkCmdDispatchIndirect(cmd, counters_.buffer, offsetof(Counters, rasterArgs));
        passBarrier(cmd);
        vk::timerMark(timer_, cmd, "raster");

        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, shade_.pipeline);
        vk::dispatch2D(cmd, shade_, width_, height_);
        vk::timerMark(timer_, cmd, "shade");

        // Results are read by copies (staging) or by the host (mapped memory).
        computeBarrier(cmd, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_HOST_READ_BIT,
                       VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT);
    }

    void resizeFrame(int width, int height) {
        if (std::uint32_t(width) == width_ && std::uint32_t(height) == height_) return;
        vkDeviceWaitIdle(ctx_.device);
        vk::destroyBuffer(visibility_, ctx_);
        vk::destroyBuffer(color_, ctx_);
        width_ = width;
        height_ = height;
        const std::size_t pixels = std::size_t(width) * height;
        vk::createBuffer(visibility_, ctx_, pixels * 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
        vk::createBuffer(color_, ctx_, pixels * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
        if (!work_.buffer) {
            // A first guess that fits typical frames: a few items per triangle
            // plus every tile of the image twice; grown on overflow.
            std::size_t tiles = std::size_t((width + kTileSize - 1) / kTileSize) * ((height + kTileSize - 1) / kTileSize);
            growWork(std::min<std::size_t>(kMaxWorkItems, std::max<std::size_t>(
                                                              65536, geometry_.triangleCount / 4 + 2 * tiles)));
        }
        descriptorsDirty_ = true;
    }

    void growWork(std::size_t items) {
        vkDeviceWaitIdle(ctx_.device);
        vk::destroyBuffer(work_, ctx_);
        workCapacity_ = std::min(kMaxWorkItems, items + items / 4);
        vk::createBuffer(work_, ctx_, workCapacity_ * 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Device);
        descriptorsDirty_ = true;
    }

    void setLights(const FrameParams& f) {
        if (uploadLights(ctx_, pool_, lights_, f, lightBytes_)) descriptorsDirty_ = true;
    }

    void writeDescriptors() {
        std::array<const vk::Buffer*, kBindingCount> b{};
        b[kBindingFrame] = &frame_;
        b[kBindingPositions] = &geometry_.positions;
        b[kBindingNormals] = &geometry_.normals;
        b[kBindingTriangles] = &geometry_.triangles;
        b[kBindingItems] = &items_;
        b[kBindingLights] = &lights_;
        b[kBindingVertexOut] = &vertexOut_;
        b[kBindingFaceColor] = &faceColor_;
        b[kBindingVisibility] = &visibility_;
        b[kBindingWork] = &work_;
        b[kBindingCounters] = &counters_;
        b[kBindingColor] = &color_;
        vk::writeDescriptors(ctx_, layout_, kBindingTypes, b);
        descriptorsDirty_ = false;
    }

    vk::Context& ctx_;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    vk::PipelineLayout layout_;
    vk::Program vertex_, setup_, args_, raster_, shade_;
    vk::Timer timer_;
    GpuGeometry geometry_;
    vk::Buffer frame_, counters_, items_, lights_, vertexOut_, faceColor_, visibility_, work_, color_;
    std::uint32_t width_ = 0, height_ = 0;
    std::size_t workCapacity_ = 0;
    std::size_t lightBytes_ = 0;
    bool descriptorsDirty_ = true;
};

} // namespace

std::unique_ptr<BackendImpl> createComputeBackend(vk::Context& ctx) { return std::make_unique<ComputeBackend>(ctx); }

} // namespace vkshade
