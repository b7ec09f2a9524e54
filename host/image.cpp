// Image encoding (spec "Output") and files through OpenImageIO.
#include "image.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "error.h"

namespace vkshade {

std::uint8_t encodeSrgb8(float linear) {
    if (std::isnan(linear)) return 0;
    double c = std::clamp(double(linear), 0.0, 1.0);
    // sRGB OETF (IEC 61966-2-1): linear segment near black, then a 1/2.4 power curve.
    double encoded = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
    return std::uint8_t(std::lround(encoded * 255.0));
}

std::vector<std::uint8_t> toSrgb8(const Image& image) {
    std::vector<std::uint8_t> bytes;
    bytes.reserve(image.pixels.size() * 3);
    for (const glm::vec4& p : image.pixels) {
        bytes.push_back(encodeSrgb8(p.r));
        bytes.push_back(encodeSrgb8(p.g));
        bytes.push_back(encodeSrgb8(p.b));
    }
    return bytes;
}

namespace {

enum class Encoding { Srgb8, LinearFloat };

// The spec's two encodings, chosen by the file's extension (lower-cased, without the dot).
std::optional<Encoding> encodingFor(std::string_view ext) {
    constexpr std::array<std::string_view, 9> kSrgb8 = {"png", "jpg",  "jpeg", "tga", "bmp",
                                                        "tif", "tiff", "ppm",  "webp"};
    constexpr std::array<std::string_view, 2> kLinearFloat = {"exr", "hdr"};
    if (std::find(kSrgb8.begin(), kSrgb8.end(), ext) != kSrgb8.end()) return Encoding::Srgb8;
    if (std::find(kLinearFloat.begin(), kLinearFloat.end(), ext) != kLinearFloat.end())
        return Encoding::LinearFloat;
    return std::nullopt;
}

std::string lowerExtension(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    if (!ext.empty()) ext.erase(0, 1); // the dot
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// "name.png" -> "name.tmp-<pid>.png": same folder (so rename is atomic), same extension (so
// OpenImageIO picks the same writer).
std::filesystem::path temporaryPath(const std::filesystem::path& file) {
    std::filesystem::path tmp = file;
    tmp.replace_filename(file.stem().string() + ".tmp-" + std::to_string(::getpid()) +
                         file.extension().string());
    return tmp;
}

// OpenImageIO's message, or `fallback` when it gives none (some end with a newline).
std::string reason(std::string message, const char* fallback) {
    while (!message.empty() && message.back() == '\n')
        message.pop_back();
    return message.empty() ? fallback : message;
}

// Writes the pixels to `path` with OpenImageIO; returns an empty string or the reason it failed.
std::string writeWithOiio(const Image& image, const std::filesystem::path& path, Encoding encoding) {
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path.string());
    if (!out) return reason(OIIO::geterror(), "no writer for this format");

    OIIO::ImageSpec spec(image.width, image.height, 3,
                         encoding == Encoding::Srgb8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    spec.attribute("oiio:ColorSpace", encoding == Encoding::Srgb8 ? "sRGB" : "linear");
    if (!out->open(path.string(), spec)) return reason(out->geterror(), "cannot open for writing");

    bool written = false;
    if (encoding == Encoding::Srgb8) {
        std::vector<std::uint8_t> bytes = toSrgb8(image);
        written = out->write_image(OIIO::TypeDesc::UINT8, bytes.data());
    } else {
        std::vector<float> rgb; // unclamped linear values
        rgb.reserve(image.pixels.size() * 3);
        for (const glm::vec4& p : image.pixels)
            rgb.insert(rgb.end(), {p.r, p.g, p.b});
        written = out->write_image(OIIO::TypeDesc::FLOAT, rgb.data());
    }
    if (!written) {
        std::string error = reason(out->geterror(), "write failed");
        out->close();
        return error;
    }
    if (!out->close()) return reason(out->geterror(), "close failed");
    return {};
}

} // namespace

void checkImagePath(const std::filesystem::path& file) {
    const std::string ext = lowerExtension(file);
    if (!encodingFor(ext) || !OIIO::ImageOutput::create(file.string())) {
        OIIO::geterror(); // clear the message a failed create leaves behind
        throw InputError(file.string() + ": unsupported image format '" + ext + "'");
    }
    const std::filesystem::path folder = file.parent_path().empty() ? "." : file.parent_path();
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec))
        throw InputError(file.string() + ": the folder " + folder.string() + " does not exist");
}

void writeImage(const Image& image, const std::filesystem::path& file) {
    checkImagePath(file);
    const std::optional<Encoding> encoding = encodingFor(lowerExtension(file));
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() != std::size_t(image.width) * std::size_t(image.height))
        throw RenderError(file.string() + ": image has " + std::to_string(image.pixels.size()) +
                          " pixels, expected " + std::to_string(image.width) + "x" +
                          std::to_string(image.height));

    const std::filesystem::path tmp = temporaryPath(file);
    std::string error = writeWithOiio(image, tmp, *encoding);
    if (error.empty()) {
        std::error_code ec;
        std::filesystem::rename(tmp, file, ec);
        if (ec) error = "cannot rename " + tmp.string() + ": " + ec.message();
    }
    if (!error.empty()) {
        std::error_code ignored;
        std::filesystem::remove(tmp, ignored);
        throw RenderError(file.string() + ": " + error);
    }
}

} // namespace vkshade
