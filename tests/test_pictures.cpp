// `vkshade compare` and `vkshade profile`: the grid's layout, panels that are
// bit for bit single-model renders, profile numbers that are the rendered
// row's luminance, the Mach-band measure (Gouraud above Phong on the demo
// sphere, ~0 on an evenly lit plane), and bad input refused with exit 2, one
// line and no output file.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "gpu.h"
#include "pictures.h"

namespace vkshade::test {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 160, kHeight = 120;

// A scene of scenes/ at the tests' small size.
Scene demoScene(const std::string& name) {
    Scene s = loadScene(sourceDir() / "scenes" / name);
    s.width = kWidth;
    s.height = kHeight;
    return s;
}

Image renderModel(const Scene& scene, const Geometry& geometry, Shading model) {
    Renderer& r = rendererFor(Backend::Compute);
    r.upload(geometry);
    Image image = r.render(frameFromScene(scene, geometry, model));
    for (const std::string& m : r.takeValidationMessages())
        ADD_FAILURE() << "validation " << m;
    return image;
}

// Whether the w x h block of `grid` at `o` holds exactly `panel`'s floats.
::testing::AssertionResult panelAt(const Image& grid, glm::ivec2 o, const Image& panel) {
    for (int y = 0; y < panel.height; ++y)
        for (int x = 0; x < panel.width; ++x)
            if (std::memcmp(&grid.at(o.x + x, o.y + y), &panel.at(x, y), sizeof(glm::vec4)) != 0)
                return ::testing::AssertionFailure()
                       << "first difference at panel pixel (" << x << ", " << y << ")";
    return ::testing::AssertionSuccess();
}

// ---- the grid, through the library ------------------------------------------

TEST(Grid, LayoutIsColumnsTimesPanelsAndRowsTimesPanelPlusStrip) {
    const int strip = labelStripHeight(kWidth);
    EXPECT_GT(strip, 0);
    GridLayout one = gridLayout(4, 4, kWidth, kHeight);
    EXPECT_EQ(one.width(), 4 * kWidth);
    EXPECT_EQ(one.height(), kHeight + strip);
    GridLayout wrapped = gridLayout(4, 3, kWidth, kHeight);
    EXPECT_EQ(wrapped.columns, 3);
    EXPECT_EQ(wrapped.rows, 2);
    EXPECT_EQ(wrapped.width(), 3 * kWidth);
    EXPECT_EQ(wrapped.height(), 2 * (kHeight + strip));
    EXPECT_EQ(wrapped.panelOrigin(0), glm::ivec2(0, strip));
    EXPECT_EQ(wrapped.panelOrigin(2), glm::ivec2(2 * kWidth, strip));
    EXPECT_EQ(wrapped.panelOrigin(3), glm::ivec2(0, 2 * strip + kHeight));
    EXPECT_EQ(gridLayout(2, 8, kWidth, kHeight).columns, 2); // never wider than its panels
}

TEST(Grid, PanelsAreTheSingleModelRendersBitForBit) {
    const Scene scene = demoScene("mach-bands.json");
    const Geometry geometry = loadGeometry(scene);
    std::vector<Panel> panels;
    for (Shading m : {Shading::Constant, Shading::Flat, Shading::Gouraud, Shading::Phong})
        panels.push_back({renderModel(scene, geometry, m), toString(m)});
    const Image grid = composeGrid(panels, 3);
    const GridLayout g = gridLayout(4, 3, kWidth, kHeight);
    ASSERT_EQ(grid.width, g.width());
    ASSERT_EQ(grid.height, g.height());
    dumpImage(grid, "pictures-grid");
    for (int i = 0; i < 4; ++i) {
        EXPECT_TRUE(panelAt(grid, g.panelOrigin(i), panels[i].image)) << panels[i].label;
        // The label is drawn: its strip holds pixels brighter than the strip's grey.
        float brightest = 0.0f;
        const glm::ivec2 o = g.panelOrigin(i);
        for (int y = o.y - g.stripHeight; y < o.y; ++y)
            for (int x = o.x; x < o.x + kWidth; ++x)
                brightest = std::max(brightest, grid.at(x, y).g);
        EXPECT_GT(brightest, 0.5f) << panels[i].label << ": no label text";
    }
}

// ---- the profile, through the library ---------------------------------------

// A plane seen from straight above, lit by one directional light, no specular:
// every model gives it one intensity.
Scene evenlyLitPlane() {
    const std::string json = R"({ "image": { "width": 160, "height": 120 },
        "camera": { "eye": [0, 3, 0], "target": [0, 0, 0], "up": [0, 0, -1] },
        "ambient": [0.1, 0.1, 0.1],
        "lights": [ { "type": "directional", "direction": [0.3, -1, 0.2], "intensity": [0.8, 0.8, 0.8] } ],
        "objects": [ { "mesh": ")" +
                             (sourceDir() / "scenes/ground.obj").string() + R"(",
                       "material": { "kd": [0.6, 0.5, 0.4], "ks": [0, 0, 0] } } ] })";
    return parseScene(json, "plane.json");
}

