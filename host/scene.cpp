#include "scene.h"

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "error.h"
#include "json.h"

namespace vkshade {

namespace {

using Pointer = Json::json_pointer;

constexpr int kMaxImageSize = 65536;
// |cross(up, view)| below this (both unit length) counts as parallel.
constexpr double kParallelEpsilon = 1e-6;

template <typename E> struct EnumName {
    const char* name;
    E value;
};

constexpr EnumName<Shading> kShadingNames[] = {{"constant", Shading::Constant},
                                               {"flat", Shading::Flat},
                                               {"gouraud", Shading::Gouraud},
                                               {"phong", Shading::Phong},
                                               {"phong-fast", Shading::PhongFast},
                                               {"normals", Shading::Normals},
                                               {"depth", Shading::Depth},
                                               {"triangles", Shading::Triangles}};
constexpr EnumName<Interpolation> kInterpolationNames[] = {{"screen", Interpolation::Screen},
                                                           {"perspective", Interpolation::Perspective}};
constexpr EnumName<NormalsMode> kNormalsNames[] = {
    {"auto", NormalsMode::Auto}, {"average", NormalsMode::Average}, {"provided", NormalsMode::Provided}};
constexpr EnumName<Cull> kCullNames[] = {{"none", Cull::None}, {"back", Cull::Back}};
constexpr EnumName<Light::Type> kLightTypeNames[] = {
    {"point", Light::Type::Point}, {"directional", Light::Type::Directional}, {"spot", Light::Type::Spot}};
constexpr EnumName<Specular> kSpecularNames[] = {{"phong", Specular::Phong}, {"blinn", Specular::Blinn}};

template <typename E, std::size_t N>
std::optional<E> lookUp(const EnumName<E> (&names)[N], std::string_view s) {
    for (const auto& n : names)
        if (s == n.name) return n.value;
    return std::nullopt;
}

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

std::string pointerText(const Pointer& p) {
    std::string s = p.to_string();
    return s.empty() ? "(root)" : s;
}

// Shortest text that reads back as d; integral values without ".0".
std::string numberText(double d) {
    if (d == std::floor(d) && std::abs(d) < 1e15) return std::to_string(static_cast<long long>(d));
    return Json(d).dump();
}

const char* typeName(const Json& v) {
    switch (v.type()) {
    case Json::value_t::null:
        return "null";
    case Json::value_t::boolean:
        return "boolean";
    case Json::value_t::string:
        return "string";
    case Json::value_t::array:
        return "array";
    case Json::value_t::object:
        return "object";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
        return "number";
    default:
        return "value";
    }
}

class SceneReader {
  public:
    explicit SceneReader(std::string file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const Pointer& p, const std::string& problem) const {
        throw InputError(oneLine(file_ + ": " + pointerText(p) + ": " + problem));
    }

    void expectObject(const Json& v, const Pointer& p) const {
        if (!v.is_object()) fail(p, std::string("expected an object, got ") + typeName(v));
    }

    // Every key of object v must be in allowed; why says whose keys they are.
    void checkKeys(const Json& v, const Pointer& p, std::initializer_list<std::string_view> allowed,
                   const char* why = nullptr) const {
        for (const auto& [key, value] : v.items()) {
            bool known = false;
            for (auto a : allowed)
                known = known || key == a;
            if (!known)
                fail(p / key, "unknown key " + jsonQuoted(key) + (why ? std::string(" (") + why + ")" : ""));
        }
    }

    const Json* find(const Json& v, const char* key) const {
        auto it = v.find(key);
        return it == v.end() ? nullptr : &*it;
    }

    const Json& require(const Json& v, const Pointer& p, const char* key) const {
        const Json* r = find(v, key);
        if (!r) fail(p / key, "missing required key");
        return *r;
    }

    // A JSON number that is finite as a 32-bit float.
    double number(const Json& v, const Pointer& p) const {
        if (!v.is_number()) fail(p, std::string("expected a number, got ") + typeName(v));
        double d = v.get<double>();
        if (!std::isfinite(d) || std::abs(d) > FLT_MAX) fail(p, "number out of range, got " + v.dump());
        return d;
    }

