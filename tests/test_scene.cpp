// Scene file parsing (docs/scene-format.md) and the camera matrices.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <cmath>

#include <gtest/gtest.h>

#include "error.h"
#include "scene.h"

namespace vkshade {
namespace {

constexpr const char* kFile = "scenes/a.json";

std::filesystem::path sourceDir() {
    if (const char* s = std::getenv("VKSHADE_SOURCE_DIR")) return s;
    return std::filesystem::path(__FILE__).parent_path().parent_path();
}

// A valid scene, edited piece by piece by each error test.
struct Doc {
    std::string image = R"("width": 64, "height": 48)";
    std::string camera = R"("eye": [0, 0, 5], "target": [0, 0, 0])";
    std::string objects = "[]";
    std::string extra; // more top-level members, each with a leading comma

    std::string text() const {
        return "{\n  \"image\": {" + image + "},\n  \"camera\": {" + camera +
               "},\n  \"objects\": " + objects + extra + "\n}\n";
    }
};

std::string errorOf(const std::string& json) {
    try {
        parseScene(json, kFile);
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no InputError for:\n" << json;
    return {};
}

// The message is one line "<file>: <pointer>: <problem>" containing problem.
void expectError(const std::string& json, std::string_view pointer, std::string_view problem) {
    const std::string m = errorOf(json);
    const std::string prefix = std::string(kFile) + ": " + std::string(pointer) + ": ";
    EXPECT_EQ(m.substr(0, prefix.size()), prefix) << m;
    EXPECT_NE(m.find(problem), std::string::npos) << "expected \"" << problem << "\" in: " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

Doc withCamera(std::string_view more) {
    Doc d;
    d.camera += ", ";
    d.camera += more;
    return d;
}

Doc withExtra(std::string_view more) {
    Doc d;
    d.extra = ", ";
    d.extra += more;
    return d;
}

Doc withObject(std::string_view more) {
    Doc d;
    d.objects = R"([{"mesh": "m.obj")" + (more.empty() ? "" : ", " + std::string(more)) + "}]";
    return d;
}

Doc withLight(std::string_view light) {
    return withExtra(R"("lights": [)" + std::string(light) + "]");
}

void expectVec(glm::vec3 a, glm::vec3 b) {
    EXPECT_FLOAT_EQ(a.x, b.x);
    EXPECT_FLOAT_EQ(a.y, b.y);
    EXPECT_FLOAT_EQ(a.z, b.z);
}

TEST(Scene, Defaults) {
    Scene s = parseScene(Doc().text(), kFile);
    EXPECT_EQ(s.file, std::filesystem::path(kFile));
    EXPECT_EQ(s.width, 64);
    EXPECT_EQ(s.height, 48);
    expectVec(s.background, glm::vec3(0.0f));
    expectVec(s.camera.eye, {0, 0, 5});
    expectVec(s.camera.target, {0, 0, 0});
    expectVec(s.camera.up, {0, 1, 0});
    EXPECT_FLOAT_EQ(s.camera.fovY, 45.0f);
    EXPECT_FLOAT_EQ(s.camera.zNear, 0.1f);
    EXPECT_FLOAT_EQ(s.camera.zFar, 100.0f);
    EXPECT_EQ(s.shading, Shading::Phong);
    EXPECT_EQ(s.interpolation, Interpolation::Screen);
    EXPECT_EQ(s.normals, NormalsMode::Auto);
    EXPECT_EQ(s.cull, Cull::None);
    expectVec(s.ambient, glm::vec3(0.0f));
    EXPECT_TRUE(s.lights.empty());
    EXPECT_TRUE(s.objects.empty());

    Scene o = parseScene(withObject(R"("shading": "flat")").text(), kFile);
    ASSERT_EQ(o.objects.size(), 1u);
    const SceneObject& obj = o.objects[0];
    expectVec(obj.transform.translate, glm::vec3(0.0f));
    expectVec(obj.transform.rotate, glm::vec3(0.0f));
    expectVec(obj.transform.scale, glm::vec3(1.0f));
    EXPECT_FALSE(obj.material.ka || obj.material.kd || obj.material.ks || obj.material.shininess ||
                 obj.material.specular);
    EXPECT_EQ(obj.shading, Shading::Flat);

    Scene l = parseScene(withLight(R"({"type": "point", "position": [1, 2, 3]})").text(), kFile);
    ASSERT_EQ(l.lights.size(), 1u);
    expectVec(l.lights[0].intensity, glm::vec3(1.0f));
    expectVec(l.lights[0].attenuation, {1, 0, 0});
}

TEST(Scene, FullScene) {
    const char* json = R"({
      "version": 1,
      "image":  { "width": 640, "height": 480.0, "background": [0.05, 0.05, 0.08] },
      "camera": { "eye": [0, 1, 4], "target": [0, 0, 0], "up": [0, 1, 0],
                  "fov_y": 50.0, "near": 0.5, "far": 50 },
      "shading": "gouraud",
      "interpolation": "perspective",
      "normals": "average",
      "cull": "back",
      "ambient": [0.2, 0.3, 0.4],
      "lights": [
        { "type": "point", "position": [2, 4, 3], "intensity": [1, 0.5, 0.25], "attenuation": [1, 0.1, 0.01] },
        { "type": "directional", "direction": [-1, -1, -1], "intensity": [0.4, 0.4, 0.4] }
      ],
      "objects": [
        { "mesh": "bunny.obj",
          "transform": { "translate": [1, 2, 3], "rotate": [10, 30, 45], "scale": 2.5 },
          "material": { "ka": [0.2, 0.1, 0.1], "kd": [0.7, 0.3, 0.3], "ks": [0.5, 0.5, 0.5], "shininess": 0 },
          "shading": "constant" },
        { "mesh": "../meshes/cube.obj", "transform": { "scale": [1, 2, 3] }, "material": { "kd": [1, 1, 1] } },
        { "mesh": "/abs/path/x.ply" }
      ]
    })";
    Scene s = parseScene(json, kFile);
    EXPECT_EQ(s.width, 640);
    EXPECT_EQ(s.height, 480);
    expectVec(s.background, {0.05f, 0.05f, 0.08f});
    expectVec(s.camera.eye, {0, 1, 4});
    EXPECT_FLOAT_EQ(s.camera.fovY, 50.0f);
    EXPECT_FLOAT_EQ(s.camera.zNear, 0.5f);
    EXPECT_FLOAT_EQ(s.camera.zFar, 50.0f);
    EXPECT_EQ(s.shading, Shading::Gouraud);
    EXPECT_EQ(s.interpolation, Interpolation::Perspective);
    EXPECT_EQ(s.normals, NormalsMode::Average);
    EXPECT_EQ(s.cull, Cull::Back);
    expectVec(s.ambient, {0.2f, 0.3f, 0.4f});

    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].type, Light::Type::Point);
    expectVec(s.lights[0].position, {2, 4, 3});
    expectVec(s.lights[0].intensity, {1, 0.5f, 0.25f});
    expectVec(s.lights[0].attenuation, {1, 0.1f, 0.01f});
    EXPECT_EQ(s.lights[1].type, Light::Type::Directional);
    expectVec(s.lights[1].direction, {-1, -1, -1});
    expectVec(s.lights[1].intensity, glm::vec3(0.4f));

