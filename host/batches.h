// Splitting geometry into batches that the device's buffers hold: every
// per-vertex and per-triangle buffer of a batch stays within one storage
// buffer range and one allocation, so a mesh of any size renders as a
// sequence of batches (up to what memory holds) instead of being refused.
// Triangles keep their global index (the depth tie-break) across batches.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "geometry.h"

namespace vkshade {

struct BatchLimits {
    std::uint64_t maxTriangles = 0; // per batch, >= 1
    std::uint64_t maxVertices = 0;  // per batch, >= 3
};

// The limits for a backend whose largest per-vertex and per-triangle buffer
// elements are vertexBytes and triangleBytes, when one buffer may hold
// bufferBytes (the device's maxStorageBufferRange and maxMemoryAllocationSize);
// maxTriangles > 0 caps the triangles of a batch further (RendererOptions).
BatchLimits batchLimits(std::uint64_t bufferBytes, std::uint32_t vertexBytes, std::uint32_t triangleBytes,
                        std::uint64_t maxTriangles);

struct BatchPlan {
    std::uint32_t firstTriangle = 0; // global index of the batch's first triangle
    std::uint32_t triangleCount = 0;
    std::uint32_t vertexCount = 0;
    bool identity = false; // the whole geometry in one batch, with its own vertex indices
};

// Consecutive triangle ranges, each as long as the limits allow (greedy in
// triangle order). Geometry that fits is one identity batch. Never empty.
std::vector<BatchPlan> planBatches(const Geometry& geometry, const BatchLimits& limits);

// A batch's buffer contents, with vertex indices local to the batch.
struct BatchData {
    std::vector<glm::vec4> positions;  // world xyz, w = draw item (uint bits)
    std::vector<glm::vec4> normals;    // world unit normal, w = 0
    std::vector<glm::uvec4> triangles; // i0, i1, i2 (local), draw item
};

// scratch is a per-vertex map reused across the calls of one upload (it is
// resized to the vertex count and left all ~0u).
BatchData buildBatch(const Geometry& geometry, const BatchPlan& plan, std::vector<std::uint32_t>& scratch);

} // namespace vkshade
