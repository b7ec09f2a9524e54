// The command line end to end: exit codes (0 ok, 1 render failed, 2 bad
// input), one-line messages that name the file and the problem, and no output
// file whenever it fails.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "cli.h"

namespace {

namespace fs = std::filesystem;

using vkshade::test::CliRun;
using vkshade::test::slurp;

fs::path tempDir() { return vkshade::test::scratchDir("cli"); }

// Runs the CLI with arguments (shell-quoted by the caller) and an optional environment prefix.
CliRun vkshade(const std::string& args, const std::string& env = "") {
    return vkshade::test::runCli(tempDir(), args, env);
}

fs::path source(const std::string& rel) {
    const char* dir = std::getenv("VKSHADE_SOURCE_DIR");
    return fs::path(dir ? dir : ".") / rel;
}

fs::path writeScene(const std::string& name, const std::string& json) {
    fs::path p = tempDir() / name;
    std::ofstream(p) << json;
    return p;
}

std::string triangleScene(const std::string& extra = "") {
    return R"({ "image": { "width": 64, "height": 48 }, "camera": { "eye": [0, 0, 3], "target": [0, 0, 0] },)" +
           extra + R"( "objects": [ { "mesh": ")" + source("tests/data/triangle.obj").string() + R"(" } ] })";
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

TEST(Cli, HelpTellsTheCommands) {
    CliRun r = vkshade("--help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("render"), std::string::npos);
    CliRun rr = vkshade("render --help");
    EXPECT_EQ(rr.code, 0);
    for (const char* option : {"--shading", "--size", "--interpolation", "--backend", "--device", "--verbose",
                               "--wireframe", "normals, depth, triangles"})
        EXPECT_NE(rr.out.find(option), std::string::npos) << option;
}

// The debug views and the wireframe from the command line: each view is a
// different picture, and --wireframe is the scene key.
std::string litTriangleScene(const std::string& extra = "") {
    return R"({ "image": { "width": 64, "height": 48 }, "camera": { "eye": [0, 0, 3], "target": [0, 0, 0] },
                "lights": [ { "type": "point", "position": [1, 2, 4] } ],)" +
           extra + R"( "objects": [ { "mesh": ")" + source("tests/data/triangle.obj").string() +
           R"(", "transform": { "scale": 0.08 } } ] })";
}

// --verbose counts fast Phong's fallbacks: the teapot's 16,256 triangles, of
// which some (the most curved) fall back and most do not, in both backends.
TEST(Cli, VerboseCountsFastPhongFallbacks) {
    for (const char* backend : {"compute", "raster"}) {
        fs::path out = tempDir() / "fast.png";
        CliRun r = vkshade("render '" + source("scenes/fast-phong.json").string() + "' -o '" + out.string() +
                           "' --size 96x54 --verbose --backend " + backend);
        ASSERT_EQ(r.code, 0) << r.err;
        const std::string marker = "vkshade: fast Phong: ";
        const std::size_t at = r.err.find(marker);
        ASSERT_NE(at, std::string::npos) << r.err;
        unsigned fell = 0, total = 0;
        ASSERT_EQ(std::sscanf(r.err.c_str() + at + marker.size(), "%u of %u", &fell, &total), 2) << r.err;
        EXPECT_EQ(total, 16256u) << backend;
        EXPECT_GT(fell, 0u) << backend;
        EXPECT_LT(fell, total / 2) << backend;
    }
}

TEST(Cli, DebugViewsAndWireframe) {
    const std::string scene = writeScene("views.json", litTriangleScene()).string();
    std::string images[5];
    const char* args[5] = {"--shading normals", "--shading depth", "--shading triangles", "--wireframe",
                           "--shading phong"};
    for (int i = 0; i < 5; ++i) {
        fs::path out = tempDir() / ("view" + std::to_string(i) + ".png");
        fs::remove(out);
        CliRun r = vkshade("render '" + scene + "' -o '" + out.string() + "' " + args[i]);
        ASSERT_EQ(r.code, 0) << args[i] << ": " << r.err;
        images[i] = slurp(out);
    }
    for (int i = 0; i < 5; ++i)
        for (int j = i + 1; j < 5; ++j) EXPECT_NE(images[i], images[j]) << args[i] << " and " << args[j];
    fs::path keyed = tempDir() / "keyed.png";
    ASSERT_EQ(vkshade("render '" + writeScene("wired.json", litTriangleScene(R"("wireframe": true,)")).string() +
                      "' -o '" + keyed.string() + "'")
                  .code,
              0);
    EXPECT_EQ(slurp(keyed), images[3]);
}

