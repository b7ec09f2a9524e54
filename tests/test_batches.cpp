// Batch planning (host/batches.h): every triangle lands in exactly one batch,
// in order, no batch exceeds its limits, and each batch's local vertices are
// the geometry's own (position, normal, draw item).
#include <algorithm>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "batches.h"
#include "procedural.h"

namespace vkshade {
namespace {

// `items` spheres of one draw item each (vertices are never shared between items).
Geometry sphereGeometry(std::size_t triangles, int items) {
    Geometry g;
    for (int item = 0; item < items; ++item) {
        MeshPart part = makeSphereWithTriangles(triangles / items);
        const std::uint32_t base = std::uint32_t(g.positions.size());
        for (const glm::vec3& p : part.positions) {
            g.positions.push_back(p + glm::vec3(float(item), 0.0f, 0.0f));
            g.normals.push_back(glm::normalize(p));
        }
        for (const glm::uvec3& t : part.triangles) g.triangles.push_back(glm::uvec4(t + base, std::uint32_t(item)));
    }
    g.items.resize(items);
    return g;
}

void checkPlan(const Geometry& g, const BatchLimits& limits) {
    std::vector<BatchPlan> plans = planBatches(g, limits);
    ASSERT_FALSE(plans.empty());
    std::uint32_t next = 0;
    std::vector<std::uint32_t> scratch;
    for (const BatchPlan& p : plans) {
        EXPECT_EQ(p.firstTriangle, next) << "batches cover the triangles in order";
        next += p.triangleCount;
        EXPECT_LE(p.triangleCount, limits.maxTriangles);
        EXPECT_LE(p.vertexCount, limits.maxVertices);
        BatchData d = buildBatch(g, p, scratch);
        ASSERT_EQ(d.triangles.size(), p.triangleCount);
        ASSERT_EQ(d.positions.size(), p.vertexCount);
        ASSERT_EQ(d.normals.size(), p.vertexCount);
        for (std::uint32_t t = 0; t < p.triangleCount; ++t) {
            const glm::uvec4 global = g.triangles[p.firstTriangle + t], local = d.triangles[t];
            EXPECT_EQ(local.w, global.w);
            for (int k = 0; k < 3; ++k) {
                ASSERT_LT(local[k], d.positions.size());
                EXPECT_EQ(glm::vec3(d.positions[local[k]]), g.positions[global[k]]);
                EXPECT_EQ(glm::vec3(d.normals[local[k]]), g.normals[global[k]]);
                std::uint32_t item;
                std::memcpy(&item, &d.positions[local[k]].w, sizeof item);
                EXPECT_EQ(item, global.w) << "a vertex carries its triangle's draw item";
            }
        }
    }
    EXPECT_EQ(next, g.triangles.size()) << "every triangle is in a batch";
    EXPECT_TRUE(std::all_of(scratch.begin(), scratch.end(), [](std::uint32_t v) { return v == ~0u; }));
}

TEST(Batches, FittingGeometryIsOneIdentityBatch) {
    Geometry g = sphereGeometry(5000, 3);
    std::vector<BatchPlan> plans = planBatches(g, BatchLimits{1u << 20, 1u << 20});
    ASSERT_EQ(plans.size(), 1u);
    EXPECT_TRUE(plans[0].identity);
    EXPECT_EQ(plans[0].triangleCount, g.triangles.size());
    EXPECT_EQ(plans[0].vertexCount, g.positions.size());
    checkPlan(g, BatchLimits{1u << 20, 1u << 20});
}

TEST(Batches, TriangleLimitSplitsInOrder) {
    Geometry g = sphereGeometry(5000, 3);
    checkPlan(g, BatchLimits{777, 1u << 20});
    EXPECT_EQ(planBatches(g, BatchLimits{777, 1u << 20}).size(), (g.triangles.size() + 776) / 777);
}

TEST(Batches, VertexLimitSplits) {
    Geometry g = sphereGeometry(5000, 2);
    checkPlan(g, BatchLimits{1u << 20, 300});
    EXPECT_GT(planBatches(g, BatchLimits{1u << 20, 300}).size(), g.positions.size() / 300);
}

TEST(Batches, OneTrianglePerBatchAtTheSmallestLimits) {
    Geometry g = sphereGeometry(200, 1);
    checkPlan(g, BatchLimits{1, 3});
    EXPECT_EQ(planBatches(g, BatchLimits{1, 3}).size(), g.triangles.size());
}

TEST(Batches, ScatteredIndicesAndRepeatedCorners) {
    // Random triangles over a large vertex pool, some with repeated corners (degenerate).
    Geometry g;
    std::mt19937 rng(7);
    for (int v = 0; v < 3000; ++v) {
        g.positions.push_back(glm::vec3(float(v), float(v % 17), float(v % 5)));
        g.normals.push_back(glm::vec3(0.0f, 0.0f, 1.0f));
    }
    std::uniform_int_distribution<std::uint32_t> pick(0, 2999);
    for (int t = 0; t < 4000; ++t) {
        glm::uvec4 tri(pick(rng), pick(rng), pick(rng), 0);
        if (t % 7 == 0) tri.y = tri.x;
        if (t % 11 == 0) tri.z = tri.y;
        g.triangles.push_back(tri);
    }
    g.items.resize(1);
    checkPlan(g, BatchLimits{500, 1000});
    checkPlan(g, BatchLimits{100000, 7});
}

TEST(Batches, EmptyGeometryIsOneEmptyBatch) {
    Geometry g;
    std::vector<BatchPlan> plans = planBatches(g, BatchLimits{10, 10});
    ASSERT_EQ(plans.size(), 1u);
    EXPECT_EQ(plans[0].triangleCount, 0u);
}

TEST(Batches, LimitsFromBufferBytes) {
    // lavapipe: 128 MiB per storage buffer; the compute backend's largest
    // per-vertex element is VertexOut (48 bytes), per-triangle a uvec4 (16).
    BatchLimits l = batchLimits(128u << 20, 48, 16, 0);
    EXPECT_EQ(l.maxVertices, (128u << 20) / 48);
    EXPECT_EQ(l.maxTriangles, (128u << 20) / 16);
    EXPECT_EQ(batchLimits(128u << 20, 48, 16, 1000).maxTriangles, 1000u);
    EXPECT_EQ(batchLimits(16, 32, 16, 0).maxVertices, 3u) << "a batch holds at least one triangle";
}

} // namespace
} // namespace vkshade
