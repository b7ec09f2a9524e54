// Splitting big meshes, busy frames and big images: geometry beyond one
// buffer goes to the device in batches, a compute frame whose raster work
// overflows the work list at its limit runs setup over several triangle
// ranges, and a compute image beyond one storage buffer is rendered in bands
// of rows. None may change a single bit of the image: every case renders once
// unsplit and once with caps that force many batches, ranges and bands, and
// the two must be equal.
#include <cstring>
#include <memory>
#include <string>

#include "gpu.h"

namespace vkshade::test {
namespace {

constexpr std::size_t kBatchTriangles = 700;
constexpr std::size_t kBandRows = 13; // 96 rows: 8 bands, the last of 5 rows

std::unique_ptr<Renderer> splitRenderer(Backend backend) {
    RendererOptions o;
    o.backend = backend;
    o.validation = true;
    o.maxBatchTriangles = kBatchTriangles;
    o.maxWorkItems = 1; // raised to the image's tile count: a range of one triangle always fits
    return std::make_unique<Renderer>(o);
}

// A fine sphere (many batches) in front of a coarse torus close to the camera
// (big triangles: raster work items), plus a second fine sphere behind.
World world(Shading model, bool nearCut) { return threeObjects(model, nearCut, 9000, 6000); }

struct Case {
    Backend backend;
    Shading model;
    Interpolation interpolation;
    Cull cull;
    bool nearCut;
};

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
    const Case& c = info.param;
    return std::string(toString(c.backend)) + "_" + toString(c.model) + "_" +
           (c.interpolation == Interpolation::Perspective ? "perspective" : "screen") + "_" +
           (c.cull == Cull::Back ? "back" : "none") + (c.nearCut ? "_nearcut" : "_outside");
}

std::vector<Case> cases() {
    std::vector<Case> out;
    for (Backend b : {Backend::Compute, Backend::Raster})
        for (Shading m : {Shading::Constant, Shading::Flat, Shading::Gouraud, Shading::Phong})
            for (bool nearCut : {false, true}) {
                out.push_back({b, m, Interpolation::Screen, Cull::None, nearCut});
                out.push_back({b, m, Interpolation::Perspective, Cull::Back, nearCut});
            }
    return out;
}

class Split : public ::testing::TestWithParam<Case> {};

TEST_P(Split, SameBitsAsOneBatch) {
    const Case& c = GetParam();
    World w = world(c.model, c.nearCut);
    w.scene.interpolation = c.interpolation;
    w.scene.cull = c.cull;
    const FrameParams frame = frameFromScene(w.scene, w.geometry);

    Renderer& whole = rendererFor(c.backend);
    whole.upload(w.geometry);
    Image expected = whole.render(frame);
    EXPECT_EQ(whole.stats().batches, 1u);
    expectNoValidationMessages({&whole});

    static std::map<Backend, std::unique_ptr<Renderer>> split;
    if (!split[c.backend]) split[c.backend] = splitRenderer(c.backend);
    Renderer& r = *split[c.backend];
    r.upload(w.geometry);
    Image image = r.render(frame);
    expectNoValidationMessages({&r});
    const FrameStats& stats = r.stats();
    const std::size_t triangles = w.geometry.triangles.size();
    EXPECT_EQ(stats.batches, (triangles + kBatchTriangles - 1) / kBatchTriangles);
    if (c.backend == Backend::Compute && !c.nearCut) {
        EXPECT_GT(stats.setupRanges, stats.batches) << "the torus's big triangles should overflow the work list";
    }

    dumpImage(image, caseName({c, 0}));

    ASSERT_EQ(image.pixels.size(), expected.pixels.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
        differ += std::memcmp(&image.pixels[i], &expected.pixels[i], sizeof(glm::vec4)) != 0;
    EXPECT_EQ(differ, 0u) << "pixels that differ from the unsplit render";
    // Not a blank frame: the split path must really draw the meshes.
    EXPECT_GT(countNonBackground(image, w.scene.background), image.pixels.size() / 4);

    // The split renderer goes back to one batch for a small mesh.
    if (c.model == Shading::Phong && !c.nearCut && c.cull == Cull::None) {
        Scene s = basicScene(64, 48, {0.0f, 0.0f, 3.0f});
        addObject(s, Shading::Phong);
        Geometry g = buildGeometry(s, std::vector<Mesh>{meshOf(makeSphere(1.0f, 8, 16))});
        r.upload(g);
        whole.upload(g);
        Image a = r.render(frameFromScene(s, g)), b = whole.render(frameFromScene(s, g));
        EXPECT_EQ(r.stats().batches, 1u);
        EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)), 0);
    }
}

INSTANTIATE_TEST_SUITE_P(Matrix, Split, ::testing::ValuesIn(cases()), caseName);

