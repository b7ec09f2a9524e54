// Image comparison by the spec's agreement rule ("Agreement between renderers"),
// on the 8-bit sRGB encoding that the PNG output uses.
#pragma once

#include <cstddef>
#include <string>

#include <glm/glm.hpp>

#include "image.h"

namespace vkshade {

struct Comparison {
    std::size_t pixels = 0;    // width * height
    std::size_t differing = 0; // pixels where any channel differs at all
    std::size_t over2 = 0;     // pixels where some channel differs by more than 2 levels
    double meanAbs = 0.0;      // mean |difference| in levels, over all pixels and the 3 channels
    bool agrees = false;       // over2 <= 0.5 % of pixels && meanAbs <= 0.5 (false when sizes differ)
    std::string report;        // one paragraph: the counts, the first differing pixel, the worst pixel
};

// Compares the RGB of a and b after toSrgb8 (alpha is ignored).
Comparison compareImages(const Image& a, const Image& b);

// Pixels whose 8-bit sRGB RGB differs from the background's: a test whose image has
// none is "not a valuable test".
std::size_t countNonBackground(const Image& image, glm::vec3 background);

} // namespace vkshade
