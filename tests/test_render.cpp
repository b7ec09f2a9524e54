// The compute pipeline against the CPU reference (the spec's agreement rule),
// and properties that fail a wrong shading model.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <tuple>

#include "gpu.h"

namespace vkshade::test {
namespace {

const Shading kModels[] = {Shading::Constant, Shading::Flat, Shading::Gouraud, Shading::Phong};

struct Case {
    const char* mesh;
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

Mesh meshNamed(const std::string& name) {
    if (name == "sphere") return meshOf(makeSphere(1.0f, 12, 24));
    if (name == "torus") return meshOf(makeTorus(0.8f, 0.35f, 24, 12));
    if (name == "cube") return loadMesh(sourceDir() / "tests/data/cube.obj");
    return loadMesh(sourceDir() / "scenes" / (name + ".obj"));
}

class Agreement : public ::testing::TestWithParam<Case> {};

TEST_P(Agreement, ComputeMatchesReference) {
    const Case& c = GetParam();
    glm::vec3 eye = c.nearCut ? glm::vec3(0.25f, 0.35f, 1.02f) : glm::vec3(1.2f, 1.6f, 3.2f);
    // Near the mesh, the camera looks past its centre so that the near plane cuts
    // the surface and some of the outside stays in view.
    Scene scene = basicScene(128, 96, eye, c.nearCut ? glm::vec3(0.9f, 0.2f, 0.0f) : glm::vec3(0.0f));
    scene.camera.zNear = c.nearCut ? 0.3f : 0.1f;
    scene.interpolation = c.interpolation;
    scene.cull = c.cull;
    addObject(scene, c.shading);
    Geometry geometry = buildGeometry(scene, std::vector<Mesh>{meshNamed(c.mesh)});

    Image gpu = renderGpu(scene, geometry);
    Image ref = renderReference(scene, geometry);
    dumpImage(gpu, caseName(c) + "_compute");
    dumpImage(ref, caseName(c) + "_reference");
    ASSERT_GT(countNonBackground(ref, scene.background), 500u) << "not a valuable test: the image is background";
    Comparison cmp = compareImages(gpu, ref);
    EXPECT_TRUE(cmp.agrees) << cmp.report;
    RecordProperty("differing_pixels", int(cmp.differing));
}

std::vector<Case> agreementCases() {
    std::vector<Case> cases;
    for (const char* mesh : {"sphere", "torus", "cube"})
        for (Shading s : kModels)
            for (Interpolation i : {Interpolation::Screen, Interpolation::Perspective})
                for (Cull cull : {Cull::None, Cull::Back})
                    for (bool nearCut : {false, true}) cases.push_back({mesh, s, i, cull, nearCut});
    return cases;
}

INSTANTIATE_TEST_SUITE_P(Matrix, Agreement, ::testing::ValuesIn(agreementCases()),
                         [](const auto& info) { return caseName(info.param); });

// One large triangle in the plane z = 0, seen from the front.
Mesh bigTriangle() {
    MeshPart p;
    p.positions = {{-2.0f, -1.5f, 0.0f}, {2.0f, -1.5f, 0.0f}, {0.0f, 2.0f, 0.0f}};
    p.triangles = {{0, 1, 2}};
    return meshOf(p);
}

Scene triangleScene(Shading shading) {
    Scene s = basicScene(160, 120, {0.0f, 0.0f, 3.0f});
    s.lights.clear();
    Light l;
    l.position = {0.3f, 0.2f, 0.6f}; // close to the middle of the triangle, off its axes
    s.lights.push_back(l);
    addObject(s, shading, {0.6f, 0.6f, 0.6f});
    s.objects[0].material.ks = glm::vec3(0.8f);
    s.objects[0].material.shininess = 64.0f;
    return s;
}

TEST(Properties, FlatGivesOneColourPerFacet) {
    // A quad of two facets at different angles to the light: exactly two colours.
    MeshPart p;
    p.positions = {{-1.5f, -1.0f, 0.0f}, {0.0f, -1.0f, 0.6f}, {0.0f, 1.0f, 0.6f}, {1.5f, 1.0f, 0.0f}};
    p.triangles = {{0, 1, 2}, {1, 3, 2}};
    Scene scene = triangleScene(Shading::Flat);
    Geometry g = buildGeometry(scene, std::vector<Mesh>{meshOf(p)});
    Image img = renderGpu(scene, g);
    std::set<std::tuple<float, float, float>> colours;
    for (const glm::vec4& px : img.pixels)
        if (glm::vec3(px) != scene.background) colours.insert({px.r, px.g, px.b});
    EXPECT_EQ(colours.size(), 2u);
    // The same scene in Gouraud has many: a colour a column at least (the
    // corners on the ridge get the same intensity, so the second facet's
    // intensity changes along x only).
    scene.objects[0].shading = Shading::Gouraud;
    g = buildGeometry(scene, std::vector<Mesh>{meshOf(p)});
    Image smooth = renderGpu(scene, g);
    colours.clear();
    for (const glm::vec4& px : smooth.pixels) colours.insert({px.r, px.g, px.b});
    EXPECT_GT(colours.size(), 50u);
}

// loadMesh shares the corners that are equal bit for bit (mesh.cpp): the
// same mesh with a vertex of its own at every corner, as assimp's OBJ
// importer gives it, renders the same bits in both backends and all four
// models (the averaged normals group corners by position, not by index).
TEST(Properties, SharedVerticesChangeNoPixel) {
    const Mesh shared = loadMesh(sourceDir() / "tests/data/sphere.obj");
    MeshPart corners;
    for (const glm::uvec3& t : shared.parts[0].triangles) {
        const auto v = std::uint32_t(corners.positions.size());
        for (std::uint32_t k : {t.x, t.y, t.z}) corners.positions.push_back(shared.parts[0].positions[k]);
        corners.triangles.push_back({v, v + 1, v + 2});
    }
    ASSERT_EQ(corners.positions.size(), 3 * shared.parts[0].triangles.size());
    ASSERT_LT(shared.parts[0].positions.size(), corners.positions.size() / 5) << "not a valuable test";
    for (Backend backend : {Backend::Compute, Backend::Raster})
        for (Shading model : kModels) {
            SCOPED_TRACE(std::string(toString(model)) + (backend == Backend::Compute ? " compute" : " raster"));
            Scene scene = basicScene(160, 120, {1.2f, 1.6f, 3.2f});
            addObject(scene, model);
            const Image a = renderGpu(scene, buildGeometry(scene, std::vector<Mesh>{shared}), backend);
            const Image b = renderGpu(scene, buildGeometry(scene, std::vector<Mesh>{meshOf(corners)}), backend);
            ASSERT_GT(countNonBackground(a, scene.background), 2000u) << "not a valuable test";
            ASSERT_EQ(a.pixels.size(), b.pixels.size());
            std::size_t differing = 0;
            for (std::size_t i = 0; i < a.pixels.size(); ++i) differing += a.pixels[i] != b.pixels[i];
            EXPECT_EQ(differing, 0u) << "pixels that differ";
        }
}

TEST(Properties, GouraudIsLinearAlongAScanline) {
    Scene scene = triangleScene(Shading::Gouraud);
    Geometry g = buildGeometry(scene, std::vector<Mesh>{bigTriangle()});
    Image img = renderGpu(scene, g);
    int y = scene.height / 2;
    int covered = 0;
    for (int x = 1; x + 1 < scene.width; ++x) {
        glm::vec3 l(img.at(x - 1, y)), c(img.at(x, y)), r(img.at(x + 1, y));
        if (l == scene.background || c == scene.background || r == scene.background) continue;
        ++covered;
        glm::vec3 second = l - 2.0f * c + r; // zero for a linear function
        EXPECT_NEAR(second.x, 0.0f, 1e-4f) << "x = " << x;
    }
    EXPECT_GT(covered, 40);
    // And not constant: the intensities differ across the row.
    EXPECT_NE(img.at(scene.width / 2 - 20, y).x, img.at(scene.width / 2 + 20, y).x);
}

TEST(Properties, PhongFindsAHighlightThatGouraudMisses) {
    // The light sits over the triangle's interior: its vertices are dark, its
    // middle carries a specular highlight. Gouraud can only interpolate the dark corners.
    Scene scene = triangleScene(Shading::Phong);
    Geometry g = buildGeometry(scene, std::vector<Mesh>{bigTriangle()});
    Image phong = renderGpu(scene, g);
    scene.objects[0].shading = Shading::Gouraud;
    g = buildGeometry(scene, std::vector<Mesh>{bigTriangle()});
    Image gouraud = renderGpu(scene, g);
    auto brightest = [](const Image& img) {
        float m = 0.0f;
        for (const glm::vec4& p : img.pixels) m = std::max(m, p.x);
        return m;
    };
    glm::vec3 corner(g.positions[0]);
    (void)corner;
    EXPECT_GT(brightest(phong), 1.0f);                      // a real highlight
    EXPECT_GT(brightest(phong), 2.5f * brightest(gouraud)); // Gouraud misses it
}

TEST(Determinism, SameSceneSameBytes) {
    Scene scene = basicScene(200, 150, {1.5f, 1.0f, 2.5f});
    addObject(scene, Shading::Phong);
    addObject(scene, Shading::Gouraud, {0.2f, 0.6f, 0.3f});
    scene.objects[1].transform.translate = {0.3f, 0.1f, 0.2f}; // interpenetrating: many depth ties to resolve
    Geometry g = buildGeometry(scene, std::vector<Mesh>{meshOf(makeSphere(1.0f, 20, 40)), meshOf(makeTorus(0.9f, 0.3f, 40, 20))});
    Image a = renderGpu(scene, g);
    Image b = renderGpu(scene, g);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_TRUE(std::equal(a.pixels.begin(), a.pixels.end(), b.pixels.begin(),
                           [](const glm::vec4& x, const glm::vec4& y) { return std::memcmp(&x, &y, sizeof x) == 0; }));
}

// Renderer::timePasses(false): a frame writes a timestamp at its start and
// end only, and stats() gives its time alone; back on, every pass again.
// The image is the same either way. Both backends, and the compute backend
// in bands too (its last pass is then a band copy).
TEST(Timing, PassTimestampsCanBeLeftOut) {
    Scene scene = basicScene(200, 150, {1.5f, 1.0f, 2.5f});
    addObject(scene, Shading::Phong);
    Geometry g = buildGeometry(scene, std::vector<Mesh>{meshOf(makeSphere(1.0f, 20, 40))});
    RendererOptions banded;
    banded.validation = true;
    banded.maxBandRows = 40;
    Renderer bands(banded);
    const std::pair<Renderer*, const char*> all[] = {
        {&rendererFor(Backend::Compute), "compute"}, {&bands, "compute in bands"}, {&rendererFor(Backend::Raster), "raster"}};
    for (auto [r, label] : all) {
        SCOPED_TRACE(label);
        r->upload(g);
        const FrameParams frame = frameFromScene(scene, g);
        Image marked = r->render(frame);
        const std::vector<PassTime> passes = r->stats().passes;
        ASSERT_GE(passes.size(), 3u) << "too few passes timed";
        EXPECT_EQ(passes.back().name, "frame");
        double sum = 0.0;
        for (std::size_t i = 0; i + 1 < passes.size(); ++i) sum += passes[i].ms;
        EXPECT_NEAR(sum, passes.back().ms, 1e-6 * passes.back().ms + 1e-9) << "the passes do not add up to the frame";
        if (r == &bands) {
            EXPECT_EQ(passes[passes.size() - 2].name, "band copy");
        }
        r->timePasses(false);
        Image unmarked = r->render(frame);
        ASSERT_EQ(r->stats().passes.size(), 1u) << "pass times with timePasses(false)";
        EXPECT_EQ(r->stats().passes[0].name, "frame");
        EXPECT_GT(r->stats().passes[0].ms, 0.0);
        ASSERT_EQ(unmarked.pixels.size(), marked.pixels.size());
        EXPECT_EQ(std::memcmp(unmarked.pixels.data(), marked.pixels.data(), marked.pixels.size() * sizeof(glm::vec4)), 0)
            << "the image depends on the pass timestamps";
        r->timePasses(true);
        r->render(frame);
        EXPECT_EQ(r->stats().passes.size(), passes.size()) << "pass times not back";
        expectNoValidationMessages({r});
    }
}

TEST(Sizes, OneTriangleFills4K) {
    // A triangle larger than the view: every pixel of 3840x2160 is covered.
    MeshPart p;
    p.positions = {{-50.0f, -50.0f, 0.0f}, {50.0f, -50.0f, 0.0f}, {0.0f, 50.0f, 0.0f}};
    p.triangles = {{0, 1, 2}};
    Scene scene = basicScene(3840, 2160, {0.0f, 0.0f, 3.0f});
    addObject(scene, Shading::Phong);
    Geometry g = buildGeometry(scene, std::vector<Mesh>{meshOf(p)});
    Image img = renderGpu(scene, g);
    EXPECT_EQ(countNonBackground(img, scene.background), img.pixels.size());
    EXPECT_GT(rendererFor(Backend::Compute).stats().workItems, 30000u); // spread over many invocations
}

// A plane of n x m quads (shared corners) at z = 0 that just overfills the
// view of basicScene's camera at (0, 0, 3) (fov_y 45 degrees) at the aspect
// ratio `aspect`: 1 % beyond each edge, so that every row and column of
// quads shows in the image.
Mesh gridPlane(int n, int m, float aspect) {
    const float h = 1.01f * 3.0f * std::tan(glm::radians(22.5f)), w = h * aspect;
    MeshPart p;
    for (int j = 0; j <= m; ++j)
        for (int i = 0; i <= n; ++i) p.positions.push_back({-w + 2.0f * w * i / n, -h + 2.0f * h * j / m, 0.0f});
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < n; ++i) {
            std::uint32_t a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + std::uint32_t(n + 1), d = c + 1;
            p.triangles.push_back({a, b, d});
            p.triangles.push_back({a, d, c});
        }
    return meshOf(p);
}

// The setup pass's workgroups take their triangles in a bit-reversed block
// order, over a dispatch padded to whole blocks (setup.comp,
// kSetupOrderBlocks): every triangle must still be set up. A plane that
// fills the view covers every pixel, and each workgroup's run of triangles
// is a few rows of quads across the whole image, so a run left out leaves
// background. 150 x 140 quads: 42,000 triangles, 16 an invocation, 42
// workgroups in blocks of 3 (48 dispatched), drawn in place; 33 x 33: 2,178
// triangles, 2 an invocation, 18 workgroups in blocks of 2 (32 dispatched),
// binned (141 pixels a triangle).
TEST(Sizes, EveryTriangleOfTheSetupOrderIsDrawn) {
    for (auto [n, m, width, height] : {std::tuple{150, 140, 320, 240}, std::tuple{33, 33, 640, 480}}) {
        Scene scene = basicScene(width, height, {0.0f, 0.0f, 3.0f});
        addObject(scene, Shading::Constant);
        Geometry g = buildGeometry(scene, std::vector<Mesh>{gridPlane(n, m, float(width) / float(height))});
        Image img = renderGpu(scene, g);
        dumpImage(img, "setup_order_" + std::to_string(n) + "x" + std::to_string(m));
        EXPECT_EQ(rendererFor(Backend::Compute).stats().setupRanges, 1u);
        EXPECT_EQ(countNonBackground(img, scene.background), img.pixels.size()) << n << " x " << m << " quads";
    }
}

TEST(Sizes, MillionTrianglesIn1080pEveryModel) {
    Scene scene = basicScene(1920, 1080, {0.0f, 0.0f, 4.0f});
    addObject(scene, Shading::Phong);
    Geometry g = buildGeometry(scene, std::vector<Mesh>{meshOf(makeSphereWithTriangles(1000000))});
    ASSERT_GE(g.triangles.size(), 990000u);
    Renderer& r = rendererFor(Backend::Compute);
    r.upload(g);
    std::size_t previous = 0;
    for (Shading s : kModels) {
        Image img = r.render(frameFromScene(scene, g, s));
        expectNoValidationMessages({&r});
        // 8,160 tiles at 1080p: a setup range holds at most 2^32 / 8160 = 526,344
        // triangles (the 32-bit work counter cannot wrap), so this frame runs two.
        EXPECT_EQ(r.stats().setupRanges, 2u);
        // The unit sphere at distance 4 with fov_y 45: a disc of radius
        // tan(asin(1/4)) / tan(22.5 deg) * 540 = 336.9 pixels, area 356,600.
        std::size_t covered = countNonBackground(img, scene.background);
        EXPECT_GT(covered, 349000u) << toString(s);
        EXPECT_LT(covered, 358000u) << toString(s);
        if (previous) {
            EXPECT_NEAR(double(covered), double(previous), 2000.0) << toString(s);
        }
        previous = covered;
    }
}

} // namespace
} // namespace vkshade::test