// Bands of rows (what an image beyond one storage buffer takes) change no
// bit of the compute image: each case once whole and once in bands of 13 rows.
TEST(SplitBands, SameBitsAsOneBand) {
    RendererOptions o;
    o.validation = true;
    o.maxBandRows = kBandRows;
    Renderer banded(o);
    Renderer& whole = rendererFor(Backend::Compute);
    for (const Case& c : cases()) {
        if (c.backend != Backend::Compute) continue;
        SCOPED_TRACE(caseName({c, 0}));
        World w = world(c.model, c.nearCut);
        w.scene.interpolation = c.interpolation;
        w.scene.cull = c.cull;
        const FrameParams frame = frameFromScene(w.scene, w.geometry);
        whole.upload(w.geometry);
        banded.upload(w.geometry);
        Image expected = whole.render(frame), image = banded.render(frame);
        EXPECT_EQ(whole.stats().bands, 1u);
        EXPECT_EQ(banded.stats().bands, (std::size_t(w.scene.height) + kBandRows - 1) / kBandRows);
        ASSERT_EQ(image.pixels.size(), expected.pixels.size());
        EXPECT_EQ(std::memcmp(image.pixels.data(), expected.pixels.data(), image.pixels.size() * sizeof(glm::vec4)), 0)
            << "the banded image differs from the whole one";
        EXPECT_GT(countNonBackground(image, w.scene.background), image.pixels.size() / 4);
    }
    expectNoValidationMessages({&banded, &whole});
}

// The compute backend's per-pixel buffers are storage buffers: an image whose
// colour buffer exceeds what one storage buffer may hold (lavapipe: 128 MiB,
// 8.4M pixels) renders in bands of rows, and agrees with the raster backend.
TEST(SplitLimits, ImageBeyondOneStorageBufferRendersInBands) {
    Scene s = basicScene(64, 48, {0.0f, 0.0f, 3.0f});
    addObject(s, Shading::Phong);
    Geometry g = buildGeometry(s, std::vector<Mesh>{meshOf(makeSphere(1.0f, 24, 48))});
    // 5120x2880: 225 MiB of colour, within the raster backend's memory budget on lavapipe.
    FrameParams f = frameFromScene(s, g);
    f.width = 5120;
    f.height = 2880;
    std::map<Backend, Image> images;
    for (Backend b : {Backend::Compute, Backend::Raster}) {
        Renderer& r = rendererFor(b);
        r.upload(g);
        images[b] = r.render(f);
        expectNoValidationMessages({&r});
        if (b == Backend::Compute && r.stats().bands == 1 && r.deviceName().find("llvmpipe") == std::string::npos)
            GTEST_SKIP() << r.deviceName() << " binds the whole colour buffer";
        if (b == Backend::Compute) {
            EXPECT_GE(r.stats().bands, 2u);
        }
    }
    Comparison cmp = compareImages(images[Backend::Compute], images[Backend::Raster]);
    EXPECT_TRUE(cmp.agrees) << cmp.report;

    // 7680x4320 (506 MiB of colour) through the compute backend: the unit
    // sphere at distance 3 with fov_y 45 is a disc of radius
    // tan(asin(1/3)) / tan(22.5 deg) * 2160 = 1843.6 pixels.
    Renderer& r = rendererFor(Backend::Compute);
    f.width = 7680;
    f.height = 4320;
    Image big = r.render(f);
    EXPECT_GE(r.stats().bands, 4u);
    const double disc = 3.14159265 * 1843.6 * 1843.6;
    EXPECT_NEAR(double(countNonBackground(big, s.background)), disc, 0.01 * disc);
    // The renderer goes back to one band for a small image.
    Image small = r.render(frameFromScene(s, g));
    EXPECT_EQ(r.stats().bands, 1u);
    EXPECT_GT(countNonBackground(small, s.background), 500u);
    expectNoValidationMessages({&r});
}

// A mesh beyond what one storage buffer holds on this device (lavapipe: 128
// MiB, i.e. 8.4M triangles of 16 bytes or 4.2M vertices of 32): both backends
// render it in batches, agree with each other, and cover the analytic disc.
TEST(SplitLimits, MeshBeyondOneStorageBufferRendersInBatches) {
    Scene scene = basicScene(320, 240, {0.0f, 0.0f, 4.0f});
    addObject(scene, Shading::Phong);
    Geometry g = buildGeometry(scene, std::vector<Mesh>{meshOf(makeSphereWithTriangles(9000000))});
    ASSERT_GE(g.triangles.size(), 8900000u);
    std::map<Backend, Image> images;
    for (Backend b : {Backend::Compute, Backend::Raster}) {
        Renderer& r = rendererFor(b);
        r.upload(g);
        images[b] = r.render(frameFromScene(scene, g));
        expectNoValidationMessages({&r});
        // lavapipe binds at most 128 MiB per storage buffer; other devices may hold it whole.
        if (r.stats().batches == 1 && r.deviceName().find("llvmpipe") == std::string::npos)
            GTEST_SKIP() << r.deviceName() << " holds the mesh in one batch";
        EXPECT_GE(r.stats().batches, 2u) << toString(b);
        // The unit sphere at distance 4 with fov_y 45: a disc of radius
        // tan(asin(1/4)) / tan(22.5 deg) * 120 = 74.84 pixels, area 17,596.
        std::size_t covered = countNonBackground(images[b], scene.background);
        EXPECT_GT(covered, 17250u) << toString(b);
        EXPECT_LT(covered, 17950u) << toString(b);
        dumpImage(images[b], std::string("beyond_one_buffer_") + toString(b));
    }
    Comparison cmp = compareImages(images[Backend::Compute], images[Backend::Raster]);
    EXPECT_LE(cmp.differing, 20u) << cmp.report;
}

} // namespace
} // namespace vkshade::test
