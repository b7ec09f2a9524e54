// Broken meshes: tests/data/bad/ (written by make_bad.py) and assimp's own
// invalid models (Debian's assimp-testmodels). Per file, loadMesh either
// throws an InputError that names the file and the problem on one line, or
// returns a usable mesh (finite positions, indices in range) -- never a
// crash, a hang, a few gigabytes, or a non-finite coordinate. No GPU.
#include <atomic>
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error.h"
#include "geometry.h"
#include "mesh.h"
#include "scene.h"

// assimp (not instrumented, not vkshade's) leaks on some error paths, e.g. the
// ASCII STL reader on a truncated number; vkshade's own leaks still count.
extern "C" const char* __lsan_default_suppressions() {
    return "leak:libassimp.so\n";
}

namespace vkshade {
namespace {

namespace fs = std::filesystem;

// Generous for a sanitizer build on a shared machine; assimp took 30-60 s and
// 3-11 GB on these files before vkshade checked the declared sizes.
constexpr double kMaxSeconds = 10.0;
constexpr long kMaxGrowthKiB = 1024 * 1024; // peak RSS growth over the whole run

fs::path sourceDir() {
    if (const char* s = std::getenv("VKSHADE_SOURCE_DIR")) return s;
    return VKSHADE_SOURCE_DIR_DEFAULT;
}

fs::path bad(const std::string& name) {
    return sourceDir() / "tests" / "data" / "bad" / name;
}

long peakRssKiB() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;
}

const long kBaselineKiB = peakRssKiB();

bool finite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// What loading a file did: the mesh, or the InputError's message.
struct Outcome {
    bool loaded = false;
    Mesh mesh;
    std::string error;
};

// Loads file under the time and memory limits; any exception other than
// InputError fails the test.
Outcome load(const fs::path& file) {
    Outcome o;
    const auto start = std::chrono::steady_clock::now();
    try {
        o.mesh = loadMesh(file);
        o.loaded = true;
    } catch (const InputError& e) {
        o.error = e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << file << ": not an InputError: " << e.what();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, kMaxSeconds) << file;
    EXPECT_LT(peakRssKiB() - kBaselineKiB, kMaxGrowthKiB) << file << ": peak memory grew by "
                                                          << (peakRssKiB() - kBaselineKiB) / 1024 << " MiB";
    return o;
}

// A loaded mesh is usable: finite positions, indices in range, no empty
// parts, and world geometry with finite unit-or-zero normals.
void expectUsable(const Mesh& m, const fs::path& file) {
    std::size_t triangles = 0;
    for (const MeshPart& part : m.parts) {
        EXPECT_FALSE(part.triangles.empty()) << file;
        EXPECT_TRUE(part.normals.empty() || part.normals.size() == part.positions.size()) << file;
        for (const glm::vec3& p : part.positions)
            ASSERT_TRUE(finite(p)) << file << ": non-finite position";
        for (const glm::uvec3& t : part.triangles)
            ASSERT_TRUE(t.x < part.positions.size() && t.y < part.positions.size() && t.z < part.positions.size())
                << file << ": index out of range";
        triangles += part.triangles.size();
    }
    EXPECT_GT(triangles, 0u) << file;

    Scene scene;
    scene.width = scene.height = 16;
    scene.objects.resize(1);
    scene.objects[0].mesh = file;
    const Geometry g = buildGeometry(scene, std::vector<Mesh>{m});
    for (const glm::vec3& p : g.positions)
        EXPECT_TRUE(finite(p)) << file;
    for (const glm::vec3& n : g.normals) {
        ASSERT_TRUE(finite(n)) << file;
        const float len = glm::length(n);
        EXPECT_TRUE(len == 0.0f || std::abs(len - 1.0f) < 1e-4f) << file << ": |n| = " << len;
    }
}

// The message is one line, starts with the file's name and says more than that.
void expectNamesTheFile(const std::string& error, const fs::path& file) {
    const std::string prefix = file.string() + ": ";
    EXPECT_EQ(error.rfind(prefix, 0), 0u) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    EXPECT_GE(error.size(), prefix.size() + 10) << "not specific: " << error;
    EXPECT_EQ(error.find("bad_alloc"), std::string::npos) << "not specific: " << error;
}

struct BadMesh {
    const char* file;
    const char* error;      // a part of the InputError's message; nullptr: the file loads
    std::size_t skipped = 0; // faces a loading file must report as skipped
};

// gtest prints the parameter into the test's name: the file, not its bytes
// (pointers, which differ from run to run and break ctest's discovery).
void PrintTo(const BadMesh& m, std::ostream* os) {
    *os << m.file;
}

class BadMeshes : public ::testing::TestWithParam<BadMesh> {};

TEST_P(BadMeshes, InputErrorOrUsableMesh) {
    const BadMesh& c = GetParam();
    const fs::path file = bad(c.file);
    ASSERT_TRUE(fs::exists(file)) << file << " (run tests/data/bad/make_bad.py)";
    Outcome o = load(file);
    if (c.error) {
        ASSERT_FALSE(o.loaded) << file << " loaded; expected an InputError with \"" << c.error << "\"";
        expectNamesTheFile(o.error, file);
        EXPECT_NE(o.error.find(c.error), std::string::npos) << o.error;
    } else {
        ASSERT_TRUE(o.loaded) << o.error;
        EXPECT_GE(o.mesh.skippedFaces, c.skipped) << file;
        expectUsable(o.mesh, file);
    }
}

const char* const kDeclaresMore = "bytes hold (truncated or corrupt)";

const std::vector<BadMesh>& badMeshes() {
    static const std::vector<BadMesh> cases = {
        // Empty and truncated.
        BadMesh{"empty.obj", "too small"}, BadMesh{"empty.off", "empty"}, BadMesh{"empty.ply", "empty"},
        BadMesh{"empty.stl", "empty"}, BadMesh{"empty.gltf", "is not glTF"},
        BadMesh{"truncated.obj", "LINE"},
        BadMesh{"truncated.off", "declares 8 vertices and 6 faces"},
        BadMesh{"truncated.ply", "declares 4 vertex and 2 face elements"},
        BadMesh{"truncated_binary.ply", "declares 4 vertex and 2 face elements"},
        BadMesh{"truncated_binary.stl", "STL"}, BadMesh{"truncated_ascii.stl", "real number"},
        // UTF-16.
        BadMesh{"utf16_bom.obj", "UTF-16"}, BadMesh{"utf16_nobom.obj", "UTF-16"},
        // Absurd declared counts: refused before assimp allocates them.
        BadMesh{"huge_vertices.off", kDeclaresMore}, BadMesh{"huge_faces.off", kDeclaresMore},
        // 353535235358 as assimp's 32-bit strtoul10 reads it (it wraps).
        BadMesh{"huge_64bit.off", "declares 1347917086 vertices"},
        // OFF tokenized as assimp's reader does: a comment ends at a \r too
        // (fuzz_mesh), a UTF-8 byte-order mark is dropped; face lines it
        // drops count its faces down.
        BadMesh{"off_comment_cr.off", "declares 4000000000 vertices and 1 faces"},
        BadMesh{"off_utf8_bom.off", "declares 4000000000 vertices and 1 faces"},
        BadMesh{"off_dropped_faces.off", "more face lines of 0 or over 9 vertices than the 1 faces"},
        // OBJ `l` statements of one vertex, as assimp's reader splits and
        // parses them (fuzz_mesh: a heap overflow), and one it reads past.
        BadMesh{"obj_line_one_vertex.obj", "line 1: an 'l' statement of one vertex"},
        BadMesh{"obj_line_one_vertex_continued.obj", "line 4: an 'l' statement of one vertex"},
        BadMesh{"obj_line_one_vertex_cr.obj", "line 1: an 'l' statement of one vertex"},
        BadMesh{"obj_line_one_vertex_after_continuation.obj", "line 1: an 'l' statement of one vertex"},
        BadMesh{"obj_line_fourth_slot.obj", "line 6: an 'l' statement that assimp's reader would read past its end"},
        BadMesh{"huge_vertices.ply", "declares 4000000000 vertex"},
        BadMesh{"huge_faces_binary.ply", "300000000 face elements"},
        BadMesh{"huge_list.ply", "face 0 declares a list of 300000000 values"},
        BadMesh{"huge_list_binary.ply", "face 0 declares a list of 300000000 values"},
        BadMesh{"negative_list.ply", "face 0 declares a list of 4294967295 values"},
        BadMesh{"huge_count.stl", "STL"},
        // A face without indices (assimp's triangulation aborted the process) is skipped.
        BadMesh{"empty_face.ply", nullptr, 1}, BadMesh{"empty_face_binary.ply", "no triangles"},
        // PLY headers that made assimp loop forever.
        BadMesh{"no_end_header.ply", "no end_header line"}, BadMesh{"end_header_at_eof.ply", "no end_header line"},
        BadMesh{"end_header_junk.ply", "control character (byte 11)"}, // "end_header\v" then data
        BadMesh{"magic_case.ply", "declares 4000000000 vertex"},
        // assimp reads the magic after a line end at the start: the checks do too.
        BadMesh{"magic_after_blank_line.ply", "declares 4000000000 vertex"},
        BadMesh{"magic_after_nuls.ply", "no end_header line"}, // found by fuzz_mesh: it looped forever
        BadMesh{"magic_after_crlf.ply", nullptr, 0},
        BadMesh{"element_name_digits.ply", "and 3000000000 3000000000junk elements"},
        BadMesh{"property_after_comment.ply", "a property line not right after its element"},
        BadMesh{"end_header_words.ply", "end_header line is not exactly \"end_header\""},
        BadMesh{"line_end_no_newline.ply", "starts with a line end and has no newline"},
        BadMesh{"two_face_elements.ply", "declares element 'face' twice"}, // assimp wrote past its arrays
        // ASCII data read as assimp reads it (found by fuzz_mesh: 18 GB).
        BadMesh{"ply_list_past_line.ply", "face 0 has fewer values than its properties"},
        BadMesh{"ply_value_in_parts.ply", "face 0 declares a list of 294967296 values"},
        BadMesh{"ply_nul_splits_line.ply", "face 1 declares a list of 4000000000 values"},
        BadMesh{"ply_crlf.ply", nullptr, 0},
        BadMesh{"ply_format_binary_other.ply", "face 0 declares a list of 300000000 values"},
        BadMesh{"ply_format_binary_b.ply", "face 0 declares a list of 300000000 values"},
        BadMesh{"two_formats.ply", "more than one format line"}, BadMesh{"ply_named.gltf", "is not glTF"},
        // Indices out of range. assimp's OFF reader clamps them to the last vertex.
        BadMesh{"index_range.obj", "index out of range"}, BadMesh{"index_negative.obj", "index out of range"},
        BadMesh{"index_zero.obj", "Invalid face index"}, BadMesh{"index_range.ply", "out of range"},
        BadMesh{"index_range.off", nullptr, 0},
        // Non-finite coordinates: their faces are dropped.
        BadMesh{"nan.obj", nullptr, 1}, BadMesh{"inf.obj", nullptr, 3}, BadMesh{"nan.off", nullptr, 1},
        BadMesh{"nan_binary.ply", nullptr, 1}, BadMesh{"nan_binary.stl", nullptr, 1},
        BadMesh{"all_nan.obj", "no triangles"},
        // Points and lines only.
        BadMesh{"points.obj", "no triangles"}, BadMesh{"lines.obj", "no triangles"},
        BadMesh{"lines.off", "no triangles"}, BadMesh{"points_lines.ply", "no triangles"},
        BadMesh{"vertices_only.obj", "no faces"},
        // Garbage.
        BadMesh{"garbage.ply", "magic number"}, BadMesh{"garbage_header.ply", "control character"},
        BadMesh{"garbage.obj", "not text"}, BadMesh{"garbage.stl", "STL"},
        BadMesh{"garbage.gltf", "is not glTF"}, BadMesh{"opengex_named.gltf", "is not glTF"},
        // glTF node graphs and buffers.
        BadMesh{"gltf_deep.gltf", "deeper than 1024 levels"},
        BadMesh{"gltf_shared.gltf", "expands to more than 1048576 nodes"},
        BadMesh{"gltf_cycle.gltf", "has a cycle (node 0 is its own descendant)"},
        BadMesh{"gltf_scene_roots.gltf", "its scene 0 expands to more than 1048576 nodes"}, BadMesh{"gltf_bad_accessor.gltf", "out of range"},
        BadMesh{"gltf_dev_zero.gltf", "/dev/zero"},
        // The same node graphs with the buffer views first: "byteOffset" (it
        // holds "off") within the first 200 bytes let them past the node checks.
        BadMesh{"gltf_deep_views_first.gltf", "deeper than 1024 levels"},
        BadMesh{"gltf_shared_views_first.gltf", "expands to more than 1048576 nodes"},
        // Binary glTF.
        BadMesh{"empty.glb", "is not glTF"}, BadMesh{"garbage.glb", "declares a JSON chunk of"},
        BadMesh{"garbage_json.glb", "malformed JSON at line 1, column 1"},
        BadMesh{"truncated.glb", "declares a JSON chunk of 616 bytes, more than its 400 bytes hold"},
        BadMesh{"glb_huge_json.glb", "declares a JSON chunk of 4294967040 bytes, more than its 716 bytes hold"},
        BadMesh{"glb_v1_huge_scene.glb", "declares a JSON chunk of 4294967040 bytes"},
        BadMesh{"glb_huge_bin.glb", "exceeds size of actual data"},
        BadMesh{"glb_huge_view.glb", "out of range"},
        // JSON that assimp's reader and the checks could read apart: an
        // invalid UTF-8 byte, text after a NUL, a key given twice.
        BadMesh{"gltf_shared_bad_utf8.gltf", "expands to more than 1048576 nodes"}, // found by fuzz_mesh
        BadMesh{"gltf_shared_nul.gltf", "expands to more than 1048576 nodes"},
        BadMesh{"gltf_shared_duplicate_key.gltf", "/nodes: duplicate key \"nodes\""},
        // glTF 1.0's node graphs (an object, children by key).
        BadMesh{"gltf1_chain.gltf", nullptr, 0}, BadMesh{"gltf1_shared.gltf", "expands to more than 1048576 nodes"},
        BadMesh{"gltf1_deep.gltf", "deeper than 1024 levels"},
        BadMesh{"gltf1_cycle.gltf", "has a cycle (node n0 is its own descendant)"},
        BadMesh{"glb1_shared.glb", "expands to more than 1048576 nodes"},
        // Formats vkshade does not read, and assimp's other importers, which
        // took a .gltf holding their keywords (MD5's refused it, ASE's made 8
        // triangles of it).
        BadMesh{"unsupported_format.3ds", "unsupported mesh format '.3ds'; vkshade reads .obj, .off, .ply"},
        BadMesh{"no_extension", "unsupported mesh format (no file extension)"},
        BadMesh{"gltf_md5_keywords.gltf", "is not glTF that assimp reads"},
        BadMesh{"gltf_ase_keywords.gltf", "is not glTF that assimp reads"},
    };
    return cases;
}

INSTANTIATE_TEST_SUITE_P(
    Data, BadMeshes, ::testing::ValuesIn(badMeshes()),
    [](const auto& info) {
        std::string n = info.param.file;
        for (char& ch : n)
            if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
        return n;
    });

// Every mesh in tests/data/bad/ is in the table above.
TEST(BadMeshesData, EveryFileIsListed) {
    std::set<std::string> listed;
    for (const BadMesh& c : badMeshes())
        listed.insert(c.file);
    int files = 0;
    for (const fs::directory_entry& e : fs::directory_iterator(bad(""))) {
        const std::string name = e.path().filename().string();
        if (name == "make_bad.py") continue;
        ++files;
        EXPECT_TRUE(listed.count(name)) << name << " is not in the table";
    }
    EXPECT_EQ(files, int(listed.size()));
}

// assimp's own broken models: whatever the format, an InputError naming the
// file or a usable mesh.
TEST(AssimpInvalidModels, InputErrorOrUsableMesh) {
    const fs::path dir = "/usr/share/assimp/models/invalid";
    if (!fs::is_directory(dir)) GTEST_SKIP() << dir << " is absent (Debian package assimp-testmodels)";
    int files = 0;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
        if (!e.is_regular_file() || e.path().filename() == "readme.txt") continue;
        ++files;
        Outcome o = load(e.path());
        if (o.loaded) {
            expectUsable(o.mesh, e.path());
        } else {
            expectNamesTheFile(o.error, e.path());
        }
    }
    EXPECT_GT(files, 5);
}

