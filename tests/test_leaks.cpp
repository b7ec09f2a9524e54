// 100 frames with changing camera, lights, materials and shading: nothing is
// re-uploaded and, under the debug preset's LeakSanitizer, nothing leaks.
#include <dlfcn.h>

#include "gpu.h"

namespace vkshade::test {
namespace {

TEST(Leaks, HundredFramesReuploadNothing) {
    // Keep the Vulkan driver and validation layer loaded after the loader
    // closes them, so that LeakSanitizer can name (and tests/lsan.supp can
    // suppress) what they keep for the life of the process.
    for (const char* lib : {"libvulkan_lvp.so", "libVkLayer_khronos_validation.so"}) dlopen(lib, RTLD_NOW | RTLD_NODELETE);

    Scene scene = basicScene(64, 48, {0.0f, 0.5f, 3.0f});
    addObject(scene, Shading::Phong);
    addObject(scene, Shading::Flat, {0.2f, 0.6f, 0.3f});
    scene.objects[1].transform.translate = {1.0f, 0.0f, -0.5f};
    Geometry g = buildGeometry(scene, std::vector<Mesh>{meshOf(makeSphere(1.0f, 16, 32)), meshOf(makeTorus(0.6f, 0.2f, 24, 12))});
    {
        RendererOptions o;
        o.validation = true;
        Renderer renderer(o);
        renderer.upload(g);
        const std::size_t geometry = renderer.geometryBytesUploaded();
        const Shading models[] = {Shading::Constant, Shading::Flat, Shading::Gouraud, Shading::Phong};
        std::size_t perFrameMax = 0;
        for (int frame = 0; frame < 100; ++frame) {
            scene.camera.eye = glm::vec3(std::sin(0.1f * frame) * 3.0f, 0.5f, std::cos(0.1f * frame) * 3.0f);
            scene.lights[0].position = glm::vec3(2.0f, 4.0f - 0.05f * frame, 3.0f);
            scene.lights.resize(1 + frame % 3, scene.lights[0]); // the light count changes too
            FrameParams f = frameFromScene(scene, g, models[frame % 4]);
            f.materials[0].kd = glm::vec3(0.5f + 0.005f * frame, 0.3f, 0.3f);
            Image img = renderer.render(f);
            ASSERT_EQ(img.pixels.size(), std::size_t(64 * 48));
            perFrameMax = std::max(perFrameMax, renderer.stats().uploadedBytes);
        }
        EXPECT_EQ(renderer.geometryBytesUploaded(), geometry);
        // A frame sends its uniforms, draw items and lights: a few hundred bytes, not geometry.
        EXPECT_LT(perFrameMax, 1024u);
        expectNoValidationMessages({&renderer});
    }
}

} // namespace
} // namespace vkshade::test
