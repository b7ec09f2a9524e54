// libFuzzer target: the mesh loader (assimp and vkshade's checks after it),
// then world geometry and averaged normals of what it returns. The first byte
// picks the file's extension (0xf0 and above: .glb, so that the corpus's
// earlier inputs keep theirs) and the scene's normals mode; the rest is the
// file. An InputError is the expected answer to bad input; a crash, a
// sanitizer report, any other exception or a non-finite position is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "error.h"
#include "geometry.h"
#include "mesh.h"
#include "scene.h"

namespace {

namespace fs = std::filesystem;

constexpr const char* kExtensions[] = {".obj", ".off", ".ply", ".stl", ".gltf"};
constexpr vkshade::NormalsMode kNormals[] = {vkshade::NormalsMode::Auto, vkshade::NormalsMode::Average,
                                             vkshade::NormalsMode::Provided};

// A folder per process that holds the input for the length of one run (files
// it names, an MTL or a glTF buffer, resolve next to it); removed after each
// run, so that it outlives only a run that crashed, with that run's input.
struct InputFolder {
    fs::path dir = fs::temp_directory_path() / ("vkshade-fuzz-mesh-" + std::to_string(::getpid()));
    InputFolder() { fs::create_directories(dir); }
    ~InputFolder() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void check(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "fuzz_mesh: %s\n", what);
        std::abort();
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const InputFolder folder;
    const fs::path file = folder.dir / (std::string("input") + (data[0] >= 0xf0 ? ".glb" : kExtensions[data[0] % 5]));
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    }
    try {
        vkshade::Mesh mesh = vkshade::loadMesh(file);
        for (const vkshade::MeshPart& part : mesh.parts) {
            check(!part.triangles.empty(), "a mesh part without triangles");
            check(part.normals.empty() || part.normals.size() == part.positions.size(),
                  "normals and positions differ in count");
            for (const glm::vec3& p : part.positions)
                check(finite(p), "a non-finite position from loadMesh");
            for (const glm::uvec3& t : part.triangles)
                check(t.x < part.positions.size() && t.y < part.positions.size() &&
                          t.z < part.positions.size(),
                      "a triangle index out of range from loadMesh");
        }

        vkshade::Scene scene;
        scene.file = "fuzz.json";
        scene.width = scene.height = 64;
        scene.normals = kNormals[(data[0] / 5) % 3];
        vkshade::SceneObject object;
        object.mesh = file;
        scene.objects.push_back(object);
        std::vector<vkshade::Mesh> meshes;
        meshes.push_back(mesh);
        vkshade::Geometry g = vkshade::buildGeometry(scene, meshes);
        check(g.normals.size() == g.positions.size(), "geometry normals and positions differ in count");
        for (const glm::vec3& p : g.positions)
            check(finite(p), "a non-finite world position");
        for (const glm::vec3& n : g.normals) {
            check(finite(n), "a non-finite world normal");
            const float len = glm::length(n);
            check(len == 0.0f || std::abs(len - 1.0f) < 1e-3f, "a world normal neither unit nor zero");
        }
        for (const glm::uvec4& t : g.triangles)
            check(t.x < g.positions.size() && t.y < g.positions.size() && t.z < g.positions.size() &&
                      t.w < g.items.size(),
                  "a geometry index out of range");

        for (const vkshade::MeshPart& part : mesh.parts)
            for (const glm::vec3& n : vkshade::averageNormals(part.positions, part.triangles))
                check(finite(n), "a non-finite averaged normal");
    } catch (const vkshade::InputError&) {
    }
    return 0;
}
