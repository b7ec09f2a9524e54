#include "bench.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <ostream>
#include <sstream>
#include <system_error>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "error.h"
#include "geometry.h"
#include "outputs.h"
#include "procedural.h"

#ifndef VKSHADE_COMMIT
#define VKSHADE_COMMIT "unknown"
#endif

namespace vkshade {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr std::size_t kKilo = 1024;
constexpr std::size_t kMega = 1024 * 1024;
constexpr std::size_t kMinTriangles = 8;          // the smallest generated sphere
constexpr std::size_t kMaxTriangles = 64 * kMega; // generated meshes stay within a few GiB
constexpr int kMaxSize = 65536;                   // as the scene format's limit
constexpr int kMaxFrames = 100000;
// The generated mesh's bounding sphere spans this fraction of the narrower field of view.
constexpr float kFill = 0.85f;

// Parses each comma-separated item of `value` (or of `fallback` when it is
// empty) with parse; drops repeats, keeps the first order.
template <typename T, typename F>
std::vector<T> parseList(const char* option, const std::string& value, const char* fallback, F parse) {
    std::vector<T> out;
    for (const std::string& item : splitList(value.empty() ? fallback : value)) {
        if (item.empty()) throw InputError(std::string(option) + ": empty item in '" + value + "'");
        T v = parse(item);
        if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
    }
    return out;
}

int parseCount(const char* option, const std::string& s, int fallback, int min) {
    if (s.empty()) return fallback;
    char* end = nullptr;
    long v = std::strtol(s.c_str(), &end, 10);
    if (end == s.c_str() || *end || v < min || v > kMaxFrames)
        throw InputError(std::string(option) + ": expected an integer from " + std::to_string(min) + " to " +
                         std::to_string(kMaxFrames) + ", got '" + s + "'");
    return int(v);
}

BenchSize parseBenchSize(const std::string& s) {
    auto [w, h] = parseSize(s);
    return {w, h};
}

void writeFileAtomically(const fs::path& file, const std::string& text) {
    PendingFiles pending;
    writeText(pending.add(file), text);
    pending.commit();
}

BenchFigure figureOf(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return {median, v.front(), v.back()};
}

// ---- the generated scene -------------------------------------------------

// A generated mesh at the origin, seen from above and to the right so that a
// torus shows its hole, framed so that its bounding sphere (radius r) spans
// kFill of the narrower field of view; one point light, one directional light.
Scene generatedScene(float r, BenchSize size) {
    Scene s;
    s.file = "bench";
    s.width = size.width;
    s.height = size.height;
    s.background = {0.05f, 0.05f, 0.08f};
    s.camera.fovY = 45.0f;
    const float halfY = glm::radians(s.camera.fovY) * 0.5f;
    const float halfX = std::atan(std::tan(halfY) * float(size.width) / float(size.height));
    const float distance = r / std::sin(kFill * std::min(halfX, halfY));
    s.camera.eye = glm::normalize(glm::vec3(0.35f, 0.6f, 1.0f)) * distance;
    s.camera.target = glm::vec3(0.0f);
    s.camera.zNear = std::max(0.01f, 0.5f * (distance - r));
    s.camera.zFar = distance + 2.0f * r;
    s.ambient = glm::vec3(0.2f);
    Light point;
    point.type = Light::Type::Point;
    point.position = glm::vec3(2.0f, 4.0f, 3.0f) * r;
    point.intensity = glm::vec3(0.8f);
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = {-1.0f, -1.0f, -1.0f};
    sun.intensity = glm::vec3(0.4f);
    s.lights = {point, sun};
    SceneObject o;
    o.mesh = "generated";
    o.material.kd = glm::vec3(0.7f, 0.3f, 0.3f);
    o.material.ka = *o.material.kd * 0.3f;
    o.material.ks = glm::vec3(0.5f);
    o.material.shininess = 32.0f;
    s.objects.push_back(o);
    return s;
}

// One triangle facing the camera, far larger than the view at any aspect
// ratio: it covers every pixel (the case that costs a compute rasterizer most).
// The camera looks down -z from z = 3 (half-height 1.24 at the plane z = 0).
Scene fullscreenScene(BenchSize size) {
    Scene s = generatedScene(1.0f, size);
    s.camera.eye = glm::vec3(0.0f, 0.0f, 3.0f);
    s.camera.zNear = 0.5f;
    s.camera.zFar = 10.0f;
    return s;
}

MeshPart fullscreenTriangle() {
    MeshPart part;
    const float big = 1.0e3f;
    part.positions = {{-big, -big, 0.0f}, {big, -big, 0.0f}, {0.0f, big, 0.0f}};
    part.triangles = {{0, 1, 2}};
    return part;
}

// One triangle count (or the user's scene): the geometry every backend uploads.
struct Group {
    std::string mesh;
    std::size_t requested = 0;
    Scene scene; // for a generated mesh: the scene at the first size (camera refit per size)
    Geometry geometry;
    float radius = 1.0f;
};

Group generatedGroup(const std::string& mesh, std::size_t triangles) {
    Group g;
    g.mesh = mesh;
    g.requested = triangles;
    MeshPart part = mesh == "torus"        ? makeTorusWithTriangles(triangles)
                    : mesh == "fullscreen" ? fullscreenTriangle()
                                           : makeSphereWithTriangles(triangles);
    if (mesh == "fullscreen") {
        g.requested = 1;
        g.scene = fullscreenScene({1, 1});
        g.geometry = buildGeometry(g.scene, std::vector<Mesh>{meshOf(std::move(part))});
        return g;
    }
    g.radius = 0.0f;
    for (const glm::vec3& p : part.positions)
        g.radius = std::max(g.radius, glm::length(p));
    g.scene = generatedScene(g.radius, {1, 1});
    g.geometry = buildGeometry(g.scene, std::vector<Mesh>{meshOf(std::move(part))});
    return g;
}

FrameParams frameFor(const Group& g, BenchSize size, Shading model, bool generated) {
    Scene s = !generated ? g.scene : g.mesh == "fullscreen" ? fullscreenScene(size) : generatedScene(g.radius, size);
    s.width = size.width;
    s.height = size.height;
    return frameFromScene(s, g.geometry, model);
}

// ---- measuring -------------------------------------------------------------

struct Runner {
    Backend backend;
    std::unique_ptr<Renderer> renderer;
};

// Accumulates one renderer's timed frames of a point.
struct PointSamples {
    std::vector<double> wall;
    std::vector<double> gpuFrame;
    std::vector<std::pair<std::string, std::vector<double>>> passes; // in first-seen order
    int attempts = 0;