    ASSERT_EQ(s.objects.size(), 3u);
    const SceneObject& a = s.objects[0];
    EXPECT_EQ(a.mesh, std::filesystem::path("scenes/bunny.obj"));
    expectVec(a.transform.translate, {1, 2, 3});
    expectVec(a.transform.rotate, {10, 30, 45});
    expectVec(a.transform.scale, glm::vec3(2.5f));
    ASSERT_TRUE(a.material.ka && a.material.kd && a.material.ks && a.material.shininess);
    expectVec(*a.material.kd, {0.7f, 0.3f, 0.3f});
    EXPECT_FLOAT_EQ(*a.material.shininess, 0.0f);
    EXPECT_EQ(a.shading, Shading::Constant);

    const SceneObject& b = s.objects[1];
    EXPECT_EQ(b.mesh, std::filesystem::path("meshes/cube.obj"));
    expectVec(b.transform.scale, {1, 2, 3});
    EXPECT_TRUE(b.material.kd && !b.material.ka && !b.material.ks && !b.material.shininess);
    EXPECT_FALSE(b.shading);
    EXPECT_EQ(s.objects[2].mesh, std::filesystem::path("/abs/path/x.ply"));
}

TEST(Scene, MeshPathsRelativeToSceneFolder) {
    Scene s = parseScene(withObject("").text(), "a.json");
    EXPECT_EQ(s.objects[0].mesh, std::filesystem::path("m.obj"));
    s = parseScene(withObject("").text(), "/data/x/scene.json");
    EXPECT_EQ(s.objects[0].mesh, std::filesystem::path("/data/x/m.obj"));
}