TEST(Profile, EdgeCrossingsAreTheProjectedEdges) {
    // The square's sides x = -1, 1 and its diagonal x = z, seen from 3 above with fov 45:
    // window x = (g / a * X / 3 + 1) / 2 * width, and the diagonal through the centre at 45 degrees.
    const Scene scene = evenlyLitPlane();
    const Geometry geometry = loadGeometry(scene);
    const RowGeometry row = rowGeometry(frameFromScene(scene, geometry), geometry, kHeight / 2);
    const double g = 1.0 / std::tan(glm::radians(22.5)), a = double(kWidth) / kHeight;
    const double side = g / a / 3.0 * 0.5 * kWidth;
    ASSERT_EQ(row.edges.size(), 3u);
    EXPECT_NEAR(row.edges[0], kWidth / 2 - side, 1e-4);
    EXPECT_NEAR(row.edges[1], kWidth / 2 + 0.5, 1e-4); // the diagonal at y = 60.5
    EXPECT_NEAR(row.edges[2], kWidth / 2 + side, 1e-4);
    ASSERT_FALSE(row.covered.empty());
}

TEST(Profile, MachBandsAreZeroOnAnEvenlyLitPlane) {
    const Scene scene = evenlyLitPlane();
    const Geometry geometry = loadGeometry(scene);
    const RowGeometry row = rowGeometry(frameFromScene(scene, geometry), geometry, kHeight / 2);
    for (Shading m : {Shading::Constant, Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        const Image image = renderModel(scene, geometry, m);
        const MachBands mb = machBands(rowLuminance(image, kHeight / 2), row);
        EXPECT_EQ(mb.crossings, 1) << toString(m) << ": the diagonal; the sides border the background";
        EXPECT_LT(mb.measure, 1e-6) << toString(m);
    }
}

TEST(Profile, GouraudHasStrongerMachBandsThanPhongOnTheDemoSphere) {
    const Scene scene = demoScene("mach-bands.json");
    const Geometry geometry = loadGeometry(scene);
    const RowGeometry row = rowGeometry(frameFromScene(scene, geometry), geometry, kHeight / 2);
    const MachBands gouraud =
        machBands(rowLuminance(renderModel(scene, geometry, Shading::Gouraud), kHeight / 2), row);
    const MachBands phong =
        machBands(rowLuminance(renderModel(scene, geometry, Shading::Phong), kHeight / 2), row);
    EXPECT_GE(gouraud.crossings, 3);
    EXPECT_EQ(gouraud.crossings, phong.crossings);
    EXPECT_GT(gouraud.measure, 2.0 * phong.measure)
        << "gouraud " << gouraud.measure << ", phong " << phong.measure;
}

TEST(Profile, LuminanceIsRec709OfTheLinearColour) {
    EXPECT_DOUBLE_EQ(luminance({1, 0, 0, 1}), 0.2126);
    EXPECT_DOUBLE_EQ(luminance({0, 1, 0, 1}), 0.7152);
    EXPECT_DOUBLE_EQ(luminance({0, 0, 1, 1}), 0.0722);
    EXPECT_NEAR(luminance({1, 1, 1, 1}), 1.0, 1e-12);
    // A kink of slope 0 -> 1 at window x = 5.2: pixel pair (4, 5), S[4] = 0 + S[5] = 1.
    RowGeometry row;
    row.edges = {5.2};
    row.covered = {{0.0, 10.0}};
    const std::vector<double> l = {0, 0, 0, 0, 0, 0, 1, 2, 3, 4};
    const MachBands mb = machBands(l, row);
    EXPECT_EQ(mb.crossings, 1);
    EXPECT_DOUBLE_EQ(mb.measure, 1.0);
    row.covered = {{3.6, 10.0}}; // pixel 3's centre is outside: not counted
    EXPECT_EQ(machBands(l, row).crossings, 0);
}

// ---- the command line ---------------------------------------------------------

fs::path tempDir() { return scratchDir("pictures"); }

// Runs the CLI with arguments (shell-quoted by the caller).
CliRun vkshade(const std::string& args) { return runCli(tempDir(), args); }

// (Appended rather than "'" + s, which GCC 12's -Wrestrict misreads.)
std::string quoted(const fs::path& p) {
    std::string q = "'";
    q += p.string();
    q += '\'';
    return q;
}

// Also with the debug views and the wireframe overlay: each panel is what
// `render --shading MODEL [--wireframe]` gives.
TEST(Cli, CompareWritesTheGridOfRenders) {
    for (bool wireframe : {false, true}) {
        SCOPED_TRACE(wireframe ? "wireframe" : "plain");
        const fs::path out = tempDir() / "grid.png";
        fs::remove(out);
        const fs::path scene = sourceDir() / "scenes/highlight.json";
        const Shading models[] = {Shading::Phong, wireframe ? Shading::Triangles : Shading::Gouraud};
        CliRun r = vkshade("compare " + quoted(scene) + " -o " + quoted(out) + " --size 160x120 --shading phong," +
                           toString(models[1]) + " --columns 1 --times" + (wireframe ? " --wireframe" : ""));
        ASSERT_EQ(r.code, 0) << r.err;

        std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(out.string());
        ASSERT_TRUE(in) << OIIO::geterror();
        const OIIO::ImageSpec spec = in->spec();
        const GridLayout g = gridLayout(2, 1, kWidth, kHeight);
        ASSERT_EQ(spec.width, g.width());
        ASSERT_EQ(spec.height, g.height());
        ASSERT_EQ(spec.nchannels, 3);
        std::vector<std::uint8_t> bytes(std::size_t(spec.width) * spec.height * 3);
        ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, bytes.data()));

        // Each panel is the 8-bit encoding `render` writes of the Renderer's image.
        Scene s = loadScene(scene);
        s.width = kWidth;
        s.height = kHeight;
        s.wireframe = wireframe;
        const Geometry geometry = loadGeometry(s);
        for (int i = 0; i < 2; ++i) {
            const std::vector<std::uint8_t> expected = toSrgb8(renderModel(s, geometry, models[i]));
            const glm::ivec2 o = g.panelOrigin(i);
            for (int y = 0; y < kHeight; ++y)
                ASSERT_EQ(std::memcmp(&bytes[(std::size_t(o.y + y) * spec.width + o.x) * 3],
                                      &expected[std::size_t(y) * kWidth * 3], std::size_t(kWidth) * 3),
                          0)
                    << toString(models[i]) << " panel, row " << y;
        }
    }
}