    void add(double wallMs, const FrameStats& stats) {
        wall.push_back(wallMs);
        for (const PassTime& t : stats.passes) {
            if (t.name == "frame") {
                gpuFrame.push_back(t.ms);
                continue;
            }
            auto it =
                std::find_if(passes.begin(), passes.end(), [&](const auto& e) { return e.first == t.name; });
            if (it == passes.end()) it = passes.insert(passes.end(), {t.name, {}});
            it->second.push_back(t.ms);
        }
        attempts = std::max(attempts, stats.attempts);
    }
};

// Renders `frames` frames of `frame` into `image`, timing each.
PointSamples timeFrames(Renderer& r, const FrameParams& frame, Image& image, int frames) {
    PointSamples s;
    for (int i = 0; i < frames; ++i) {
        auto start = std::chrono::steady_clock::now();
        r.render(frame, image);
        auto end = std::chrono::steady_clock::now();
        s.add(std::chrono::duration<double, std::milli>(end - start).count(), r.stats());
    }
    return s;
}

// Measures one point on every runner, one after the other, starting with
// runner `first`: each renders its warm-up frames, then its timed frames
// with timestamps at their start and end only, then as many frames again
// with one after every pass (Renderer::timePasses), for the pass times
// alone: on lavapipe each timestamp costs about 30 us of the frame it
// measures, some 0.4 ms of a compute frame of a dozen short passes (1K
// triangles at 512x512), about 15 % of it, against the raster backend's
// three passes.
// A point's backends are so timed seconds apart, not minutes: on a shared
// machine whose speed drifts (a virtual machine's neighbours), a point's
// frames moved by up to 65 % between runs minutes apart, and with one
// backend's points all timed before the other's, so did their ratio. (Frame
// by frame alternation was tried and dropped: each backend's frames then
// follow the other's, and the raster backend's frames at 512x512 took
// 40-50 % longer than back to back, the compute backend's about the same.)
// One image per runner for every frame, as a program that renders a stream
// of frames keeps it: after the first frame (a warm-up one, unless there are
// none) the wall time is the frame's and the readback's, not the first
// touch of a fresh allocation's pages.
std::vector<BenchPoint> measurePoint(std::vector<Runner>& runners, std::size_t first, const FrameParams& frame,
                                     int warmup, int frames) {
    const std::size_t n = runners.size();
    std::vector<BenchPoint> out(n);
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t b = (first + k) % n;
        Renderer& r = *runners[b].renderer;
        Image image;
        for (int i = 0; i < warmup; ++i)
            r.render(frame, image); // pipelines compile at first use; buffers grow
        PointSamples timed;
        {
            struct PassesBack { // on again however the frames end
                Renderer& r;
                ~PassesBack() { r.timePasses(true); }
            } back{r};
            r.timePasses(false);
            timed = timeFrames(r, frame, image, frames);
        }
        PointSamples marked = timeFrames(r, frame, image, frames);
        const FrameStats& stats = r.stats();
        BenchPoint& p = out[b];
        p.attempts = std::max(timed.attempts, marked.attempts);
        p.wallMs = figureOf(timed.wall);
        if (!timed.gpuFrame.empty()) p.frameMs = figureOf(timed.gpuFrame);
        if (!marked.gpuFrame.empty()) p.markedFrameMs = figureOf(marked.gpuFrame);
        for (const auto& [name, times] : marked.passes)
            p.passes.push_back({name, figureOf(times)});
        p.deviceBytes = stats.deviceBytes;
        p.geometryBytes = stats.geometryBytes;
        p.intermediateBytes = stats.intermediateBytes;
        p.workItems = stats.workItems;
        p.batches = stats.batches;
        p.setupRanges = stats.setupRanges;
        p.fastPhongTriangles = stats.fastPhongTriangles;
        p.fastPhongFallbacks = stats.fastPhongFallbacks;
    }
    return out;
}