TEST(Cli, RendersAPngOfTheRequestedSize) {
    fs::path out = tempDir() / "ok.png";
    fs::remove(out);
    CliRun r = vkshade("render '" + writeScene("ok.json", triangleScene()).string() + "' -o '" + out.string() +
                    "' --size 80x60 --shading gouraud");
    ASSERT_EQ(r.code, 0) << r.err;
    std::string png = slurp(out);
    ASSERT_GT(png.size(), 24u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
    auto be32 = [&](std::size_t at) {
        return (unsigned(std::uint8_t(png[at])) << 24) | (unsigned(std::uint8_t(png[at + 1])) << 16) |
               (unsigned(std::uint8_t(png[at + 2])) << 8) | unsigned(std::uint8_t(png[at + 3]));
    };
    EXPECT_EQ(be32(16), 80u); // IHDR width
    EXPECT_EQ(be32(20), 60u); // IHDR height
}

TEST(Cli, SameSceneTwiceGivesIdenticalFiles) {
    fs::path a = tempDir() / "a.png", b = tempDir() / "b.png";
    std::string scene = source("scenes/default.json").string();
    ASSERT_EQ(vkshade("render '" + scene + "' --size 200x150 -o '" + a.string() + "'").code, 0);
    ASSERT_EQ(vkshade("render '" + scene + "' --size 200x150 -o '" + b.string() + "'").code, 0);
    EXPECT_EQ(slurp(a), slurp(b));
}

struct BadInput {
    const char* name;
    std::string scene;  // JSON, or "" to use a missing file
    std::string args;   // extra arguments
    std::string expect; // must appear in the message
    std::string ext = ".png";
};

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsTwoWithOneLineAndNoFile) {
    const BadInput& c = GetParam();
    fs::path out = tempDir() / (std::string(c.name) + c.ext);
    fs::remove(out);
    std::string scene = c.scene.empty() ? (tempDir() / "missing.json").string()
                                        : writeScene(std::string(c.name) + ".json", c.scene).string();
    CliRun r = vkshade("render '" + scene + "' -o '" + out.string() + "' " + c.args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    ::testing::Values(BadInput{"missing_scene", "", "", "missing.json"},
                      BadInput{"malformed", "{ \"image\": ", "", "malformed.json"},
                      BadInput{"unknown_key", triangleScene(R"("colour": 1,)"), "", "colour"},
                      BadInput{"wrong_type", triangleScene(R"("shading": 3,)"), "", "/shading"},
                      BadInput{"missing_mesh",
                               R"({ "image": { "width": 8, "height": 8 }, "camera": { "eye": [0, 0, 3], "target": [0, 0, 0] }, "objects": [ { "mesh": "nowhere.obj" } ] })",
                               "", "nowhere.obj"},
                      BadInput{"bad_size", triangleScene(), "--size 0x10", "--size"},
                      BadInput{"bad_shading", triangleScene(), "--shading glossy", "glossy"},
                      BadInput{"bad_shading_names_the_views", triangleScene(), "--shading normal",
                               "normals, depth or triangles"},
                      BadInput{"bad_wireframe", triangleScene(R"("wireframe": "yes",)"), "", "/wireframe"},
                      BadInput{"bad_transparency",
                               R"({ "image": { "width": 8, "height": 8 }, "camera": { "eye": [0, 0, 3], "target": [0, 0, 0] }, "objects": [ { "mesh": ")" +
                                   source("tests/data/triangle.obj").string() +
                                   R"(", "material": { "transparency": 2 } } ] })",
                               "", "/objects/0/material/transparency: must be between 0 and 1"},
                      BadInput{"bad_format", triangleScene(), "", "xyz", ".xyz"},
                      BadInput{"huge_image", triangleScene(), "--size 60000x60000", "limit"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Cli, OutputIntoAMissingFolderIsRefusedBeforeRendering) {
    fs::path out = tempDir() / "no-such-folder" / "out.png";
    CliRun r = vkshade("render '" + writeScene("mf.json", triangleScene()).string() + "' -o '" + out.string() + "'",
                       "VKSHADE_DEVICE=no-such-gpu"); // exit 2, not the missing device's 1: refused first
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out.parent_path()));
}

TEST(Cli, MissingDeviceExitsOneAndNamesIt) {
    fs::path out = tempDir() / "nodevice.png";
    fs::remove(out);
    CliRun r = vkshade("render '" + writeScene("nd.json", triangleScene()).string() + "' -o '" + out.string() + "'",
                    "VKSHADE_DEVICE=no-such-gpu");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("no-such-gpu"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

// Driver failures (injected, VKSHADE_FAULT): exit 1, one line that says what
// happened, and neither the output nor its temporary file left behind.
struct Fault {
    const char* name;
    const char* plan;
    const char* expect;
};

class CliFault : public ::testing::TestWithParam<Fault> {};

TEST_P(CliFault, ExitsOneWithOneLineAndNoFile) {
    const Fault& c = GetParam();
    fs::path dir = tempDir() / c.name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::path out = dir / "out.png";
    CliRun r = vkshade("render '" + source("scenes/default.json").string() + "' --size 96x64 -o '" + out.string() + "'",
                       std::string("VKSHADE_FAULT=") + c.plan);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(dir)) << "no output and no temporary file";
}

INSTANTIATE_TEST_SUITE_P(Cases, CliFault,
                         ::testing::Values(Fault{"first_allocation", "alloc:1", "out of memory"},
                                           Fault{"geometry_allocation", "alloc:4", "out of memory"},
                                           Fault{"frame_allocation", "alloc:12", "out of memory"},
                                           Fault{"lost_device", "lost:1", "device was lost"}),
                         [](const auto& info) { return std::string(info.param.name); });

} // namespace
