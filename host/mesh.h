// Triangle meshes loaded through assimp.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "scene.h"

namespace vkshade {

// One assimp mesh: triangles only, in the file's order.
struct MeshPart {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals; // empty when the file provides none
    std::vector<glm::uvec3> triangles;
    std::optional<Material> material; // the mesh's own (MTL Ka Kd Ks Ns); none for assimp's default
};

struct Mesh {
    std::vector<MeshPart> parts; // assimp's meshes in order
    std::size_t skippedFaces = 0; // points, lines and invalid faces that were dropped
};

// Loads a mesh file: OBJ+MTL, OFF, PLY, STL or glTF (.gltf, .glb), by its
// extension; any other is refused. assimp triangulates; it never generates
// or smooths normals. Throws InputError naming the file.
Mesh loadMesh(const std::filesystem::path& file);

} // namespace vkshade