TEST(SceneErrors, MalformedJson) {
    const std::string m = errorOf("{\n  \"image\": {\"width\": 64,,\n}");
    EXPECT_EQ(m.rfind(std::string(kFile) + ": malformed JSON at line 2, column ", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;

    for (const char* bad : {"", "{", "[1, 2", "{\"a\": tru}", "{} {}", "{\"a\": 1e999}", "{'a': 1}"}) {
        const std::string e = errorOf(bad);
        EXPECT_EQ(e.rfind(std::string(kFile) + ": malformed JSON at line 1, column ", 0), 0u) << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    }
    EXPECT_NE(errorOf("{\"a\": 1e999}").find("1e999"), std::string::npos);
}

TEST(SceneErrors, DuplicateKey) {
    expectError(withCamera(R"("fov_y": 30, "fov_y": 40)").text(), "/camera/fov_y", "duplicate key \"fov_y\"");
}

TEST(SceneErrors, RootAndSectionTypes) {
    expectError("[1, 2]", "(root)", "expected an object, got array");
    expectError(R"({"image": 5, "camera": {}, "objects": []})", "/image", "expected an object, got number");
    expectError(R"({"image": {"width": 1, "height": 1}, "camera": [], "objects": []})", "/camera",
                "expected an object, got array");
    Doc o;
    o.objects = "{}";
    expectError(o.text(), "/objects", "expected an array, got object");
    o.objects = "[3]";
    expectError(o.text(), "/objects/0", "expected an object, got number");
    expectError(withExtra(R"("lights": {})").text(), "/lights", "expected an array, got object");
    expectError(withExtra(R"("lights": [true])").text(), "/lights/0", "expected an object, got boolean");
    expectError(withObject(R"("transform": [])").text(), "/objects/0/transform",
                "expected an object, got array");
    expectError(withObject(R"("material": "red")").text(), "/objects/0/material",
                "expected an object, got string");
}

TEST(SceneErrors, UnknownKeys) {
    expectError(withExtra(R"("shadows": true)").text(), "/shadows", "unknown key \"shadows\"");
    Doc d;
    d.image += R"(, "depth": 8)";
    expectError(d.text(), "/image/depth", "unknown key \"depth\"");
    expectError(withCamera(R"("fovy": 45)").text(), "/camera/fovy", "unknown key \"fovy\"");
    expectError(withObject(R"("colour": [1, 0, 0])").text(), "/objects/0/colour", "unknown key \"colour\"");
    expectError(withObject(R"("transform": {"skew": 1})").text(), "/objects/0/transform/skew",
                "unknown key \"skew\"");
    expectError(withObject(R"("material": {"ns": 1})").text(), "/objects/0/material/ns",
                "unknown key \"ns\"");
    expectError(
        withLight(R"({"type": "directional", "direction": [0, -1, 0], "attenuation": [1, 0, 0]})").text(),
        "/lights/0/attenuation", "unknown key \"attenuation\" (not allowed for a directional light)");
    expectError(withLight(R"({"type": "point", "position": [0, 1, 0], "direction": [0, -1, 0]})").text(),
                "/lights/0/direction", "unknown key \"direction\" (not allowed for a point light)");
    // A key with characters that JSON pointers escape.
    expectError(withExtra(R"("a/b~c": 1)").text(), "/a~1b~0c", "unknown key \"a/b~c\"");
}

TEST(SceneErrors, MissingRequiredKeys) {
    expectError(R"({"camera": {"eye": [0, 0, 1], "target": [0, 0, 0]}, "objects": []})", "/image",
                "missing required key");
    expectError(R"({"image": {"width": 1, "height": 1}, "objects": []})", "/camera", "missing required key");
    expectError(R"({"image": {"width": 1, "height": 1}, "camera": {"eye": [0, 0, 1], "target": [0, 0, 0]}})",
                "/objects", "missing required key");
    Doc d;
    d.image = R"("height": 48)";
    expectError(d.text(), "/image/width", "missing required key");
    d.image = R"("width": 48)";
    expectError(d.text(), "/image/height", "missing required key");
    d = Doc();
    d.camera = R"("target": [0, 0, 0])";
    expectError(d.text(), "/camera/eye", "missing required key");
    d.camera = R"("eye": [0, 0, 1])";
    expectError(d.text(), "/camera/target", "missing required key");
    d = Doc();
    d.objects = R"([{"mesh": "a.obj"}, {"shading": "flat"}])";
    expectError(d.text(), "/objects/1/mesh", "missing required key");
    expectError(withLight(R"({"position": [0, 1, 0]})").text(), "/lights/0/type", "missing required key");
    expectError(withLight(R"({"type": "point"})").text(), "/lights/0/position", "missing required key");
    expectError(withLight(R"({"type": "directional"})").text(), "/lights/0/direction",
                "missing required key");
}

TEST(SceneErrors, WrongTypes) {
    expectError(withCamera(R"("fov_y": "wide")").text(), "/camera/fov_y", "expected a number, got string");
    expectError(withCamera(R"("near": null)").text(), "/camera/near", "expected a number, got null");
    expectError(withCamera(R"("up": "y")").text(), "/camera/up",
                "expected an array of 3 numbers, got string");
    expectError(withCamera(R"("up": [0, 1])").text(), "/camera/up",
                "expected an array of 3 numbers, got 2 elements");
    expectError(withCamera(R"("up": [0, true, 0])").text(), "/camera/up/1", "expected a number, got boolean");
    expectError(withExtra(R"("shading": 2)").text(), "/shading", "expected a string, got number");
    Doc d;
    d.objects = R"([{"mesh": ["a.obj"]}])";
    expectError(d.text(), "/objects/0/mesh", "expected a string, got array");
    d.objects = R"([{"mesh": 5}])";
    expectError(d.text(), "/objects/0/mesh", "expected a string, got number");
    expectError(withObject(R"("transform": {"scale": "big"})").text(), "/objects/0/transform/scale",
                "expected a number or an array of 3 numbers, got string");
    expectError(withObject(R"("transform": {"scale": [1, 2]})").text(), "/objects/0/transform/scale",
                "expected an array of 3 numbers, got 2 elements");
    expectError(withObject(R"("transform": {"rotate": {}})").text(), "/objects/0/transform/rotate",
                "expected an array of 3 numbers, got object");
    expectError(withObject(R"("material": {"shininess": [32]})").text(), "/objects/0/material/shininess",
                "expected a number, got array");
    expectError(withObject(R"("material": {"kd": [1, 1, 1, 1]})").text(), "/objects/0/material/kd",
                "expected an array of 3 numbers, got 4 elements");
}

TEST(SceneErrors, Version) {
    expectError(withExtra(R"("version": 2)").text(), "/version", "unsupported version 2 (expected 1)");
    expectError(withExtra(R"("version": "1")").text(), "/version", "expected a number, got string");
    EXPECT_NO_THROW(parseScene(withExtra(R"("version": 1)").text(), kFile));
}

TEST(SceneErrors, NumbersMustBeFinite) {
    // Finite as a double but not as a 32-bit float.
    expectError(withCamera(R"("fov_y": 1e39)").text(), "/camera/fov_y", "number out of range");
    expectError(withExtra(R"("ambient": [0, -1e300, 0])").text(), "/ambient/1", "number out of range");
    expectError(withObject(R"("transform": {"translate": [0, 0, 3.5e38]})").text(),
                "/objects/0/transform/translate/2", "number out of range");
}

TEST(SceneErrors, ImageSize) {
    Doc d;
    d.image = R"("width": 640.5, "height": 48)";
    expectError(d.text(), "/image/width", "expected an integer, got 640.5");
    d.image = R"("width": 0, "height": 48)";
    expectError(d.text(), "/image/width", "must be between 1 and 65536, got 0");
    d.image = R"("width": 64, "height": -3)";
    expectError(d.text(), "/image/height", "must be between 1 and 65536, got -3");
    d.image = R"("width": 65537, "height": 48)";
    expectError(d.text(), "/image/width", "must be between 1 and 65536, got 65537");
    d.image = R"("width": "64", "height": 48)";
    expectError(d.text(), "/image/width", "expected a number, got string");
    d.image = R"("width": 65536, "height": 1e0)";
    Scene s = parseScene(d.text(), kFile);
    EXPECT_EQ(s.width, 65536);
    EXPECT_EQ(s.height, 1);
}

TEST(SceneErrors, Camera) {
    expectError(withCamera(R"("fov_y": 0)").text(), "/camera/fov_y", "must be in (0, 180) degrees, got 0");
    expectError(withCamera(R"("fov_y": 180)").text(), "/camera/fov_y",
                "must be in (0, 180) degrees, got 180");
    expectError(withCamera(R"("fov_y": -10)").text(), "/camera/fov_y", "must be in (0, 180) degrees");
    expectError(withCamera(R"("near": 0)").text(), "/camera/near", "must be > 0, got 0");
    expectError(withCamera(R"("near": -1)").text(), "/camera/near", "must be > 0, got -1");
    expectError(withCamera(R"("near": 1, "far": 1)").text(), "/camera/far",
                "must be greater than near (1), got 1");
    expectError(withCamera(R"("far": 0.05)").text(), "/camera/far", "must be greater than near (0.1");
    expectError(withCamera(R"("near": 200)").text(), "/camera/near", "must be less than far (100), got 200");

    Doc d;
    d.camera = R"("eye": [1, 2, 3], "target": [1, 2, 3])";
    expectError(d.text(), "/camera/target", "must differ from eye");
    expectError(withCamera(R"("up": [0, 0, 0])").text(), "/camera/up", "must be non-zero");
    expectError(withCamera(R"("up": [0, 0, -2])").text(), "/camera/up",
                "must not be parallel to the view direction (target - eye)");
    d.camera = R"("eye": [0, 5, 0], "target": [0, 0, 0])";
    expectError(d.text(), "/camera/up", "the default [0, 1, 0] is parallel to the view direction");
    d.camera = R"("eye": [0, 5, 0], "target": [0, 0, 0], "up": [0, 0, -1])";
    EXPECT_NO_THROW(parseScene(d.text(), kFile));
}

// The renderer's matrices are floats: a scene whose camera overflows them is
// refused; values that only overflowed float intermediates are accepted.
TEST(SceneErrors, CameraMatricesStayFinite) {
    // Above 0 as a double, 0 as a float.
    expectError(withCamera(R"("fov_y": 1e-46)").text(), "/camera/fov_y", "must be in (0, 180) degrees");
    expectError(withCamera(R"("fov_y": 1e-38)").text(), "/camera/fov_y",
                "too small: the projection overflows a float");
    Doc d;
    d.camera = R"("eye": [3e38, -3e38, 3e38], "target": [0, 0, 0])";
    expectError(d.text(), "/camera/eye", "too far from the origin: the view matrix overflows a float");
    d.camera = R"("eye": [1e36, 0, 0], "target": [1e36, 0, -1], "fov_y": 1e-4)";
    expectError(d.text(), "/camera/eye", "too far from the origin for fov_y 0.0001: the view-projection overflows");
    expectError(withCamera(R"("near": 3e38, "far": 3.4e38)").text(), "/camera/far",
                "near * far / (far - near) overflows a float (near 3e+38, far 3.4e+38)");

    auto finite = [](const glm::mat4& m) {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                if (!std::isfinite(m[c][r])) return false;
        return true;
    };
    // A tiny up vector normalises in double (in float it underflowed to NaN).
    Scene tiny = parseScene(withCamera(R"("up": [1e-40, 1e-41, 0])").text(), kFile);
    EXPECT_TRUE(finite(viewMatrix(tiny.camera)));
    Camera unit = tiny.camera;
    unit.up = {1.0f, 0.1f, 0.0f};
    const glm::mat4 a = viewMatrix(tiny.camera), b = viewMatrix(unit);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(a[c][r], b[c][r], 1e-5f) << c << " " << r;
    // near * far overflowed a float; the projection does not.
    Scene far = parseScene(withCamera(R"("near": 1e30, "far": 1e31)").text(), kFile);
    EXPECT_TRUE(finite(projectionMatrix(far.camera, far.width, far.height)));
}

TEST(SceneErrors, Enums) {
    expectError(withExtra(R"("shading": "blinn")").text(), "/shading",
                "expected one of \"constant\", \"flat\", \"gouraud\", \"phong\", \"phong-fast\", \"normals\", \"depth\", \"triangles\", got \"blinn\"");
    expectError(withExtra(R"("shading": "Phong")").text(), "/shading", "got \"Phong\"");
    expectError(withExtra(R"("interpolation": "linear")").text(), "/interpolation",
                "expected one of \"screen\", \"perspective\", got \"linear\"");
    expectError(withExtra(R"("normals": "smooth")").text(), "/normals",
                "expected one of \"auto\", \"average\", \"provided\", got \"smooth\"");
    expectError(withExtra(R"("cull": "front")").text(), "/cull",
                "expected one of \"none\", \"back\", got \"front\"");
    expectError(withObject(R"("shading": "toon")").text(), "/objects/0/shading", "got \"toon\"");
    expectError(withLight(R"({"type": "area", "position": [0, 1, 0]})").text(), "/lights/0/type",
                "expected one of \"point\", \"directional\", \"spot\", got \"area\"");
}

TEST(SceneErrors, Lights) {
    expectError(withLight(R"({"type": "directional", "direction": [0, 0, 0]})").text(), "/lights/0/direction",
                "must be non-zero");
    expectError(withLight(R"({"type": "point", "position": [0, 1, 0], "attenuation": [0, 0, 0]})").text(),
                "/lights/0/attenuation", "must not be all zero");
    expectError(withLight(R"({"type": "point", "position": [0, 1, 0], "attenuation": [1, -0.5, 0]})").text(),
                "/lights/0/attenuation/1", "must be >= 0, got -0.5");
    expectError(withLight(R"({"type": "point", "position": [0, 1, 0], "intensity": [1, 1, -1]})").text(),
                "/lights/0/intensity/2", "must be >= 0, got -1");
    expectError(
        withExtra(R"("lights": [{"type": "point", "position": [0, 1, 0]}, {"type": "point"}])").text(),
        "/lights/1/position", "missing required key");
    EXPECT_NO_THROW(parseScene(
        withLight(R"({"type": "point", "position": [0, 1, 0], "attenuation": [0, 0, 1]})").text(), kFile));
}

TEST(SceneErrors, ColoursAndMaterial) {
    expectError(withExtra(R"("ambient": [0.1, -0.1, 0.1])").text(), "/ambient/1", "must be >= 0, got -0.1");
    Doc d;
    d.image += R"(, "background": [-1, 0, 0])";
    expectError(d.text(), "/image/background/0", "must be >= 0, got -1");
    expectError(withObject(R"("material": {"ks": [0, 0, -2]})").text(), "/objects/0/material/ks/2",
                "must be >= 0, got -2");
    expectError(withObject(R"("material": {"shininess": -1})").text(), "/objects/0/material/shininess",
                "must be >= 0, got -1");
    expectError(withObject(R"("transform": {"scale": 0})").text(), "/objects/0/transform/scale",
                "must be non-zero");
    expectError(withObject(R"("transform": {"scale": [1, 0, 1]})").text(), "/objects/0/transform/scale/1",
                "must be non-zero");
    Doc e;
    e.objects = R"([{"mesh": ""}])";
    expectError(e.text(), "/objects/0/mesh", "must not be empty");
}

// Issue 13: "specular" in a material, "two_sided" at the top level, spot lights.
TEST(Scene, LightingKeys) {
    Scene s = parseScene(withObject("").text(), kFile);
    EXPECT_FALSE(s.twoSided);
    EXPECT_FALSE(s.objects[0].material.specular);
    EXPECT_EQ(Material{}.specular, Specular::Phong);

    Doc d = withObject(R"("material": {"specular": "blinn", "shininess": 8})");
    d.extra = R"(, "two_sided": true)";
    s = parseScene(d.text(), kFile);
    EXPECT_TRUE(s.twoSided);
    ASSERT_TRUE(s.objects[0].material.specular);
    EXPECT_EQ(*s.objects[0].material.specular, Specular::Blinn);
    s = parseScene(withObject(R"("material": {"specular": "phong"})").text(), kFile);
    EXPECT_EQ(*s.objects[0].material.specular, Specular::Phong);
    EXPECT_FALSE(parseScene(withExtra(R"("two_sided": false)").text(), kFile).twoSided);

    s = parseScene(withLight(R"({"type": "spot", "position": [1, 2, 3], "direction": [0, -2, 0],
                                 "cone_deg": 30, "exponent": 4, "intensity": [2, 2, 2],
                                 "attenuation": [1, 0.5, 0.25]})")
                       .text(),
                   kFile);
    ASSERT_EQ(s.lights.size(), 1u);
    const Light& spot = s.lights[0];
    EXPECT_EQ(spot.type, Light::Type::Spot);
    expectVec(spot.position, {1, 2, 3});
    expectVec(spot.direction, {0, -2, 0});
    EXPECT_FLOAT_EQ(spot.coneDeg, 30.0f);
    EXPECT_FLOAT_EQ(spot.exponent, 4.0f);
    expectVec(spot.intensity, glm::vec3(2.0f));
    expectVec(spot.attenuation, {1, 0.5f, 0.25f});

    // Defaults: exponent 0, attenuation [1, 0, 0], intensity [1, 1, 1]; a 90-degree cone is allowed.
    s = parseScene(
        withLight(R"({"type": "spot", "position": [0, 1, 0], "direction": [1, 0, 0], "cone_deg": 90})")
            .text(),
        kFile);
    EXPECT_FLOAT_EQ(s.lights[0].coneDeg, 90.0f);
    EXPECT_FLOAT_EQ(s.lights[0].exponent, 0.0f);
    expectVec(s.lights[0].attenuation, {1, 0, 0});
    expectVec(s.lights[0].intensity, glm::vec3(1.0f));
}

TEST(SceneErrors, LightingKeys) {
    expectError(withObject(R"("material": {"specular": "cook-torrance"})").text(),
                "/objects/0/material/specular",
                "expected one of \"phong\", \"blinn\", got \"cook-torrance\"");
    expectError(withObject(R"("material": {"specular": "Blinn"})").text(), "/objects/0/material/specular",
                "got \"Blinn\"");
    expectError(withObject(R"("material": {"specular": 1})").text(), "/objects/0/material/specular",
                "expected a string, got number");
    expectError(withExtra(R"("specular": "blinn")").text(), "/specular", "unknown key \"specular\"");
    expectError(withExtra(R"("two_sided": "yes")").text(), "/two_sided", "expected a boolean, got string");
    expectError(withExtra(R"("two_sided": 1)").text(), "/two_sided", "expected a boolean, got number");
    expectError(withExtra(R"("two_sided": null)").text(), "/two_sided", "expected a boolean, got null");

    auto spot = [](std::string_view more) {
        return withLight(R"({"type": "spot", "position": [0, 2, 0], "direction": [0, -1, 0])" +
                         std::string(more) + "}")
            .text();
    };
    for (const char* cone : {"0", "-5", "90.5", "120", "180", "1e-46"})
        expectError(spot(std::string(R"(, "cone_deg": )") + cone), "/lights/0/cone_deg",
                    std::string("must be in (0, 90] degrees, got ") + cone);
    expectError(spot(R"(, "cone_deg": "wide")"), "/lights/0/cone_deg", "expected a number, got string");
    expectError(spot(R"(, "cone_deg": 1e39)"), "/lights/0/cone_deg", "number out of range");
    expectError(spot(""), "/lights/0/cone_deg", "missing required key");
    expectError(spot(R"(, "cone_deg": 30, "exponent": -1)"), "/lights/0/exponent", "must be >= 0, got -1");
    expectError(spot(R"(, "cone_deg": 30, "exponent": [2])"), "/lights/0/exponent",
                "expected a number, got array");
    expectError(spot(R"(, "cone_deg": 30, "attenuation": [0, 0, 0])"), "/lights/0/attenuation",
                "must not be all zero");
    expectError(spot(R"(, "cone_deg": 30, "falloff": 2)"), "/lights/0/falloff",
                "unknown key \"falloff\" (not allowed for a spot light)");
    expectError(withLight(R"({"type": "spot", "direction": [0, -1, 0], "cone_deg": 30})").text(),
                "/lights/0/position", "missing required key");
    expectError(withLight(R"({"type": "spot", "position": [0, 2, 0], "cone_deg": 30})").text(),
                "/lights/0/direction", "missing required key");
    expectError(
        withLight(R"({"type": "spot", "position": [0, 2, 0], "direction": [0, 0, 0], "cone_deg": 30})")
            .text(),
        "/lights/0/direction", "must be non-zero");
    // The spot's keys belong to spot lights only.
    expectError(withLight(R"({"type": "point", "position": [0, 1, 0], "cone_deg": 30})").text(),
                "/lights/0/cone_deg", "unknown key \"cone_deg\" (not allowed for a point light)");
    expectError(withLight(R"({"type": "directional", "direction": [0, -1, 0], "exponent": 2})").text(),
                "/lights/0/exponent", "unknown key \"exponent\" (not allowed for a directional light)");
}

TEST(SceneErrors, MessagesStayOnOneLine) {
    const std::string m = errorOf(withExtra("\"line\\nbreak\": 1").text());
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_NE(m.find("unknown key \"line\\nbreak\""), std::string::npos) << m;
}

TEST(SceneFile, LoadsAndResolvesMeshPaths) {
    const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "vkshade_test_scene";
    std::filesystem::create_directories(dir);
    const std::filesystem::path file = dir / "s.json";
    std::ofstream(file) << withObject("").text();
    Scene s = loadScene(file);
    EXPECT_EQ(s.file, file);
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.objects[0].mesh, dir / "m.obj");
    std::filesystem::remove_all(dir);
}

