// World-space geometry ready for upload: every object's meshes transformed,
// normals chosen per the scene's `normals` mode, triangles in draw order.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "mesh.h"
#include "scene.h"

namespace vkshade {

// One (object, mesh part) pair: the unit that has one material and one model.
struct DrawItem {
    Material material;
    Shading shading = Shading::Phong;
    std::uint32_t firstTriangle = 0;
    std::uint32_t triangleCount = 0;
};

struct Geometry {
    std::vector<glm::vec3> positions;   // world space
    std::vector<glm::vec3> normals;     // world space, unit length (zero where undefined)
    std::vector<glm::uvec4> triangles;  // (i0, i1, i2, draw item index), in depth-tie order
    std::vector<DrawItem> items;
    std::vector<std::string> warnings;  // e.g. "bunny.obj: skipped 12 faces (points, lines or invalid)"
};

// Averaged vertex normals (spec "Normals"): N_v = sum N_i / |sum N_i| over the
// unit normals of the non-degenerate facets that share the vertex's position
// (equal coordinates, whatever the indexing). A vertex with no such facet, or
// whose facet normals cancel, gets the zero vector.
std::vector<glm::vec3> averageNormals(std::span<const glm::vec3> positions,
                                      std::span<const glm::uvec3> triangles);

// The facet normal normalise(cross(p1 - p0, p2 - p0)); zero when degenerate.
glm::vec3 facetNormal(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2);

// Builds world-space geometry for a scene whose meshes are already loaded
// (meshes[i] belongs to scene.objects[i]). Throws InputError when `normals`
// is `provided` and a mesh has none.
Geometry buildGeometry(const Scene& scene, std::span<const Mesh> meshes);

// Loads every object's mesh and builds its geometry. Throws InputError.
Geometry loadGeometry(const Scene& scene);

} // namespace vkshade
