// The debug views (normals, depth, triangles) and the wireframe overlay:
// both backends against the CPU reference by the agreement rule, the values
// each view defines on scenes where they are known exactly, the triangles
// view's independence of batching, and the wireframe touching only the
// pixels near the edges (test_fast_paths checks their specialized passes).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "gpu.h"

namespace vkshade::test {
namespace {

const Shading kViews[] = {Shading::Normals, Shading::Depth, Shading::Triangles};
const Shading kAllModels[] = {Shading::Constant, Shading::Flat,  Shading::Gouraud,  Shading::Phong,
                              Shading::Normals,  Shading::Depth, Shading::Triangles};

void expectAgreement(const Image& a, const Image& b, const char* what) {
    Comparison cmp = compareImages(a, b);
    EXPECT_TRUE(cmp.agrees) << what << ": " << cmp.report;
}

void expectNoValidationMessagesFromEitherBackend() {
    expectNoValidationMessages({&rendererFor(Backend::Compute), &rendererFor(Backend::Raster)});
}

// Each view, and the wireframe over every model, in both backends and the
// reference, with the camera outside the objects and inside one (near-plane
// clipping, vertices behind the eye), in both interpolation modes.
TEST(DebugViews, BothBackendsAgreeWithTheReference) {
    for (bool wireframe : {false, true})
        for (Shading model : kAllModels) {
            bool view = std::find(std::begin(kViews), std::end(kViews), model) != std::end(kViews);
            if (!wireframe && !view) continue; // the lecture's models have their own agreement tests
            for (bool nearCut : {false, true})
                for (Interpolation interpolation : {Interpolation::Screen, Interpolation::Perspective}) {
                    if (interpolation == Interpolation::Perspective && model != Shading::Normals) continue;
                    const std::string name = std::string(toString(model)) + (wireframe ? "_wireframe" : "") +
                                             (nearCut ? "_nearcut" : "_outside") +
                                             (interpolation == Interpolation::Screen ? "_screen" : "_perspective");
                    SCOPED_TRACE(name);
                    World w = threeObjects(model, nearCut, 3000, 2000);
                    w.scene.wireframe = wireframe;
                    w.scene.interpolation = interpolation;
                    Image reference = renderReference(w.scene, w.geometry);
                    Image compute = renderGpu(w.scene, w.geometry, Backend::Compute);
                    Image raster = renderGpu(w.scene, w.geometry, Backend::Raster);
                    dumpImage(compute, "debug_" + name + "_compute");
                    dumpImage(raster, "debug_" + name + "_raster");
                    ASSERT_GT(countNonBackground(reference, w.scene.background), reference.pixels.size() / 4)
                        << "not a valuable test: the image is mostly background";
                    expectAgreement(compute, reference, "compute against the reference");
                    expectAgreement(raster, reference, "raster against the reference");
                    expectAgreement(raster, compute, "raster against compute");
                }
        }
}

// A square in the plane y = 0 seen from straight above at height h, filling
// the middle of a 64x64 image: every covered pixel is at view distance h.
World squareFromAbove(Shading model, float height) {
    World w;
    w.scene = basicScene(64, 64, {0.0f, height, 0.0f});
    w.scene.camera.up = {0.0f, 0.0f, -1.0f};
    w.scene.camera.zNear = 0.1f;
    w.scene.camera.zFar = 100.0f;
    addObject(w.scene, model);
    w.scene.objects[0].transform.scale = glm::vec3(10.0f); // beyond the view: every pixel covered
    w.geometry = buildGeometry(w.scene, std::vector<Mesh>{loadMesh(sourceDir() / "scenes/ground.obj")});
    return w;
}

glm::vec3 centrePixel(const Image& image) {
    return glm::vec3(image.at(image.width / 2, image.height / 2));
}

TEST(DebugViews, NormalsViewIsHalfTheNormalPlusOneHalf) {
    World w = squareFromAbove(Shading::Normals, 3.0f); // the square's normal is +y
    for (Backend b : {Backend::Compute, Backend::Raster}) {
        SCOPED_TRACE(toString(b));
        Image image = renderGpu(w.scene, w.geometry, b);
        for (const glm::vec4& p : image.pixels) {
            ASSERT_NEAR(p.r, 0.5f, 1e-6f);
            ASSERT_NEAR(p.g, 1.0f, 1e-6f);
            ASSERT_NEAR(p.b, 0.5f, 1e-6f);
        }
    }
}

// grey = 1 - ln(d / n) / ln(f / n): the value at a known distance, and every
// doubling of the distance the same step ln 2 / ln(f / n) darker.
TEST(DebugViews, DepthViewIsLogarithmicInTheViewDistance) {
    const double n = 0.1, f = 100.0;
    for (Backend b : {Backend::Compute, Backend::Raster}) {
        SCOPED_TRACE(toString(b));
        World nearer = squareFromAbove(Shading::Depth, 3.0f), farther = squareFromAbove(Shading::Depth, 6.0f);
        glm::vec3 a = centrePixel(renderGpu(nearer.scene, nearer.geometry, b));
        glm::vec3 c = centrePixel(renderGpu(farther.scene, farther.geometry, b));
        EXPECT_NEAR(a.r, 1.0 - std::log(3.0 / n) / std::log(f / n), 1e-4);
        EXPECT_EQ(a.r, a.g);
        EXPECT_EQ(a.r, a.b);
        EXPECT_NEAR(a.r - c.r, std::log(2.0) / std::log(f / n), 1e-4);
    }
}

// The colour of a triangle depends on its index in the uploaded geometry, not
// on the batch that holds it: batches of 500 triangles give the same bits.
TEST(DebugViews, TrianglesViewDoesNotDependOnBatching) {
    World w = threeObjects(Shading::Triangles, false, 3000, 2000);
    for (bool wireframe : {false, true})
        for (Backend b : {Backend::Compute, Backend::Raster}) {
            SCOPED_TRACE(std::string(toString(b)) + (wireframe ? " wireframe" : ""));
            w.scene.wireframe = wireframe;
            RendererOptions o;
            o.backend = b;
            o.validation = true;
            o.maxBatchTriangles = 500;
            Renderer batched(o);
            batched.upload(w.geometry);
            Image split = batched.render(frameFromScene(w.scene, w.geometry));
            expectNoValidationMessages({&batched});
            EXPECT_GT(batched.stats().batches, 5u);
            Image whole = renderGpu(w.scene, w.geometry, b);
            ASSERT_EQ(split.pixels.size(), whole.pixels.size());
            EXPECT_EQ(std::memcmp(split.pixels.data(), whole.pixels.data(), split.pixels.size() * sizeof(glm::vec4)), 0);
        }
}

// One large triangle in constant shading: the overlay changes no pixel whose
// centre is a pixel or more from every edge, and turns the pixels whose centre
// lies on an edge's line (within 0.1 pixel) nearly white.
TEST(Wireframe, DrawsTheEdgesAndLeavesTheRestAlone) {
    Scene scene = basicScene(96, 80, {0.0f, 0.0f, 3.0f});
    addObject(scene, Shading::Constant, {0.2f, 0.3f, 0.6f});
    MeshPart part;
    part.positions = {{-1.1f, -0.9f, 0.0f}, {1.0f, -0.7f, -0.3f}, {0.1f, 1.05f, 0.2f}};
    part.triangles = {{0, 1, 2}};
    Geometry g = buildGeometry(scene, std::vector<Mesh>{meshOf(part)});
    // The projected vertices, for the distances of the pixel centres to the edge lines.
    const glm::dmat4 viewProj = glm::dmat4(projectionMatrix(scene.camera, scene.width, scene.height)) *
                                glm::dmat4(viewMatrix(scene.camera));
    glm::dvec2 win[3];
    for (int k = 0; k < 3; ++k) {
        glm::dvec4 c = viewProj * glm::dvec4(glm::dvec3(g.positions[k]), 1.0);
        win[k] = (glm::dvec2(c) / c.w + 1.0) * 0.5 * glm::dvec2(scene.width, scene.height);
    }
    auto edgeDistance = [&](int x, int y) {
        double d = HUGE_VAL;
        for (int k = 0; k < 3; ++k) {
            glm::dvec2 a = win[k], b = win[(k + 1) % 3], p(x + 0.5, y + 0.5);
            glm::dvec2 e = b - a;
            d = std::min(d, std::abs(e.x * (p.y - a.y) - e.y * (p.x - a.x)) / glm::length(e));
        }
        return d;
    };
    for (Backend b : {Backend::Compute, Backend::Raster}) {
        SCOPED_TRACE(toString(b));
        scene.wireframe = false;
        Image plain = renderGpu(scene, g, b);
        scene.wireframe = true;
        Image wired = renderGpu(scene, g, b);
        std::size_t onEdge = 0, changed = 0;
        for (int y = 0; y < scene.height; ++y)
            for (int x = 0; x < scene.width; ++x) {
                glm::vec3 p = glm::vec3(plain.at(x, y)), q = glm::vec3(wired.at(x, y));
                changed += p != q;
                if (p == scene.background) { // not covered: no overlay
                    EXPECT_EQ(q, scene.background) << x << "," << y;
                    continue;
                }
                double d = edgeDistance(x, y);
                if (d >= 1.0) {
                    EXPECT_EQ(p, q) << "pixel " << x << "," << y << " at " << d << " px from an edge";
                }
                if (d <= 0.1) {
                    ++onEdge;
                    EXPECT_GT(std::min({q.r, q.g, q.b}), 0.85f) << "pixel " << x << "," << y << " on an edge";
                }
            }
        EXPECT_GT(onEdge, 5u) << "not a valuable test: no pixel centre on an edge";
        EXPECT_GT(changed, 150u) << "the overlay should draw the three edges";
        EXPECT_LT(changed, 700u) << "the overlay should draw the three edges only";
    }
    expectNoValidationMessagesFromEitherBackend();
}

} // namespace
} // namespace vkshade::test