// Fills the ratio of every point whose other backend ran at the same point.
void setRatios(std::vector<BenchPoint>& points) {
    auto same = [](const BenchPoint& a, const BenchPoint& b) {
        return a.mesh == b.mesh && a.triangles == b.triangles && a.size == b.size && a.model == b.model;
    };
    for (BenchPoint& c : points) {
        if (c.backend != Backend::Compute || !c.frameMs) continue;
        for (BenchPoint& r : points)
            if (r.backend == Backend::Raster && r.frameMs && same(c, r) && r.frameMs->median > 0.0) {
                c.ratio = r.ratio = c.frameMs->median / r.frameMs->median;
            }
    }
}

// ---- outputs ---------------------------------------------------------------

Json figureJson(const BenchFigure& f) {
    return Json{{"median", f.median}, {"min", f.min}, {"max", f.max}};
}

Json recordJson(const BenchPoint& p, const BenchPlan& plan) {
    Json env = Json::object();
    for (const char* name : {"VKSHADE_VALIDATION", "VKSHADE_FORCE_STAGING", "LP_NUM_THREADS"}) {
        const char* v = std::getenv(name);
        env[name] = v ? Json(v) : Json(nullptr);
    }
    Json passes = Json::array();
    for (const BenchPass& pass : p.passes)
        passes.push_back(
            {{"name", pass.name}, {"median", pass.ms.median}, {"min", pass.ms.min}, {"max", pass.ms.max}});
    return Json{
        {"vkshade_commit", VKSHADE_COMMIT},
        {"device", p.device},
        {"driver", p.driver},
        {"cpu_threads", std::thread::hardware_concurrency()},
        {"environment", env},
        {"mesh", p.mesh},
        {"scene", plan.scene.empty() ? Json(nullptr) : Json(plan.scene.string())},
        {"triangles_requested", p.trianglesRequested ? Json(p.trianglesRequested) : Json(nullptr)},
        {"triangles", p.triangles},
        {"vertices", p.vertices},
        {"width", p.size.width},
        {"height", p.size.height},
        {"pixels", std::size_t(p.size.width) * p.size.height},
        {"shading", toString(p.model)},
        {"backend", toString(p.backend)},
        {"warmup_frames", plan.warmup},
        {"timed_frames", plan.frames},
        {"frame_ms", p.frameMs ? figureJson(*p.frameMs) : Json(nullptr)},
        {"wall_ms", figureJson(p.wallMs)},
        {"marked_frame_ms", p.markedFrameMs ? figureJson(*p.markedFrameMs) : Json(nullptr)},
        {"passes_ms", passes},
        {"device_bytes", p.deviceBytes},
        {"geometry_bytes", p.geometryBytes},
        {"intermediate_bytes", p.intermediateBytes},
        {"intermediate_bytes_per_triangle",
         p.triangles ? double(p.intermediateBytes) / double(p.triangles) : 0.0},
        {"work_items", p.workItems},
        {"attempts", p.attempts},
        {"batches", p.batches},
        {"setup_ranges", p.setupRanges},
        {"fast_phong_triangles", p.fastPhongTriangles},
        {"fast_phong_fallbacks", p.fastPhongFallbacks},
        {"ratio_compute_over_raster", p.ratio ? Json(*p.ratio) : Json(nullptr)},
    };
}