TEST(Cli, ProfileJsonIsTheRowsLuminance) {
    const fs::path dir = tempDir() / "profile";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path plot = dir / "profile.png", json = dir / "profile.json";
    const fs::path scene = sourceDir() / "scenes/mach-bands.json";
    const int row = 50;
    CliRun r = vkshade("profile " + quoted(scene) + " --row " + std::to_string(row) + " -o " + quoted(plot) +
                       " --json " + quoted(json) + " --size 160x120");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(plot).substr(1, 3), "PNG");
    const nlohmann::json j = nlohmann::json::parse(slurp(json));
    EXPECT_EQ(j["row"], row);
    ASSERT_EQ(j["models"].size(), 4u);

    Scene s = demoScene("mach-bands.json");
    const Geometry geometry = loadGeometry(s);
    const RowGeometry geo = rowGeometry(frameFromScene(s, geometry), geometry, row);
    EXPECT_EQ(j["edges"].get<std::vector<double>>(), geo.edges);
    for (const nlohmann::json& m : j["models"]) {
        const Shading model = *parseShading(m["model"].get<std::string>());
        const Image image = renderModel(s, geometry, model);
        const std::vector<double> values = m["luminance"].get<std::vector<double>>();
        ASSERT_EQ(values.size(), std::size_t(kWidth));
        for (int x = 0; x < kWidth; ++x)
            ASSERT_EQ(values[x], luminance(image.at(x, row))) << toString(model) << " x " << x;
        const MachBands mb = machBands(values, geo);
        EXPECT_EQ(m["mach_band"].get<double>(), mb.measure) << toString(model);
        EXPECT_EQ(m["mach_band_crossings"].get<int>(), mb.crossings) << toString(model);
    }
    // Nothing but the two outputs: no temporaries left behind.
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
}

struct BadInput {
    const char* name;
    std::string args; // after the subcommand's scene
    std::string expect;
    bool profile = true;
};

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsTwoWithOneLineAndNoFile) {
    const BadInput& c = GetParam();
    const fs::path dir = tempDir() / c.name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string scene = quoted(sourceDir() / "scenes/mach-bands.json");
    const std::string outputs = c.profile
                                    ? " -o " + quoted(dir / "p.png") + " --json " + quoted(dir / "p.json")
                                    : " -o " + quoted(dir / "grid.png");
    CliRun r = vkshade(std::string(c.profile ? "profile " : "compare ") + scene + outputs +
                       " --size 160x120 " + c.args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(dir)) << "no output and no temporary file";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    ::testing::Values(BadInput{"row_below", "--row 120", "--row"},
                      BadInput{"row_negative", "--row -1", "--row"},
                      BadInput{"row_not_a_number", "--row 3x", "--row"},
                      BadInput{"profile_empty_list", "--row 10 --shading ''", "--shading"},
                      BadInput{"profile_empty_item", "--row 10 --shading phong,,flat", "--shading"},
                      BadInput{"profile_unknown_model", "--row 10 --shading phong,glossy", "glossy"},
                      BadInput{"profile_repeated_model", "--row 10 --shading phong,phong", "twice"},
                      BadInput{"compare_empty_list", "--shading ''", "--shading", false},
                      BadInput{"compare_unknown_model", "--shading toon", "toon", false},
                      BadInput{"compare_zero_columns", "--columns 0", "--columns", false}),
    [](const auto& info) { return std::string(info.param.name); });

} // namespace
} // namespace vkshade::test
