// `vkshade bench` end to end: the command line runs the quick sweep into a temp
// folder and the JSON Lines it writes are checked for shape, completeness and
// figures that are positive and finite (no timing thresholds); bad arguments
// are refused with exit code 2 and a one-line message.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "renderer.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct CliRun {
    int code = -1;
    std::string out, err;
};

std::string readText(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// A fresh folder under the system's temp folder, removed by the test's end.
struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& name)
        : path(fs::temp_directory_path() /
               ("vkshade-test-bench-" + std::to_string(::getpid()) + "-" + name)) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        if (!::testing::Test::HasFailure()) fs::remove_all(path, ec); // kept for a look when a test fails
    }
};

// The vkshade executable: VKSHADE_CLI (set by ctest), else the one this test was built with.
std::string cliPath() {
    const char* env = std::getenv("VKSHADE_CLI");
    return env && *env ? env : VKSHADE_CLI_DEFAULT;
}

// Runs `vkshade ARGS` with stdout and stderr captured in dir. Paths are
// single-quoted for the shell.
CliRun runCli(const std::string& args, const fs::path& dir) {
    const std::string cli = cliPath();
    const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
    std::string command =
        "'" + std::string(cli) + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
    int status = std::system(command.c_str());
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = readText(out);
    r.err = readText(err);
    return r;
}

