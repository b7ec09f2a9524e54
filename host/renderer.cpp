#include "renderer.h"

#include "backend.h"
#include "check.h"
#include "context.h"

namespace vkshade {

const char* toString(Backend b) { return b == Backend::Compute ? "compute" : "raster"; }

std::optional<Backend> parseBackend(std::string_view s) {
    if (s == "compute") return Backend::Compute;
    if (s == "raster") return Backend::Raster;
    return std::nullopt;
}

FrameParams frameFromScene(const Scene& scene, const Geometry& geometry, std::optional<Shading> shading) {
    FrameParams f;
    f.width = scene.width;
    f.height = scene.height;
    f.background = scene.background;
    f.camera = scene.camera;
    f.interpolation = scene.interpolation;
    f.cull = scene.cull;
    f.ambient = scene.ambient;
    f.lights = scene.lights;
    for (const DrawItem& item : geometry.items) {
        f.materials.push_back(item.material);
        f.shading.push_back(shading.value_or(item.shading));
    }
    return f;
}

struct Renderer::Impl {
    vk::Context ctx;
    std::unique_ptr<BackendImpl> backend;
    FrameStats stats;
    std::uint32_t itemCount = 0;
    bool uploaded = false;

    ~Impl() {
        backend.reset();
        vk::destroyContext(ctx);
    }
};

namespace {
// Vulkan failures reach the caller as RenderError with the call and result.
template <typename F> auto translate(F&& f) {
    try {
        return f();
    } catch (const vk::VulkanError& e) {
        throw RenderError(e.what());
    }
}
} // namespace

Renderer::Renderer(const RendererOptions& options) : impl_(std::make_unique<Impl>()) {
    translate([&] {
        try {
            vk::ContextOptions o;
            o.device = options.device;
            o.validation = options.validation;
            o.forceStaging = options.forceStaging;
            vk::createContext(impl_->ctx, o);
            impl_->backend = options.backend == Backend::Compute ? createComputeBackend(impl_->ctx)
                                                                 : createRasterBackend(impl_->ctx);
        } catch (const vk::VulkanError&) {
            throw;
        } catch (const std::runtime_error& e) {
            throw RenderError(e.what());
        }
    });
}

Renderer::~Renderer() = default;

std::string Renderer::deviceName() const { return impl_->ctx.properties.deviceName; }
std::string Renderer::driverInfo() const { return impl_->ctx.driverName; }

void Renderer::upload(const Geometry& geometry) {
    translate([&] { impl_->backend->upload(geometry); });
    impl_->itemCount = std::uint32_t(geometry.items.size());
    impl_->uploaded = true;
}

Image Renderer::render(const FrameParams& frame) {
    if (!impl_->uploaded) throw std::logic_error("Renderer::render before Renderer::upload");
    if (frame.materials.size() != impl_->itemCount || frame.shading.size() != impl_->itemCount)
        throw std::invalid_argument("FrameParams must give one material and one shading model per draw item");
    Image out;
    impl_->stats = {};
    translate([&] { impl_->backend->render(frame, out, impl_->stats); });
    return out;
}

const FrameStats& Renderer::stats() const { return impl_->stats; }

std::vector<std::string> Renderer::takeValidationMessages() { return vk::takeValidationMessages(impl_->ctx); }

} // namespace vkshade
