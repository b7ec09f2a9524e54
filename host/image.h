// Linear float images and their files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

namespace vkshade {

// Linear RGB(A) in float, row 0 at the top.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<glm::vec4> pixels; // width * height

    glm::vec4& at(int x, int y) { return pixels[std::size_t(y) * width + x]; }
    const glm::vec4& at(int x, int y) const { return pixels[std::size_t(y) * width + x]; }
};

// The sRGB transfer function of one clamped linear channel, rounded to 8 bits.
std::uint8_t encodeSrgb8(float linear);

// 8-bit sRGB RGB bytes, row 0 first (the spec's PNG encoding).
std::vector<std::uint8_t> toSrgb8(const Image& image);

// Writes .png/.jpg/... as 8-bit sRGB, .exr (and .hdr) as linear float. The
// file appears whole or not at all (written to a temporary, then renamed).
// Throws InputError for an unknown extension, RenderError when writing fails.
void writeImage(const Image& image, const std::filesystem::path& file);

// Throws InputError unless writeImage could write `file`: a known format and
// an existing folder. Lets a caller refuse a bad output name before rendering.
void checkImagePath(const std::filesystem::path& file);

} // namespace vkshade
