// The spec's agreement rule: on 8-bit sRGB output, at most 0.5 % of pixels differ by more
// than 2 levels in some channel, and the mean absolute difference over all pixels and the
// three channels is at most 0.5 levels.
#include "compare.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace vkshade {
namespace {

std::string rgbText(const std::vector<std::uint8_t>& bytes, std::size_t pixel) {
    char text[32];
    std::snprintf(text, sizeof text, "(%d, %d, %d)", bytes[3 * pixel], bytes[3 * pixel + 1],
                  bytes[3 * pixel + 2]);
    return text;
}

std::string pixelText(const char* what, std::size_t pixel, int width, const std::vector<std::uint8_t>& a,
                      const std::vector<std::uint8_t>& b) {
    return std::string(what) + " at (" + std::to_string(pixel % width) + ", " +
           std::to_string(pixel / width) + "): " + rgbText(a, pixel) + " vs " + rgbText(b, pixel);
}

} // namespace

Comparison compareImages(const Image& a, const Image& b) {
    Comparison c;
    if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size()) {
        c.report = "image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                   " vs " + std::to_string(b.width) + "x" + std::to_string(b.height);
        return c;
    }
    const std::vector<std::uint8_t> ea = toSrgb8(a), eb = toSrgb8(b);
    c.pixels = a.pixels.size();

    std::size_t first = c.pixels, worst = c.pixels;
    int worstDiff = 0;
    double sumAbs = 0.0;
    for (std::size_t p = 0; p < c.pixels; ++p) {
        int maxDiff = 0;
        for (int ch = 0; ch < 3; ++ch) {
            int d = std::abs(int(ea[3 * p + ch]) - int(eb[3 * p + ch]));
            sumAbs += d;
            maxDiff = std::max(maxDiff, d);
        }
        if (maxDiff == 0) continue;
        ++c.differing;
        if (maxDiff > 2) ++c.over2;
        if (first == c.pixels) first = p;
        if (maxDiff > worstDiff) worstDiff = maxDiff, worst = p;
    }
    c.meanAbs = c.pixels ? sumAbs / (3.0 * double(c.pixels)) : 0.0;
    c.agrees = double(c.over2) <= 0.005 * double(c.pixels) && c.meanAbs <= 0.5;

    char summary[256];
    std::snprintf(summary, sizeof summary,
                  "%dx%d: %zu of %zu pixels differ, %zu by more than 2 levels (%.3f %%, limit 0.5 %%); "
                  "mean |diff| %.4f levels (limit 0.5)",
                  a.width, a.height, c.differing, c.pixels, c.over2,
                  c.pixels ? 100.0 * double(c.over2) / double(c.pixels) : 0.0, c.meanAbs);
    c.report = summary;
    if (c.differing) {
        c.report += "; " + pixelText("first", first, a.width, ea, eb);
        c.report +=
            "; " + pixelText("worst", worst, a.width, ea, eb) + " (" + std::to_string(worstDiff) + " levels)";
    }
    c.report += c.agrees ? ". They agree." : ". They do NOT agree.";
    return c;
}

std::size_t countNonBackground(const Image& image, glm::vec3 background) {
    const std::uint8_t bg[3] = {encodeSrgb8(background.r), encodeSrgb8(background.g),
                                encodeSrgb8(background.b)};
    const std::vector<std::uint8_t> bytes = toSrgb8(image);
    std::size_t count = 0;
    for (std::size_t p = 0; p < image.pixels.size(); ++p)
        if (bytes[3 * p] != bg[0] || bytes[3 * p + 1] != bg[1] || bytes[3 * p + 2] != bg[2]) ++count;
    return count;
}

} // namespace vkshade
