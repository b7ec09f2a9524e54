// The vkshade command line: a thin client of the renderer API.
// Exit codes: 0 success, 1 rendering failed, 2 bad input.
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "bench.h"
#include "geometry.h"
#include "image.h"
#include "outputs.h"
#include "pictures.h"
#include "renderer.h"
#include "scene.h"

namespace {

using namespace vkshade;

struct RenderArgs {
    std::string scene, output, shading, size, interpolation, backend = "compute", device;
    bool verbose = false, wireframe = false;
};

int renderCommand(const RenderArgs& a) {
    Scene scene = loadScene(a.scene);
    checkImagePath(a.output); // before the work, not after it
    std::optional<Shading> shading;
    if (!a.shading.empty()) {
        shading = parseShading(a.shading);
        if (!shading) throw InputError(std::string("--shading: expected ") + shadingChoices() + ", got '" + a.shading + "'");
    }
    if (!a.interpolation.empty()) {
        auto i = parseInterpolation(a.interpolation);
        if (!i) throw InputError("--interpolation: expected screen or perspective, got '" + a.interpolation + "'");
        scene.interpolation = *i;
    }
    if (!a.size.empty()) std::tie(scene.width, scene.height) = parseSize(a.size);
    if (a.wireframe) scene.wireframe = true;
    auto backend = parseBackend(a.backend);
    if (!backend) throw InputError("--backend: expected compute or raster, got '" + a.backend + "'");

    Geometry geometry = loadGeometry(scene);
    for (const std::string& w : geometry.warnings) std::cerr << "vkshade: warning: " << w << "\n";

    RendererOptions options;
    options.backend = *backend;
    options.device = a.device;
    Renderer renderer(options);
    if (a.verbose)
        std::cerr << "vkshade: device: " << renderer.deviceName() << " (" << renderer.driverInfo() << ")\n";
    renderer.upload(geometry);
    Image image = renderer.render(frameFromScene(scene, geometry, shading));

    std::vector<std::string> messages = renderer.takeValidationMessages();
    for (const std::string& m : messages) std::cerr << "vkshade: validation " << m << "\n";
    if (!messages.empty()) throw RenderError(std::to_string(messages.size()) + " Vulkan validation messages");

    if (a.verbose) {
        for (const PassTime& p : renderer.stats().passes) std::cerr << "vkshade: " << p.name << " " << p.ms << " ms\n";
        std::cerr << "vkshade: " << geometry.triangles.size() << " triangles, " << renderer.stats().workItems
                  << " work items, " << renderer.stats().deviceBytes / 1048576.0 << " MiB of device memory\n";
        if (renderer.stats().fastPhongTriangles > 0)
            std::cerr << "vkshade: fast Phong: " << renderer.stats().fastPhongFallbacks << " of "
                      << renderer.stats().fastPhongTriangles << " phong-fast triangles fell back to exact Phong\n";
    }
    writeImage(image, a.output);
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"vkshade: polygon shading (constant, flat, Gouraud, Phong, and debug views) in Vulkan compute shaders"};
    app.require_subcommand(1);

    RenderArgs r;
    CLI::App* render = app.add_subcommand("render", "Render a scene file (scene format v1, see docs/scene-format.md) to an image");
    render->add_option("scene", r.scene, "Scene file (JSON, scene format v1: docs/scene-format.md)")->required();
    render->add_option("-o,--output", r.output, "Output image: .png (8-bit sRGB), .exr (linear float), ...")->required();
    render->add_option("--shading", r.shading, "Override every object's shading: constant, flat, gouraud, phong, "
                                               "phong-fast (Bishop-Weimer), or a debug view: normals, depth, triangles");
    render->add_flag("--wireframe", r.wireframe, "Draw every triangle's edges over its model (white)");
    render->add_option("--size", r.size, "Override the image size, WIDTHxHEIGHT");
    render->add_option("--interpolation", r.interpolation, "Override the interpolation: screen or perspective");
    render->add_option("--backend", r.backend, "compute (vkshade's compute pipeline, default) or raster "
                                               "(Vulkan's graphics pipeline)");
    render->add_option("--device", r.device, "Vulkan device: index or name substring (VKSHADE_DEVICE overrides)");
    render->add_flag("-v,--verbose", r.verbose, "Print the device, pass timings and memory use");

