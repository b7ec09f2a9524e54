#include "backend.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "batches.h"
#include "check.h"
#include "error.h"
#include "fastphong.comp.h"

namespace vkshade {

std::uint64_t maxStorageBufferBytes(const vk::Context& ctx) {
    std::uint64_t bytes = ctx.properties.limits.maxStorageBufferRange;
    if (ctx.maxAllocationSize > 0) bytes = std::min<std::uint64_t>(bytes, ctx.maxAllocationSize);
    return bytes;
}

void uploadGeometry(GpuGeometry& g, const vk::Context& ctx, VkCommandPool pool, const Geometry& geometry,
                    GeometryUse use, std::uint64_t maxBatchTriangles) {
    if (geometry.positions.size() >= (1ull << 32) || geometry.triangles.size() >= (1ull << 32) - 1)
        throw InputError("geometry: more than 2^32 vertices or triangles");
    destroyGeometry(g, ctx);
    g.triangleCount = std::uint32_t(geometry.triangles.size());
    g.itemCount = std::uint32_t(geometry.items.size());

    const bool compute = use == GeometryUse::Compute;
    const std::uint32_t vertexBytes = compute ? sizeof(gpu::VertexOut) : sizeof(glm::vec4);
    const std::uint32_t triangleBytes = compute ? sizeof(glm::uvec4) : kRasterFlatBytes;
    const BatchLimits limits =
        batchLimits(maxStorageBufferBytes(ctx), vertexBytes, triangleBytes, maxBatchTriangles);
    // The compute pipeline's passes may read its buffers through texel views too (config.h).
    const VkBufferUsageFlags readUsage =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | (compute ? VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT : 0);
    const VkBufferUsageFlags vertexUsage = readUsage | (compute ? 0 : VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    const std::vector<BatchPlan> plans = planBatches(geometry, limits);
    std::vector<std::uint32_t> scratch;
    try {
        for (const BatchPlan& plan : plans) {
            BatchData data = buildBatch(geometry, plan, scratch);
            GpuBatch& b = g.batches.emplace_back();
            b.firstTriangle = plan.firstTriangle;
            b.triangleCount = plan.triangleCount;
            b.vertexCount = plan.vertexCount;
            // Every buffer holds at least one element (a binding needs a buffer).
            if (data.positions.empty()) data.positions.push_back(glm::vec4(0.0f));
            if (data.normals.empty()) data.normals.push_back(glm::vec4(0.0f));
            if (data.triangles.empty()) data.triangles.push_back(glm::uvec4(0));
            for (std::uint32_t t = 0; t < plan.triangleCount; ++t) {
                std::uint32_t item = data.triangles[t].w;
                if (b.runs.empty() || b.runs.back().item != item) b.runs.push_back({item, t, 0});
                b.runs.back().count++;
            }
            auto make = [&](vk::Buffer& buf, const void* bytes, std::size_t size, VkBufferUsageFlags usage) {
                vk::createBuffer(buf, ctx, size, usage, vk::MemoryUse::Device);
                vk::uploadBuffer(ctx, pool, buf, bytes, size);
                g.bytes += size;
            };
            make(b.positions, data.positions.data(), data.positions.size() * sizeof(glm::vec4), vertexUsage);
            make(b.normals, data.normals.data(), data.normals.size() * sizeof(glm::vec4), vertexUsage);
            make(b.triangles, data.triangles.data(), data.triangles.size() * sizeof(glm::uvec4), readUsage);
            if (compute) {
                vk::createBuffer(b.vertexOut, ctx, data.positions.size() * sizeof(gpu::VertexOut), readUsage,
                                 vk::MemoryUse::Device);
                vk::createBuffer(b.faceColor, ctx, data.triangles.size() * sizeof(glm::vec4), readUsage,
                                 vk::MemoryUse::Device);
                g.intermediateBytes += b.vertexOut.size + b.faceColor.size;
            } else {
                std::vector<std::uint32_t> indices(3 * data.triangles.size());
                for (std::size_t t = 0; t < data.triangles.size(); ++t)
                    for (int k = 0; k < 3; ++k) indices[3 * t + k] = data.triangles[t][k];
                make(b.indices, indices.data(), indices.size() * sizeof(std::uint32_t),
                     VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
            }
        }
        vk::createBuffer(g.items, ctx, std::max<std::size_t>(g.itemCount, 1) * sizeof(gpu::ItemGpu), readUsage,
                         vk::MemoryUse::Device);
        g.intermediateBytes += g.items.size;
    } catch (...) {
        destroyGeometry(g, ctx);
        throw;
    }
}

void destroyGeometry(GpuGeometry& g, const vk::Context& ctx) {
    for (GpuBatch& b : g.batches)
        for (vk::Buffer* buf : {&b.positions, &b.normals, &b.triangles, &b.indices, &b.vertexOut, &b.faceColor})
            vk::destroyBuffer(*buf, ctx);
    vk::destroyBuffer(g.items, ctx);
    g = {};
}

void bindBatch(std::span<const vk::Buffer*> b, const GpuBatch& batch, const vk::Buffer& frame,
               const vk::Buffer& items, const vk::Buffer& lights) {
    b[gpu::kBindingFrame] = &frame;
    b[gpu::kBindingPositions] = &batch.positions;
    b[gpu::kBindingNormals] = &batch.normals;
    b[gpu::kBindingTriangles] = &batch.triangles;
    b[gpu::kBindingItems] = &items;
    b[gpu::kBindingLights] = &lights;
    b[gpu::kBindingVertexOut] = &batch.vertexOut;
    b[gpu::kBindingFaceColor] = &batch.faceColor;
}

gpu::FrameGpu makeFrameGpu(const FrameParams& f, std::uint32_t vertexCount, std::uint32_t triangleCount) {
    gpu::FrameGpu g{};
    g.viewProj = projectionMatrix(f.camera, f.width, f.height) * viewMatrix(f.camera);
    g.eye = glm::vec4(f.camera.eye, 1.0f);
    g.ambient = glm::vec4(f.ambient, 0.0f);
    g.background = glm::vec4(f.background, 1.0f);
    // Guard band: |window - centre| <= kGuardBandPixels, i.e. |ndc| <= 2 G / size.
    g.viewport = glm::vec4(float(f.width), float(f.height), 2.0f * gpu::kGuardBandPixels / float(f.width),
                           2.0f * gpu::kGuardBandPixels / float(f.height));
    g.size = glm::uvec4(f.width, f.height, (f.width + gpu::kTileSize - 1) / gpu::kTileSize,
                        (f.height + gpu::kTileSize - 1) / gpu::kTileSize);
    g.counts = glm::uvec4(vertexCount, triangleCount, std::uint32_t(f.lights.size()), 0);
    g.options =
        glm::uvec4(f.interpolation == Interpolation::Perspective ? gpu::kInterpolationPerspective
                                                                 : gpu::kInterpolationScreen,
                   f.cull == Cull::Back ? gpu::kCullBack : gpu::kCullNone, 0, f.twoSided ? 1u : 0u);
    g.depthRange = glm::vec4(f.camera.zNear, f.camera.zFar, 0.0f, 0.0f);
    return g;
}

std::vector<gpu::ItemGpu> makeItemsGpu(const FrameParams& f, std::uint32_t itemCount) {
    if (f.materials.size() != itemCount || f.shading.size() != itemCount)
        throw std::invalid_argument("frame has " + std::to_string(f.materials.size()) + " materials and " +
                                    std::to_string(f.shading.size()) + " shading models for " +
                                    std::to_string(itemCount) + " draw items");
    std::vector<gpu::ItemGpu> items(std::max<std::uint32_t>(itemCount, 1));
    for (std::uint32_t i = 0; i < itemCount; ++i) {
        const Material& m = f.materials[i];
        items[i].ka = glm::vec4(m.ka, 0.0f);
        items[i].kd = glm::vec4(m.kd, m.transparency);
        items[i].ks = glm::vec4(m.ks, m.shininess);
        items[i].info =
            glm::uvec4(std::uint32_t(f.shading[i]),
                       m.specular == Specular::Blinn ? gpu::kSpecularBlinn : gpu::kSpecularPhong, 0, 0);
    }
    return items;
}

static_assert(std::uint32_t(Shading::Constant) == gpu::kShadingConstant);
static_assert(std::uint32_t(Shading::Flat) == gpu::kShadingFlat);
static_assert(std::uint32_t(Shading::Gouraud) == gpu::kShadingGouraud);
static_assert(std::uint32_t(Shading::Phong) == gpu::kShadingPhong);
static_assert(std::uint32_t(Shading::Normals) == gpu::kShadingNormals);
static_assert(std::uint32_t(Shading::Depth) == gpu::kShadingDepth);
static_assert(std::uint32_t(Shading::Triangles) == gpu::kShadingTriangles);
static_assert(std::uint32_t(Shading::PhongFast) == gpu::kShadingPhongFast);
static_assert(std::uint32_t(Shading::PhongFast) + 1 == gpu::kShadingModels);

std::vector<gpu::LightGpu> makeLightsGpu(const FrameParams& f) {
    std::vector<gpu::LightGpu> lights(std::max<std::size_t>(f.lights.size(), 1));
    for (std::size_t i = 0; i < f.lights.size(); ++i) {
        const Light& l = f.lights[i];
        gpu::LightGpu& g = lights[i];
        if (l.type == Light::Type::Directional)
            g.position = glm::vec4(-glm::normalize(l.direction), 0.0f);
        else
            g.position = glm::vec4(l.position, 1.0f);
        g.intensity = glm::vec4(l.intensity, 0.0f);
        g.attenuation = glm::vec4(l.attenuation, 0.0f);
        // A point light is the spot that holds every direction, with e = 0 (lighting.h).
        g.spot = glm::vec4(0.0f, 0.0f, 0.0f, -1.0f);
        if (l.type == Light::Type::Spot) {
            // In double: a direction near FLT_MAX or 1e-40 normalises without overflow or underflow.
            g.spot = glm::vec4(glm::vec3(glm::normalize(glm::dvec3(l.direction))),
                               float(std::cos(glm::radians(double(l.coneDeg)))));
            g.attenuation.w = l.exponent;
        }
    }
    return lights;
}

bool uploadLights(const vk::Context& ctx, VkCommandPool pool, vk::Buffer& lights, const FrameParams& f,
                  std::size_t& bytes) {
    std::vector<gpu::LightGpu> data = makeLightsGpu(f);
    bytes = data.size() * sizeof(gpu::LightGpu);
    bool recreated = false;
    if (lights.size < bytes) {
        vkDeviceWaitIdle(ctx.device);
        vk::destroyBuffer(lights, ctx);
        // The compute passes may read it through a texel view too (texels.h).
        vk::createBuffer(lights, ctx, bytes,
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                         vk::MemoryUse::Device);
        recreated = true;
    }
    vk::uploadBuffer(ctx, pool, lights, data.data(), bytes);
    return recreated;
}

std::uint32_t lightingFeatures(const FrameParams& f) {
    std::uint32_t features = f.twoSided ? gpu::kLightingTwoSided : 0u;
    for (const Light& l : f.lights)
        if (l.type == Light::Type::Spot) features |= gpu::kLightingSpot;
    for (const Material& m : f.materials)
        if (m.specular == Specular::Blinn) features |= gpu::kLightingBlinn;
    return features;
}

void createUniformLights(vk::Buffer& lights, const vk::Context& ctx) {
    vk::createBuffer(lights, ctx, gpu::kMaxUniformLights * sizeof(gpu::LightGpu), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                     vk::MemoryUse::Device);
}

std::size_t uploadUniformLights(const vk::Context& ctx, VkCommandPool pool, vk::Buffer& lights, const FrameParams& f) {
    std::vector<gpu::LightGpu> data = makeLightsGpu(f);
    data.resize(std::min<std::size_t>(data.size(), gpu::kMaxUniformLights));
    vk::uploadBuffer(ctx, pool, lights, data.data(), data.size() * sizeof(gpu::LightGpu));
    return data.size() * sizeof(gpu::LightGpu);
}

bool hasTransparency(const FrameParams& f) {
    return std::any_of(f.materials.begin(), f.materials.end(), [](const Material& m) { return m.transparency > 0.0f; });
}

bool usesFastPhong(const FrameParams& f) {
    return std::find(f.shading.begin(), f.shading.end(), Shading::PhongFast) != f.shading.end();
}

void createFastPhong(FastPhongPass& p, const vk::Context& ctx, const vk::PipelineLayout& layout) {
    // Constants 2-5 of bindings.h: any model, clipping (unused), the storage lights, every feature.
    const std::uint32_t spec[] = {gpu::kFrameModelAny, 1, 1, gpu::kLightingAll};
    vk::createComputeProgram(p.program, ctx, layout, kSpv_fastphong_comp, gpu::kGroupSize1D, 1, spec);
    sizeFastPhong(p, ctx, 0);
}

void destroyFastPhong(FastPhongPass& p, const vk::Context& ctx) {
    vk::destroyProgram(p.program, ctx);
    vk::destroyBuffer(p.buffer, ctx);
}

bool sizeFastPhong(FastPhongPass& p, const vk::Context& ctx, std::uint32_t triangleCount) {
    const VkDeviceSize bytes = sizeof(gpu::FastPhongCounts) + 4 * ((VkDeviceSize(triangleCount) + 31) / 32 + 1);
    if (p.buffer.buffer && p.buffer.size >= bytes) return false;
    vk::destroyBuffer(p.buffer, ctx);
    vk::createBuffer(p.buffer, ctx, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                     vk::MemoryUse::Device);
    return true;
}

void recordFastPhong(VkCommandBuffer cmd, const vk::Context& ctx, const FastPhongPass& p,
                     const vk::PipelineLayout& layout, const GpuGeometry& g, VkShaderStageFlags pushStages,
                     VkPipelineStageFlags dstStages) {
    VkMemoryBarrier b = {VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    // The previous frame's reads are done before the clear.
    b.srcAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT;
    b.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    vkCmdPipelineBarrier(cmd, dstStages | VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &b, 0,
                         nullptr, 0, nullptr);
    vkCmdFillBuffer(cmd, p.buffer.buffer, 0, VK_WHOLE_SIZE, 0u);
    b.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &b, 0,
                         nullptr, 0, nullptr);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.program.pipeline);
    for (std::uint32_t i = 0; i < g.batches.size(); ++i) {
        const GpuBatch& batch = g.batches[i];
        if (batch.triangleCount == 0) continue;
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout.layout, 0, 1, &layout.sets[i], 0,
                                nullptr);
        vk::Groups1D groups = vk::groups1D(ctx, p.program, batch.triangleCount);
        PassPush push = {batch.triangleCount, 0, groups.stride, batch.firstTriangle, 0};
        vkCmdPushConstants(cmd, layout.layout, pushStages, 0, sizeof push, &push);
        vk::dispatch1D(cmd, groups);
    }
    b.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, dstStages | VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1,
                         &b, 0, nullptr, 0, nullptr);
}

