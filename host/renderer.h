// The renderer API: a scene's geometry is uploaded once, then any number of
// frames are rendered with their own camera, lights, materials and shading.
// Errors are exceptions (InputError for bad input, RenderError and
// std::runtime_error otherwise); the renderer never prints or exits.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "error.h"
#include "geometry.h"
#include "image.h"
#include "scene.h"

namespace vkshade {

enum class Backend {
    Compute, // vkshade's compute-shader pipeline
    Raster,  // Vulkan's graphics pipeline on the same device (oracle and baseline)
};

const char* toString(Backend b);
std::optional<Backend> parseBackend(std::string_view s);

struct RendererOptions {
    Backend backend = Backend::Compute;
    std::string device;        // index or name substring; "" picks one (VKSHADE_DEVICE overrides)
    bool validation = false;   // Khronos validation layer (VKSHADE_VALIDATION=1 forces it)
    bool forceStaging = false; // never map device memory (VKSHADE_FORCE_STAGING=1 forces it)
};

// Everything a frame needs besides the geometry.
struct FrameParams {
    int width = 0;
    int height = 0;
    glm::vec3 background{0.0f};
    Camera camera;
    Interpolation interpolation = Interpolation::Screen;
    Cull cull = Cull::None;
    glm::vec3 ambient{0.0f};
    std::vector<Light> lights;
    std::vector<Material> materials; // one per draw item of the uploaded geometry
    std::vector<Shading> shading;    // one per draw item
};

// The frame a scene describes; `shading` replaces every item's model when given.
FrameParams frameFromScene(const Scene& scene, const Geometry& geometry,
                           std::optional<Shading> shading = std::nullopt);

struct PassTime {
    std::string name;
    double ms = 0.0;
};

struct FrameStats {
    std::vector<PassTime> passes; // GPU timestamps per pass, then "frame" (empty without timestamps)
    std::size_t deviceBytes = 0;  // device memory the backend holds
    std::size_t geometryBytes = 0;     // of which uploaded geometry
    std::size_t intermediateBytes = 0; // of which per-frame intermediate buffers
    std::size_t workItems = 0;         // compute: (triangle, tile) items of the last frame
    int attempts = 1;                  // compute: frames rendered to fit the work list
};

class Renderer {
public:
    explicit Renderer(const RendererOptions& options);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    std::string deviceName() const;
    std::string driverInfo() const;

    // Uploads geometry (replacing any earlier upload).
    void upload(const Geometry& geometry);

    // Renders one frame of the uploaded geometry. Throws InputError when the
    // frame is impossible (size beyond the device's limits or memory budget).
    Image render(const FrameParams& frame);

    // Statistics of the last render().
    const FrameStats& stats() const;

    // Validation-layer messages since the last call (empty without validation).
    std::vector<std::string> takeValidationMessages();

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

} // namespace vkshade
