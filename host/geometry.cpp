#include "geometry.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include <glm/gtc/matrix_inverse.hpp>

#include "error.h"

namespace vkshade {

namespace {

// A vertex whose summed facet normals are shorter than this gets the zero
// vector: the facets cancel (their sum of unit normals is 0 up to rounding).
constexpr double kCancelEpsilon = 1e-9;

// IEEE bits with -0 mapped to +0, so that equal coordinates have equal keys.
std::uint32_t coordinateKey(float f) {
    return f == 0.0f ? 0u : std::bit_cast<std::uint32_t>(f);
}

// Unit cross(p1 - p0, p2 - p0) in double; zero when degenerate or not finite.
glm::dvec3 unitFacetNormal(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2) {
    glm::dvec3 a = glm::dvec3(p0);
    glm::dvec3 n = glm::cross(glm::dvec3(p1) - a, glm::dvec3(p2) - a);
    double len = glm::length(n);
    if (!(len > 0.0) || !std::isfinite(len)) return glm::dvec3(0.0);
    return n / len;
}

bool finite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Unit length, or zero where the direction is undefined.
glm::vec3 normalisedOrZero(glm::dvec3 n) {
    double len = glm::length(n);
    if (!(len > 0.0) || !std::isfinite(len)) return glm::vec3(0.0f);
    return glm::vec3(n / len);
}

std::string skippedWarning(const std::filesystem::path& file, std::size_t n) {
    return file.string() + ": skipped " + std::to_string(n) + (n == 1 ? " face" : " faces") +
           " (points, lines or invalid)";
}

Geometry build(const Scene& scene, std::span<const Mesh* const> meshes) {
    if (meshes.size() != scene.objects.size())
        throw std::invalid_argument("buildGeometry: one mesh per scene object expected");
    constexpr std::size_t kMaxIndex = std::numeric_limits<std::uint32_t>::max();

    Geometry g;
    std::size_t vertexCount = 0, triangleCount = 0, partCount = 0;
    for (const Mesh* m : meshes)
        for (const MeshPart& part : m->parts) {
            vertexCount += part.positions.size();
            triangleCount += part.triangles.size();
            ++partCount;
        }
    g.positions.reserve(vertexCount);
    g.normals.reserve(vertexCount);
    g.triangles.reserve(triangleCount);
    g.items.reserve(partCount);

    std::set<std::filesystem::path> warned;
    for (std::size_t oi = 0; oi < scene.objects.size(); ++oi) {
        const SceneObject& object = scene.objects[oi];
        const Mesh& mesh = *meshes[oi];
        const std::string name = object.mesh.string();
        if (mesh.skippedFaces > 0 && warned.insert(object.mesh).second)
            g.warnings.push_back(skippedWarning(object.mesh, mesh.skippedFaces));

        const glm::dmat4 m = glm::dmat4(modelMatrix(object.transform));
        const glm::dmat3 normalMatrix = glm::inverseTranspose(glm::dmat3(m));

        // Which parts use their own normals; the rest are averaged over the
        // whole object's world-space facets.
        std::vector<bool> provided(mesh.parts.size());
        bool anyAveraged = false;
        for (std::size_t pi = 0; pi < mesh.parts.size(); ++pi) {
            const MeshPart& part = mesh.parts[pi];
            const bool has = !part.normals.empty() && part.normals.size() == part.positions.size();
            if (scene.normals == NormalsMode::Provided && !has)
                throw InputError(name + ": has no vertex normals (scene \"normals\": \"provided\")");
            provided[pi] = has && scene.normals != NormalsMode::Average;
            anyAveraged = anyAveraged || !provided[pi];
        }

        // World positions beyond float range (a huge scale times a far vertex)
        // become zero and their triangles are dropped, so that every buffer
        // the renderer sees is finite.
        const std::size_t objectFirst = g.positions.size();
        std::vector<glm::uvec3> objectTriangles;
        std::vector<bool> inRange; // per object-local vertex
        std::size_t outOfRange = 0;
        auto usable = [&](glm::uvec3 t, std::size_t base) {
            return inRange[base + t.x] && inRange[base + t.y] && inRange[base + t.z];
        };
        for (const MeshPart& part : mesh.parts) {
            const std::size_t base = g.positions.size() - objectFirst;
            if (g.positions.size() + part.positions.size() > kMaxIndex)
                throw InputError(name + ": too many vertices in the scene");
            for (const glm::vec3& p : part.positions) {
                const glm::vec3 w(m * glm::dvec4(p, 1.0));
                const bool ok = finite(w);
                inRange.push_back(ok);
                g.positions.push_back(ok ? w : glm::vec3(0.0f));
            }
            for (const glm::uvec3& t : part.triangles) {
                if (t.x >= part.positions.size() || t.y >= part.positions.size() ||
                    t.z >= part.positions.size())
                    throw InputError(name + ": triangle index out of range");
                if (!usable(t, base)) {
                    ++outOfRange;
                    continue;
                }
                if (anyAveraged) objectTriangles.push_back(t + glm::uvec3(static_cast<std::uint32_t>(base)));
            }
        }
        if (outOfRange > 0)
            g.warnings.push_back(name + ": skipped " + std::to_string(outOfRange) +
                                 (outOfRange == 1 ? " face" : " faces") +
                                 " whose world coordinates overflow a float (object " + std::to_string(oi) +
                                 "'s transform)");
        std::vector<glm::vec3> averaged;
        if (anyAveraged)
            averaged = averageNormals(std::span(g.positions).subspan(objectFirst), objectTriangles);

        std::size_t base = objectFirst;
        for (std::size_t pi = 0; pi < mesh.parts.size(); ++pi) {
            const MeshPart& part = mesh.parts[pi];
            if (provided[pi]) {
                for (const glm::vec3& n : part.normals)
                    g.normals.push_back(normalisedOrZero(normalMatrix * glm::dvec3(n)));
            } else {
                auto first = averaged.begin() + static_cast<std::ptrdiff_t>(base - objectFirst);
                g.normals.insert(g.normals.end(), first,
                                 first + static_cast<std::ptrdiff_t>(part.positions.size()));
            }

            DrawItem item;
            if (part.material) item.material = *part.material;
            const MaterialOverride& o = object.material;
            if (o.ka) item.material.ka = *o.ka;
            if (o.kd) item.material.kd = *o.kd;
            if (o.ks) item.material.ks = *o.ks;
            if (o.shininess) item.material.shininess = *o.shininess;
            if (o.specular) item.material.specular = *o.specular;
            if (o.transparency) item.material.transparency = *o.transparency;
            item.shading = object.shading.value_or(scene.shading);
            if (g.triangles.size() + part.triangles.size() > kMaxIndex)
                throw InputError(name + ": too many triangles in the scene");
            item.firstTriangle = static_cast<std::uint32_t>(g.triangles.size());

            const auto itemIndex = static_cast<std::uint32_t>(g.items.size());
            const auto offset = static_cast<std::uint32_t>(base);
            for (const glm::uvec3& t : part.triangles)
                if (usable(t, base - objectFirst))
                    g.triangles.emplace_back(t.x + offset, t.y + offset, t.z + offset, itemIndex);
            item.triangleCount = static_cast<std::uint32_t>(g.triangles.size() - item.firstTriangle);
            g.items.push_back(item);
            base += part.positions.size();
        }
    }
    return g;
}

} // namespace

glm::vec3 facetNormal(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2) {
    return glm::vec3(unitFacetNormal(p0, p1, p2));
}

std::vector<glm::vec3> averageNormals(std::span<const glm::vec3> positions,
                                      std::span<const glm::uvec3> triangles) {
    const std::size_t n = positions.size();

    // Group vertices by equal position: sort (x, y, z, index) by coordinate
    // bits, then number the runs of equal keys. O(n log n).
    struct Key {
        std::uint32_t x, y, z, index;
    };
    std::vector<Key> keys(n);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec3& p = positions[i];
        keys[i] = {coordinateKey(p.x), coordinateKey(p.y), coordinateKey(p.z), static_cast<std::uint32_t>(i)};
    }
    std::sort(keys.begin(), keys.end(),
              [](const Key& a, const Key& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); });
    std::vector<std::uint32_t> group(n);
    std::uint32_t groups = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (i > 0 && std::tie(keys[i].x, keys[i].y, keys[i].z) !=
                         std::tie(keys[i - 1].x, keys[i - 1].y, keys[i - 1].z))
            ++groups;
        group[keys[i].index] = groups;
    }
    if (n > 0) ++groups;

    // N_v = (N_1 + ... + N_n) / |N_1 + ... + N_n| over the unit normals of the
    // non-degenerate facets at the position. A facet with two corners at one
    // position is degenerate, so each facet adds to a group at most once.
    std::vector<glm::dvec3> sums(groups, glm::dvec3(0.0));
    for (const glm::uvec3& t : triangles) {
        if (t.x >= n || t.y >= n || t.z >= n) continue;
        glm::dvec3 f = unitFacetNormal(positions[t.x], positions[t.y], positions[t.z]);
        if (f == glm::dvec3(0.0)) continue;
        sums[group[t.x]] += f;
        sums[group[t.y]] += f;
        sums[group[t.z]] += f;
    }

    std::vector<glm::vec3> normals(n);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3& s = sums[group[i]];
        double len = glm::length(s);
        normals[i] = len < kCancelEpsilon ? glm::vec3(0.0f) : glm::vec3(s / len);
    }
    return normals;
}

Geometry buildGeometry(const Scene& scene, std::span<const Mesh> meshes) {
    std::vector<const Mesh*> pointers;
    pointers.reserve(meshes.size());
    for (const Mesh& m : meshes)
        pointers.push_back(&m);
    return build(scene, pointers);
}

Geometry loadGeometry(const Scene& scene) {
    std::map<std::filesystem::path, std::size_t> index;
    std::vector<Mesh> distinct;
    std::vector<std::size_t> objectMesh;
    distinct.reserve(scene.objects.size());
    for (const SceneObject& o : scene.objects) {
        auto [it, inserted] = index.try_emplace(o.mesh, distinct.size());
        if (inserted) distinct.push_back(loadMesh(o.mesh));
        objectMesh.push_back(it->second);
    }
    std::vector<const Mesh*> pointers;
    pointers.reserve(objectMesh.size());
    for (std::size_t i : objectMesh)
        pointers.push_back(&distinct[i]);
    return build(scene, pointers);
}

} // namespace vkshade
