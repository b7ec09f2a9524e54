// Mesh loading through assimp, averaged normals (spec "Normals") and the
// world-space geometry built from a scene.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "error.h"
#include "geometry.h"
#include "mesh.h"
#include "scene.h"

namespace vkshade {
namespace {

std::filesystem::path sourceDir() {
    if (const char* s = std::getenv("VKSHADE_SOURCE_DIR")) return s;
    return std::filesystem::path(__FILE__).parent_path().parent_path();
}

std::filesystem::path data(const char* name) {
    return sourceDir() / "tests" / "data" / name;
}

void expectNear(glm::vec3 a, glm::vec3 b, float eps = 1e-6f) {
    EXPECT_LT(glm::length(a - b), eps)
        << "(" << a.x << ", " << a.y << ", " << a.z << ") vs (" << b.x << ", " << b.y << ", " << b.z << ")";
}

std::string inputErrorOf(const std::filesystem::path& file) {
    try {
        loadMesh(file);
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no InputError for " << file;
    return {};
}

// A scene with one object per mesh, all at the origin.
Scene sceneWithObjects(std::size_t n) {
    Scene s;
    s.width = s.height = 16;
    s.objects.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        s.objects[i].mesh = "mesh" + std::to_string(i) + ".obj";
    return s;
}

MeshPart triangle(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    MeshPart p;
    p.positions = {a, b, c};
    p.triangles = {{0, 1, 2}};
    return p;
}

TEST(FacetNormal, CounterClockwiseAndDegenerate) {
    expectNear(facetNormal({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), {0, 0, 1});
    expectNear(facetNormal({0, 0, 0}, {0, 1, 0}, {1, 0, 0}), {0, 0, -1});
    expectNear(facetNormal({1, 1, 1}, {1, 1, 1}, {2, 3, 4}), glm::vec3(0.0f));
    expectNear(facetNormal({0, 0, 0}, {1, 1, 1}, {2, 2, 2}), glm::vec3(0.0f));
    // Unit length regardless of size.
    expectNear(facetNormal({0, 0, 0}, {1e-3f, 0, 0}, {0, 0, -1e-3f}), {0, 1, 0});
}

TEST(AverageNormals, CubeCorner) {
    // Three faces of a cube meeting at the origin, one triangle each, facing outward (-x, -y, -z).
    std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    std::vector<glm::uvec3> t = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}};
    std::vector<glm::vec3> n = averageNormals(p, t);
    ASSERT_EQ(n.size(), 4u);
    expectNear(n[0], glm::normalize(glm::vec3(-1, -1, -1)));
    expectNear(n[1], glm::normalize(glm::vec3(0, -1, -1))); // on the -z and -y faces
    expectNear(n[2], glm::normalize(glm::vec3(-1, 0, -1)));
    expectNear(n[3], glm::normalize(glm::vec3(-1, -1, 0)));
}

TEST(AverageNormals, EachFacetCountsOnceWhateverItsArea) {
    // A huge facet in z = 0 and a tiny one in x = 0 share the origin.
    std::vector<glm::vec3> p = {{0, 0, 0}, {1000, 0, 0}, {0, 1000, 0}, {0, 1e-3f, 0}, {0, 0, 1e-3f}};
    std::vector<glm::uvec3> t = {{0, 1, 2}, {0, 3, 4}};
    std::vector<glm::vec3> n = averageNormals(p, t);
    expectNear(n[0], glm::normalize(glm::vec3(1, 0, 1)));
    expectNear(n[1], {0, 0, 1});
    expectNear(n[4], {1, 0, 0});
}

TEST(AverageNormals, EqualPositionsAreOneVertex) {
    // Two facets with separate indices meet at (0, 0, 0) and (-0, 0, 0): one position.
    std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-0.0f, 0, 0}, {0, 0, 1}, {1, 0, 0}};
    std::vector<glm::uvec3> t = {{0, 1, 2}, {3, 4, 5}};
    std::vector<glm::vec3> n = averageNormals(p, t);
    const glm::vec3 shared = glm::normalize(glm::vec3(0, 1, 1)); // (0, 0, 1) and (0, 1, 0)
    expectNear(n[0], shared);
    expectNear(n[3], shared);
    expectNear(n[1], shared);
    expectNear(n[5], shared);
    expectNear(n[2], {0, 0, 1});
    expectNear(n[4], {0, 1, 0});
}

