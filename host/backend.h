// What the two backends share: device-side geometry, the per-frame uniform
// data, and the interface the Renderer drives. Internal to host/.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "buffer.h"
#include "context.h"
#include "program.h"
#include "renderer.h"
#include "types.h"

namespace vkshade {

// A run of consecutive triangles of one batch that belong to one draw item.
struct DrawRun {
    std::uint32_t item = 0;
    std::uint32_t first = 0; // local index of the run's first triangle
    std::uint32_t count = 0;
};

// One batch of the geometry on the device (bindings 1-3 and 6-7 of config.h),
// its vertex indices local to the batch (host/batches.h).
struct GpuBatch {
    vk::Buffer positions; // vec4: world xyz, w = draw item (uint bits); also a vertex buffer (raster)
    vk::Buffer normals;   // vec4: world unit normal; also a vertex buffer (raster)
    vk::Buffer triangles; // uvec4: i0, i1, i2 (local), draw item
    vk::Buffer indices;   // uint32 i0, i1, i2 per triangle: the index buffer (raster backend only)
    vk::Buffer vertexOut; // VertexOut per vertex (compute backend only)
    vk::Buffer faceColor; // vec4 per triangle: flat shading's colour (compute backend only)
    std::vector<DrawRun> runs; // the batch's triangles by draw item, in order
    std::uint32_t firstTriangle = 0; // global index of local triangle 0
    std::uint32_t triangleCount = 0;
    std::uint32_t vertexCount = 0;
};

// Which backend the geometry is for: the compute backend's batches hold
// vertexOut and faceColor; the raster backend's hold an index buffer, their
// vertices are vertex buffers, and their size leaves room for the flat
// stream (kRasterFlatBytes a triangle, draw.h) in one storage buffer.
enum class GeometryUse { Compute, Raster };
inline constexpr std::uint32_t kRasterFlatBytes = 3 * 2 * sizeof(glm::vec4);

// Geometry on the device, uploaded once, in batches that the device's buffer
// limits allow (one batch unless the mesh is very large).
struct GpuGeometry {
    std::vector<GpuBatch> batches;
    vk::Buffer items; // ItemGpu per draw item (binding 4), filled each frame
    std::uint32_t triangleCount = 0;
    std::uint32_t itemCount = 0;
    std::size_t bytes = 0; // geometry buffers (positions, normals, triangles)
    std::size_t intermediateBytes = 0; // vertexOut, faceColor and items
};

// Per-vertex and per-triangle bytes of the largest buffer elements, for batchLimits.
struct BatchElementBytes {
    std::uint32_t vertex;
    std::uint32_t triangle;
};

// The largest buffer the device takes as one storage buffer and one allocation.
std::uint64_t maxStorageBufferBytes(const vk::Context& ctx);

// Uploads geometry in batches for one backend and allocates the draw items'
// buffer. maxBatchTriangles > 0 caps the triangles per batch (RendererOptions).
void uploadGeometry(GpuGeometry& g, const vk::Context& ctx, VkCommandPool pool, const Geometry& geometry,
                    GeometryUse use, std::uint64_t maxBatchTriangles);
void destroyGeometry(GpuGeometry& g, const vk::Context& ctx);

// Points bindings 0-7 of config.h (frame, geometry, items, lights, vertexOut,
// faceColor) at a batch's buffers and the frame's (compute backend).
void bindBatch(std::span<const vk::Buffer*> bindings, const GpuBatch& batch, const vk::Buffer& frame,
               const vk::Buffer& items, const vk::Buffer& lights);

// The push constants of every compute pass (bindings.h's Push block).
struct PassPush {
    std::uint32_t count;  // invocations (or triangles) the dispatch covers
    std::uint32_t first;  // first local triangle of a setup range
    std::uint32_t stride; // invocations per row of workgroups (vk::Groups1D::stride)
    std::uint32_t base;   // global index of the batch's local triangle 0
    std::uint32_t flags;  // shade: kShadeBackground
    std::uint32_t bandFirst = 0; // compute: the image band's first row
    std::uint32_t bandRows = 0;  // and its rows
    std::uint32_t range = 0;     // compute: the setup range (transparency's lists)
    std::uint32_t batch = 0;     // compute setup: triangles per invocation
    std::uint32_t blockGroups = 0; // compute setup: workgroups a block of its dispatch order (kSetupOrderBlocks)
};

// The uniform block, draw items and lights of one frame.
gpu::FrameGpu makeFrameGpu(const FrameParams& f, std::uint32_t vertexCount, std::uint32_t triangleCount);
std::vector<gpu::ItemGpu> makeItemsGpu(const FrameParams& f, std::uint32_t itemCount);
std::vector<gpu::LightGpu> makeLightsGpu(const FrameParams& f);

// Uploads the frame's lights into `lights`, growing it when needed (after the
// device is idle); bytes receives the size sent. True when the buffer was recreated.
bool uploadLights(const vk::Context& ctx, VkCommandPool pool, vk::Buffer& lights, const FrameParams& f,
                  std::size_t& bytes);

// The uniform array of lights.h (kMaxUniformLights lights), and its upload:
// the frame's first kMaxUniformLights lights; returns the bytes sent.
void createUniformLights(vk::Buffer& lights, const vk::Context& ctx);
std::size_t uploadUniformLights(const vk::Context& ctx, VkCommandPool pool, vk::Buffer& lights, const FrameParams& f);

// The lighting features (kLighting*) the frame uses: pipelines specialized
// for them leave out the code of the others (lights.h).
std::uint32_t lightingFeatures(const FrameParams& f);

// True when the frame has more lights than the uniform array holds (the
// pipelines then read them from the storage buffer: lights.h).
inline bool needsStorageLights(const FrameParams& f) { return f.lights.size() > gpu::kMaxUniformLights; }

// The light count the frame's passes are specialized to (lights.h's
// kLightCount, read from the uniform array): 1 to kMaxUnrolledLights, else 0.
inline std::uint32_t unrolledLightCount(const FrameParams& f) {
    return f.lights.size() <= gpu::kMaxUnrolledLights ? std::uint32_t(f.lights.size()) : 0u;
}

// lights.h's constant 13 for the frame: with its lights unrolled, bit i set
// where light i is a point or spot light (a directional one's evaluation
// then has no point-light code); otherwise every bit (read from the light).
inline std::uint32_t positionalLights(const FrameParams& f) {
    if (unrolledLightCount(f) == 0) return 0xffffffffu;
    std::uint32_t bits = 0;
    for (std::size_t i = 0; i < f.lights.size(); ++i)
        if (f.lights[i].type != Light::Type::Directional) bits |= 1u << i;
    return bits;
}

// Fast Phong's triangle pass (fastphong.comp) and its buffer (binding
// kBindingFastPhong: FastPhongCounts, then one bit per triangle of the
// geometry), the same in both backends; run when a frame has phong-fast items.
struct FastPhongPass {
    vk::Program program;
    vk::Buffer buffer;
};
bool usesFastPhong(const FrameParams& f);
// Whether some draw item of the frame is transparent (kt > 0): depth peeling.
bool hasTransparency(const FrameParams& f);
// The pipeline (layout: the backend's, with bindings.h's push block) and a buffer for no triangles.
void createFastPhong(FastPhongPass& p, const vk::Context& ctx, const vk::PipelineLayout& layout);
void destroyFastPhong(FastPhongPass& p, const vk::Context& ctx);
// Sizes the buffer for the geometry; true when it was recreated (descriptors to rewrite).
bool sizeFastPhong(FastPhongPass& p, const vk::Context& ctx, std::uint32_t triangleCount);
// Clears the buffer and runs the pass over every batch (descriptor set b for
// batch b, push constants for pushStages); its writes become visible to the
// shader reads of dstStages.
void recordFastPhong(VkCommandBuffer cmd, const vk::Context& ctx, const FastPhongPass& p,
                     const vk::PipelineLayout& layout, const GpuGeometry& g, VkShaderStageFlags pushStages,
                     VkPipelineStageFlags dstStages);
// After the frame: the counts into stats.
void readFastPhong(const vk::Context& ctx, VkCommandPool pool, const FastPhongPass& p, FrameStats& stats);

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
    // Renderer::timePasses.
    virtual void timePasses(bool on) = 0;
};

// Caps below the device's limits (RendererOptions); 0 = none.
struct SplitOptions {
    std::uint64_t maxBatchTriangles = 0;
    std::uint64_t maxWorkItems = 0;
    bool specializeModels = true; // RendererOptions::specializeModels
    bool texelLoads = true;       // RendererOptions::texelLoads
    bool binning = true;          // RendererOptions::binning
    bool backSkip = true;         // RendererOptions::backSkip
    bool fusedShading = true;     // RendererOptions::fusedShading
    bool planes = true;           // RendererOptions::planes
    bool facetsPerPixel = true;   // RendererOptions::facetsPerPixel
    std::uint64_t maxBandRows = 0;  // RendererOptions::maxBandRows
};

std::unique_ptr<BackendImpl> createComputeBackend(vk::Context& ctx, const SplitOptions& split);
std::unique_ptr<BackendImpl> createRasterBackend(vk::Context& ctx, const SplitOptions& split);

} // namespace vkshade
