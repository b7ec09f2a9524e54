// Broken meshes through the whole program: `vkshade render` of a scene whose
// object is a file of tests/data/bad/ exits 2 with one line that names the
// mesh and writes no image; a mesh that loads with skipped faces renders
// (exit 0) and warns. Never a crash, never a hang.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "cli.h"

namespace {

namespace fs = std::filesystem;

using vkshade::test::CliRun;
using vkshade::test::slurp;

fs::path tempDir() { return vkshade::test::scratchDir("cli-meshes"); }

// Runs the CLI with arguments (shell-quoted by the caller).
CliRun vkshade(const std::string& args) { return vkshade::test::runCli(tempDir(), args); }

fs::path source(const std::string& rel) {
    const char* dir = std::getenv("VKSHADE_SOURCE_DIR");
    return fs::path(dir ? dir : ".") / rel;
}

fs::path bad(const std::string& name) {
    return source("tests/data/bad/" + name);
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

// A scene with one object: the mesh, by absolute path.
fs::path sceneWith(const fs::path& mesh, const std::string& name) {
    fs::path p = tempDir() / (name + ".json");
    std::ofstream(p) << R"({ "image": { "width": 32, "height": 24 }, "camera": { "eye": [0.3, 0.3, 3], "target": [0.3, 0.3, 0] },)"
                     << R"( "objects": [ { "mesh": ")" << mesh.string() << R"(" } ] })";
    return p;
}

std::string safeName(std::string s) {
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
}

// Renders the scene of one mesh; the caller checks the outcome.
CliRun renderMesh(const fs::path& mesh, fs::path& out) {
    const std::string name = safeName(mesh.filename().string());
    out = tempDir() / (name + ".png");
    fs::remove(out);
    return vkshade("render '" + sceneWith(mesh, name).string() + "' -o '" + out.string() + "'");
}

struct BadMesh {
    const char* file;
    std::string expect; // must appear in the one line
};

// gtest prints the parameter into the test's name: the file, not its bytes
// (pointers, which differ from run to run and break ctest's discovery).
void PrintTo(const BadMesh& m, std::ostream* os) {
    *os << m.file;
}

class CliBadMesh : public ::testing::TestWithParam<BadMesh> {};

TEST_P(CliBadMesh, ExitsTwoWithOneLineNamingTheMeshAndNoFile) {
    const BadMesh& c = GetParam();
    fs::path out;
    CliRun r = renderMesh(bad(c.file), out);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(bad(c.file).string() + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_LT(r.seconds, 30.0);
}

INSTANTIATE_TEST_SUITE_P(
    Files, CliBadMesh,
    ::testing::Values(BadMesh{"empty.obj", "too small"}, BadMesh{"empty.ply", "empty"},
                      BadMesh{"truncated.off", "declares 8 vertices and 6 faces"},
                      BadMesh{"truncated.ply", "truncated or corrupt"},
                      BadMesh{"truncated_binary.stl", "STL"}, BadMesh{"utf16_bom.obj", "UTF-16"},
                      BadMesh{"huge_vertices.off", "declares 4000000000 vertices"},
                      BadMesh{"huge_64bit.off", "declares 1347917086 vertices"},
                      BadMesh{"huge_vertices.ply", "declares 4000000000 vertex"},
                      BadMesh{"huge_list_binary.ply", "list of 300000000 values"},
                      BadMesh{"empty_face_binary.ply", "no triangles"},
                      BadMesh{"end_header_at_eof.ply", "no end_header line"},
                      BadMesh{"index_range.obj", "index out of range"}, BadMesh{"all_nan.obj", "no triangles"},
                      BadMesh{"points.obj", "no triangles"}, BadMesh{"lines.off", "no triangles"},
                      BadMesh{"garbage.ply", "magic number"}, BadMesh{"garbage.obj", "not text"},
                      BadMesh{"gltf_shared.gltf", "expands to more than"},
                      BadMesh{"gltf_deep.gltf", "deeper than"},
                      BadMesh{"glb_huge_json.glb", "declares a JSON chunk of 4294967040 bytes"}),
    [](const auto& info) { return safeName(info.param.file); });

// Meshes whose faces with NaN or infinite coordinates are dropped render, and
// the program warns (one line naming the file) before it does.
TEST(CliBadMeshes, NonFiniteFacesAreSkippedWithAWarning) {
    for (const char* file : {"nan.obj", "inf.obj", "nan_binary.ply", "nan_binary.stl"}) {
        fs::path out;
        CliRun r = renderMesh(bad(file), out);
        EXPECT_EQ(r.code, 0) << file << ": " << r.err;
        EXPECT_NE(r.err.find("warning: " + bad(file).string() + ": skipped"), std::string::npos) << r.err;
        EXPECT_TRUE(fs::exists(out)) << file;
    }
}

// Every file of tests/data/bad/: exit 2 with one line naming it and no image,
// or exit 0 with the image. Never a crash (a signal), never another code.
TEST(CliBadMeshes, EveryFileExitsTwoOrRenders) {
    int files = 0;
    for (const fs::directory_entry& e : fs::directory_iterator(source("tests/data/bad"))) {
        if (e.path().filename() == "make_bad.py") continue;
        ++files;
        fs::path out;
        CliRun r = renderMesh(e.path(), out);
        const std::string file = e.path().filename().string();
        ASSERT_TRUE(r.code == 0 || r.code == 2) << file << ": exit " << r.code << ": " << r.err;
        if (r.code == 2) {
            EXPECT_EQ(lines(r.err), 1) << file << ": " << r.err;
            EXPECT_NE(r.err.find(e.path().string() + ": "), std::string::npos) << r.err;
            EXPECT_FALSE(fs::exists(out)) << file;
        } else {
            EXPECT_TRUE(fs::exists(out)) << file;
        }
        EXPECT_LT(r.seconds, 30.0) << file;
    }
    EXPECT_GT(files, 40);
}

} // namespace