std::string jsonLines(const std::vector<BenchPoint>& points, const BenchPlan& plan) {
    std::string text;
    for (const BenchPoint& p : points)
        text += recordJson(p, plan).dump() + "\n";
    return text;
}

void printTable(std::ostream& out, const std::vector<BenchPoint>& points) {
    const std::vector<std::string> header = {"mesh",    "triangles", "size",      "model",
                                             "backend", "frame ms",  "[min-max]", "wall ms",
                                             "MiB",     "B/tri",     "c/r",       "passes (median ms)"};
    // Columns 1 and 5..10 hold numbers (right-aligned); the others text.
    auto numeric = [](std::size_t c) { return c == 1 || (c >= 5 && c <= 10 && c != 6); };
    std::vector<std::vector<std::string>> rows = {header};
    for (const BenchPoint& p : points) {
        std::string passes;
        for (const BenchPass& pass : p.passes)
            passes += (passes.empty() ? "" : " ") + pass.name + " " + format("%.2f", pass.ms.median);
        rows.push_back({p.mesh, std::to_string(p.triangles),
                        std::to_string(p.size.width) + "x" + std::to_string(p.size.height), toString(p.model),
                        toString(p.backend), p.frameMs ? format("%.2f", p.frameMs->median) : "-",
                        p.frameMs ? format("[%.2f", p.frameMs->min) + format("-%.2f]", p.frameMs->max) : "-",
                        format("%.2f", p.wallMs.median),
                        format("%.1f", double(p.deviceBytes) / double(kMega)),
                        format("%.1f", p.triangles ? double(p.intermediateBytes) / double(p.triangles) : 0.0),
                        p.ratio ? format("%.2f", *p.ratio) : "-", passes});
    }
    std::vector<std::size_t> width(header.size(), 0);
    for (const auto& row : rows)
        for (std::size_t c = 0; c < row.size(); ++c)
            width[c] = std::max(width[c], row[c].size());
    for (const auto& row : rows) {
        std::string line;
        for (std::size_t c = 0; c < row.size(); ++c) {
            std::string pad(width[c] - row[c].size(), ' ');
            if (c) line += "  ";
            line += numeric(c) ? pad + row[c] : (c + 1 == row.size() ? row[c] : row[c] + pad);
        }
        out << line << "\n";
    }
}

