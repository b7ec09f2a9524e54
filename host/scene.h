// The scene file format v1 (docs/scene-format.md) as plain data.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace vkshade {

// The lecture's four models, then the debug views (docs/scene-format.md):
// the interpolated normal as a colour, the depth, a colour per triangle.
// Last, Bishop and Weimer's fast Phong (an approximation of Phong).
enum class Shading { Constant, Flat, Gouraud, Phong, Normals, Depth, Triangles, PhongFast };
enum class Interpolation { Screen, Perspective };
enum class NormalsMode { Auto, Average, Provided };
enum class Cull { None, Back };

struct Camera {
    glm::vec3 eye{0.0f};
    glm::vec3 target{0.0f, 0.0f, -1.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovY = 45.0f; // degrees
    float zNear = 0.1f;
    float zFar = 100.0f;
};

struct Light {
    enum class Type { Point, Directional, Spot };
    Type type = Type::Point;
    glm::vec3 position{0.0f}; // point and spot lights
    // Directional lights: the direction light travels; spot lights: the cone's
    // axis, from the light into the scene. Non-zero; its length does not matter.
    glm::vec3 direction{0.0f, -1.0f, 0.0f};
    glm::vec3 intensity{1.0f};
    glm::vec3 attenuation{1.0f, 0.0f, 0.0f}; // point and spot: f = 1 / (c + l*d + q*d^2)
    // Spot lights: the cone's half-angle in degrees, (0, 90], and the falloff
    // exponent e >= 0 of s = (-L.D)^e inside the cone (docs/scene-format.md).
    float coneDeg = 45.0f;
    float exponent = 0.0f;
};

// The specular term: Phong's max(R.V, 0)^n or Blinn's max(N.H, 0)^n.
enum class Specular { Phong, Blinn };

struct Material {
    glm::vec3 ka{0.2f};
    glm::vec3 kd{0.8f};
    glm::vec3 ks{0.5f};
    float shininess = 32.0f;
    Specular specular = Specular::Phong;
    // kt in [0, 1]: the pixel is (1 - kt) this surface + kt what lies behind
    // it (docs/scene-format.md, "Transparency"); 0 is opaque.
    float transparency = 0.0f;
};

// A scene's material block overrides the mesh's own material field by field.
struct MaterialOverride {
    std::optional<glm::vec3> ka, kd, ks;
    std::optional<float> shininess;
    std::optional<Specular> specular;
    std::optional<float> transparency;
};

struct Transform {
    glm::vec3 translate{0.0f};
    glm::vec3 rotate{0.0f}; // degrees about x, then y, then z
    glm::vec3 scale{1.0f};
};

struct SceneObject {
    std::filesystem::path mesh; // absolute, or relative to the working directory
    Transform transform;
    MaterialOverride material;
    std::optional<Shading> shading; // falls back to Scene::shading
};

struct Scene {
    std::filesystem::path file; // where it was loaded from (for messages)
    int width = 0;
    int height = 0;
    glm::vec3 background{0.0f};
    Camera camera;
    Shading shading = Shading::Phong;
    Interpolation interpolation = Interpolation::Screen;
    NormalsMode normals = NormalsMode::Auto;
    Cull cull = Cull::None;
    // Two-sided lighting ("two_sided"): a normal facing away from the eye,
    // dot(N, eye - P) < 0, is flipped before lighting.
    bool twoSided = false;
    // The wireframe overlay ("wireframe"): every triangle's edges drawn over its model.
    bool wireframe = false;
    glm::vec3 ambient{0.0f};
    std::vector<Light> lights;
    std::vector<SceneObject> objects;
};

// Parses a scene from JSON text. Mesh paths are resolved relative to file's
// folder. Throws InputError naming file, the JSON pointer and the problem.
Scene parseScene(std::string_view json, const std::filesystem::path& file);

// Reads and parses a scene file. Throws InputError.
Scene loadScene(const std::filesystem::path& file);

// Model matrix M = T * Rz * Ry * Rx * S.
glm::mat4 modelMatrix(const Transform& t);

// Right-handed look-at view matrix and a Vulkan projection (depth [0, 1],
// world up at the top of the image, i.e. clip-space y points down).
glm::mat4 viewMatrix(const Camera& c);
glm::mat4 projectionMatrix(const Camera& c, int width, int height);

const char* toString(Shading s);
// "constant, flat, gouraud, phong, phong-fast, normals, depth or triangles", for messages.
const char* shadingChoices();
std::optional<Shading> parseShading(std::string_view s);
std::optional<Interpolation> parseInterpolation(std::string_view s);

} // namespace vkshade