TEST(SceneFile, MissingFileIsAnInputError) {
    try {
        loadScene("no/such/scene.json");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no/such/scene.json"), std::string::npos) << e.what();
    }
    EXPECT_THROW(loadScene(testing::TempDir()), InputError);
}

TEST(SceneFile, DefaultSceneParses) {
    Scene s = loadScene(sourceDir() / "scenes" / "default.json");
    EXPECT_EQ(s.width, 800);
    EXPECT_EQ(s.height, 600);
    EXPECT_EQ(s.shading, Shading::Phong);
    EXPECT_GE(s.objects.size(), 3u);
    EXPECT_GE(s.lights.size(), 2u);
    for (const SceneObject& o : s.objects)
        EXPECT_TRUE(std::filesystem::exists(o.mesh)) << o.mesh;
}

TEST(SceneFile, LightingDemoScenesParse) {
    Scene spot = loadScene(sourceDir() / "scenes" / "spot.json");
    ASSERT_EQ(spot.lights.size(), 1u);
    EXPECT_EQ(spot.lights[0].type, Light::Type::Spot);
    Scene blinn = loadScene(sourceDir() / "scenes" / "blinn.json");
    ASSERT_EQ(blinn.objects.size(), 3u);
    EXPECT_EQ(blinn.objects[1].material.specular, Specular::Phong);
    EXPECT_EQ(blinn.objects[2].material.specular, Specular::Blinn);
    Scene fast = loadScene(sourceDir() / "scenes" / "fast-phong.json");
    EXPECT_EQ(fast.shading, Shading::PhongFast);
    Scene glass = loadScene(sourceDir() / "scenes" / "transparency.json");
    EXPECT_EQ(std::count_if(glass.objects.begin(), glass.objects.end(),
                            [](const SceneObject& o) { return o.material.transparency.value_or(0.0f) > 0.0f; }),
              3);
    Scene sides = loadScene(sourceDir() / "scenes" / "two-sided.json");
    EXPECT_TRUE(sides.twoSided);
    for (const Scene* s : {&spot, &blinn, &fast, &glass, &sides})
        for (const SceneObject& o : s->objects)
            EXPECT_TRUE(std::filesystem::exists(o.mesh)) << o.mesh;
}