// Frame time against triangle count (at the largest size) and against pixel
// count (at the largest triangle count): two panels of one PNG, one line per
// model and backend, drawn by gnuplot.
void writePlot(const BenchPlan& plan, const std::vector<BenchPoint>& points) {
    BenchSize bigSize = plan.sizes.front();
    std::size_t bigTriangles = 0;
    for (const BenchSize& s : plan.sizes)
        if (std::size_t(s.width) * s.height > std::size_t(bigSize.width) * bigSize.height) bigSize = s;
    for (const BenchPoint& p : points)
        bigTriangles = std::max(bigTriangles, p.triangles);

    static constexpr std::array<const char*, 4> kColors = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a"};
    std::ostringstream data;
    data.precision(10);
    std::string plots[2];
    int block = 0;
    const std::string sizeName = std::to_string(bigSize.width) + "x" + std::to_string(bigSize.height);
    for (int panel = 0; panel < 2; ++panel) {
        double lo = 0.0, hi = 0.0;
        for (Shading model : plan.models)
            for (Backend backend : plan.backends) {
                std::vector<std::pair<double, double>> xy;
                for (const BenchPoint& p : points) {
                    if (p.model != model || p.backend != backend || !p.frameMs) continue;
                    if (panel == 0 && p.size == bigSize)
                        xy.push_back({double(p.triangles), p.frameMs->median});
                    if (panel == 1 && p.triangles == bigTriangles)
                        xy.push_back({double(p.size.width) * p.size.height, p.frameMs->median});
                }
                if (xy.empty()) continue;
                std::sort(xy.begin(), xy.end());
                lo = lo == 0.0 ? xy.front().first : std::min(lo, xy.front().first);
                hi = std::max(hi, xy.back().first);
                data << "$d" << block << " << EOD\n";
                for (auto [x, y] : xy)
                    data << x << " " << y << "\n";
                data << "EOD\n";
                const bool compute = backend == Backend::Compute;
                plots[panel] += (plots[panel].empty() ? "plot " : ", \\\n     ") +
                                ("$d" + std::to_string(block)) + " using 1:2 with linespoints lw 2 lc rgb '" +
                                kColors[std::size_t(model)] + "' dt " + (compute ? "1" : "2") + " pt " +
                                (compute ? "7" : "6") + " title '" + toString(model) + " " +
                                toString(backend) + "'";
                ++block;
            }
        if (panel == 1 && !plots[panel].empty()) { // name the sizes on the pixel axis
            std::string tics;
            for (const BenchSize& s : plan.sizes)
                tics += (tics.empty() ? "" : ", ") +
                        gnuplotQuote(std::to_string(s.width) + "x" + std::to_string(s.height)) + " " +
                        std::to_string(std::size_t(s.width) * s.height);
            plots[panel] = "set xtics (" + tics + ")\n" + plots[panel];
        }
        // A single x value: widen the range by hand (gnuplot warns on an empty one).
        if (!plots[panel].empty())
            plots[panel] =
                (lo == hi ? "set xrange [" + std::to_string(lo / 2) + ":" + std::to_string(hi * 2) + "]\n"
                          : std::string("set autoscale x\n")) +
                plots[panel];
    }
    if (block == 0) throw RenderError("--plot: no point has a GPU frame time to plot");

    PendingFiles pending;
    const fs::path tmp = pending.add(plan.plot);
    std::ostringstream script;
    script << "set terminal pngcairo size 1600,600 noenhanced font 'sans,10'\n"
           << "set output " << gnuplotQuote(tmp.string()) << "\n"
           << data.str() << "set multiplot layout 1,2 title "
           << gnuplotQuote("vkshade bench (" + std::string(VKSHADE_COMMIT) + "): " + points.at(0).device +
                           ", " + std::to_string(plan.frames) + " frames a point")
           << "\nset grid\nset logscale xy\nset key top left\nset ylabel 'GPU frame time (ms, median)'\n"
           << "set xlabel 'triangles'\nset format x '%.0s%c'\nset title "
           << gnuplotQuote("against triangles at " + sizeName) << "\n"
           << plots[0] << "\nset xlabel 'pixels'\nset title "
           << gnuplotQuote("against pixels at " + std::to_string(bigTriangles) + " triangles") << "\n"
           << plots[1] << "\nunset multiplot\nset output\n";

    runGnuplot(plan.gnuplot, script.str(), tmp, "--plot");
    pending.commit();
}

} // namespace

std::size_t parseTriangleCount(std::string_view s) {
    std::string text(s);
    std::size_t unit = 1;
    if (!text.empty() && (text.back() == 'K' || text.back() == 'k')) unit = kKilo;
    if (!text.empty() && (text.back() == 'M' || text.back() == 'm')) unit = kMega;
    if (unit != 1) text.pop_back();
    char* end = nullptr;
    unsigned long long v = text.empty() || !std::isdigit(static_cast<unsigned char>(text[0]))
                               ? 0
                               : std::strtoull(text.c_str(), &end, 10);
    if (v == 0 || *end || v > kMaxTriangles / unit || v * unit < kMinTriangles)
        throw InputError("--triangles: expected a count from 8 to 64M such as 5000, 16K or 1M (K = 1024, "
                         "M = 1048576), got '" +
                         std::string(s) + "'");
    return std::size_t(v * unit);
}