    double numberAtLeast(const Json& v, const Pointer& p, double min) const {
        double d = number(v, p);
        if (!(d >= min)) fail(p, "must be >= " + numberText(min) + ", got " + v.dump());
        return d;
    }

    int integer(const Json& v, const Pointer& p, int min, int max) const {
        double d = number(v, p);
        if (d != std::floor(d)) fail(p, "expected an integer, got " + v.dump());
        if (d < min || d > max)
            fail(p, "must be between " + std::to_string(min) + " and " + std::to_string(max) + ", got " +
                        v.dump());
        return static_cast<int>(d);
    }

    glm::vec3 vec3(const Json& v, const Pointer& p) const {
        if (!v.is_array()) fail(p, std::string("expected an array of 3 numbers, got ") + typeName(v));
        if (v.size() != 3)
            fail(p, "expected an array of 3 numbers, got " + std::to_string(v.size()) + " elements");
        glm::vec3 r;
        for (int i = 0; i < 3; ++i)
            r[i] = static_cast<float>(number(v[i], p / std::to_string(i)));
        return r;
    }

    // Colours, intensities, attenuation: every component >= 0.
    glm::vec3 nonNegative(const Json& v, const Pointer& p) const {
        glm::vec3 r = vec3(v, p);
        for (int i = 0; i < 3; ++i)
            if (!(r[i] >= 0.0f)) fail(p / std::to_string(i), "must be >= 0, got " + v[i].dump());
        return r;
    }

    glm::vec3 nonZero(const Json& v, const Pointer& p) const {
        glm::vec3 r = vec3(v, p);
        if (r == glm::vec3(0.0f)) fail(p, "must be non-zero");
        return r;
    }

    bool boolean(const Json& v, const Pointer& p) const {
        if (!v.is_boolean()) fail(p, std::string("expected a boolean, got ") + typeName(v));
        return v.get<bool>();
    }

    std::string string(const Json& v, const Pointer& p) const {
        if (!v.is_string()) fail(p, std::string("expected a string, got ") + typeName(v));
        return v.get<std::string>();
    }

    template <typename E, std::size_t N>
    E choice(const Json& v, const Pointer& p, const EnumName<E> (&names)[N]) const {
        std::string s = string(v, p);
        if (auto e = lookUp(names, s)) return *e;
        std::string list;
        for (const auto& n : names)
            list += (list.empty() ? "" : ", ") + jsonQuoted(n.name);
        fail(p, "expected one of " + list + ", got " + jsonQuoted(s));
    }

    Scene read(const Json& root, const std::filesystem::path& file) const {
        Pointer p;
        expectObject(root, p);
        checkKeys(root, p,
                  {"version", "image", "camera", "shading", "interpolation", "normals", "cull", "two_sided",
                   "wireframe", "ambient", "lights", "objects"});
        Scene s;
        s.file = file;
        if (const Json* v = find(root, "version")) {
            if (number(*v, p / "version") != 1.0)
                fail(p / "version", "unsupported version " + v->dump() + " (expected 1)");
        }
        readImage(require(root, p, "image"), p / "image", s);
        s.camera = readCamera(require(root, p, "camera"), p / "camera");
        if (const Json* v = find(root, "shading")) s.shading = choice(*v, p / "shading", kShadingNames);
        if (const Json* v = find(root, "interpolation"))
            s.interpolation = choice(*v, p / "interpolation", kInterpolationNames);
        if (const Json* v = find(root, "normals")) s.normals = choice(*v, p / "normals", kNormalsNames);
        if (const Json* v = find(root, "cull")) s.cull = choice(*v, p / "cull", kCullNames);
        if (const Json* v = find(root, "two_sided")) s.twoSided = boolean(*v, p / "two_sided");
        if (const Json* v = find(root, "wireframe")) s.wireframe = boolean(*v, p / "wireframe");
        if (const Json* v = find(root, "ambient")) s.ambient = nonNegative(*v, p / "ambient");
        if (const Json* v = find(root, "lights")) {
            if (!v->is_array()) fail(p / "lights", std::string("expected an array, got ") + typeName(*v));
            for (std::size_t i = 0; i < v->size(); ++i)
                s.lights.push_back(readLight((*v)[i], p / "lights" / std::to_string(i)));
        }
        const Json& objects = require(root, p, "objects");
        if (!objects.is_array())
            fail(p / "objects", std::string("expected an array, got ") + typeName(objects));
        for (std::size_t i = 0; i < objects.size(); ++i)
            s.objects.push_back(
                readObject(objects[i], p / "objects" / std::to_string(i), file.parent_path()));
        return s;
    }

