#include "mesh.h"

#include <cmath>
#include <cstring>
#include <string>
#include <system_error>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <glm/gtc/matrix_inverse.hpp>

#include "error.h"

namespace vkshade {

namespace {

// No normal generation, smoothing, vertex joining or degenerate removal:
// vkshade averages normals itself (spec "Normals") and keeps every face.
constexpr unsigned kImportFlags = aiProcess_Triangulate | aiProcess_ValidateDataStructure;

std::string oneLine(std::string s) {
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 0x20) c = ' ';
    while (!s.empty() && s.back() == ' ')
        s.pop_back();
    return s;
}

// aiMatrix4x4 is row-major (a1..a4 is the first row); glm is column-major.
glm::dmat4 toGlm(const aiMatrix4x4& m) {
    glm::dmat4 r;
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col)
            r[col][row] = m[row][col];
    return r;
}

// The accumulated transform of the first node, depth-first from the root,
// that references each mesh; identity for a mesh no node references.
std::vector<glm::dmat4> meshTransforms(const aiScene& scene) {
    std::vector<glm::dmat4> transforms(scene.mNumMeshes, glm::dmat4(1.0));
    std::vector<bool> seen(scene.mNumMeshes, false);
    struct Entry {
        const aiNode* node;
        glm::dmat4 parent;
    };
    std::vector<Entry> stack;
    if (scene.mRootNode) stack.push_back({scene.mRootNode, glm::dmat4(1.0)});
    while (!stack.empty()) {
        Entry e = stack.back();
        stack.pop_back();
        glm::dmat4 m = e.parent * toGlm(e.node->mTransformation);
        for (unsigned i = 0; i < e.node->mNumMeshes; ++i) {
            unsigned mesh = e.node->mMeshes[i];
            if (mesh < scene.mNumMeshes && !seen[mesh]) {
                seen[mesh] = true;
                transforms[mesh] = m;
            }
        }
        // Children pushed in reverse so that they are visited in order.
        for (unsigned i = e.node->mNumChildren; i-- > 0;)
            stack.push_back({e.node->mChildren[i], m});
    }
    return transforms;
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// assimp's default material: the OBJ and STL importers name it
// AI_DEFAULT_MATERIAL_NAME; the OFF, PLY and glTF importers generate an
// unnamed one (white, or 0.6 grey) for files that have none. So an unnamed
// material counts as the default too, including an unnamed glTF material.
std::optional<Material> meshMaterial(const aiScene& scene, unsigned index) {
    if (scene.mNumMaterials == 0 || index >= scene.mNumMaterials) return std::nullopt;
    const aiMaterial& m = *scene.mMaterials[index];
    aiString name;
    if (m.Get(AI_MATKEY_NAME, name) != AI_SUCCESS || name.length == 0 ||
        std::strcmp(name.C_Str(), AI_DEFAULT_MATERIAL_NAME) == 0)
        return std::nullopt;
    Material out;
    // A field the file lacks (or gives as a non-finite value) keeps Material's default.
    auto colour = [&](const char* key, unsigned type, unsigned idx, glm::vec3& field) {
        aiColor3D c;
        if (m.Get(key, type, idx, c) != AI_SUCCESS) return;
        glm::vec3 v(c.r, c.g, c.b);
        if (finite(v)) field = v;
    };
    colour(AI_MATKEY_COLOR_AMBIENT, out.ka);
    colour(AI_MATKEY_COLOR_DIFFUSE, out.kd);
    colour(AI_MATKEY_COLOR_SPECULAR, out.ks);
    float shininess = 0.0f;
    if (m.Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS && std::isfinite(shininess))
        out.shininess = shininess;
    return out;
}

} // namespace

Mesh loadMesh(const std::filesystem::path& file) {
    const std::string name = file.string();
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) throw InputError(name + ": no such file");
    if (std::filesystem::is_directory(file, ec)) throw InputError(name + ": is a directory");

    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(name, kImportFlags);
    if (!scene) throw InputError(oneLine(name + ": " + importer.GetErrorString()));

    const std::vector<glm::dmat4> transforms = meshTransforms(*scene);
    Mesh out;
    std::size_t triangleCount = 0;
    for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
        const aiMesh& am = *scene->mMeshes[mi];
        const glm::dmat4& m = transforms[mi];
        const bool identity = m == glm::dmat4(1.0);
        const glm::dmat3 normalMatrix = glm::inverseTranspose(glm::dmat3(m));

        MeshPart part;
        part.positions.resize(am.mNumVertices);
        std::vector<bool> valid(am.mNumVertices);
        for (unsigned v = 0; v < am.mNumVertices; ++v) {
            const aiVector3D& a = am.mVertices[v];
            glm::vec3 p(a.x, a.y, a.z);
            if (!identity) p = glm::vec3(m * glm::dvec4(p, 1.0));
            valid[v] = finite(p);
            // Unreferenced once its faces are dropped; zero keeps the buffers finite.
            part.positions[v] = valid[v] ? p : glm::vec3(0.0f);
        }
        if (am.HasNormals()) {
            part.normals.resize(am.mNumVertices);
            for (unsigned v = 0; v < am.mNumVertices; ++v) {
                const aiVector3D& a = am.mNormals[v];
                glm::vec3 n(a.x, a.y, a.z);
                if (!identity) n = glm::vec3(normalMatrix * glm::dvec3(n));
                part.normals[v] = n;
            }
        }
        part.triangles.reserve(am.mNumFaces);
        for (unsigned f = 0; f < am.mNumFaces; ++f) {
            const aiFace& face = am.mFaces[f];
            bool ok = face.mNumIndices == 3;
            for (unsigned k = 0; ok && k < 3; ++k)
                ok = face.mIndices[k] < am.mNumVertices && valid[face.mIndices[k]];
            if (!ok) {
                ++out.skippedFaces;
                continue;
            }
            part.triangles.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
        }
        if (part.triangles.empty()) continue;
        part.material = meshMaterial(*scene, am.mMaterialIndex);
        triangleCount += part.triangles.size();
        out.parts.push_back(std::move(part));
    }
    if (triangleCount == 0)
        throw InputError(name + ": no triangles (" + std::to_string(out.skippedFaces) +
                         " points/lines skipped)");
    return out;
}

} // namespace vkshade