    BenchArgs b;
    CLI::App* bench = app.add_subcommand("bench", "Time both backends over triangle counts, image sizes and "
                                                  "shading models, each point on both before the next (table on "
                                                  "stdout, progress on stderr)");
    bench->add_option("--triangles", b.triangles, "Generated triangle counts, e.g. 1K,16K,1M (K = 1024, M = 1048576; "
                                                  "default 1K,16K,256K,1M,4M)");
    bench->add_option("--mesh", b.mesh, "Generated mesh: sphere (default), torus, or fullscreen (one triangle covering the image)");
    bench->add_option("--scene", b.scene, "Benchmark a scene file's geometry, camera and lights instead");
    bench->add_option("--size", b.sizes, "Image sizes, e.g. 512x512,1920x1080 (default 512x512,1920x1080,3840x2160)");
    bench->add_option("--shading", b.shading, "Shading models (default constant,flat,gouraud,phong)");
    bench->add_option("--backend", b.backends, "Backends (default compute,raster)");
    bench->add_option("--frames", b.frames, "Timed frames per point, and as many again for the pass times (default 10)");
    bench->add_option("--warmup", b.warmup, "Untimed frames per point before them (default 3)");
    bench->add_option("--device", b.device, "Vulkan device: index or name substring (VKSHADE_DEVICE overrides)");
    bench->add_option("--json", b.json, "Write one JSON record per point to FILE (JSON Lines)");
    bench->add_option("--plot", b.plot, "Draw frame time against triangles and against pixels to FILE.png (gnuplot)");
    bench->add_flag("--quick", b.quick, "Small sweep: 1K,16K triangles, 512x512, 2 warm-up + 5 timed frames");

    CompareArgs c;
    CLI::App* compare = app.add_subcommand("compare", "Render a scene in several shading models into one labelled "
                                                      "grid, each panel exactly the pixels `render` gives");
    compare->add_option("scene", c.scene, "Scene file (JSON, scene format v1: docs/scene-format.md)")->required();
    compare->add_option("-o,--output", c.output, "Output image: .png (8-bit sRGB), .exr (linear float), ...")->required();
    compare->add_option("--shading", c.shading, "Models, left to right (default constant,flat,gouraud,phong)");
    compare->add_flag("--wireframe", c.wireframe, "Draw every triangle's edges over each panel (white)");
    compare->add_option("--columns", c.columns, "Panels per row (default: all in one row)");
    compare->add_flag("--times", c.times, "Add each panel's GPU frame time (ms) to its label");
    compare->add_option("--size", c.size, "Override each panel's size, WIDTHxHEIGHT");
    compare->add_option("--backend", c.backend, "compute (default) or raster");
    compare->add_option("--device", c.device, "Vulkan device: index or name substring (VKSHADE_DEVICE overrides)");

    ProfileArgs p;
    CLI::App* profile = app.add_subcommand(
        "profile", "Plot the luminance along one image row and its first difference for each model (gnuplot), "
                   "with the row's crossings of projected triangle edges marked (all triangles of the row, "
                   "hidden ones included; with cull back, back faces left out)");
    profile->add_option("scene", p.scene, "Scene file (JSON, scene format v1: docs/scene-format.md)")->required();
    profile->add_option("--row", p.row, "Image row Y, 0 at the top")->required();
    profile->add_option("-o,--output", p.output, "Output plot, .png")->required();
    profile->add_option("--json", p.json, "Also write each model's row luminance and Mach-band measure to FILE");
    profile->add_option("--shading", p.shading, "Models (default constant,flat,gouraud,phong)");
    profile->add_option("--size", p.size, "Override the image size, WIDTHxHEIGHT");
    profile->add_option("--backend", p.backend, "compute (default) or raster");
    profile->add_option("--device", p.device, "Vulkan device: index or name substring (VKSHADE_DEVICE overrides)");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }

    try {
        if (*render) return renderCommand(r);
        if (*bench) return benchCommand(b, std::cout, std::cerr);
        if (*compare) return compareCommand(c, std::cerr);
        if (*profile) return profileCommand(p, std::cerr);
    } catch (const InputError& e) {
        std::cerr << "vkshade: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "vkshade: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