  private:
    void readImage(const Json& v, const Pointer& p, Scene& s) const {
        expectObject(v, p);
        checkKeys(v, p, {"width", "height", "background"});
        s.width = integer(require(v, p, "width"), p / "width", 1, kMaxImageSize);
        s.height = integer(require(v, p, "height"), p / "height", 1, kMaxImageSize);
        if (const Json* b = find(v, "background")) s.background = nonNegative(*b, p / "background");
    }

    Camera readCamera(const Json& v, const Pointer& p) const {
        expectObject(v, p);
        checkKeys(v, p, {"eye", "target", "up", "fov_y", "near", "far"});
        Camera c;
        c.eye = vec3(require(v, p, "eye"), p / "eye");
        c.target = vec3(require(v, p, "target"), p / "target");
        if (const Json* u = find(v, "up")) c.up = nonZero(*u, p / "up");
        if (const Json* f = find(v, "fov_y")) {
            double d = number(*f, p / "fov_y");
            c.fovY = static_cast<float>(d);
            // Checked as the float too: 1e-46 is > 0 but rounds to 0.
            if (!(d > 0.0 && d < 180.0 && c.fovY > 0.0f && c.fovY < 180.0f))
                fail(p / "fov_y", "must be in (0, 180) degrees, got " + f->dump());
        }
        // Compared as the floats the renderer uses; reported as written.
        double zNear = 0.1, zFar = 100.0;
        const Json* nearValue = find(v, "near");
        const Json* farValue = find(v, "far");
        if (nearValue) {
            zNear = number(*nearValue, p / "near");
            c.zNear = static_cast<float>(zNear);
            if (!(c.zNear > 0.0f)) fail(p / "near", "must be > 0, got " + nearValue->dump());
        }
        if (farValue) {
            zFar = number(*farValue, p / "far");
            c.zFar = static_cast<float>(zFar);
        }
        if (!(c.zFar > c.zNear)) {
            if (farValue)
                fail(p / "far",
                     "must be greater than near (" + numberText(zNear) + "), got " + farValue->dump());
            fail(p / "near", "must be less than far (" + numberText(zFar) + "), got " + numberText(zNear));
        }
        glm::dvec3 view = glm::dvec3(c.target) - glm::dvec3(c.eye);
        if (glm::length(view) == 0.0) fail(p / "target", "must differ from eye");
        glm::dvec3 side = glm::cross(glm::normalize(view), glm::normalize(glm::dvec3(c.up)));
        if (glm::length(side) < kParallelEpsilon)
            fail(p / "up", find(v, "up")
                               ? "must not be parallel to the view direction (target - eye)"
                               : "the default [0, 1, 0] is parallel to the view direction (target - eye)");
        // The renderer's matrices are floats: an eye near FLT_MAX or a tiny
        // fov_y overflows them. The projection is checked at the most extreme
        // aspect ratio an image may have, and multiplied as the renderer does.
        if (!finite(viewMatrix(c)))
            fail(p / "eye", "too far from the origin: the view matrix overflows a float, got " +
                                require(v, p, "eye").dump());
        const Json* fovValue = find(v, "fov_y");
        const std::string fovText = fovValue ? fovValue->dump() : numberText(c.fovY); // as written
        const glm::mat4 projection = projectionMatrix(c, 1, kMaxImageSize);
        if (!std::isfinite(projection[0][0]) || !std::isfinite(projection[1][1]))
            fail(p / "fov_y", "too small: the projection overflows a float, got " + fovText);
        if (!finite(projection))
            fail(p / (farValue ? "far" : "near"),
                 "near * far / (far - near) overflows a float (near " + numberText(zNear) + ", far " +
                     numberText(zFar) + ")");
        if (!finite(projection * viewMatrix(c)))
            fail(p / "eye", "too far from the origin for fov_y " + fovText +
                                ": the view-projection overflows a float");
        return c;
    }

