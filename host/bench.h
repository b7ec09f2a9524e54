// `vkshade bench`: times the backends over a sweep of triangle counts, image
// sizes and shading models, and reports GPU pass times, wall time per frame,
// device memory and the compute/raster ratio as a table, JSON Lines and a plot.
// Like the renderer it never exits: errors are InputError (bad arguments or
// scene) or RenderError / std::runtime_error (rendering or output failed).
//
// --json writes JSON Lines: one object per point, one line each, in table
// order (triangle count, size, model, backend). Times in ms, sizes in bytes:
//   vkshade_commit, device, driver, cpu_threads,
//   environment {VKSHADE_VALIDATION, VKSHADE_FORCE_STAGING, LP_NUM_THREADS} (string or null),
//   mesh ("sphere", "torus", "fullscreen" or the scene's file name), scene (path or null),
//   triangles_requested (null for a scene), triangles, vertices, width, height, pixels,
//   shading, backend, warmup_frames, timed_frames,
//   frame_ms {median, min, max} (GPU timestamps at each timed frame's start and end; null
//   without timestamps), wall_ms {median, min, max} (the same frames),
//   passes_ms [{name, median, min, max}, ...] (the backend's passes, "frame" excluded, from
//   as many frames again that write a timestamp after every pass),
//   marked_frame_ms {median, min, max} (those frames' GPU time, the timestamps' cost
//   included; null without timestamps),
//   device_bytes, geometry_bytes, intermediate_bytes, intermediate_bytes_per_triangle,
//   work_items (compute's (triangle, tile) items; 0 for raster), attempts,
//   batches (geometry batches: 1 unless the mesh exceeds one storage buffer),
//   setup_ranges (compute's setup -> raster ranges; 0 for raster),
//   fast_phong_triangles, fast_phong_fallbacks (the frame's phong-fast triangles,
//   and how many of those fell back to exact Phong; 0 without phong-fast),
//   ratio_compute_over_raster (median frame_ms of compute over raster at the same
//   point, in both records of the pair; null unless both backends ran).
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "renderer.h"
#include "scene.h"

namespace vkshade {

// The arguments as typed on the command line; an empty string picks the default.
struct BenchArgs {
    std::string triangles; // "1K,16K,256K,1M,4M" (K = 1024, M = 1048576)
    std::string sizes;     // "512x512,1920x1080,3840x2160"
    std::string shading;   // "constant,flat,gouraud,phong"
    std::string backends;  // "compute,raster"
    std::string mesh;      // "sphere", "torus" or "fullscreen"
    std::string scene;     // a scene file instead of generated meshes
    std::string frames;    // timed frames per point, "10"
    std::string warmup;    // untimed frames per point before them, "3"
    std::string device;    // as RendererOptions::device
    std::string json;      // JSON Lines output file
    std::string plot;      // PNG output file (gnuplot)
    bool quick = false;    // 1K,16K; 512x512; all models and backends; 2 + 5 frames
};

struct BenchSize {
    int width = 0;
    int height = 0;
    bool operator==(const BenchSize&) const = default;
};

// A checked sweep.
struct BenchPlan {
    std::string mesh = "sphere";        // generated mesh (when scene is empty)
    std::filesystem::path scene;        // a user's scene: its geometry, camera and lights
    std::vector<std::size_t> triangles; // requested triangle counts (generated meshes only)
    std::vector<BenchSize> sizes;
    std::vector<Shading> models;
    std::vector<Backend> backends;
    int warmup = 3;
    int frames = 10;
    std::string device;
    std::filesystem::path json; // empty: none
    std::filesystem::path plot; // empty: none
    std::string gnuplot;        // gnuplot's path when plot is set
};

// Median, minimum and maximum of one figure over the timed frames.
struct BenchFigure {
    double median = 0.0;
    double min = 0.0;
    double max = 0.0;
};

struct BenchPass {
    std::string name;
    BenchFigure ms;
};

// One (mesh, triangle count, size, model, backend) point of the sweep.
struct BenchPoint {
    std::string mesh;                   // "sphere", "torus", "fullscreen" or the scene file's name
    std::size_t trianglesRequested = 0; // 0 for a scene
    std::size_t triangles = 0;          // actually rendered
    std::size_t vertices = 0;
    BenchSize size;
    Shading model = Shading::Phong;
    Backend backend = Backend::Compute;
    std::string device, driver;
    std::vector<BenchPass> passes;      // GPU time of each pass, without "frame" (frames with pass timestamps)
    std::optional<BenchFigure> frameMs; // GPU time of the whole frame (none without timestamps)
    std::optional<BenchFigure> markedFrameMs; // the same, of the frames with pass timestamps
    BenchFigure wallMs;                 // host time around Renderer::render, readback included
    std::size_t deviceBytes = 0, geometryBytes = 0, intermediateBytes = 0, workItems = 0;
    int attempts = 1;            // most renders a timed frame needed (compute's work list)
    std::size_t batches = 1, setupRanges = 1; // FrameStats of the last frame
    std::size_t fastPhongTriangles = 0, fastPhongFallbacks = 0; // phong-fast: triangles, of which exact Phong
    std::optional<double> ratio; // compute / raster median GPU frame time at this point
};

// "16K" -> 16384, "1M" -> 1048576, "5000" -> 5000. Throws InputError.
std::size_t parseTriangleCount(std::string_view s);

// 16384 -> "16K", 1048576 -> "1M", 5000 -> "5000".
std::string triangleLabel(std::size_t n);

// Checks the arguments (values, conflicts, output folders, gnuplot when
// plotting) before any device work. Throws InputError; std::runtime_error
// when --plot is given and gnuplot is not on PATH.
BenchPlan planBench(const BenchArgs& args);

// Runs the sweep: progress lines to `progress`, the table to `table`, and the
// plan's JSON Lines and plot files (each written whole or not at all; the JSON
// file is rewritten after every triangle count, so an interrupted sweep keeps
// the counts it finished). A backend that cannot be created is skipped with a
// warning when another one runs. Returns the points in table order.
std::vector<BenchPoint> runBench(const BenchPlan& plan, std::ostream& table, std::ostream& progress);

// planBench, then runBench. Returns the exit code (0); throws as they do.
int benchCommand(const BenchArgs& args, std::ostream& out, std::ostream& err);

} // namespace vkshade