void readFastPhong(const vk::Context& ctx, VkCommandPool pool, const FastPhongPass& p, FrameStats& stats) {
    gpu::FastPhongCounts counts{};
    vk::readBuffer(ctx, pool, p.buffer, &counts, sizeof counts);
    stats.fastPhongTriangles = counts.triangles;
    stats.fastPhongFallbacks = counts.fallbacks;
}

void checkImageSize(const vk::Context& ctx, int width, int height, std::size_t bytesPerPixel) {
    const std::uint32_t limit = ctx.properties.limits.maxImageDimension2D;
    if (width <= 0 || height <= 0 || std::uint32_t(width) > limit || std::uint32_t(height) > limit)
        throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                         " is beyond the device's limit of " + std::to_string(limit) + " pixels a side");
    // Budget: per-pixel buffers may use at most half of the largest device heap.
    VkDeviceSize heap = 0;
    for (std::uint32_t i = 0; i < ctx.memoryProperties.memoryHeapCount; ++i)
        heap = std::max(heap, ctx.memoryProperties.memoryHeaps[i].size);
    double need = double(width) * double(height) * double(bytesPerPixel);
    if (need > double(heap) / 2)
        throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) + " needs " +
                         std::to_string(std::llround(need / 1048576.0)) + " MiB, beyond the memory budget of " +
                         std::to_string(heap / 2 / 1048576) + " MiB (half the device's largest heap)");
}

} // namespace vkshade
