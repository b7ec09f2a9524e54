// Helpers for tests that render on the Vulkan device: one Renderer per backend
// per process (validation on), a failure on any validation message, and small
// scene builders.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "compare.h"
#include "geometry.h"
#include "procedural.h"
#include "reference.h"
#include "renderer.h"
#include "scene.h"

namespace vkshade::test {

inline std::filesystem::path sourceDir() {
    const char* env = std::getenv("VKSHADE_SOURCE_DIR");
    return env ? std::filesystem::path(env) : std::filesystem::path(VKSHADE_SOURCE_DIR_DEFAULT);
}

inline std::map<Backend, std::unique_ptr<Renderer>>& renderers() {
    static std::map<Backend, std::unique_ptr<Renderer>> map;
    return map;
}

// Destroys the renderers when the tests end, before exit: exit handlers run in
// reverse order of registration, so the validation layer's static state (the
// layer is loaded after the map is made) would go first, and the renderers'
// Vulkan calls through it crash (seen with two renderers in one process).
struct ReleaseRenderers : ::testing::Environment {
    void TearDown() override { renderers().clear(); }
};
inline ::testing::Environment* const kReleaseRenderers = ::testing::AddGlobalTestEnvironment(new ReleaseRenderers);

inline Renderer& rendererFor(Backend backend) {
    auto& r = renderers()[backend];
    if (!r) {
        RendererOptions o;
        o.backend = backend;
        o.validation = true;
        r = std::make_unique<Renderer>(o);
    }
    return *r;
}

// Fails the test on any validation message these renderers have had since
// they were last asked.
inline void expectNoValidationMessages(std::initializer_list<Renderer*> renderers) {
    for (Renderer* r : renderers)
        for (const std::string& m : r->takeValidationMessages()) ADD_FAILURE() << "validation " << m;
}

// Renders on the GPU and fails the test on any validation message.
inline Image renderGpu(const Scene& scene, const Geometry& geometry, Backend backend = Backend::Compute) {
    Renderer& r = rendererFor(backend);
    r.upload(geometry);
    Image image = r.render(frameFromScene(scene, geometry));
    expectNoValidationMessages({&r});
    return image;
}

// A scene with one point light, one directional light and ambient light.
inline Scene basicScene(int width, int height, glm::vec3 eye, glm::vec3 target = glm::vec3(0.0f)) {
    Scene s;
    s.file = "test";
    s.width = width;
    s.height = height;
    s.background = {0.05f, 0.05f, 0.08f};
    s.camera.eye = eye;
    s.camera.target = target;
    s.camera.zNear = 0.1f;
    s.camera.zFar = 100.0f;
    s.ambient = {0.2f, 0.2f, 0.2f};
    Light point;
    point.type = Light::Type::Point;
    point.position = {2.0f, 4.0f, 3.0f};
    point.intensity = {1.0f, 1.0f, 1.0f};
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = {-1.0f, -1.0f, -1.0f};
    sun.intensity = {0.4f, 0.4f, 0.4f};
    s.lights = {point, sun};
    return s;
}

// Adds an object whose mesh is given in code; returns its index.
inline Geometry geometryOf(const Scene& scene, const std::vector<Mesh>& meshes) {
    return buildGeometry(scene, meshes);
}

inline void addObject(Scene& s, Shading shading, glm::vec3 kd = {0.7f, 0.3f, 0.3f}) {
    SceneObject o;
    o.mesh = "generated";
    o.shading = shading;
    o.material.kd = kd;
    o.material.ka = kd * 0.3f;
    o.material.ks = glm::vec3(0.5f);
    o.material.shininess = 32.0f;
    s.objects.push_back(o);
}

// Three objects: a fine sphere of about `front` triangles (the first model), a
// coarse torus close to the camera (big triangles; `others[0]` or the first
// model) and a second sphere of about `back` triangles behind (`others[1]`).
// nearCut puts the camera inside the first sphere (near-plane clipping).
struct World {
    Scene scene;
    Geometry geometry;
};

inline World threeObjects(Shading model, bool nearCut, std::size_t front, std::size_t back,
                          std::vector<Shading> others = {}) {
    World w;
    w.scene = basicScene(128, 96, nearCut ? glm::vec3(0.15f, 0.1f, 1.03f) : glm::vec3(0.3f, 0.6f, 3.2f));
    addObject(w.scene, model, {0.7f, 0.3f, 0.3f});
    addObject(w.scene, others.size() > 0 ? others[0] : model, {0.3f, 0.7f, 0.3f});
    addObject(w.scene, others.size() > 1 ? others[1] : model, {0.3f, 0.3f, 0.8f});
    w.scene.objects[1].transform.translate = {0.2f, -0.1f, 1.2f};
    w.scene.objects[1].transform.rotate = {70.0f, 0.0f, 0.0f};
    w.scene.objects[2].transform.translate = {-1.5f, 0.3f, -2.0f};
    w.geometry = buildGeometry(w.scene, std::vector<Mesh>{meshOf(makeSphereWithTriangles(front)),
                                                          meshOf(makeTorus(0.9f, 0.35f, 6, 4)),
                                                          meshOf(makeSphereWithTriangles(back))});
    return w;
}

// With VKSHADE_TEST_DUMP=DIR set, writes an image there for a person to look at.
inline void dumpImage(const Image& image, const std::string& name) {
    if (const char* dir = std::getenv("VKSHADE_TEST_DUMP"); dir && *dir) {
        std::filesystem::create_directories(dir);
        writeImage(image, std::filesystem::path(dir) / (name + ".png"));
    }
}

} // namespace vkshade::test