// docs/scene-format.md's complete example is a scene that loads (next to
// the meshes in scenes/, as the page says), and it holds "every key" as it
// claims: each key of the page's key tables (a row of a table whose first
// column is "key") is in it.
TEST(SceneFile, DocumentedExampleHoldsEveryKey) {
    std::ifstream in(sourceDir() / "docs" / "scene-format.md");
    ASSERT_TRUE(in) << "docs/scene-format.md";
    std::string line, example;
    std::vector<std::string> keys;
    bool keyTable = false, fenced = false, sawExample = false;
    while (std::getline(in, line)) {
        if (!sawExample && line == "```json") {
            fenced = sawExample = true;
            continue;
        }
        if (fenced) {
            if (line == "```") fenced = false;
            else example += line + "\n";
            continue;
        }
        if (line.rfind("| key |", 0) == 0) keyTable = true;
        else if (line.rfind("|", 0) != 0) keyTable = false;
        else if (keyTable && line.rfind("| `", 0) == 0) {
            const std::size_t end = line.find('`', 3);
            keys.push_back(line.substr(3, end - 3));
        }
    }
    ASSERT_FALSE(example.empty()) << "no json example";
    EXPECT_GE(keys.size(), 40u); // the page's tables, found
    for (const std::string& k : keys)
        EXPECT_NE(example.find('"' + k + '"'), std::string::npos) << "the example lacks \"" << k << '"';
    Scene s = parseScene(example, sourceDir() / "scenes" / "example.json");
    EXPECT_EQ(s.objects.size(), 3u);
    EXPECT_EQ(s.lights.size(), 3u);
    for (const SceneObject& o : s.objects)
        EXPECT_TRUE(std::filesystem::exists(o.mesh)) << o.mesh;
}

