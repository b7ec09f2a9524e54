// The raster backend (Vulkan's graphics pipeline) against the compute backend,
// by the spec's agreement rule, over every shading model, interpolation, cull
// mode and a camera outside or cut by the near plane, on procedural meshes and
// real models; a ground plane clipped on every side (the lavapipe
// noperspective bug); and the raster backend's determinism. One line per case
// on stdout says how many pixels differ and of which kind.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "gpu.h"

namespace vkshade::test {
namespace {

const Shading kModels[] = {Shading::Constant, Shading::Flat, Shading::Gouraud, Shading::Phong};

// Meshes by name: procedural ones, the teapot of scenes/, and models of
// Debian's assimp-testmodels package (skipped when it is not installed).
struct MeshSource {
    const char* name;
    const char* file; // "" for procedural; relative to the source dir, or absolute
};

const MeshSource kMeshes[] = {
    {"sphere", ""},
    {"torus", ""},
    {"teapot", "scenes/teapot.obj"},
    {"spider", "/usr/share/assimp/models/OBJ/spider.obj"},
    {"wuson", "/usr/share/assimp/models/PLY/Wuson.ply"},
    {"spherewithhole", "/usr/share/assimp/models/STL/sphereWithHole.stl"},
};

void PrintTo(const MeshSource& m, std::ostream* os) {
    *os << m.name;
}

struct Case {
    const char* mesh;
    const char* file;
    Shading shading;
    Interpolation interpolation;
    Cull cull;
    bool nearCut; // camera so close that the near plane cuts the mesh
};

std::string caseName(const Case& c) {
    return std::string(c.mesh) + "_" + toString(c.shading) +
           (c.interpolation == Interpolation::Screen ? "_screen" : "_perspective") +
           (c.cull == Cull::Back ? "_cullback" : "_cullnone") + (c.nearCut ? "_nearcut" : "_outside");
}

std::filesystem::path meshPath(const char* file) {
    std::filesystem::path p(file);
    return p.is_absolute() ? p : sourceDir() / p;
}

Mesh loadMeshSource(const MeshSource& m) {
    if (std::string(m.name) == "sphere") return meshOf(makeSphere(1.0f, 12, 24));
    if (std::string(m.name) == "torus") return meshOf(makeTorus(0.8f, 0.35f, 24, 12));
    return loadMesh(meshPath(m.file));
}

// Places a loaded model so that it fills the view of the outside camera: its
// bounding box centred at the origin (M = T S: translate = -s * centre), and
// the scale s found by bisection so that the box's eight corners project to at
// most 0.9 of the image's half-width and half-height.
void fitToView(Scene& scene, const Mesh& mesh) {
    Geometry g = buildGeometry(scene, std::span<const Mesh>(&mesh, 1));
    ASSERT_FALSE(g.positions.empty());
    glm::vec3 lo = g.positions[0], hi = g.positions[0];
    for (const glm::vec3& p : g.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    glm::vec3 centre = 0.5f * (lo + hi), half = 0.5f * (hi - lo);
    float longest = 2.0f * std::max({half.x, half.y, half.z});
    ASSERT_GT(longest, 0.0f);
    glm::mat4 viewProj = projectionMatrix(scene.camera, scene.width, scene.height) * viewMatrix(scene.camera);
    auto fits = [&](float s) {
        for (int k = 0; k < 8; ++k) {
            glm::vec3 corner = s * half * glm::vec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
            glm::vec4 c = viewProj * glm::vec4(corner, 1.0f);
            if (c.w <= scene.camera.zNear || std::max(std::abs(c.x), std::abs(c.y)) > 0.9f * c.w)
                return false;
        }
        return true;
    };
    float small = 0.01f / longest, large = 10.0f / longest;
    for (int i = 0; i < 40; ++i) {
        float mid = 0.5f * (small + large);
        (fits(mid) ? small : large) = mid;
    }
    scene.objects[0].transform.scale = glm::vec3(small);
    scene.objects[0].transform.translate = -small * centre;
}

// For the near-plane camera on a loaded model (fitted by fitToView): slides
// the model so that its frontmost vertex along the line of sight lies at depth
// 0.27, just inside the near plane (0.3), left of the image centre. The eye
// stays in front of the model's support plane, so it sees the model's
// outside, and the near plane cuts the surface around that vertex, as it cuts
// the sphere at the left of its near-plane image.
void slideToNearPlane(Scene& scene, const Mesh& mesh) {
    Geometry g = buildGeometry(scene, std::span<const Mesh>(&mesh, 1));
    const Camera& cam = scene.camera;
    glm::vec3 sight = glm::normalize(cam.target - cam.eye);
    glm::vec3 right = glm::normalize(glm::cross(sight, cam.up));
    glm::vec3 front = g.positions[0];
    for (const glm::vec3& p : g.positions)
        if (glm::dot(p, sight) < glm::dot(front, sight)) front = p;
    const float depth = 0.27f;
    float halfWidth =
        depth * std::tan(glm::radians(cam.fovY) * 0.5f) * float(scene.width) / float(scene.height);
    glm::vec3 place = cam.eye + depth * sight - 0.5f * halfWidth * right;
    scene.objects[0].transform.translate += place - front;
}

// Triangles that reach both sides of the near plane (view depth along the line of sight).
std::size_t trianglesCutByNearPlane(const Scene& scene, const Geometry& g) {
    glm::vec3 sight = glm::normalize(scene.camera.target - scene.camera.eye);
    std::size_t cut = 0;
    for (const glm::uvec4& t : g.triangles) {
        float d[3];
        for (int k = 0; k < 3; ++k)
            d[k] = glm::dot(g.positions[t[k]] - scene.camera.eye, sight);
        float lo = std::min({d[0], d[1], d[2]}), hi = std::max({d[0], d[1], d[2]});
        cut += lo < scene.camera.zNear && hi > scene.camera.zNear;
    }
    return cut;
}

// Where two images differ, by kind: `edge` pixels are background in one image
// and covered in the other (coverage: the fill rule on differently rounded or
// snapped vertices, clipped ones above all); `inside` pixels are covered in
// both (float rounding of the interpolated values, or another triangle winning
// a near-tie in depth). Counted on the 8-bit sRGB values, like Comparison.
struct DiffKinds {
    std::size_t edge = 0, inside = 0;
    int edgeLevels = 0, insideLevels = 0; // largest channel difference of each kind
};

DiffKinds diffKinds(const Image& a, const Image& b, glm::vec3 background) {
    DiffKinds k;
    const std::vector<std::uint8_t> ea = toSrgb8(a), eb = toSrgb8(b);
    for (std::size_t p = 0; p < a.pixels.size(); ++p) {
        int levels = 0;
        for (int ch = 0; ch < 3; ++ch)
            levels = std::max(levels, std::abs(int(ea[3 * p + ch]) - int(eb[3 * p + ch])));
        if (levels == 0) continue;
        bool edge = (glm::vec3(a.pixels[p]) == background) != (glm::vec3(b.pixels[p]) == background);
        (edge ? k.edge : k.inside)++;
        int& worst = edge ? k.edgeLevels : k.insideLevels;
        worst = std::max(worst, levels);
    }
    return k;
}

// The camera setup of test_render's Agreement test: outside the unit sphere,
// or so close that the near plane cuts it, looking past its centre so that
// some of the outside stays in view.
Scene sceneFor(const Case& c) {
    glm::vec3 eye = c.nearCut ? glm::vec3(0.25f, 0.35f, 1.02f) : glm::vec3(1.2f, 1.6f, 3.2f);
    Scene scene = basicScene(128, 96, eye, c.nearCut ? glm::vec3(0.9f, 0.2f, 0.0f) : glm::vec3(0.0f));
    scene.camera.zNear = c.nearCut ? 0.3f : 0.1f;
    scene.interpolation = c.interpolation;
    scene.cull = c.cull;
    addObject(scene, c.shading);
    return scene;
}

// Where a mesh goes for each camera: identity for the procedural meshes (made
// for these cameras), fitted and moved by fitToView and slideToNearPlane for
// loaded models.
struct Placement {
    Transform outside, nearCut;
};

Placement placementFor(const MeshSource& m, const Mesh& mesh) {
    Placement p;
    if (!*m.file) return p;
    Case c = {m.name, m.file, Shading::Phong, Interpolation::Screen, Cull::None, false};
    Scene scene = sceneFor(c);
    fitToView(scene, mesh);
    p.outside = scene.objects[0].transform;
    c.nearCut = true;
    scene = sceneFor(c);
    scene.objects[0].transform = p.outside;
    slideToNearPlane(scene, mesh);
    p.nearCut = scene.objects[0].transform;
    return p;
}

// Renders one case with both backends and checks the agreement; returns the
// number of differing pixels and prints one line about them.
std::size_t checkCase(const Case& c, const Mesh& mesh, const Placement& placement) {
    Scene scene = sceneFor(c);
    scene.objects[0].transform = c.nearCut ? placement.nearCut : placement.outside;
    Geometry geometry = buildGeometry(scene, std::span<const Mesh>(&mesh, 1));
    if (c.nearCut && trianglesCutByNearPlane(scene, geometry) == 0) {
        ADD_FAILURE() << "the near plane misses the mesh";
        return 0;
    }

    Image compute = renderGpu(scene, geometry, Backend::Compute);
    Image raster = renderGpu(scene, geometry, Backend::Raster);
    dumpImage(compute, caseName(c) + "_compute");
    dumpImage(raster, caseName(c) + "_raster");
    if (countNonBackground(compute, scene.background) <= 500u) {
        ADD_FAILURE() << "not a valuable test: the image is background";
        return 0;
    }
    Comparison cmp = compareImages(raster, compute);
    EXPECT_TRUE(cmp.agrees) << cmp.report;
    DiffKinds kinds = diffKinds(raster, compute, scene.background);
    std::cout << "agreement " << caseName(c) << ": " << cmp.differing << " of " << cmp.pixels
              << " pixels differ (edge " << kinds.edge << " up to " << kinds.edgeLevels << " levels, inside "
              << kinds.inside << " up to " << kinds.insideLevels << "), " << cmp.over2
              << " by more than 2, mean " << cmp.meanAbs << "; " << geometry.triangles.size()
              << " triangles\n";
    return cmp.differing;
}

// One test per mesh (one process under ctest, which pays for Vulkan's start
// once), over every model x interpolation x cull x camera.
class Backends : public ::testing::TestWithParam<MeshSource> {};

TEST_P(Backends, RasterAgreesWithCompute) {
    const MeshSource& m = GetParam();
    if (*m.file && !std::filesystem::exists(meshPath(m.file)))
        GTEST_SKIP() << meshPath(m.file) << " is missing (Debian package assimp-testmodels)";
    const Mesh mesh = loadMeshSource(m);
    const Placement placement = placementFor(m, mesh);
    std::size_t most = 0;
    for (Shading s : kModels)
        for (Interpolation i : {Interpolation::Screen, Interpolation::Perspective})
            for (Cull cull : {Cull::None, Cull::Back})
                for (bool nearCut : {false, true}) {
                    Case c = {m.name, m.file, s, i, cull, nearCut};
                    SCOPED_TRACE(caseName(c));
                    most = std::max(most, checkCase(c, mesh, placement));
                }
    RecordProperty("most_differing_pixels", int(most));
}

INSTANTIATE_TEST_SUITE_P(Matrix, Backends, ::testing::ValuesIn(kMeshes),
                         [](const auto& info) { return std::string(info.param.name); });

// A ground plane that runs off the image on every side and behind the camera:
// its triangles are clipped by the near plane and by x and y planes, where
// Mesa 22.3's noperspective outputs go wrong (the raster backend interpolates
// (V w, w) instead; see shaders/draw.h).
TEST(RasterClipping, GroundPlaneRunningBehindTheCamera) {
    for (Shading s : {Shading::Gouraud, Shading::Phong})
        for (Interpolation i : {Interpolation::Screen, Interpolation::Perspective}) {
            SCOPED_TRACE(std::string(toString(s)) +
                         (i == Interpolation::Screen ? " screen" : " perspective"));
            Scene scene = basicScene(128, 96, {0.3f, 0.4f, 1.0f}, {0.6f, 0.2f, -2.0f});
            scene.interpolation = i;
            scene.lights[0].position = {0.5f, 2.0f, 0.0f};
            addObject(scene, s);
            scene.objects[0].transform.scale = {8.0f, 1.0f, 8.0f};
            Geometry g = buildGeometry(scene, std::vector<Mesh>{loadMesh(sourceDir() / "scenes/ground.obj")});
            Image compute = renderGpu(scene, g, Backend::Compute);
            Image raster = renderGpu(scene, g, Backend::Raster);
            ASSERT_GT(countNonBackground(compute, scene.background), 5000u);
            Comparison cmp = compareImages(raster, compute);
            EXPECT_TRUE(cmp.agrees) << cmp.report;
            std::cout << "ground " << toString(s) << (i == Interpolation::Screen ? " screen" : " perspective")
                      << ": " << cmp.differing << " of " << cmp.pixels << " pixels differ\n";
        }
}

TEST(RasterDeterminism, SameSceneSameBytes) {
    Scene scene = basicScene(200, 150, {1.5f, 1.0f, 2.5f});
    addObject(scene, Shading::Phong);
    addObject(scene, Shading::Gouraud, {0.2f, 0.6f, 0.3f});
    addObject(scene, Shading::Flat, {0.3f, 0.3f, 0.7f});
    scene.objects[1].transform.translate = {0.3f, 0.1f, 0.2f}; // interpenetrating: many depth ties to resolve
    scene.objects[2].transform.translate = {-0.4f, -0.2f, 0.1f};
    Geometry g = buildGeometry(scene, std::vector<Mesh>{meshOf(makeSphere(1.0f, 20, 40)),
                                                        meshOf(makeTorus(0.9f, 0.3f, 40, 20)),
                                                        meshOf(makeSphere(0.7f, 10, 20))});
    Image a = renderGpu(scene, g, Backend::Raster);
    Image b = renderGpu(scene, g, Backend::Raster);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    ASSERT_GT(countNonBackground(a, scene.background), 5000u);
    EXPECT_TRUE(std::equal(
        a.pixels.begin(), a.pixels.end(), b.pixels.begin(),
        [](const glm::vec4& x, const glm::vec4& y) { return std::memcmp(&x, &y, sizeof x) == 0; }));
}

} // namespace
} // namespace vkshade::test