bool onPath(const std::string& program) {
    return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

// Whether this build's raster backend can be created (until it lands, bench skips it).
bool rasterAvailable() {
    try {
        vkshade::RendererOptions o;
        o.backend = vkshade::Backend::Raster;
        vkshade::Renderer r(o);
        return true;
    } catch (const std::exception&) {
        return false;
    }
}

// r[key], or null when r has no such key (operator[] on a const json must not miss).
const json& field(const json& r, const std::string& key) {
    static const json null;
    auto it = r.find(key);
    return it == r.end() ? null : *it;
}

bool positive(const json& v) {
    return v.is_number() && std::isfinite(v.get<double>()) && v.get<double>() > 0.0;
}

// {"median", "min", "max"}: positive, finite, min <= median <= max.
void expectFigure(const json& f, const std::string& what) {
    ASSERT_TRUE(f.is_object()) << what << ": " << f.dump();
    for (const char* k : {"median", "min", "max"})
        EXPECT_TRUE(positive(f.value(k, json()))) << what << "." << k;
    if (positive(field(f, "median")) && positive(field(f, "min")) && positive(field(f, "max"))) {
        EXPECT_LE(field(f, "min").get<double>(), field(f, "median").get<double>()) << what;
        EXPECT_LE(field(f, "median").get<double>(), field(f, "max").get<double>()) << what;
    }
}

void expectNonEmptyString(const json& r, const char* key) {
    EXPECT_TRUE(r.contains(key) && r[key].is_string() && !r[key].get<std::string>().empty()) << key;
}

TEST(Bench, QuickSweepWritesCompleteRecords) {
    TempDir dir("quick");
    const bool plot = onPath("gnuplot");
    const fs::path jsonFile = dir.path / "bench.jsonl", pngFile = dir.path / "bench.png";
    std::string args = "bench --quick --json '" + jsonFile.string() + "'";
    if (plot) args += " --plot '" + pngFile.string() + "'";
    CliRun run = runCli(args, dir.path);
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_EQ(run.err.find("validation"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("[1/"), std::string::npos) << "no progress lines on stderr:\n" << run.err;

    const bool raster = rasterAvailable();
    // A point is measured on both backends before the next point: one
    // progress line gives both (and there are 8 points, not 16).
    if (raster) {
        EXPECT_NE(run.err.find("[1/8] 1K tris 512x512 constant ... compute "), std::string::npos) << run.err;
        EXPECT_NE(run.err.find(" ms, raster "), std::string::npos) << run.err;
    }
    const std::set<std::string> models = {"constant", "flat", "gouraud", "phong"};
    const std::set<std::size_t> counts = {1024, 16384};
    const std::size_t expected = counts.size() * models.size() * (raster ? 2 : 1);

    std::vector<json> records;
    std::istringstream lines(readText(jsonFile));
    for (std::string line; std::getline(lines, line);) {
        ASSERT_NO_THROW(records.push_back(json::parse(line))) << line; // JSON Lines: one object a line
        ASSERT_TRUE(records.back().is_object()) << line;
    }
    ASSERT_EQ(records.size(), expected) << "raster backend " << (raster ? "available" : "not available");

    std::set<std::tuple<std::size_t, std::string, std::string>> seen;
    std::map<std::tuple<std::size_t, std::string, std::string>, double> medians;
    for (const json& r : records) {
        SCOPED_TRACE(r.dump());
        for (const char* key : {"vkshade_commit", "device", "driver", "mesh", "shading", "backend"})
            expectNonEmptyString(r, key);
        EXPECT_EQ(r.value("mesh", ""), "sphere");
        EXPECT_TRUE(models.count(r.value("shading", "")));
        const std::string backend = r.value("backend", "");
        EXPECT_TRUE(backend == "compute" || (raster && backend == "raster")) << backend;
        EXPECT_TRUE(field(r, "environment").is_object());
        // The CLI ran with this test's validation setting.
        if (const char* v = std::getenv("VKSHADE_VALIDATION")) {
            EXPECT_EQ(field(field(r, "environment"), "VKSHADE_VALIDATION"), v);
        }
        EXPECT_EQ(field(r, "scene"), json(nullptr));

        const std::size_t requested = r.value("triangles_requested", std::size_t(0));
        EXPECT_TRUE(counts.count(requested)) << requested;
        for (const char* key : {"triangles", "vertices", "width", "height", "pixels", "timed_frames",
                                "device_bytes", "geometry_bytes", "intermediate_bytes",
                                "intermediate_bytes_per_triangle", "attempts", "batches", "cpu_threads"})
            EXPECT_TRUE(positive(r.value(key, json()))) << key;
        EXPECT_EQ(r.value("width", 0), 512);
        EXPECT_EQ(r.value("height", 0), 512);
        EXPECT_EQ(r.value("pixels", 0), 512 * 512);
        EXPECT_EQ(r.value("warmup_frames", -1), 2);
        EXPECT_EQ(r.value("timed_frames", -1), 5);
        // Generated meshes come close to the requested count.
        const double triangles = r.value("triangles", 0.0);
        EXPECT_NEAR(triangles, double(requested), 0.1 * double(requested));
        EXPECT_LE(r.value("geometry_bytes", 0.0), r.value("device_bytes", 0.0));
        EXPECT_NEAR(r.value("intermediate_bytes_per_triangle", 0.0),
                    r.value("intermediate_bytes", 0.0) / triangles, 1e-6);
        // Work items count large triangles' tiles: zero when every triangle is
        // small enough for setup to rasterize in place, never negative.
        EXPECT_TRUE(r.value("work_items", json()).is_number_unsigned()) << r.value("work_items", json());
        // The quick sweep's meshes fit one batch; compute runs one setup range per batch.
        EXPECT_EQ(r.value("batches", 0), 1);
        EXPECT_EQ(r.value("setup_ranges", -1), r.value("backend", std::string()) == "compute" ? 1 : 0);
        // Fast Phong's counts are there (zero: the quick sweep has no phong-fast model).
        EXPECT_EQ(r.value("fast_phong_triangles", -1), 0);
        EXPECT_EQ(r.value("fast_phong_fallbacks", -1), 0);

        expectFigure(field(r, "frame_ms"), "frame_ms");
        expectFigure(field(r, "wall_ms"), "wall_ms");
        expectFigure(field(r, "marked_frame_ms"), "marked_frame_ms"); // the frames that time the passes
        ASSERT_TRUE(field(r, "passes_ms").is_array());
        EXPECT_FALSE(field(r, "passes_ms").empty());
        for (const json& pass : field(r, "passes_ms")) {
            ASSERT_TRUE(pass.contains("name") && field(pass, "name").is_string()) << pass.dump();
            EXPECT_NE(field(pass, "name"), "frame") << "the frame's time belongs in frame_ms";
            expectFigure(pass, "passes_ms." + field(pass, "name").get<std::string>());
        }

        const json& ratio = field(r, "ratio_compute_over_raster");
        if (raster) {
            EXPECT_TRUE(positive(ratio)) << "ratio";
        } else {
            EXPECT_TRUE(ratio.is_null()) << "ratio without a raster run";
        }

        auto key = std::make_tuple(requested, r.value("shading", ""), backend);
        EXPECT_TRUE(seen.insert(key).second) << "repeated point";
        if (field(r, "frame_ms").is_object()) medians[key] = field(r, "frame_ms").value("median", 0.0);
    }

    // The ratio is compute's median frame time over raster's at the same point.
    for (const json& r : records) {
        if (raster) {
            const std::size_t n = r.value("triangles_requested", std::size_t(0));
            const std::string model = r.value("shading", "");
            double c = medians[{n, model, "compute"}], g = medians[{n, model, "raster"}];
            if (c > 0.0 && g > 0.0 && positive(field(r, "ratio_compute_over_raster"))) {
                EXPECT_NEAR(field(r, "ratio_compute_over_raster").get<double>(), c / g, 1e-9 * (c / g));
            }
        }
    }

    // The table: a header and one row per record.
    std::size_t rows = 0;
    std::istringstream table(run.out);
    for (std::string line; std::getline(table, line);)
        rows += line.rfind("sphere ", 0) == 0;
    EXPECT_EQ(rows, expected) << run.out;
    EXPECT_NE(run.out.find("frame ms"), std::string::npos) << run.out;

    if (plot) {
        std::string png = readText(pngFile);
        EXPECT_GT(png.size(), 1000u);
        EXPECT_EQ(png.substr(0, 4), "\x89PNG");
    }
    // Outputs are renamed into place: no temporaries are left behind.
    for (const auto& entry : fs::directory_iterator(dir.path))
        EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

// --mesh fullscreen: one triangle whose tiles are every tile of the image.
TEST(Bench, FullscreenIsOneTriangleOverEveryTile) {
    TempDir dir("fullscreen");
    const fs::path jsonFile = dir.path / "fullscreen.jsonl";
    CliRun run = runCli("bench --mesh fullscreen --size 64x48 --shading constant --frames 1 --warmup 0 --json '" +
                            jsonFile.string() + "'",
                        dir.path);
    ASSERT_EQ(run.code, 0) << run.err;
    std::istringstream lines(readText(jsonFile));
    std::size_t records = 0;
    for (std::string line; std::getline(lines, line); ++records) {
        const json r = json::parse(line);
        SCOPED_TRACE(line);
        EXPECT_EQ(r.value("mesh", ""), "fullscreen");
        EXPECT_EQ(r.value("triangles", 0), 1);
        EXPECT_EQ(r.value("pixels", 0), 64 * 48);
        // 64x48 is 4x3 tiles of 16x16 pixels, all covered: one work item each.
        if (r.value("backend", "") == "compute") {
            EXPECT_EQ(r.value("work_items", 0), 12);
        }
    }
    EXPECT_EQ(records, rasterAvailable() ? 2u : 1u);
}

TEST(Bench, BadArgumentsExitWithTwo) {
    TempDir dir("bad");
    for (const char* args :
         {"--triangles 3X", "--triangles 1K,0", "--size 512", "--size 0x512", "--shading shiny",
          "--backend cpu", "--mesh cube", "--frames 0", "--warmup x", "--plot out.jpg",
          "--json /nonexistent-folder/b.jsonl", "--scene s.json --triangles 1K",
          "--mesh fullscreen --triangles 1K"}) {
        CliRun run = runCli(std::string("bench ") + args, dir.path);
        EXPECT_EQ(run.code, 2) << args << ": " << run.err;
        EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << args << ": " << run.err;
        EXPECT_EQ(run.err.rfind("vkshade: ", 0), 0u) << args << ": " << run.err;
        EXPECT_TRUE(run.out.empty()) << args << ": " << run.out;
    }
}

} // namespace
