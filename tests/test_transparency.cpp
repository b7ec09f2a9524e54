// Transparency by depth peeling (docs/scene-format.md, "Transparency"): stacked
// planes against hand-computed colours in both backends, the layer limit,
// independence of the triangle order, and both backends against the CPU
// reference on curved, clipped and flat-shaded transparent objects.
#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>
#include <string>

#include "config.h"
#include "gpu.h"

namespace vkshade::test {
namespace {

constexpr Backend kBackends[] = {Backend::Compute, Backend::Raster};

// A square in the plane z = depth, facing the camera on the +z axis.
MeshPart square(float z, float half) {
    MeshPart p;
    p.positions = {{-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z}};
    p.triangles = {{0, 1, 2}, {0, 2, 3}};
    return p;
}

// Constant-shaded squares one behind the other, nearest first, each with
// its colour and transparency; an opaque square behind them when asked.
struct Stack {
    Scene scene;
    Geometry geometry;
};

Stack stackOf(const std::vector<std::pair<glm::vec3, float>>& layers, bool opaqueBehind, glm::vec3 back) {
    Stack s;
    s.scene = basicScene(48, 40, {0.0f, 0.0f, 4.0f});
    std::vector<Mesh> meshes;
    for (std::size_t i = 0; i < layers.size(); ++i) {
        addObject(s.scene, Shading::Constant, layers[i].first);
        s.scene.objects.back().material.transparency = layers[i].second;
        meshes.push_back(meshOf(square(0.5f - 0.1f * float(i), 1.0f)));
    }
    if (opaqueBehind) {
        addObject(s.scene, Shading::Constant, back);
        meshes.push_back(meshOf(square(-1.5f, 3.0f)));
    }
    s.geometry = buildGeometry(s.scene, meshes);
    return s;
}

// I = (1 - kt1) I1 + kt1 ((1 - kt2) I2 + kt2 (... behind)), nearest first.
glm::vec3 composite(const std::vector<std::pair<glm::vec3, float>>& layers, glm::vec3 behind) {
    glm::vec3 colour = behind;
    for (auto it = layers.rbegin(); it != layers.rend(); ++it)
        colour = (1.0f - it->second) * it->first + it->second * colour;
    return colour;
}

void expectCentre(const Image& image, glm::vec3 expected, const std::string& what) {
    const glm::vec3 got = glm::vec3(image.at(image.width / 2, image.height / 2));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expected[c], 2e-6f) << what << ", channel " << c;
}

TEST(Transparency, StackedPlanesGiveTheHandComputedColour) {
    const glm::vec3 red{0.9f, 0.1f, 0.1f}, green{0.1f, 0.8f, 0.2f}, blue{0.1f, 0.2f, 0.9f}, grey{0.5f, 0.5f, 0.5f};
    const std::vector<std::vector<std::pair<glm::vec3, float>>> stacks = {
        {{red, 0.5f}, {green, 0.25f}},
        {{red, 0.3f}, {green, 0.6f}, {blue, 0.5f}},
        {{blue, 1.0f}, {red, 0.0f}}, // fully transparent in front of an opaque one
    };
    for (Backend b : kBackends)
        for (const auto& layers : stacks)
            for (bool opaqueBehind : {false, true}) {
                const std::string what = std::string(toString(b)) + ", " + std::to_string(layers.size()) +
                                         " planes" + (opaqueBehind ? " before an opaque one" : "");
                Stack s = stackOf(layers, opaqueBehind, grey);
                const glm::vec3 behind = opaqueBehind ? grey : s.scene.background;
                // An opaque layer (kt = 0) hides everything behind it: composite the stack up to it.
                std::vector<std::pair<glm::vec3, float>> visible;
                for (const auto& l : layers) {
                    visible.push_back(l);
                    if (l.second == 0.0f) break;
                }
                expectCentre(renderGpu(s.scene, s.geometry, b), composite(visible, behind), what);
            }
}

// Ten planes, each half transparent: the nearest kMaxTransparentLayers are
// composited over what lies behind, the two farthest are left out.
TEST(Transparency, BeyondTheLayerLimitTheFarthestAreLeftOut) {
    ASSERT_EQ(gpu::kMaxTransparentLayers, 8u);
    std::vector<std::pair<glm::vec3, float>> layers;
    for (int i = 0; i < 10; ++i)
        layers.push_back({glm::vec3(0.1f * float(i), 1.0f - 0.1f * float(i), 0.5f), 0.5f});
    const glm::vec3 grey{0.5f, 0.5f, 0.5f};
    Stack s = stackOf(layers, true, grey);
    const std::vector<std::pair<glm::vec3, float>> nearest(layers.begin(), layers.begin() + 8);
    for (Backend b : kBackends) {
        Image image = renderGpu(s.scene, s.geometry, b);
        expectCentre(image, composite(nearest, grey), std::string(toString(b)) + ": the nearest eight");
        const glm::vec3 all = composite(layers, grey), got = glm::vec3(image.at(24, 20));
        EXPECT_GT(glm::length(all - got), 1e-3f) << "the test must tell eight layers from ten";
    }
    Image reference = renderReference(s.scene, s.geometry);
    expectCentre(reference, composite(nearest, grey), "reference: the nearest eight");
}

// Curved, interpenetrating transparent objects in every model, with an
// opaque one among them, outside and cut by the near plane.
World transparentWorld(Shading model, bool nearCut) {
    World w = threeObjects(model, nearCut, 3000, 2000, {Shading::Phong, Shading::Flat});
    w.scene.objects[0].material.transparency = 0.5f;  // the fine sphere
    w.scene.objects[1].material.transparency = 0.35f; // the torus close to the camera
    w.scene.objects[1].transform.translate = {0.1f, 0.0f, 0.6f}; // through the sphere
    w.geometry = buildGeometry(w.scene, std::vector<Mesh>{meshOf(makeSphereWithTriangles(3000)),
                                                          meshOf(makeTorus(0.9f, 0.35f, 6, 4)),
                                                          meshOf(makeSphereWithTriangles(2000))});
    return w;
}

TEST(Transparency, BothBackendsAgreeWithTheReference) {
    for (Shading model : {Shading::Constant, Shading::Gouraud, Shading::Phong, Shading::Triangles})
        for (bool nearCut : {false, true}) {
            const std::string name = std::string(toString(model)) + (nearCut ? "_nearcut" : "_outside");
            SCOPED_TRACE(name);
            World w = transparentWorld(model, nearCut);
            Image reference = renderReference(w.scene, w.geometry);
            ASSERT_GT(countNonBackground(reference, w.scene.background), reference.pixels.size() / 4);
            Image images[2];
            for (Backend b : kBackends) {
                images[int(b)] = renderGpu(w.scene, w.geometry, b);
                dumpImage(images[int(b)], "transparency_" + name + "_" + toString(b));
                Comparison cmp = compareImages(images[int(b)], reference);
                EXPECT_TRUE(cmp.agrees) << toString(b) << " against the reference: " << cmp.report;
            }
            Comparison cmp = compareImages(images[1], images[0]);
            EXPECT_TRUE(cmp.agrees) << "raster against compute: " << cmp.report;
            // Not the opaque picture: the transparency shows.
            World opaque = w;
            for (SceneObject& o : opaque.scene.objects) o.material.transparency = 0.0f;
            opaque.geometry = buildGeometry(opaque.scene, std::vector<Mesh>{meshOf(makeSphereWithTriangles(3000)),
                                                                            meshOf(makeTorus(0.9f, 0.35f, 6, 4)),
                                                                            meshOf(makeSphereWithTriangles(2000))});
            EXPECT_FALSE(compareImages(renderGpu(opaque.scene, opaque.geometry, Backend::Compute), images[0]).agrees);
        }
}

// The transparent objects' triangles in another order give the same bytes:
// the layers are sorted per pixel by depth, not drawn in order.
TEST(Transparency, TriangleOrderChangesNoPixel) {
    World w = transparentWorld(Shading::Phong, false);
    Geometry shuffled = w.geometry;
    std::mt19937 random(12345);
    for (std::size_t item = 0; item < 2; ++item) { // the two transparent objects
        const DrawItem& d = shuffled.items[item];
        auto first = shuffled.triangles.begin() + std::ptrdiff_t(d.firstTriangle);
        std::shuffle(first, first + std::ptrdiff_t(d.triangleCount), random);
    }
    ASSERT_NE(std::memcmp(shuffled.triangles.data(), w.geometry.triangles.data(),
                          shuffled.triangles.size() * sizeof(glm::uvec4)),
              0);
    for (Backend b : kBackends) {
        SCOPED_TRACE(toString(b));
        Image a = renderGpu(w.scene, w.geometry, b), c = renderGpu(w.scene, shuffled, b);
        ASSERT_EQ(a.pixels.size(), c.pixels.size());
        std::size_t differ = 0;
        for (std::size_t i = 0; i < a.pixels.size(); ++i)
            differ += std::memcmp(&a.pixels[i], &c.pixels[i], sizeof(glm::vec4)) != 0;
        EXPECT_EQ(differ, 0u);
    }
}

// The compute backend's fast path (layers shaded over the tiles the peel
// pass flagged) gives the bits of its reference passes (every pixel).
TEST(Transparency, FastPathGivesTheReferencePassesBits) {
    RendererOptions o;
    o.validation = true;
    o.specializeModels = false;
    Renderer reference(o);
    for (bool nearCut : {false, true}) {
        World w = transparentWorld(Shading::Phong, nearCut);
        reference.upload(w.geometry);
        Image expected = reference.render(frameFromScene(w.scene, w.geometry));
        Image image = renderGpu(w.scene, w.geometry, Backend::Compute);
        ASSERT_EQ(image.pixels.size(), expected.pixels.size());
        EXPECT_EQ(std::memcmp(image.pixels.data(), expected.pixels.data(), image.pixels.size() * sizeof(glm::vec4)), 0)
            << (nearCut ? "near cut" : "outside");
    }
    expectNoValidationMessages({&reference});
}

// An image rendered in bands of rows (the compute backend's path for images
// beyond one storage buffer) peels each band on its own: the same bits.
TEST(Transparency, BandsGiveTheSameBits) {
    RendererOptions o;
    o.validation = true;
    o.maxBandRows = 16;
    Renderer banded(o);
    World w = transparentWorld(Shading::Phong, false);
    banded.upload(w.geometry);
    Image image = banded.render(frameFromScene(w.scene, w.geometry));
    EXPECT_GE(banded.stats().bands, 6u);
    Image whole = renderGpu(w.scene, w.geometry, Backend::Compute);
    ASSERT_EQ(image.pixels.size(), whole.pixels.size());
    EXPECT_EQ(std::memcmp(image.pixels.data(), whole.pixels.data(), image.pixels.size() * sizeof(glm::vec4)), 0);
    expectNoValidationMessages({&banded});
}

} // namespace
} // namespace vkshade::test
