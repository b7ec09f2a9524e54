// Issue 13's lighting: Blinn's specular term, spot lights and two-sided
// lighting (docs/scene-format.md, "Lighting model"). For each, in the four
// models, the compute backend against the CPU reference and the raster backend
// against the compute backend (the spec's agreement rule), then properties that
// fail a wrong formula: Blinn's wider highlight, the cone's edge where the cone
// puts it with only ambient light outside, and a back face lit as the mirrored
// front face. One line per agreement case on stdout gives the differing pixels.
#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>

#include "gpu.h"

namespace vkshade::test {
namespace {

const Shading kModels[] = {Shading::Constant, Shading::Flat, Shading::Gouraud, Shading::Phong};

// An n x n grid of squares over [-half, half]^2 in the plane y = 0, counter-
// clockwise seen from above (normal +y, like scenes/ground.obj), or clockwise
// (normal -y) when flipped. Vertex normals are left to averaging.
MeshPart makeGrid(int n, float half, bool flipped = false) {
    MeshPart p;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            p.positions.push_back(
                {-half + 2.0f * half * float(i) / float(n), 0.0f, -half + 2.0f * half * float(j) / float(n)});
    auto at = [n](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            // (i, j+1) lies towards +z: (i, j) -> (i, j+1) -> (i+1, j+1) is CCW seen from +y.
            glm::uvec3 a(at(i, j), at(i, j + 1), at(i + 1, j + 1)),
                b(at(i, j), at(i + 1, j + 1), at(i + 1, j));
            if (flipped) std::swap(a.y, a.z), std::swap(b.y, b.z);
            p.triangles.push_back(a);
            p.triangles.push_back(b);
        }
    return p;
}

Scene emptyScene(glm::vec3 eye, glm::vec3 target) {
    Scene s = basicScene(128, 96, eye, target);
    s.lights.clear();
    return s;
}

Light spotLight(glm::vec3 position, glm::vec3 direction, float coneDeg, float exponent) {
    Light l;
    l.type = Light::Type::Spot;
    l.position = position;
    l.direction = direction;
    l.coneDeg = coneDeg;
    l.exponent = exponent;
    return l;
}

// A Blinn sphere over a Blinn ground grid, lit by basicScene's two lights.
World blinnWorld(Shading model) {
    World w;
    w.scene = basicScene(128, 96, {1.2f, 1.6f, 3.2f});
    addObject(w.scene, model);
    addObject(w.scene, model, {0.4f, 0.45f, 0.4f});
    for (SceneObject& o : w.scene.objects) {
        o.material.specular = Specular::Blinn;
        o.material.shininess = 24.0f;
    }
    w.scene.objects[1].transform.translate = {0.0f, -1.0f, 0.0f};
    w.geometry = buildGeometry(
        w.scene, std::vector<Mesh>{meshOf(makeSphere(1.0f, 12, 24)), meshOf(makeGrid(24, 2.5f))});
    return w;
}

// One spot light, tilted, on a ground grid and a sphere standing in its cone:
// the cone's edge crosses both.
World spotWorld(Shading model) {
    World w;
    w.scene = emptyScene({0.0f, 3.0f, 4.0f}, {0.0f, 0.0f, 0.0f});
    Light spot = spotLight({0.3f, 2.5f, 0.6f}, {-0.1f, -1.0f, -0.25f}, 28.0f, 2.0f);
    spot.attenuation = {1.0f, 0.0f, 0.05f};
    spot.intensity = glm::vec3(1.6f);
    w.scene.lights = {spot};
    addObject(w.scene, model, {0.5f, 0.5f, 0.45f});
    addObject(w.scene, model);
    w.scene.objects[1].transform.translate = {0.4f, 0.5f, -0.2f};
    w.scene.objects[1].transform.scale = glm::vec3(0.5f);
    w.geometry = buildGeometry(
        w.scene, std::vector<Mesh>{meshOf(makeGrid(32, 2.0f)), meshOf(makeSphere(1.0f, 12, 24))});
    return w;
}

// A grid seen from below (its back face), lit from below, two-sided; and a
// sphere under it seen from outside.
World twoSidedWorld(Shading model) {
    World w;
    w.scene = emptyScene({0.6f, -2.4f, 2.6f}, {0.0f, 0.0f, 0.0f});
    w.scene.twoSided = true;
    Light below;
    below.position = {-0.4f, -1.2f, 0.9f};
    below.attenuation = {1.0f, 0.0f, 0.1f};
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = {0.3f, 1.0f, -0.4f}; // travels upwards: lights the underside
    sun.intensity = glm::vec3(0.3f);
    w.scene.lights = {below, sun};
    addObject(w.scene, model, {0.45f, 0.5f, 0.6f});
    addObject(w.scene, model);
    w.scene.objects[1].transform.translate = {-0.7f, -0.7f, 0.2f};
    w.scene.objects[1].transform.scale = glm::vec3(0.45f);
    w.geometry = buildGeometry(
        w.scene, std::vector<Mesh>{meshOf(makeGrid(24, 1.8f)), meshOf(makeSphere(1.0f, 12, 24))});
    return w;
}

// Renders the world with both backends and the reference; checks compute
// against the reference and raster against compute, and prints their counts.
void checkAgreement(const char* feature, const World& w) {
    const std::string name = std::string(feature) + "_" + toString(w.scene.objects[0].shading.value());
    Image compute = renderGpu(w.scene, w.geometry, Backend::Compute);
    Image raster = renderGpu(w.scene, w.geometry, Backend::Raster);
    Image reference = renderReference(w.scene, w.geometry);
    dumpImage(compute, name + "_compute");
    dumpImage(raster, name + "_raster");
    dumpImage(reference, name + "_reference");
    ASSERT_GT(countNonBackground(reference, w.scene.background), 3000u)
        << "not a valuable test: the image is background";
    Comparison toReference = compareImages(compute, reference);
    Comparison backends = compareImages(raster, compute);
    EXPECT_TRUE(toReference.agrees) << "compute vs reference: " << toReference.report;
    EXPECT_TRUE(backends.agrees) << "raster vs compute: " << backends.report;
    std::cout << "agreement " << name << ": compute vs reference " << toReference.differing << " of "
              << toReference.pixels << " pixels differ (" << toReference.over2 << " by more than 2, mean "
              << toReference.meanAbs << "), raster vs compute " << backends.differing << " ("
              << backends.over2 << ", mean " << backends.meanAbs << ")\n";
    ::testing::Test::RecordProperty("differing_" + name, int(toReference.differing));
    ::testing::Test::RecordProperty("backends_differing_" + name, int(backends.differing));
}

void checkEveryModel(const char* feature, const std::function<World(Shading)>& world) {
    for (Shading s : kModels) {
        SCOPED_TRACE(toString(s));
        checkAgreement(feature, world(s));
    }
}

TEST(LightingAgreement, Blinn) {
    checkEveryModel("blinn", blinnWorld);
}

TEST(LightingAgreement, Spot) {
    checkEveryModel("spot", spotWorld);
}

TEST(LightingAgreement, TwoSided) {
    checkEveryModel("two_sided", twoSidedWorld);
}

// The lit part of each image changes with the feature (so the agreement
// cases above test it): Phong vs Blinn, the spot vs a point light at the same
// place, two-sided vs one-sided.
TEST(LightingAgreement, FeaturesChangeTheImage) {
    auto changed = [](const World& a, const World& b) {
        Comparison c =
            compareImages(renderReference(a.scene, a.geometry), renderReference(b.scene, b.geometry));
        return c.over2;
    };
    World blinn = blinnWorld(Shading::Phong), phong = blinn;
    for (SceneObject& o : phong.scene.objects)
        o.material.specular = Specular::Phong;
    phong.geometry = buildGeometry(
        phong.scene, std::vector<Mesh>{meshOf(makeSphere(1.0f, 12, 24)), meshOf(makeGrid(24, 2.5f))});
    EXPECT_GT(changed(blinn, phong), 500u);
    World spot = spotWorld(Shading::Phong), point = spot;
    point.scene.lights[0].type = Light::Type::Point;
    EXPECT_GT(changed(spot, point), 2000u);
    World twoSided = twoSidedWorld(Shading::Phong), oneSided = twoSided;
    oneSided.scene.twoSided = false;
    EXPECT_GT(changed(twoSided, oneSided), 3000u);
}

// ---------------------------------------------------------------------------
// Properties, on the compute and raster images and the reference.

struct Rendered {
    const char* renderer;
    Image image;
};

std::vector<Rendered> renderAll(const Scene& scene, const Geometry& geometry) {
    return {{"compute", renderGpu(scene, geometry, Backend::Compute)},
            {"raster", renderGpu(scene, geometry, Backend::Raster)},
            {"reference", renderReference(scene, geometry)}};
}

// A ground grid seen from above with only specular light: ka = kd = 0, ks = 1.
Scene highlightScene(Specular specular) {
    Scene s = emptyScene({0.0f, 2.0f, 2.5f}, {0.0f, 0.0f, 0.0f});
    s.width = 161; // pixel column 80 is the image's centre line x = 0
    s.height = 120;
    Light l;
    l.position = {0.0f, 1.5f, -1.0f};
    s.lights = {l};
    addObject(s, Shading::Phong, glm::vec3(0.0f));
    s.objects[0].material.ka = glm::vec3(0.0f);
    s.objects[0].material.ks = glm::vec3(1.0f);
    s.objects[0].material.shininess = 40.0f;
    s.objects[0].material.specular = specular;
    return s;
}

// With the same n, Blinn's highlight is wider: the half vector turns about half
// as far from N as R turns from V. Both peak where R = V (then H = N) at 1. On
// the centre line x = 0, N, L and V are coplanar and the half is exact: with
// only specular light, Phong gives cos(a)^n and Blinn cos(a/2)^n.
TEST(LightingProperties, BlinnHighlightIsWiderThanPhong) {
    Scene phong = highlightScene(Specular::Phong), blinn = highlightScene(Specular::Blinn);
    const std::vector<Mesh> ground{meshOf(makeGrid(8, 3.0f))};
    std::vector<Rendered> a = renderAll(phong, buildGeometry(phong, ground));
    std::vector<Rendered> b = renderAll(blinn, buildGeometry(blinn, ground));
    for (std::size_t r = 0; r < a.size(); ++r) {
        SCOPED_TRACE(a[r].renderer);
        auto bright = [](const Image& img, float threshold) {
            std::size_t n = 0;
            for (const glm::vec4& p : img.pixels)
                n += p.x > threshold;
            return n;
        };
        auto peak = [](const Image& img) {
            std::size_t best = 0;
            for (std::size_t i = 0; i < img.pixels.size(); ++i)
                if (img.pixels[i].x > img.pixels[best].x) best = i;
            return best;
        };
        std::size_t phongSpot = bright(a[r].image, 0.25f), blinnSpot = bright(b[r].image, 0.25f);
        EXPECT_GT(phongSpot, 30u);
        EXPECT_GT(blinnSpot, 3 * phongSpot)
            << "Phong " << phongSpot << ", Blinn " << blinnSpot << " pixels above 0.25";
        const int width = phong.width;
        std::size_t pa = peak(a[r].image), pb = peak(b[r].image);
        EXPECT_NEAR(int(pa % width), int(pb % width), 2);
        EXPECT_NEAR(int(pa / width), int(pb / width), 2);
        EXPECT_GT(a[r].image.pixels[pa].x, 0.9f);
        EXPECT_GT(b[r].image.pixels[pb].x, 0.9f);

        const double n = phong.objects[0].material.shininess.value();
        int checked = 0;
        for (int y = 0; y < phong.height; ++y) {
            const double p = a[r].image.at(80, y).x, q = b[r].image.at(80, y).x;
            if (glm::vec3(a[r].image.at(80, y)) == phong.background || !(p > 1e-3)) continue;
            ++checked;
            EXPECT_NEAR(std::acos(std::pow(p, 1.0 / n)), 2.0 * std::acos(std::pow(q, 1.0 / n)), 2e-3)
                << "row " << y;
        }
        EXPECT_GT(checked, 10);
    }
}

// A spot straight down from height h onto the ground (perspective
// interpolation, so a pixel's P is where its centre's ray meets the plane):
// inside the cone, r < h tan(cone) from its axis, the spot lights the ground;
// outside, the pixel is ka Ia exactly, the ambient term alone.
TEST(LightingProperties, SpotConeEdgeAndOnlyAmbientOutside) {
    const float h = 1.5f, cone = 30.0f;
    Scene scene = emptyScene({0.0f, 2.6f, 3.0f}, {0.0f, 0.0f, 0.0f});
    scene.width = 160;
    scene.height = 120;
    scene.interpolation = Interpolation::Perspective;
    scene.lights = {spotLight({0.0f, h, 0.0f}, {0.0f, -1.0f, 0.0f}, cone, 1.0f)};
    addObject(scene, Shading::Phong, {0.6f, 0.6f, 0.6f});
    Geometry g = buildGeometry(scene, std::vector<Mesh>{meshOf(makeGrid(4, 2.0f))});
    const glm::vec3 ambient = glm::vec3(g.items[0].material.ka) * scene.ambient;
    const double radius = h * std::tan(glm::radians(double(cone)));

    // The pixel centre's ray, through the inverse view-projection, meets y = 0.
    const glm::dmat4 inverse =
        glm::inverse(glm::dmat4(projectionMatrix(scene.camera, scene.width, scene.height)) *
                     glm::dmat4(viewMatrix(scene.camera)));
    auto onGround = [&](int x, int y) {
        glm::dvec2 ndc(2.0 * (x + 0.5) / scene.width - 1.0, 2.0 * (y + 0.5) / scene.height - 1.0);
        glm::dvec4 a = inverse * glm::dvec4(ndc, 0.0, 1.0), b = inverse * glm::dvec4(ndc, 1.0, 1.0);
        glm::dvec3 p = glm::dvec3(a) / a.w, q = glm::dvec3(b) / b.w;
        return p + (q - p) * (p.y / (p.y - q.y));
    };
    for (const Rendered& r : renderAll(scene, g)) {
        SCOPED_TRACE(r.renderer);
        std::size_t inside = 0, outside = 0;
        for (int y = 0; y < scene.height; ++y)
            for (int x = 0; x < scene.width; ++x) {
                glm::dvec3 p = onGround(x, y);
                if (std::max(std::abs(p.x), std::abs(p.z)) > 1.95) continue; // off or at the grid's border
                const glm::vec3 c(r.image.at(x, y));
                const double distance = std::hypot(p.x, p.z);
                if (distance < radius - 0.02) {
                    ++inside;
                    EXPECT_GT(c.x, ambient.x + 0.1f) << "inside the cone at pixel " << x << ", " << y;
                } else if (distance > radius + 0.02) {
                    ++outside;
                    ASSERT_EQ(c, ambient) << "outside the cone at pixel " << x << ", " << y;
                }
            }
        EXPECT_GT(inside, 1500u);
        EXPECT_GT(outside, 3000u);
    }
}

// Two-sided lighting of a grid seen from below equals one-sided lighting of
// the same grid turned over (winding reversed, so its normals point down):
// the flip is exactly the negation. One-sided, the underside gets ambient only.
TEST(LightingProperties, TwoSidedBackFaceIsTheTurnedOverFrontFace) {
    for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        SCOPED_TRACE(toString(s));
        Scene scene = emptyScene({0.5f, -2.0f, 2.2f}, {0.0f, 0.0f, 0.0f});
        Light below;
        below.position = {0.2f, -0.8f, 0.4f};
        scene.lights = {below};
        addObject(scene, s, {0.5f, 0.6f, 0.4f});
        Geometry up = buildGeometry(scene, std::vector<Mesh>{meshOf(makeGrid(16, 1.5f))});
        Geometry down = buildGeometry(scene, std::vector<Mesh>{meshOf(makeGrid(16, 1.5f, true))});
        const glm::vec3 ambient = glm::vec3(up.items[0].material.ka) * scene.ambient;

        std::vector<Rendered> oneSided = renderAll(scene, up);
        std::vector<Rendered> turned = renderAll(scene, down);
        scene.twoSided = true;
        std::vector<Rendered> twoSided = renderAll(scene, up);
        for (std::size_t r = 0; r < twoSided.size(); ++r) {
            SCOPED_TRACE(twoSided[r].renderer);
            std::size_t covered = 0;
            float worst = 0.0f;
            for (std::size_t i = 0; i < twoSided[r].image.pixels.size(); ++i) {
                const glm::vec3 c(twoSided[r].image.pixels[i]);
                if (c == scene.background) continue;
                ++covered;
                // Gouraud interpolates the three equal vertex values: within an ulp or two.
                const glm::vec3 e = glm::abs(glm::vec3(oneSided[r].image.pixels[i]) - ambient);
                EXPECT_LE(std::max({e.x, e.y, e.z}), 1e-6f) << "one-sided, pixel " << i;
                const glm::vec3 d = glm::abs(c - glm::vec3(turned[r].image.pixels[i]));
                worst = std::max({worst, d.x, d.y, d.z});
            }
            EXPECT_GT(covered, 5000u);
            EXPECT_LT(worst, 1e-5f);
        }
    }
}

} // namespace
} // namespace vkshade::test
