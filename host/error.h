// Error types that cross the renderer API. The library never prints or exits:
// the command line maps InputError to exit code 2 and every other error to 1.
#pragma once

#include <stdexcept>
#include <string>

namespace vkshade {

// Bad input: a broken scene or mesh file, an absurd image size. The message is
// one line and names the file and the problem ("scene.json: /camera/fov_y: ...").
struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Rendering failed: no Vulkan device, an allocation failure, a lost device.
struct RenderError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

} // namespace vkshade