// A FIFO would block assimp's read forever: refused as not a regular file.
// A FIFO named by an OBJ's mtllib is not opened (a reader would block until
// a writer came): the mesh loads with the default material. A watchdog
// opens the FIFO for writing after a while, which succeeds only where a
// reader waits, and so ends a blocked load and records it.
TEST(BadMeshesSpecial, FifoMaterialLibraryIsNotOpened) {
    const fs::path dir = fs::temp_directory_path() / ("vkshade-fifo-mtl-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path fifo = dir / "m.mtl", obj = dir / "m.obj";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::ofstream(obj) << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";
    std::atomic<bool> done{false}, readerWaited{false};
    std::thread watchdog([&] {
        for (int i = 0; i < 100 && !done; ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        while (!done) {
            const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
            if (fd >= 0) {
                readerWaited = true;
                ::close(fd);
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
    });
    Outcome o = load(obj);
    done = true;
    watchdog.join();
    fs::remove_all(dir);
    EXPECT_FALSE(readerWaited) << "the loader opened the FIFO";
    ASSERT_TRUE(o.loaded) << o.error;
    expectUsable(o.mesh, obj);
}

TEST(BadMeshesSpecial, FifoIsRefused) {
    const fs::path fifo = fs::temp_directory_path() / ("vkshade-fifo-" + std::to_string(::getpid()) + ".obj");
    fs::remove(fifo);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    Outcome o = load(fifo);
    fs::remove(fifo);
    ASSERT_FALSE(o.loaded);
    expectNamesTheFile(o.error, fifo);
    EXPECT_NE(o.error.find("not a regular file"), std::string::npos) << o.error;
}

} // namespace
} // namespace vkshade