    Light readLight(const Json& v, const Pointer& p) const {
        expectObject(v, p);
        Light l;
        l.type = choice(require(v, p, "type"), p / "type", kLightTypeNames);
        if (l.type == Light::Type::Point)
            checkKeys(v, p, {"type", "position", "intensity", "attenuation"},
                      "not allowed for a point light");
        else if (l.type == Light::Type::Spot)
            checkKeys(v, p,
                      {"type", "position", "direction", "cone_deg", "exponent", "intensity", "attenuation"},
                      "not allowed for a spot light");
        else
            checkKeys(v, p, {"type", "direction", "intensity"}, "not allowed for a directional light");
        if (l.type != Light::Type::Directional) {
            l.position = vec3(require(v, p, "position"), p / "position");
            if (const Json* a = find(v, "attenuation")) {
                l.attenuation = nonNegative(*a, p / "attenuation");
                if (l.attenuation == glm::vec3(0.0f)) fail(p / "attenuation", "must not be all zero");
            }
        }
        if (l.type != Light::Type::Point) l.direction = nonZero(require(v, p, "direction"), p / "direction");
        if (l.type == Light::Type::Spot) {
            const Json& cone = require(v, p, "cone_deg");
            double d = number(cone, p / "cone_deg");
            l.coneDeg = static_cast<float>(d);
            // Checked as the float too: 1e-46 is > 0 but rounds to 0.
            if (!(d > 0.0 && d <= 90.0 && l.coneDeg > 0.0f))
                fail(p / "cone_deg", "must be in (0, 90] degrees, got " + cone.dump());
            if (const Json* e = find(v, "exponent"))
                l.exponent = static_cast<float>(numberAtLeast(*e, p / "exponent", 0.0));
        }
        if (const Json* i = find(v, "intensity")) l.intensity = nonNegative(*i, p / "intensity");
        return l;
    }

    Transform readTransform(const Json& v, const Pointer& p) const {
        expectObject(v, p);
        checkKeys(v, p, {"translate", "rotate", "scale"});
        Transform t;
        if (const Json* a = find(v, "translate")) t.translate = vec3(*a, p / "translate");
        if (const Json* a = find(v, "rotate")) t.rotate = vec3(*a, p / "rotate");
        if (const Json* a = find(v, "scale")) {
            const Pointer ps = p / "scale";
            if (a->is_number()) {
                t.scale = glm::vec3(static_cast<float>(number(*a, ps)));
                if (t.scale.x == 0.0f) fail(ps, "must be non-zero");
            } else if (a->is_array()) {
                t.scale = vec3(*a, ps);
                for (int i = 0; i < 3; ++i)
                    if (t.scale[i] == 0.0f) fail(ps / std::to_string(i), "must be non-zero");
            } else {
                fail(ps, std::string("expected a number or an array of 3 numbers, got ") + typeName(*a));
            }
            // Rotating a scale near FLT_MAX can round past it.
            if (!finite(modelMatrix(t))) fail(ps, "too large: the model matrix overflows a float");
        }
        return t;
    }