// Issue 13: "transparency" in a material, kt in [0, 1].
TEST(Scene, TransparencyKey) {
    Scene s = parseScene(withObject(R"("material": {"transparency": 0.25})").text(), kFile);
    ASSERT_TRUE(s.objects[0].material.transparency);
    EXPECT_FLOAT_EQ(*s.objects[0].material.transparency, 0.25f);
    EXPECT_FALSE(parseScene(withObject("").text(), kFile).objects[0].material.transparency);
    EXPECT_EQ(Material{}.transparency, 0.0f);
    for (const char* edge : {"0", "1"})
        EXPECT_NO_THROW(parseScene(withObject(std::string(R"("material": {"transparency": )") + edge + "}").text(), kFile));
    expectError(withObject(R"("material": {"transparency": 1.5})").text(), "/objects/0/material/transparency",
                "must be between 0 and 1, got 1.5");
    expectError(withObject(R"("material": {"transparency": -0.1})").text(), "/objects/0/material/transparency",
                "must be between 0 and 1, got -0.1");
    expectError(withObject(R"("material": {"transparency": "half"})").text(), "/objects/0/material/transparency",
                "expected a number, got string");
}

// Issue 12: the debug views are shading models; "wireframe" is a top-level boolean.
TEST(Scene, DebugViewKeys) {
    Doc d = withObject(R"("shading": "triangles")");
    d.extra = R"(, "shading": "normals", "wireframe": true)";
    Scene s = parseScene(d.text(), kFile);
    EXPECT_EQ(s.shading, Shading::Normals);
    EXPECT_EQ(s.objects[0].shading, Shading::Triangles);
    EXPECT_TRUE(s.wireframe);
    EXPECT_FALSE(parseScene(withObject("").text(), kFile).wireframe);
    EXPECT_EQ(parseScene(withExtra(R"("shading": "depth")").text(), kFile).shading, Shading::Depth);
    expectError(withExtra(R"("wireframe": 1)").text(), "/wireframe", "expected a boolean, got number");
    expectError(withExtra(R"("wireframe": "on")").text(), "/wireframe", "expected a boolean, got string");
    expectError(withExtra(R"("shading": "normal")").text(), "/shading",
                "expected one of \"constant\", \"flat\", \"gouraud\", \"phong\", \"phong-fast\", \"normals\", \"depth\", "
                "\"triangles\", got \"normal\"");
}