std::string triangleLabel(std::size_t n) {
    if (n % kMega == 0) return std::to_string(n / kMega) + "M";
    if (n % kKilo == 0) return std::to_string(n / kKilo) + "K";
    return std::to_string(n);
}

BenchPlan planBench(const BenchArgs& a) {
    BenchPlan plan;
    if (!a.scene.empty() && (!a.triangles.empty() || !a.mesh.empty()))
        throw InputError(
            "--scene benchmarks a scene's own geometry: it cannot be combined with --triangles or --mesh");
    if (!a.mesh.empty()) {
        if (a.mesh != "sphere" && a.mesh != "torus" && a.mesh != "fullscreen")
            throw InputError("--mesh: expected sphere, torus or fullscreen, got '" + a.mesh + "'");
        if (a.mesh == "fullscreen" && !a.triangles.empty())
            throw InputError("--mesh fullscreen is one triangle: it cannot be combined with --triangles");
        plan.mesh = a.mesh;
    }
    plan.scene = a.scene;
    if (plan.mesh == "fullscreen")
        plan.triangles = {1};
    else if (plan.scene.empty())
        plan.triangles = parseList<std::size_t>("--triangles", a.triangles,
                                                a.quick ? "1K,16K" : "1K,16K,256K,1M,4M", parseTriangleCount);
    plan.sizes = parseList<BenchSize>("--size", a.sizes, a.quick ? "512x512" : "512x512,1920x1080,3840x2160",
                                      parseBenchSize);
    plan.models =
        parseList<Shading>("--shading", a.shading, "constant,flat,gouraud,phong", [](const std::string& s) {
            auto m = parseShading(s);
            if (!m) throw InputError(std::string("--shading: expected ") + shadingChoices() + ", got '" + s + "'");
            return *m;
        });
    plan.backends = parseList<Backend>("--backend", a.backends, "compute,raster", [](const std::string& s) {
        auto b = parseBackend(s);
        if (!b) throw InputError("--backend: expected compute or raster, got '" + s + "'");
        return *b;
    });
    plan.warmup = parseCount("--warmup", a.warmup, a.quick ? 2 : 3, 0);
    plan.frames = parseCount("--frames", a.frames, a.quick ? 5 : 10, 1);
    plan.device = a.device;
    plan.json = a.json;
    plan.plot = a.plot;
    if (!plan.json.empty()) checkOutputFolder("--json", plan.json);
    if (!plan.plot.empty()) {
        std::string ext = plan.plot.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(),
                       [](unsigned char c) { return char(std::tolower(c)); });
        if (ext != ".png") throw InputError("--plot: expected a .png file, got '" + a.plot + "'");
        checkOutputFolder("--plot", plan.plot);
        plan.gnuplot = findOnPath("gnuplot");
        if (plan.gnuplot.empty())
            throw std::runtime_error(
                "--plot needs gnuplot, which is not on PATH (Debian: apt install gnuplot-nox)");
    }
    return plan;
}

