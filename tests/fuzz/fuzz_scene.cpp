// libFuzzer target: the scene parser on arbitrary text. An InputError is the
// expected answer to bad input; a crash, a sanitizer report, any other
// exception, or an accepted scene whose camera or transforms give non-finite
// matrices is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "error.h"
#include "scene.h"

namespace {

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

void check(bool ok, const char* what) {
    if (!ok) {
        std::fprintf(stderr, "fuzz_scene: %s\n", what);
        std::abort();
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const vkshade::Scene scene = vkshade::parseScene(text, "fuzz.json");
        check(scene.width >= 1 && scene.height >= 1, "an image size below 1");
        const glm::mat4 view = vkshade::viewMatrix(scene.camera);
        const glm::mat4 projection = vkshade::projectionMatrix(scene.camera, scene.width, scene.height);
        check(finite(view), "a non-finite view matrix");
        check(finite(projection), "a non-finite projection matrix");
        check(finite(projection * view), "a non-finite view-projection matrix");
        for (const vkshade::SceneObject& o : scene.objects)
            check(finite(vkshade::modelMatrix(o.transform)), "a non-finite model matrix");
    } catch (const vkshade::InputError&) {
    }
    return 0;
}