TEST(AverageNormals, DegenerateFacetsAreIgnored) {
    std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}, {2, 0, 0}, {7, 7, 7}};
    std::vector<glm::uvec3> t = {
        {0, 1, 2}, {0, 1, 4}, // collinear
        {0, 3, 3},            // repeated index
        {5, 5, 5}, {0, 3, 9}, // out of range
    };
    std::vector<glm::vec3> n = averageNormals(p, t);
    expectNear(n[0], {0, 0, 1});
    expectNear(n[1], {0, 0, 1});
    expectNear(n[3], glm::vec3(0.0f)); // only on degenerate facets
    expectNear(n[4], glm::vec3(0.0f));
    expectNear(n[5], glm::vec3(0.0f));
}

TEST(AverageNormals, CancellingAndUnusedVerticesGetZero) {
    // The same facet twice, once each way round: the normals cancel.
    std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3, 3, 3}};
    std::vector<glm::uvec3> t = {{0, 1, 2}, {0, 2, 1}};
    std::vector<glm::vec3> n = averageNormals(p, t);
    for (const glm::vec3& v : n)
        expectNear(v, glm::vec3(0.0f));
}

TEST(AverageNormals, LargeUnindexedGrid) {
    // 2 * 300 * 300 triangles with three vertices each, as STL files come.
    const int k = 300;
    std::vector<glm::vec3> p;
    std::vector<glm::uvec3> t;
    std::mt19937 rng{1337};
    std::uniform_real_distribution<float> jitter(-0.2f, 0.2f);
    std::vector<float> h((k + 1) * (k + 1));
    for (float& v : h)
        v = jitter(rng);
    auto at = [&](int i, int j) { return glm::vec3(i, h[i * (k + 1) + j], -j); };
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
            glm::vec3 a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            for (glm::vec3 q : {a, b, c, a, c, d})
                p.push_back(q);
            auto base = static_cast<std::uint32_t>(p.size() - 6);
            t.push_back({base, base + 1, base + 2});
            t.push_back({base + 3, base + 4, base + 5});
        }
    std::vector<glm::vec3> n = averageNormals(p, t);
    ASSERT_EQ(n.size(), p.size());
    // Copies of one position agree and face up.
    for (std::size_t i = 0; i < 6; ++i)
        EXPECT_GT(n[i].y, 0.5f);
    const std::size_t centre =
        (static_cast<std::size_t>(k / 2) * k + k / 2) * 6; // corner a of quad (k/2, k/2)
    const std::size_t left =
        (static_cast<std::size_t>(k / 2 - 1) * k + k / 2) * 6 + 1; // corner b of quad (k/2-1, k/2)
    ASSERT_EQ(p[centre], p[left]);
    EXPECT_EQ(n[centre], n[left]);
    EXPECT_NEAR(glm::length(n[centre]), 1.0f, 1e-6f);
}