    MaterialOverride readMaterial(const Json& v, const Pointer& p) const {
        expectObject(v, p);
        checkKeys(v, p, {"ka", "kd", "ks", "shininess", "specular", "transparency"});
        MaterialOverride m;
        if (const Json* a = find(v, "ka")) m.ka = nonNegative(*a, p / "ka");
        if (const Json* a = find(v, "kd")) m.kd = nonNegative(*a, p / "kd");
        if (const Json* a = find(v, "ks")) m.ks = nonNegative(*a, p / "ks");
        if (const Json* a = find(v, "shininess"))
            m.shininess = static_cast<float>(numberAtLeast(*a, p / "shininess", 0.0));
        if (const Json* a = find(v, "specular")) m.specular = choice(*a, p / "specular", kSpecularNames);
        if (const Json* a = find(v, "transparency")) {
            double kt = number(*a, p / "transparency");
            if (!(kt >= 0.0 && kt <= 1.0)) fail(p / "transparency", "must be between 0 and 1, got " + a->dump());
            m.transparency = static_cast<float>(kt);
        }
        return m;
    }

    SceneObject readObject(const Json& v, const Pointer& p, const std::filesystem::path& folder) const {
        expectObject(v, p);
        checkKeys(v, p, {"mesh", "transform", "material", "shading"});
        SceneObject o;
        std::string mesh = string(require(v, p, "mesh"), p / "mesh");
        if (mesh.empty()) fail(p / "mesh", "must not be empty");
        o.mesh = (folder / std::filesystem::path(mesh)).lexically_normal();
        if (const Json* t = find(v, "transform")) o.transform = readTransform(*t, p / "transform");
        if (const Json* m = find(v, "material")) o.material = readMaterial(*m, p / "material");
        if (const Json* s = find(v, "shading")) o.shading = choice(*s, p / "shading", kShadingNames);
        return o;
    }

    std::string file_;
};

} // namespace

Scene parseScene(std::string_view json, const std::filesystem::path& file) {
    const std::string name = file.string();
    return SceneReader(name).read(parseStrictJson(json, name), file);
}

Scene loadScene(const std::filesystem::path& file) {
    const std::string name = file.string();
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throw InputError(oneLine(name + ": cannot read scene: is a directory"));
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(oneLine(name + ": cannot open scene: " + std::strerror(errno)));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw InputError(oneLine(name + ": cannot read scene: " + std::strerror(errno)));
    return parseScene(text, file);
}

glm::mat4 modelMatrix(const Transform& t) {
    const glm::mat4 identity(1.0f);
    glm::mat4 m = glm::translate(identity, t.translate);
    m = glm::rotate(m, glm::radians(t.rotate.z), glm::vec3(0.0f, 0.0f, 1.0f));
    m = glm::rotate(m, glm::radians(t.rotate.y), glm::vec3(0.0f, 1.0f, 0.0f));
    m = glm::rotate(m, glm::radians(t.rotate.x), glm::vec3(1.0f, 0.0f, 0.0f));
    return glm::scale(m, t.scale);
}

// Both in double, rounded once: in float, normalising a tiny `up` (1e-40)
// underflows to NaN and near * far overflows for far planes near FLT_MAX.
glm::mat4 viewMatrix(const Camera& c) {
    return glm::mat4(glm::lookAtRH(glm::dvec3(c.eye), glm::dvec3(c.target), glm::dvec3(c.up)));
}

glm::mat4 projectionMatrix(const Camera& c, int width, int height) {
    glm::dmat4 p = glm::perspectiveRH_ZO(glm::radians(double(c.fovY)), double(width) / double(height),
                                         double(c.zNear), double(c.zFar));
    // Vulkan's clip-space y points down the image: flip it so world up is at the top.
    p[1][1] *= -1.0;
    return glm::mat4(p);
}

const char* toString(Shading s) {
    for (const auto& n : kShadingNames)
        if (n.value == s) return n.name;
    return "unknown";
}

const char* shadingChoices() {
    return "constant, flat, gouraud, phong, phong-fast, normals, depth or triangles";
}

std::optional<Shading> parseShading(std::string_view s) {
    return lookUp(kShadingNames, s);
}

std::optional<Interpolation> parseInterpolation(std::string_view s) {
    return lookUp(kInterpolationNames, s);
}

} // namespace vkshade
