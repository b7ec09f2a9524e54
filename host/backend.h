// What the two backends share: device-side geometry, the per-frame uniform
// data, and the interface the Renderer drives. Internal to host/.
#pragma once

#include <memory>

#include "buffer.h"
#include "context.h"
#include "renderer.h"
#include "types.h"

namespace vkshade {

// Geometry on the device, uploaded once (bindings 1-3 of config.h).
struct GpuGeometry {
    vk::Buffer positions; // vec4: world xyz, w = draw item (uint bits)
    vk::Buffer normals;   // vec4: world unit normal
    vk::Buffer triangles; // uvec4: i0, i1, i2, draw item
    std::uint32_t vertexCount = 0;
    std::uint32_t triangleCount = 0;
    std::uint32_t itemCount = 0;
    std::size_t bytes = 0;
};

void uploadGeometry(GpuGeometry& g, const vk::Context& ctx, VkCommandPool pool, const Geometry& geometry);
void destroyGeometry(GpuGeometry& g, const vk::Context& ctx);

// The uniform block, draw items and lights of one frame.
gpu::FrameGpu makeFrameGpu(const FrameParams& f, std::uint32_t vertexCount, std::uint32_t triangleCount);
std::vector<gpu::ItemGpu> makeItemsGpu(const FrameParams& f, std::uint32_t itemCount);
std::vector<gpu::LightGpu> makeLightsGpu(const FrameParams& f);

// Uploads the frame's lights into `lights`, growing it when needed (after the
// device is idle); bytes receives the size sent. True when the buffer was recreated.
bool uploadLights(const vk::Context& ctx, VkCommandPool pool, vk::Buffer& lights, const FrameParams& f,
                  std::size_t& bytes);

// Throws InputError when a width x height image is beyond the device's limits.
void checkImageSize(const vk::Context& ctx, int width, int height, std::size_t bytesPerPixel);

struct BackendImpl {
    virtual ~BackendImpl() = default;
    virtual void upload(const Geometry& geometry) = 0;
    // Renders a frame and waits for it; the result stays on the device as
    // width * height vec4 of linear colour in the returned buffer (valid until
    // the next call), usable as a transfer source. The Renderer reads it back
    // or copies it into an application's target.
    virtual const vk::Buffer& renderToDevice(const FrameParams& frame, FrameStats& stats) = 0;
};

std::unique_ptr<BackendImpl> createComputeBackend(vk::Context& ctx);
std::unique_ptr<BackendImpl> createRasterBackend(vk::Context& ctx);

} // namespace vkshade