TEST(SceneEnums, NamesRoundTrip) {
    for (Shading s : {Shading::Constant, Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::Normals,
                      Shading::Depth, Shading::Triangles, Shading::PhongFast})
        EXPECT_EQ(parseShading(toString(s)), s);
    EXPECT_EQ(parseShading("phong"), Shading::Phong);
    EXPECT_FALSE(parseShading("PHONG"));
    EXPECT_EQ(parseInterpolation("perspective"), Interpolation::Perspective);
    EXPECT_EQ(parseInterpolation("screen"), Interpolation::Screen);
    EXPECT_FALSE(parseInterpolation(""));
}

// Model matrix M = T * Rz * Ry * Rx * S, degrees.
TEST(Matrices, ModelMatrixOrder) {
    auto apply = [](const Transform& t, glm::vec3 p) {
        return glm::vec3(modelMatrix(t) * glm::vec4(p, 1.0f));
    };
    const float eps = 1e-6f;
    Transform t;
    t.rotate = {90, 0, 0}; // y -> z
    EXPECT_LT(glm::length(apply(t, {0, 1, 0}) - glm::vec3(0, 0, 1)), eps);
    t.rotate = {0, 90, 0}; // z -> x
    EXPECT_LT(glm::length(apply(t, {0, 0, 1}) - glm::vec3(1, 0, 0)), eps);
    t.rotate = {0, 0, 90}; // x -> y
    EXPECT_LT(glm::length(apply(t, {1, 0, 0}) - glm::vec3(0, 1, 0)), eps);
    t.rotate = {90, 90, 0}; // x first: y -> z, then y: z -> x
    EXPECT_LT(glm::length(apply(t, {0, 1, 0}) - glm::vec3(1, 0, 0)), eps);
    t.rotate = {0, 90, 90}; // y first: x -> -z, then z leaves it
    EXPECT_LT(glm::length(apply(t, {1, 0, 0}) - glm::vec3(0, 0, -1)), eps);
    t.rotate = {0, 0, 90};
    t.scale = {2, 1, 1};        // scale before rotation
    t.translate = {10, 20, 30}; // translation last
    EXPECT_LT(glm::length(apply(t, {1, 0, 0}) - glm::vec3(10, 22, 30)), 1e-5f);
}

