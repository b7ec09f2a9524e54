#include "procedural.h"

#include <cmath>

#include <glm/gtc/constants.hpp>

namespace vkshade {

MeshPart makeSphere(float r, int rings, int segments) {
    MeshPart m;
    // Vertex (i, j): latitude i in [0, rings], longitude j in [0, segments) ; poles shared.
    m.positions.push_back({0.0f, r, 0.0f});
    for (int i = 1; i < rings; ++i) {
        float theta = glm::pi<float>() * float(i) / float(rings);
        for (int j = 0; j < segments; ++j) {
            float phi = 2.0f * glm::pi<float>() * float(j) / float(segments);
            m.positions.push_back({r * std::sin(theta) * std::cos(phi), r * std::cos(theta),
                                   -r * std::sin(theta) * std::sin(phi)});
        }
    }
    m.positions.push_back({0.0f, -r, 0.0f});
    auto at = [&](int i, int j) { return std::uint32_t(1 + (i - 1) * segments + (j % segments)); };
    const std::uint32_t south = std::uint32_t(m.positions.size() - 1);
    for (int j = 0; j < segments; ++j) m.triangles.push_back({0, at(1, j), at(1, j + 1)});
    for (int i = 1; i + 1 < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    for (int j = 0; j < segments; ++j) m.triangles.push_back({at(rings - 1, j), south, at(rings - 1, j + 1)});
    return m;
}

MeshPart makeTorus(float R, float r, int rings, int segments) {
    MeshPart m;
    for (int i = 0; i < rings; ++i) {
        float u = 2.0f * glm::pi<float>() * float(i) / float(rings);
        for (int j = 0; j < segments; ++j) {
            float v = 2.0f * glm::pi<float>() * float(j) / float(segments);
            float d = R + r * std::cos(v);
            m.positions.push_back({d * std::cos(u), r * std::sin(v), -d * std::sin(u)});
        }
    }
    auto at = [&](int i, int j) { return std::uint32_t((i % rings) * segments + (j % segments)); };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

MeshPart makeSphereWithTriangles(std::size_t triangles) {
    // 2 s (r - 1) triangles with s = 2 r.
    int rings = std::max(2, int(std::lround(std::sqrt(double(triangles) / 4.0))));
    return makeSphere(1.0f, rings, 2 * rings);
}

MeshPart makeTorusWithTriangles(std::size_t triangles) {
    // 2 r s triangles with r = 2 s.
    int segments = std::max(3, int(std::lround(std::sqrt(double(triangles) / 4.0))));
    return makeTorus(1.0f, 0.4f, 2 * segments, segments);
}

Mesh meshOf(MeshPart part) {
    Mesh m;
    m.parts.push_back(std::move(part));
    return m;
}

} // namespace vkshade
