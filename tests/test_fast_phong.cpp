// Fast Phong (Bishop and Weimer): both backends against the CPU reference,
// the fallback count against the reference's, the error against exact Phong
// within the bound docs/scene-format.md gives (the table it prints is the
// one documented there), and the fallback where the expansion would be poor.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "gpu.h"

namespace vkshade::test {
namespace {

std::size_t fallbacks(Backend b) { return rendererFor(b).stats().fastPhongFallbacks; }
std::size_t fastTriangles(Backend b) { return rendererFor(b).stats().fastPhongTriangles; }

TEST(FastPhong, BothBackendsAgreeWithTheReference) {
    for (bool nearCut : {false, true})
        for (Interpolation interpolation : {Interpolation::Screen, Interpolation::Perspective}) {
            SCOPED_TRACE(std::string(nearCut ? "near cut" : "outside") +
                         (interpolation == Interpolation::Screen ? " screen" : " perspective"));
            World w = threeObjects(Shading::PhongFast, nearCut, 3000, 2000);
            w.scene.interpolation = interpolation;
            Image reference = renderReference(w.scene, w.geometry);
            ASSERT_GT(countNonBackground(reference, w.scene.background), reference.pixels.size() / 4);
            const std::size_t expected = fastPhongFallbacks(w.scene, w.geometry);
            Image images[2];
            for (Backend b : {Backend::Compute, Backend::Raster}) {
                images[int(b)] = renderGpu(w.scene, w.geometry, b);
                Comparison cmp = compareImages(images[int(b)], reference);
                EXPECT_TRUE(cmp.agrees) << toString(b) << " against the reference: " << cmp.report;
                EXPECT_EQ(fastTriangles(b), w.geometry.triangles.size()) << toString(b);
                // The float and double decisions may part only on triangles at the threshold.
                EXPECT_NEAR(double(fallbacks(b)), double(expected), 2.0 + 0.002 * double(expected)) << toString(b);
            }
            Comparison cmp = compareImages(images[1], images[0]);
            EXPECT_TRUE(cmp.agrees) << "raster against compute: " << cmp.report;
            std::cout << "phong-fast " << (nearCut ? "near cut" : "outside") << ": " << fallbacks(Backend::Compute)
                      << " of " << w.geometry.triangles.size() << " triangles fall back (reference " << expected
                      << ")\n";
        }
}

// A sphere of `triangles` triangles seen from outside with every object's
// shininess n, a directional and a point light.
World litSphere(Shading model, float shininess, std::size_t triangles) {
    World w;
    w.scene = basicScene(160, 120, {0.4f, 0.9f, 3.0f});
    addObject(w.scene, model, {0.6f, 0.35f, 0.3f});
    w.scene.objects[0].material.shininess = shininess;
    w.scene.objects[0].material.ks = glm::vec3(0.6f);
    w.geometry = buildGeometry(w.scene, std::vector<Mesh>{meshOf(makeSphereWithTriangles(triangles))});
    return w;
}

// The largest and the mean channel difference (linear values) of two renders,
// over the pixels either covers.
struct Error {
    double max = 0.0, mean = 0.0;
};

Error errorOf(const Image& a, const Image& b, glm::vec3 background) {
    Error e;
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        if (glm::vec3(a.pixels[i]) == background && glm::vec3(b.pixels[i]) == background) continue;
        for (int c = 0; c < 3; ++c) {
            double d = std::abs(double(a.pixels[i][c]) - double(b.pixels[i][c]));
            e.max = std::max(e.max, d);
            e.mean += d;
        }
        ++n;
    }
    if (n) e.mean /= 3.0 * double(n);
    return e;
}

// The error of fast Phong against exact Phong, by shininess, on spheres of
// 5K and 20K triangles (their normals turn by about 5 and 2.5 degrees a
// triangle, so none falls back), with the bound of docs/scene-format.md:
// in a linear channel, max error <= 0.01 n^(1/2) + 0.02 and mean error <=
// 0.003 on these spheres.
TEST(FastPhong, ErrorAgainstPhongStaysWithinTheDocumentedBound) {
    std::printf("| triangles | shininess | fallbacks | max error | mean error |\n");
    for (std::size_t triangles : {5000u, 20000u})
        for (float n : {4.0f, 16.0f, 64.0f, 256.0f}) {
            SCOPED_TRACE("n = " + std::to_string(n) + ", " + std::to_string(triangles) + " triangles");
            World fast = litSphere(Shading::PhongFast, n, triangles), exact = litSphere(Shading::Phong, n, triangles);
            Image a = renderGpu(fast.scene, fast.geometry, Backend::Compute);
            const std::size_t fell = fallbacks(Backend::Compute);
            Image b = renderGpu(exact.scene, exact.geometry, Backend::Compute);
            Error e = errorOf(a, b, fast.scene.background);
            std::printf("| %zu | %g | %zu | %.4f | %.5f |\n", fast.geometry.triangles.size(), n, fell, e.max, e.mean);
            EXPECT_EQ(fell, 0u) << "not a test of the expansion: triangles fell back";
            EXPECT_LE(e.max, 0.01 * std::sqrt(n) + 0.02);
            EXPECT_LE(e.mean, 0.003);
            EXPECT_GT(e.max, 0.0) << "the expansion is an approximation: some pixel must differ";
        }
}

// Where the expansion would be poor the triangle falls back, and its pixels
// are exact Phong's: every triangle of a coarse sphere (its normals turn by
// about 26 degrees a triangle), none of a fine sphere lit from far away, and
// the triangles under a point light close to a square.
TEST(FastPhong, FallsBackWhereTheExpansionWouldBePoor) {
    for (Backend b : {Backend::Compute, Backend::Raster}) {
        SCOPED_TRACE(toString(b));
        World coarse = litSphere(Shading::PhongFast, 32.0f, 100);
        Image fast = renderGpu(coarse.scene, coarse.geometry, b);
        EXPECT_EQ(fallbacks(b), coarse.geometry.triangles.size());
        World exact = litSphere(Shading::Phong, 32.0f, 100);
        Error e = errorOf(fast, renderGpu(exact.scene, exact.geometry, b), coarse.scene.background);
        EXPECT_LT(e.max, 1e-5) << "a triangle that falls back is shaded with exact Phong";

        World fine = litSphere(Shading::PhongFast, 32.0f, 20000);
        fine.scene.lights[0].position = {200.0f, 400.0f, 300.0f};
        fine.scene.lights[0].attenuation = {1.0f, 0.0f, 0.0f};
        renderGpu(fine.scene, fine.geometry, b);
        EXPECT_EQ(fallbacks(b), 0u);
        EXPECT_EQ(fastTriangles(b), fine.geometry.triangles.size());

        Scene square = loadScene(sourceDir() / "scenes/highlight.json");
        square.width = 64;
        square.height = 48;
        square.shading = Shading::PhongFast;
        for (SceneObject& o : square.objects) o.shading.reset();
        Geometry g = loadGeometry(square);
        renderGpu(square, g, b);
        EXPECT_EQ(fallbacks(b), fastPhongFallbacks(square, g));
        EXPECT_GT(fallbacks(b), 0u) << "the light close above the square turns by more than 15 degrees";
    }
}

} // namespace
} // namespace vkshade::test
