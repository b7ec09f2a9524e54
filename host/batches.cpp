#include "batches.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace vkshade {

BatchLimits batchLimits(std::uint64_t bufferBytes, std::uint32_t vertexBytes, std::uint32_t triangleBytes,
                        std::uint64_t maxTriangles) {
    BatchLimits l;
    l.maxTriangles = bufferBytes / triangleBytes;
    l.maxVertices = bufferBytes / vertexBytes;
    if (maxTriangles > 0) l.maxTriangles = std::min(l.maxTriangles, maxTriangles);
    // A triangle needs its three vertices in the same batch.
    l.maxTriangles = std::max<std::uint64_t>(l.maxTriangles, 1);
    l.maxVertices = std::max<std::uint64_t>(l.maxVertices, 3);
    return l;
}

std::vector<BatchPlan> planBatches(const Geometry& g, const BatchLimits& limits) {
    const std::size_t triangles = g.triangles.size(), vertices = g.positions.size();
    if (triangles <= limits.maxTriangles && vertices <= limits.maxVertices)
        return {BatchPlan{0, std::uint32_t(triangles), std::uint32_t(vertices), true}};

    // stamp[v] == batch number + 1 when vertex v is already in the current batch.
    std::vector<std::uint32_t> stamp(vertices, 0);
    std::vector<BatchPlan> plans;
    BatchPlan current;
    std::uint32_t id = 1;
    for (std::size_t t = 0; t < triangles; ++t) {
        const glm::uvec4& tri = g.triangles[t];
        auto fresh = [&] {
            std::uint32_t n = 0;
            for (int k = 0; k < 3; ++k) {
                bool repeat = (k > 0 && tri[k] == tri[0]) || (k > 1 && tri[k] == tri[1]);
                if (!repeat && stamp[tri[k]] != id) ++n;
            }
            return n;
        };
        std::uint32_t n = fresh();
        if (current.triangleCount + 1 > limits.maxTriangles || current.vertexCount + n > limits.maxVertices) {
            plans.push_back(current);
            current = BatchPlan{std::uint32_t(t), 0, 0, false};
            ++id;
            n = fresh();
        }
        for (int k = 0; k < 3; ++k) stamp[tri[k]] = id;
        current.triangleCount += 1;
        current.vertexCount += n;
    }
    plans.push_back(current);
    return plans;
}

BatchData buildBatch(const Geometry& g, const BatchPlan& plan, std::vector<std::uint32_t>& scratch) {
    BatchData d;
    const auto first = g.triangles.begin() + plan.firstTriangle;
    const auto last = first + plan.triangleCount;
    auto vertex = [&](std::uint32_t v, std::uint32_t item) {
        float itemBits;
        std::memcpy(&itemBits, &item, sizeof itemBits);
        d.positions.push_back(glm::vec4(g.positions[v], itemBits));
        d.normals.push_back(v < g.normals.size() ? glm::vec4(g.normals[v], 0.0f) : glm::vec4(0.0f));
    };
    if (plan.identity) {
        // Every vertex belongs to the draw item of the triangles that use it.
        std::vector<std::uint32_t> item(g.positions.size(), 0);
        for (auto t = first; t != last; ++t) item[t->x] = item[t->y] = item[t->z] = t->w;
        d.positions.reserve(g.positions.size());
        d.normals.reserve(g.positions.size());
        for (std::uint32_t v = 0; v < g.positions.size(); ++v) vertex(v, item[v]);
        d.triangles.assign(first, last);
        return d;
    }
    scratch.resize(g.positions.size(), ~0u);
    std::vector<std::uint32_t> used; // the batch's global vertices, to reset scratch
    used.reserve(plan.vertexCount);
    d.positions.reserve(plan.vertexCount);
    d.normals.reserve(plan.vertexCount);
    d.triangles.reserve(plan.triangleCount);
    for (auto t = first; t != last; ++t) {
        glm::uvec4 local(0, 0, 0, t->w);
        for (int k = 0; k < 3; ++k) {
            std::uint32_t v = (*t)[k];
            if (scratch[v] == ~0u) {
                scratch[v] = std::uint32_t(used.size());
                used.push_back(v);
                vertex(v, t->w);
            }
            local[k] = scratch[v];
        }
        d.triangles.push_back(local);
    }
    for (std::uint32_t v : used) scratch[v] = ~0u;
    if (used.size() != plan.vertexCount) throw std::logic_error("buildBatch: the plan's vertex count is wrong");
    return d;
}

} // namespace vkshade