std::vector<BenchPoint> runBench(const BenchPlan& plan, std::ostream& table, std::ostream& progress) {
    const bool generated = plan.scene.empty();
    Scene userScene;
    if (!generated) userScene = loadScene(plan.scene); // bad scenes fail before any device work

    // One renderer per backend for the whole sweep; a backend that cannot be
    // created (not built, unsupported) is skipped while another one runs.
    std::vector<Runner> runners;
    std::vector<std::pair<Backend, std::string>> failures;
    for (Backend b : plan.backends) {
        try {
            RendererOptions o;
            o.backend = b;
            o.device = plan.device;
            runners.push_back({b, std::make_unique<Renderer>(o)});
        } catch (const InputError&) {
            throw;
        } catch (const std::exception& e) {
            failures.push_back({b, e.what()});
        }
    }
    if (runners.empty()) throw RenderError(failures.front().second); // e.g. no such device
    for (const auto& [b, what] : failures)
        progress << "vkshade: warning: skipping the " << toString(b) << " backend: " << what << "\n";
    for (const Runner& r : runners)
        progress << "vkshade: " << toString(r.backend) << ": " << r.renderer->deviceName() << " ("
                 << r.renderer->driverInfo() << ")\n";

    const std::size_t groups = generated ? plan.triangles.size() : 1;
    const std::size_t S = plan.sizes.size(), M = plan.models.size(), B = runners.size();
    const std::size_t total = groups * S * M; // points, each measured on every backend
    std::size_t done = 0;
    std::vector<BenchPoint> points; // table order: group, size, model, backend
    for (std::size_t gi = 0; gi < groups; ++gi) {
        Group g;
        if (generated) {
            progress << "vkshade: building a " << triangleLabel(plan.triangles[gi]) << "-triangle "
                     << plan.mesh << "\n";
            g = generatedGroup(plan.mesh, plan.triangles[gi]);
        } else {
            g.mesh = plan.scene.filename().string();
            g.scene = userScene;
            g.geometry = loadGeometry(userScene);
            for (const std::string& w : g.geometry.warnings)
                progress << "vkshade: warning: " << w << "\n";
        }
        const std::string label =
            generated ? triangleLabel(g.requested) + " tris"
                      : g.mesh + " (" + std::to_string(g.geometry.triangles.size()) + " tris)";
        std::vector<BenchPoint> group;
        for (Runner& r : runners)
            r.renderer->upload(g.geometry); // once per triangle count and backend, outside the timed frames
        for (std::size_t si = 0; si < S; ++si)
            for (std::size_t mi = 0; mi < M; ++mi) {
                const BenchSize size = plan.sizes[si];
                progress << "[" << ++done << "/" << total << "] " << label << " " << size.width << "x" << size.height
                         << " " << toString(plan.models[mi]) << " ..." << std::flush;
                std::vector<BenchPoint> measured =
                    measurePoint(runners, done - 1, frameFor(g, size, plan.models[mi], generated), plan.warmup,
                                 plan.frames);
                for (std::size_t bi = 0; bi < B; ++bi) {
                    Renderer& r = *runners[bi].renderer;
                    std::vector<std::string> messages = r.takeValidationMessages();
                    for (const std::string& m : messages)
                        progress << "\nvkshade: validation " << m;
                    if (!messages.empty())
                        throw RenderError(std::to_string(messages.size()) + " Vulkan validation messages");
                    BenchPoint& p = measured[bi];
                    progress << (bi == 0 ? " " : ", ") << toString(runners[bi].backend) << " "
                             << (p.frameMs ? format("%.2f", p.frameMs->median) : "-") << " ms";
                    p.mesh = g.mesh;
                    p.trianglesRequested = g.requested;
                    p.triangles = g.geometry.triangles.size();
                    p.vertices = g.geometry.positions.size();
                    p.size = size;
                    p.model = plan.models[mi];
                    p.backend = runners[bi].backend;
                    p.device = r.deviceName();
                    p.driver = r.driverInfo();
                    group.push_back(std::move(p));
                }
                progress << "\n";
            }
        setRatios(group);
        points.insert(points.end(), std::make_move_iterator(group.begin()),
                      std::make_move_iterator(group.end()));
        if (!plan.json.empty()) writeFileAtomically(plan.json, jsonLines(points, plan));
    }

    table << "vkshade bench, commit " << VKSHADE_COMMIT << ": " << runners.front().renderer->deviceName()
          << " (" << runners.front().renderer->driverInfo() << "), " << plan.warmup << " warm-up + "
          << plan.frames
          << " timed frames a point (+ " << plan.frames
          << " for the passes); frame = GPU timestamps at a frame's start and end, wall = host time around "
             "render(), passes = GPU timestamps after each pass, in frames of their own\n";
    if (const char* v = std::getenv("VKSHADE_VALIDATION"); v && *v && std::string(v) != "0")
        table << "note: VKSHADE_VALIDATION is on; times include the validation layer's overhead\n";
    table << "\n";
    printTable(table, points);
    if (!plan.plot.empty()) writePlot(plan, points);
    return points;
}

int benchCommand(const BenchArgs& args, std::ostream& out, std::ostream& err) {
    runBench(planBench(args), out, err);
    return 0;
}

} // namespace vkshade
