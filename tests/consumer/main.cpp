// Renders a generated sphere through the installed vkshade and checks that
// the middle of the image is the sphere and a corner is background.
#include <cstdio>
#include <exception>

#include <vkshade/procedural.h>
#include <vkshade/renderer.h>

int main() {
    try {
        vkshade::Scene scene;
        scene.width = 64;
        scene.height = 48;
        scene.background = {0.0f, 0.0f, 1.0f};
        scene.camera.eye = {0.0f, 0.0f, 4.0f};
        scene.camera.target = {0.0f, 0.0f, 0.0f};
        scene.objects.push_back({});
        scene.objects[0].shading = vkshade::Shading::Constant;
        scene.objects[0].material.kd = glm::vec3(1.0f, 0.0f, 0.0f);
        std::vector<vkshade::Mesh> meshes = {vkshade::meshOf(vkshade::makeSphere(1.0f, 16, 32))};
        vkshade::Geometry geometry = vkshade::buildGeometry(scene, meshes);

        vkshade::Renderer renderer(vkshade::RendererOptions{});
        renderer.upload(geometry);
        vkshade::Image image = renderer.render(vkshade::frameFromScene(scene, geometry));
        glm::vec4 centre = image.at(32, 24), corner = image.at(0, 0);
        if (centre != glm::vec4(1, 0, 0, 1) || corner != glm::vec4(0, 0, 1, 1)) {
            std::fprintf(stderr, "consumer: wrong pixels: centre (%g %g %g) corner (%g %g %g)\n", centre.r,
                         centre.g, centre.b, corner.r, corner.g, corner.b);
            return 1;
        }
        std::printf("consumer: rendered on %s\n", renderer.deviceName().c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "consumer: %s\n", e.what());
        return 1;
    }
}