struct Projected {
    glm::vec2 window; // pixels, y down
    float depth;
};

Projected project(const Camera& c, int w, int h, glm::vec3 p) {
    glm::vec4 clip = projectionMatrix(c, w, h) * viewMatrix(c) * glm::vec4(p, 1.0f);
    glm::vec3 ndc = glm::vec3(clip) / clip.w;
    return {{(ndc.x + 1.0f) * 0.5f * static_cast<float>(w), (ndc.y + 1.0f) * 0.5f * static_cast<float>(h)},
            ndc.z};
}

TEST(Matrices, CameraProjection) {
    Camera c;
    c.eye = {1, 2, 6};
    c.target = {0, 0.5f, 0};
    c.fovY = 40.0f;
    c.zNear = 0.5f;
    c.zFar = 30.0f;
    const int w = 800, h = 600;

    Projected centre = project(c, w, h, c.target);
    EXPECT_NEAR(centre.window.x, 400.0f, 1e-3f);
    EXPECT_NEAR(centre.window.y, 300.0f, 1e-3f);

    // World up is at the top of the image (smaller window y), camera right to the right.
    EXPECT_LT(project(c, w, h, c.target + glm::vec3(0, 0.5f, 0)).window.y, 300.0f);
    glm::vec3 right = glm::normalize(glm::cross(c.target - c.eye, c.up));
    EXPECT_GT(project(c, w, h, c.target + 0.5f * right).window.x, 400.0f);

    // Vulkan depth range: 0 on the near plane, 1 on the far plane.
    glm::vec3 forward = glm::normalize(c.target - c.eye);
    EXPECT_NEAR(project(c, w, h, c.eye + c.zNear * forward).depth, 0.0f, 1e-5f);
    EXPECT_NEAR(project(c, w, h, c.eye + c.zFar * forward).depth, 1.0f, 1e-5f);
    float mid = project(c, w, h, c.target).depth;
    EXPECT_GT(mid, 0.0f);
    EXPECT_LT(mid, 1.0f);

    // fov_y spans the image height: a point at the top edge of the view cone maps to y = 0.
    float half = glm::radians(c.fovY) * 0.5f;
    glm::vec3 up = glm::normalize(glm::cross(right, forward));
    glm::vec3 top = c.eye + 5.0f * (forward + std::tan(half) * up);
    EXPECT_NEAR(project(c, w, h, top).window.y, 0.0f, 1e-2f);
}

} // namespace
} // namespace vkshade