TEST(BuildGeometry, TransformsOffsetsAndItems) {
    Scene s = sceneWithObjects(2);
    s.shading = Shading::Gouraud;
    s.objects[0].transform.translate = {10, 0, 0};
    s.objects[1].shading = Shading::Flat;
    Mesh a;
    a.parts.push_back(triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
    a.parts.push_back(triangle({0, 0, 0}, {0, 1, 0}, {0, 0, 1}));
    Mesh b;
    b.parts.push_back(triangle({0, 0, 0}, {1, 0, 0}, {0, 0, -1}));
    std::vector<Mesh> meshes = {a, b};
    Geometry g = buildGeometry(s, meshes);

    ASSERT_EQ(g.positions.size(), 9u);
    ASSERT_EQ(g.normals.size(), 9u);
    ASSERT_EQ(g.items.size(), 3u);
    ASSERT_EQ(g.triangles.size(), 3u);
    expectNear(g.positions[1], {11, 0, 0});
    expectNear(g.positions[6], {0, 0, 0});
    EXPECT_EQ(g.triangles[0], glm::uvec4(0, 1, 2, 0));
    EXPECT_EQ(g.triangles[1], glm::uvec4(3, 4, 5, 1));
    EXPECT_EQ(g.triangles[2], glm::uvec4(6, 7, 8, 2));
    for (std::uint32_t i = 0; i < 3; ++i) {
        EXPECT_EQ(g.items[i].firstTriangle, i);
        EXPECT_EQ(g.items[i].triangleCount, 1u);
    }
    EXPECT_EQ(g.items[0].shading, Shading::Gouraud);
    EXPECT_EQ(g.items[1].shading, Shading::Gouraud);
    EXPECT_EQ(g.items[2].shading, Shading::Flat);

    // Averaging spans the parts of one object (they share (10, 0, 0) and (10, 1, 0)) ...
    expectNear(g.normals[0], glm::normalize(glm::vec3(1, 0, 1)));
    expectNear(g.normals[3], glm::normalize(glm::vec3(1, 0, 1)));
    expectNear(g.normals[2], glm::normalize(glm::vec3(1, 0, 1)));
    expectNear(g.normals[1], {0, 0, 1});
    // ... but not objects: object 1 alone at the origin.
    expectNear(g.normals[6], {0, 1, 0});
    EXPECT_TRUE(g.warnings.empty());
}

TEST(BuildGeometry, FacesBeyondFloatRangeAreDropped) {
    // Scale 1e30 takes the vertex at x = 1e10 to 1e40: not a float.
    Scene s = sceneWithObjects(1);
    s.objects[0].transform.scale = glm::vec3(1e30f);
    Mesh m;
    m.parts.push_back(triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
    m.parts[0].positions.push_back({1e10f, 0, 0});
    m.parts[0].triangles.push_back({0, 3, 2});
    m.parts.push_back(triangle({1e10f, 0, 0}, {0, 1e10f, 0}, {0, 0, 1}));
    Geometry g = buildGeometry(s, std::vector<Mesh>{m});
    ASSERT_EQ(g.triangles.size(), 1u);
    EXPECT_EQ(g.triangles[0], glm::uvec4(0, 1, 2, 0));
    ASSERT_EQ(g.items.size(), 2u);
    EXPECT_EQ(g.items[0].triangleCount, 1u);
    EXPECT_EQ(g.items[1].firstTriangle, 1u);
    EXPECT_EQ(g.items[1].triangleCount, 0u);
    for (const glm::vec3& p : g.positions)
        EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    expectNear(g.positions[1], {1e30f, 0, 0}, 1e24f);
    expectNear(g.normals[0], {0, 0, 1}); // averaged over the triangle that stays
    ASSERT_EQ(g.warnings.size(), 1u);
    EXPECT_NE(g.warnings[0].find("skipped 2 faces whose world coordinates overflow a float"), std::string::npos)
        << g.warnings[0];
}

TEST(BuildGeometry, AveragesWorldSpaceFacets) {
    // Non-uniform scale changes the facet normal; averaging happens after it.
    Scene s = sceneWithObjects(1);
    s.objects[0].transform.scale = {1, 4, 1};
    s.objects[0].transform.rotate = {0, 0, 90};
    Mesh m;
    m.parts.push_back(triangle({1, 0, 0}, {0, 1, 0}, {0, 0, 1}));
    Geometry g = buildGeometry(s, std::vector<Mesh>{m});
    const glm::vec3 expected = facetNormal(g.positions[0], g.positions[1], g.positions[2]);
    expectNear(expected, glm::normalize(glm::vec3(-0.25f, 1, 1)), 1e-5f);
    for (const glm::vec3& n : g.normals)
        expectNear(n, expected);
}

TEST(BuildGeometry, ProvidedNormalsUseTheInverseTranspose) {
    // A facet in the plane x + z = 1 with its normal (1, 0, 1), unnormalised.
    Scene s = sceneWithObjects(1);
    s.objects[0].transform.scale = {2, 1, 1};
    Mesh m;
    m.parts.push_back(triangle({1, 0, 0}, {0, 1, 1}, {0, 0, 1}));
    m.parts[0].normals.assign(3, glm::vec3(1, 0, 1));
    for (NormalsMode mode : {NormalsMode::Auto, NormalsMode::Provided}) {
        s.normals = mode;
        Geometry g = buildGeometry(s, std::vector<Mesh>{m});
        const glm::vec3 facet = facetNormal(g.positions[0], g.positions[1], g.positions[2]);
        expectNear(facet, glm::normalize(glm::vec3(0.5f, 0, 1)));
        for (const glm::vec3& n : g.normals)
            expectNear(n, facet);
    }
}

TEST(BuildGeometry, NormalsModes) {
    Scene s = sceneWithObjects(1);
    Mesh m;
    m.parts.push_back(triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
    m.parts[0].normals = {{1, 0, 0}, {0, 1, 0}, {0, 0, 0}};
    std::vector<Mesh> meshes = {m};

    s.normals = NormalsMode::Auto;
    Geometry g = buildGeometry(s, meshes);
    expectNear(g.normals[0], {1, 0, 0});
    expectNear(g.normals[1], {0, 1, 0});
    expectNear(g.normals[2], glm::vec3(0.0f)); // a zero provided normal stays zero

    s.normals = NormalsMode::Average;
    g = buildGeometry(s, meshes);
    for (const glm::vec3& n : g.normals)
        expectNear(n, {0, 0, 1});

    s.normals = NormalsMode::Provided;
    meshes[0].parts[0].normals.clear();
    try {
        buildGeometry(s, meshes);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "mesh0.obj: has no vertex normals (scene \"normals\": \"provided\")");
    }
    s.normals = NormalsMode::Auto;
    g = buildGeometry(s, meshes);
    for (const glm::vec3& n : g.normals)
        expectNear(n, {0, 0, 1});
}

TEST(BuildGeometry, MaterialPrecedence) {
    Scene s = sceneWithObjects(2);
    Mesh m;
    m.parts.push_back(triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
    m.parts.push_back(triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
    Material own;
    own.ka = {0.1f, 0.2f, 0.3f};
    own.kd = {0.4f, 0.5f, 0.6f};
    own.ks = {0.7f, 0.8f, 0.9f};
    own.shininess = 7.0f;
    m.parts[0].material = own; // part 1 has none
    s.objects[1].material.kd = glm::vec3(1, 0, 0);
    s.objects[1].material.shininess = 99.0f;
    Geometry g = buildGeometry(s, std::vector<Mesh>{m, m});
    ASSERT_EQ(g.items.size(), 4u);
    const Material defaults;

    // Object 0: the part's own material, or the defaults.
    expectNear(g.items[0].material.ka, own.ka);
    expectNear(g.items[0].material.kd, own.kd);
    EXPECT_EQ(g.items[0].material.shininess, 7.0f);
    expectNear(g.items[1].material.kd, defaults.kd);
    expectNear(g.items[1].material.ka, defaults.ka);
    expectNear(g.items[1].material.ks, defaults.ks);
    EXPECT_EQ(g.items[1].material.shininess, defaults.shininess);

    // Object 1: the scene overrides kd and shininess, field by field.
    expectNear(g.items[2].material.ka, own.ka);
    expectNear(g.items[2].material.kd, {1, 0, 0});
    expectNear(g.items[2].material.ks, own.ks);
    EXPECT_EQ(g.items[2].material.shininess, 99.0f);
    expectNear(g.items[3].material.ka, defaults.ka);
    expectNear(g.items[3].material.kd, {1, 0, 0});
    expectNear(g.items[3].material.ks, defaults.ks);
    EXPECT_EQ(g.items[3].material.shininess, 99.0f);
}

// The tetrahedron (0,0,0) (1,0,0) (0,1,0) (0,0,1) in each format: 4 triangles
// whose facet normals point away from the centre.
void expectTetrahedron(const MeshPart& p, glm::vec3 offset = glm::vec3(0.0f)) {
    ASSERT_EQ(p.triangles.size(), 4u);
    const glm::vec3 centre = offset + glm::vec3(0.25f);
    for (const glm::uvec3& t : p.triangles) {
        glm::vec3 a = p.positions[t.x], b = p.positions[t.y], c = p.positions[t.z];
        EXPECT_GT(glm::dot(facetNormal(a, b, c), (a + b + c) / 3.0f - centre), 0.0f);
    }
    for (const glm::vec3& q : p.positions) {
        glm::vec3 l = q - offset;
        EXPECT_TRUE(l == glm::vec3(0) || l == glm::vec3(1, 0, 0) || l == glm::vec3(0, 1, 0) ||
                    l == glm::vec3(0, 0, 1))
            << q.x << " " << q.y << " " << q.z;
    }
}

TEST(LoadMesh, ObjWithMtl) {
    Mesh m = loadMesh(data("materials.obj"));
    EXPECT_EQ(m.skippedFaces, 0u);
    ASSERT_EQ(m.parts.size(), 2u);
    ASSERT_TRUE(m.parts[0].material);
    expectNear(m.parts[0].material->ka, {0.1f, 0, 0});
    expectNear(m.parts[0].material->kd, {0.9f, 0.1f, 0.1f});
    expectNear(m.parts[0].material->ks, {0.3f, 0.3f, 0.3f});
    EXPECT_FLOAT_EQ(m.parts[0].material->shininess, 12.0f);
    EXPECT_FLOAT_EQ(m.parts[0].material->transparency, 0.75f); // d 0.25
    ASSERT_TRUE(m.parts[1].material);
    expectNear(m.parts[1].material->kd, {0.2f, 0.4f, 0.6f});
    EXPECT_FLOAT_EQ(m.parts[1].material->transparency, 0.4f); // Tr 0.4
    expectNear(m.parts[1].positions[m.parts[1].triangles[0].x], {2, 0, 0});
    EXPECT_TRUE(m.parts[0].normals.empty());
}

TEST(LoadMesh, ObjWithoutMaterialAndWithNormals) {
    Mesh cube = loadMesh(data("cube.obj"));
    ASSERT_EQ(cube.parts.size(), 1u);
    EXPECT_EQ(cube.parts[0].triangles.size(), 12u);
    EXPECT_FALSE(cube.parts[0].material);
    EXPECT_TRUE(cube.parts[0].normals.empty());

    Mesh n = loadMesh(data("normals.obj"));
    ASSERT_EQ(n.parts.size(), 1u);
    const MeshPart& p = n.parts[0];
    ASSERT_EQ(p.normals.size(), p.positions.size());
    // The file's own normals, as written (vkshade normalises them later).
    for (std::size_t i = 0; i < 3; ++i) {
        const glm::vec3 q = p.positions[p.triangles[0][static_cast<int>(i)]];
        const glm::vec3 expected = q == glm::vec3(0)         ? glm::vec3(1, 0, 1)
                                   : q == glm::vec3(1, 0, 0) ? glm::vec3(0, 1, 1)
                                                             : glm::vec3(0, 0, 2);
        expectNear(p.normals[p.triangles[0][static_cast<int>(i)]], expected);
    }
}

TEST(LoadMesh, Off) {
    Mesh m = loadMesh(data("tetra.off"));
    ASSERT_EQ(m.parts.size(), 1u);
    expectTetrahedron(m.parts[0]);
    EXPECT_FALSE(m.parts[0].material); // the OFF importer's generated material
    EXPECT_TRUE(m.parts[0].normals.empty());
}

TEST(LoadMesh, PlyWithNormals) {
    Mesh m = loadMesh(data("tetra.ply"));
    ASSERT_EQ(m.parts.size(), 1u);
    const MeshPart& p = m.parts[0];
    expectTetrahedron(p);
    EXPECT_FALSE(p.material); // the PLY importer's generated white material
    ASSERT_EQ(p.normals.size(), p.positions.size());
    for (std::size_t i = 0; i < p.positions.size(); ++i)
        expectNear(p.normals[i], p.positions[i] - glm::vec3(0.25f));
}

TEST(LoadMesh, StlHasFacetNormals) {
    Mesh m = loadMesh(data("tetra.stl"));
    ASSERT_EQ(m.parts.size(), 1u);
    const MeshPart& p = m.parts[0];
    expectTetrahedron(p);
    EXPECT_FALSE(p.material);
    ASSERT_EQ(p.normals.size(), p.positions.size());
    for (const glm::uvec3& t : p.triangles)
        expectNear(p.normals[t.x], facetNormal(p.positions[t.x], p.positions[t.y], p.positions[t.z]), 1e-5f);
}

TEST(LoadMesh, GltfNodeTransformAndMaterial) {
    Mesh m = loadMesh(data("tetra.gltf"));
    ASSERT_EQ(m.parts.size(), 1u);
    const MeshPart& p = m.parts[0];
    expectTetrahedron(p, {1, 2, 3}); // the node's translation is applied
    ASSERT_TRUE(p.material);
    expectNear(p.material->kd, {0.25f, 0.5f, 0.75f});
    // glTF has no ambient or specular colour: those keep Material's defaults.
    const Material defaults;
    expectNear(p.material->ka, defaults.ka);
    expectNear(p.material->ks, defaults.ks);
}

// tetra.gltf as binary glTF (tests/data/make_glb.py): the same mesh, node and material.
TEST(LoadMesh, GlbNodeTransformAndMaterial) {
    Mesh m = loadMesh(data("tetra.glb"));
    ASSERT_EQ(m.parts.size(), 1u);
    const MeshPart& p = m.parts[0];
    expectTetrahedron(p, {1, 2, 3});
    ASSERT_TRUE(p.material);
    expectNear(p.material->kd, {0.25f, 0.5f, 0.75f});
}

TEST(LoadMesh, GltfNodeHierarchy) {
    // parent (translate 1, 2, 3) -> child (scale 2, 1, 1) -> mesh 0, which a
    // later node (translate 100, 0, 0) uses again: the first node counts.
    Mesh m = loadMesh(data("nodes.gltf"));
    ASSERT_EQ(m.parts.size(), 1u);
    const MeshPart& p = m.parts[0];
    ASSERT_EQ(p.positions.size(), 4u);
    ASSERT_EQ(p.normals.size(), 4u);
    for (const glm::vec3& q : p.positions) {
        glm::vec3 local = (q - glm::vec3(1, 2, 3)) / glm::vec3(2, 1, 1);
        EXPECT_TRUE(local == glm::vec3(0) || local == glm::vec3(1, 0, 0) || local == glm::vec3(0, 1, 0) ||
                    local == glm::vec3(0, 0, 1))
            << q.x << " " << q.y << " " << q.z;
    }
    // Normals (1, 0, 1) through the inverse transpose diag(1/2, 1, 1).
    for (const glm::vec3& n : p.normals)
        expectNear(glm::normalize(n), glm::normalize(glm::vec3(0.5f, 0, 1)));
}

TEST(LoadMesh, SkipsPointsLinesAndInvalidFaces) {
    Mesh m = loadMesh(data("points_lines.obj"));
    ASSERT_EQ(m.parts.size(), 1u);
    EXPECT_EQ(m.parts[0].triangles.size(), 2u);
    EXPECT_EQ(m.skippedFaces, 4u); // one point, three line segments

    Mesh f = loadMesh(data("nonfinite.obj"));
    ASSERT_EQ(f.parts.size(), 1u);
    EXPECT_EQ(f.parts[0].triangles.size(), 1u);
    EXPECT_EQ(f.skippedFaces, 1u);
    for (const glm::vec3& q : f.parts[0].positions)
        EXPECT_TRUE(std::isfinite(q.x));

    const std::string e = inputErrorOf(data("only_lines.obj"));
    EXPECT_NE(e.find("only_lines.obj: no triangles (2 points/lines skipped)"), std::string::npos) << e;
}

TEST(LoadMesh, Errors) {
    std::string e = inputErrorOf(data("empty.obj"));
    EXPECT_NE(e.find(data("empty.obj").string() + ": "), std::string::npos) << e;
    e = inputErrorOf(data("malformed.ply"));
    EXPECT_NE(e.find(data("malformed.ply").string() + ": "), std::string::npos) << e;
    EXPECT_NE(e.find("out of range"), std::string::npos) << e;
    e = inputErrorOf(data("no_such_mesh.obj"));
    EXPECT_NE(e.find("no_such_mesh.obj: no such file"), std::string::npos) << e;
    EXPECT_THROW(loadMesh(data("")), InputError); // a directory
    for (const char* f : {"empty.obj", "malformed.ply", "only_lines.obj"})
        EXPECT_EQ(inputErrorOf(data(f)).find('\n'), std::string::npos);
}

// assimp's OBJ importer makes a vertex of every face corner; loadMesh makes
// the corners equal bit for bit in position and normal one vertex again, as
// the file has them: the cube's six quads use its eight corners. A corner
// whose normal differs stays apart: the STL tetrahedron's facets each have
// their own normal, so its 12 corners stay 12.
TEST(LoadMesh, VerticesAreSharedAsTheFileWritesThem) {
    Mesh cube = loadMesh(data("cube.obj"));
    ASSERT_EQ(cube.parts.size(), 1u);
    const MeshPart& p = cube.parts[0];
    ASSERT_EQ(p.triangles.size(), 12u);
    ASSERT_EQ(p.positions.size(), 8u);
    for (std::size_t i = 0; i < p.positions.size(); ++i) {
        EXPECT_EQ(glm::abs(p.positions[i]), glm::vec3(0.5f)) << i;
        for (std::size_t j = 0; j < i; ++j) EXPECT_NE(p.positions[i], p.positions[j]) << i << " " << j;
    }
    for (const glm::uvec3& t : p.triangles) // each facet still faces outwards
        EXPECT_GT(glm::dot(facetNormal(p.positions[t.x], p.positions[t.y], p.positions[t.z]),
                           p.positions[t.x] + p.positions[t.y] + p.positions[t.z]),
                  0.0f);
    EXPECT_EQ(loadMesh(data("sphere.obj")).parts[0].positions.size(), 482u); // its 482 `v` lines
    const MeshPart stl = loadMesh(data("tetra.stl")).parts[0];
    EXPECT_EQ(stl.positions.size(), 12u);
}

TEST(LoadMesh, SphereAndTriangle) {
    Mesh sphere = loadMesh(data("sphere.obj"));
    ASSERT_EQ(sphere.parts.size(), 1u);
    EXPECT_EQ(sphere.parts[0].triangles.size(), 960u);
    std::vector<glm::vec3> n = averageNormals(sphere.parts[0].positions, sphere.parts[0].triangles);
    for (std::size_t i = 0; i < n.size(); ++i)
        EXPECT_GT(glm::dot(n[i], sphere.parts[0].positions[i]), 0.995f) << i;

    Mesh tri = loadMesh(data("triangle.obj"));
    ASSERT_EQ(tri.parts.size(), 1u);
    n = averageNormals(tri.parts[0].positions, tri.parts[0].triangles);
    for (const glm::vec3& v : n)
        expectNear(v, {0, 0, 1});
}

TEST(LoadGeometry, WarnsOncePerFile) {
    Scene s = sceneWithObjects(3);
    s.objects[0].mesh = data("points_lines.obj");
    s.objects[1].mesh = data("cube.obj");
    s.objects[2].mesh = data("points_lines.obj");
    Geometry g = loadGeometry(s);
    ASSERT_EQ(g.warnings.size(), 1u);
    EXPECT_EQ(g.warnings[0],
              data("points_lines.obj").string() + ": skipped 4 faces (points, lines or invalid)");
    ASSERT_EQ(g.items.size(), 3u);
    EXPECT_EQ(g.items[1].firstTriangle, 2u);
    EXPECT_EQ(g.items[2].firstTriangle, 14u);
    EXPECT_EQ(g.triangles.size(), 16u);
}

TEST(LoadGeometry, DefaultSceneIsInView) {
    Scene s = loadScene(sourceDir() / "scenes" / "default.json");
    Geometry g = loadGeometry(s);
    EXPECT_TRUE(g.warnings.empty());
    EXPECT_GT(g.triangles.size(), 10000u);
    const glm::mat4 pv = projectionMatrix(s.camera, s.width, s.height) * viewMatrix(s.camera);
    for (std::size_t i = 0; i < g.positions.size(); ++i) {
        glm::vec4 c = pv * glm::vec4(g.positions[i], 1.0f);
        ASSERT_GT(c.w, 0.0f);
        glm::vec3 ndc = glm::vec3(c) / c.w;
        ASSERT_TRUE(std::abs(ndc.x) < 1 && std::abs(ndc.y) < 1 && ndc.z > 0 && ndc.z < 1) << "vertex " << i;
        ASSERT_NEAR(glm::length(g.normals[i]), 1.0f, 1e-5f) << "vertex " << i;
    }
}

TEST(LoadGeometry, TeapotIsClosedEnoughAndFacesOutward) {
    Mesh m = loadMesh(sourceDir() / "scenes" / "teapot.obj");
    ASSERT_EQ(m.parts.size(), 1u);
    const MeshPart& p = m.parts[0];
    double volume = 0.0; // divergence theorem: positive when the facets face outward
    for (const glm::uvec3& t : p.triangles)
        volume += glm::dot(glm::dvec3(p.positions[t.x]),
                           glm::cross(glm::dvec3(p.positions[t.y]), glm::dvec3(p.positions[t.z])));
    EXPECT_GT(volume / 6.0, 20.0);
    float top = 0.0f;
    for (const glm::vec3& q : p.positions)
        top = std::max(top, q.y);
    EXPECT_FLOAT_EQ(top, 3.15f); // y up: the lid knob
}

} // namespace
} // namespace vkshade
