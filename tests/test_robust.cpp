// Hostile geometry on the compute pipeline: degenerate and sliver triangles,
// triangles far outside the view or behind the eye, coordinates around 1e30,
// a ground plane that runs off the image and behind the camera. Every output
// pixel must be finite, and the image must agree with the CPU reference
// (docs/scene-format.md, "Agreement between renderers") wherever the
// reference is meaningful; elsewhere every pixel must be the background or
// within the range of the object's lighting.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gpu.h"

namespace vkshade::test {
namespace {

const Shading kModels[] = {Shading::Constant, Shading::Flat, Shading::Gouraud, Shading::Phong};
const Interpolation kModes[] = {Interpolation::Screen, Interpolation::Perspective};

std::string modeName(Interpolation i) {
    return i == Interpolation::Screen ? "screen" : "perspective";
}

// The first non-finite channel of an image, or "" when all are finite.
std::string firstNonFinite(const Image& image) {
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const glm::vec4& p = image.at(x, y);
            for (int c = 0; c < 4; ++c)
                if (!std::isfinite(p[c]))
                    return "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") channel " +
                           std::to_string(c) + " = " + std::to_string(p[c]);
        }
    return "";
}

// An upper bound of the lighting model for a material under the scene's lights
// (f <= 1 / c, N.L <= 1, the specular factor <= 1), per channel.
glm::vec3 maxIntensity(const Scene& s, const Material& m, Shading shading) {
    if (shading == Shading::Constant) return m.kd;
    glm::vec3 top = m.ka * s.ambient;
    for (const Light& l : s.lights) {
        const float f = l.type == Light::Type::Point ? 1.0f / l.attenuation.x : 1.0f;
        top += f * l.intensity * (m.kd + m.ks);
    }
    return top;
}

// Every pixel is the background or inside [0, maxIntensity] of some draw item.
void expectBackgroundOrObjectColours(const Image& image, const Scene& s, const Geometry& g,
                                     const std::string& name) {
    glm::vec3 top(0.0f);
    for (const DrawItem& item : g.items)
        top = glm::max(top, maxIntensity(s, item.material, item.shading));
    int bad = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const glm::vec3 p(image.at(x, y));
            if (p == s.background) continue;
            const bool inRange = glm::all(glm::greaterThanEqual(p, glm::vec3(0.0f))) &&
                                 glm::all(glm::lessThanEqual(p, top * 1.001f + 1e-6f));
            if (!inRange && bad++ < 3)
                ADD_FAILURE() << name << ": pixel (" << x << ", " << y << ") = (" << p.x << ", " << p.y << ", "
                              << p.z << ") is neither the background nor within the object's colours (max "
                              << top.x << ", " << top.y << ", " << top.z << ")";
        }
    EXPECT_EQ(bad, 0) << name;
}

struct Rendered {
    Image gpu, ref;
};

// Renders on the GPU and with the reference; both must be finite everywhere.
Rendered renderBoth(const Scene& scene, const Geometry& g, const std::string& name) {
    Rendered r{renderGpu(scene, g), renderReference(scene, g)};
    dumpImage(r.gpu, name + "_compute");
    dumpImage(r.ref, name + "_reference");
    EXPECT_EQ(firstNonFinite(r.gpu), "") << name << ": compute";
    EXPECT_EQ(firstNonFinite(r.ref), "") << name << ": reference";
    return r;
}

void expectAgreement(const Rendered& r, const std::string& name) {
    const Comparison c = compareImages(r.gpu, r.ref);
    EXPECT_TRUE(c.agrees) << name << ": " << c.report;
}

MeshPart triangles(std::vector<glm::vec3> positions) {
    MeshPart p;
    p.positions = std::move(positions);
    for (std::uint32_t i = 0; i + 2 < p.positions.size(); i += 3)
        p.triangles.push_back({i, i + 1, i + 2});
    return p;
}

// The basic scene with one object in the given model.
Scene sceneFor(Shading shading, Interpolation mode, int w = 96, int h = 72, glm::vec3 eye = {0.0f, 0.0f, 3.0f},
               glm::vec3 target = glm::vec3(0.0f)) {
    Scene s = basicScene(w, h, eye, target);
    s.interpolation = mode;
    addObject(s, shading);
    return s;
}

// ---------------------------------------------------------------------------
// Degenerate triangles cover nothing, in every model.

TEST(Robust, DegenerateTrianglesCoverNothing) {
    const MeshPart degenerate = triangles({
        {-1, 0, 0}, {0, 0, 0}, {1, 0, 0},              // collinear
        {0.5f, 0.5f, 0}, {0.5f, 0.5f, 0}, {0, 1, 0},   // two equal corners
        {0.2f, -0.3f, 0}, {0.2f, -0.3f, 0}, {0.2f, -0.3f, 0}, // one point
        {-1, -0.5f, -1}, {1, -0.5f, -1}, {0, -0.5f, 1}, // edge-on: in a plane through the eye's line of sight
        {-0.8f, 0.8f, 0}, {-0.8f + 1e-7f, 0.8f, 0}, {-0.8f, 0.8f + 1e-7f, 0}, // zero area after snapping
    });
    for (Shading m : kModels)
        for (Interpolation i : kModes) {
            const std::string name = std::string("degenerate_") + toString(m) + "_" + modeName(i);
            Scene s = sceneFor(m, i);
            s.camera.eye = {0.0f, -0.5f, 3.0f}; // level with the edge-on triangle
            s.camera.target = {0.0f, -0.5f, 0.0f};
            const Geometry g = buildGeometry(s, std::vector<Mesh>{meshOf(degenerate)});
            const Rendered r = renderBoth(s, g, name);
            EXPECT_EQ(countNonBackground(r.gpu, s.background), 0u) << name;
            EXPECT_EQ(countNonBackground(r.ref, s.background), 0u) << name;
        }
}

// Slivers draw a thin line or nothing, never garbage; a fan of slivers draws a
// disc without holes.
TEST(Robust, SliverTrianglesAgreeWithReference) {
    MeshPart slivers = triangles({
        {-1.4f, 0.9f, 0}, {1.4f, 0.9f, 0}, {0, 0.9f + 2e-3f, 0},   // horizontal, a fraction of a pixel thick
        {-1.2f, -1.0f, 0}, {1.3f, 0.7f, 0}, {1.3f, 0.72f, 0},      // a long needle at an angle
        {-1.3f, -1.0f, 0}, {-1.3f, 1.0f, 0}, {-1.3f + 1e-3f, 0, 0}, // vertical
    });
    // A fan of 720 slivers around (0.3, -0.2).
    const int n = 720;
    const glm::vec3 c(0.3f, -0.2f, 0.0f);
    for (int k = 0; k < n; ++k) {
        const float a0 = 2.0f * 3.14159265f * float(k) / n, a1 = 2.0f * 3.14159265f * float(k + 1) / n;
        const auto base = std::uint32_t(slivers.positions.size());
        slivers.positions.push_back(c);
        slivers.positions.push_back(c + 0.6f * glm::vec3(std::cos(a0), std::sin(a0), 0));
        slivers.positions.push_back(c + 0.6f * glm::vec3(std::cos(a1), std::sin(a1), 0));
        slivers.triangles.push_back({base, base + 1, base + 2});
    }
    for (Shading m : kModels)
        for (Interpolation i : kModes) {
            const std::string name = std::string("slivers_") + toString(m) + "_" + modeName(i);
            Scene s = sceneFor(m, i, 128, 96);
            const Geometry g = buildGeometry(s, std::vector<Mesh>{meshOf(slivers)});
            const Rendered r = renderBoth(s, g, name);
            ASSERT_GT(countNonBackground(r.ref, s.background), 500u) << "not a valuable test";
            expectAgreement(r, name);
            expectBackgroundOrObjectColours(r.gpu, s, g, name);
        }
}

// ---------------------------------------------------------------------------
// Triangles outside the view volume draw nothing.

TEST(Robust, TrianglesFarOutsideTheViewDrawNothing) {
    const MeshPart outside = triangles({
        {1000, 0, 0}, {1001, 0, 0}, {1000, 1, 0},            // far to the right
        {-1, 1e6f, 0}, {1, 1e6f, 0}, {0, 1e6f + 1, 0},       // far above
        {-1, -1, 10}, {1, -1, 10}, {0, 1, 10},               // wholly behind the eye (z = 3)
        {-50, -50, -200}, {50, -50, -200}, {0, 50, -200},    // beyond the far plane (100)
        {1e20f, 1e20f, 0}, {2e20f, 1e20f, 0}, {1e20f, 2e20f, 0}, // huge, off to the side
        {-1, -1, 3}, {1, -1, 3}, {0, 1, 3},                  // in the eye's plane (w = 0)
        {-1e30f, 5, 0}, {1e30f, 5, 0}, {0, 6, 0},             // huge, but wholly above the view
    });
    for (Shading m : {Shading::Flat, Shading::Phong})
        for (Interpolation i : kModes) {
            const std::string name = std::string("outside_") + toString(m) + "_" + modeName(i);
            Scene s = sceneFor(m, i);
            const Geometry g = buildGeometry(s, std::vector<Mesh>{meshOf(outside)});
            const Rendered r = renderBoth(s, g, name);
            EXPECT_EQ(countNonBackground(r.gpu, s.background), 0u) << name;
            EXPECT_EQ(countNonBackground(r.ref, s.background), 0u) << name;
        }
}

// A triangle with a vertex behind the eye renders its visible part.
TEST(Robust, VertexBehindTheEyeRendersTheVisiblePart) {
    const MeshPart behind = triangles({
        {-1.5f, -1.0f, 0}, {1.5f, -1.0f, 0}, {0.2f, 0.4f, 6.0f}, // the eye is at z = 3
        {-0.8f, 0.3f, -1.0f}, {-0.3f, 1.2f, 5.0f}, {0.9f, 0.6f, -2.0f},
    });
    for (Shading m : kModels)
        for (Interpolation i : kModes) {
            const std::string name = std::string("behind_") + toString(m) + "_" + modeName(i);
            Scene s = sceneFor(m, i, 128, 96);
            const Geometry g = buildGeometry(s, std::vector<Mesh>{meshOf(behind)});
            const Rendered r = renderBoth(s, g, name);
            ASSERT_GT(countNonBackground(r.ref, s.background), 1000u) << "not a valuable test";
            expectAgreement(r, name);
        }
}

// A ground plane: one quad from x, z = -1000 to 1000 under an eye 1 above it,
// looking at the horizon. It runs off the image's sides, past the far plane,
// and behind the camera. Also tessellated into 40 x 40 quads.
MeshPart groundPlane(int cells) {
    MeshPart p;
    const float extent = 1000.0f;
    for (int j = 0; j <= cells; ++j)
        for (int i = 0; i <= cells; ++i)
            p.positions.push_back({-extent + 2 * extent * float(i) / cells, 0.0f,
                                   -extent + 2 * extent * float(j) / cells});
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i) {
            const auto a = std::uint32_t(j * (cells + 1) + i), b = a + 1, c = a + std::uint32_t(cells + 1),
                       d = c + 1;
            p.triangles.push_back({a, c, b}); // counter-clockwise seen from above
            p.triangles.push_back({b, c, d});
        }
    return p;
}

TEST(Robust, GroundPlaneOffTheImageAndBehindTheCamera) {
    for (int cells : {1, 40})
        for (Shading m : kModels)
            for (Interpolation i : kModes) {
                const std::string name = "ground" + std::to_string(cells) + "_" + toString(m) + "_" + modeName(i);
                Scene s = sceneFor(m, i, 128, 96, {0.0f, 1.0f, 0.0f}, {0.0f, 0.8f, -5.0f});
                s.cull = Cull::Back;
                s.lights[0].position = {1.0f, 3.0f, -4.0f};
                const Geometry g = buildGeometry(s, std::vector<Mesh>{meshOf(groundPlane(cells))});
                const Rendered r = renderBoth(s, g, name);
                ASSERT_GT(countNonBackground(r.ref, s.background), 3000u) << "not a valuable test";
                expectAgreement(r, name);
            }
}

// ---------------------------------------------------------------------------
// Coordinates around 1e30.
//
// These once failed on the compute pipeline: length() overflows to inf once
// |v| > ~1.8e19 (its square passes FLT_MAX), so the facet normal, V and L
// collapsed to 0, and 0 * inf made the attenuation NaN. shaders/lighting.h now
// scales before normalising (safeNormalize, facetNormal) and leaves zero
// attenuation terms out; a vertex whose clip coordinates overflow float drops
// its triangle (raster.h). The comments below record what each case got.

Scene hugeScene(Shading m, Interpolation i, float k) {
    Scene s = sceneFor(m, i, 96, 72, {1.2f * k, 1.6f * k, 3.2f * k});
    s.camera.zNear = 0.1f * k;
    s.camera.zFar = 100.0f * k;
    s.objects[0].transform.scale = glm::vec3(k);
    return s;
}

void renderScaledSphere(Shading m, Interpolation i, bool pointLight) {
    const float k = 1e30f;
    const std::string name = std::string("scale1e30_") + (pointLight ? "point_" : "") + toString(m) + "_" +
                             modeName(i);
    Scene s = hugeScene(m, i, k);
    if (pointLight) {
        s.lights.resize(1);
        s.lights[0].position *= k; // attenuation [1, 0, 0]: f = 1 at any distance
    } else {
        s.lights.erase(s.lights.begin()); // the directional light only
    }
    const Geometry g = buildGeometry(s, std::vector<Mesh>{meshOf(makeSphere(1.0f, 12, 24))});
    const Rendered r = renderBoth(s, g, name);
    ASSERT_GT(countNonBackground(r.ref, s.background), 500u) << "not a valuable test";
    expectAgreement(r, name);
    expectBackgroundOrObjectColours(r.gpu, s, g, name);
}

// A sphere of radius 1e30 seen from 4e30 away (near and far scaled alike) is
// the unit sphere seen from 4: coverage and depth at 1e30 agree.
TEST(Robust, ObjectScaledTo1e30FromFarAway) {
    for (Interpolation i : kModes)
        renderScaledSphere(Shading::Constant, i, false);
}

// Was: the lit models at that scale. Expected: agreement with the
// reference. Got (directional light only, 96x72): flat is ambient only on
// every pixel (1760 pixels differ, e.g. (52, 26) compute (58, 36, 36) vs
// reference (158, 111, 111): the facet normal overflows to 0); Gouraud and
// Phong miss the specular highlight (146 / 105 pixels differ by up to 52
// levels, e.g. (52, 33) (152, 103, 103) vs (188, 155, 155): V = 0).
TEST(Robust, ObjectScaledTo1e30FromFarAwayLit) {
    for (Shading m : {Shading::Flat, Shading::Gouraud, Shading::Phong})
        for (Interpolation i : kModes)
            renderScaledSphere(m, i, false);
}

// Was: the same lit by a point light at 1e30 scale (light - P is ~1e30
// long). Expected: agreement. Got: ambient only in flat, Gouraud and Phong
// (about 1700 of 6912 pixels differ, e.g. (48, 25) compute (58, 36, 36) vs
// reference (255, 218, 218)): L = 0.
TEST(Robust, ObjectScaledTo1e30LitByAPointLight) {
    for (Shading m : {Shading::Flat, Shading::Gouraud, Shading::Phong})
        for (Interpolation i : kModes)
            renderScaledSphere(m, i, true);
}

// One vertex far away: straight up at 1e30 (the visible part is a strip up to
// the image's top), or down the view axis, past the far plane (a wedge that
// the far plane cuts). Directional light: the lighting is defined everywhere.
void renderFarVertex(const char* label, glm::vec3 far, Shading m, Interpolation i, bool exact) {
    const MeshPart part = triangles({{-1.0f, -1.0f, 0}, {1.0f, -1.0f, 0}, far});
    const std::string name = std::string("vertex_") + label + "_" + toString(m) + "_" + modeName(i);
    Scene s = sceneFor(m, i);
    s.lights.erase(s.lights.begin());
    const Geometry g = buildGeometry(s, std::vector<Mesh>{meshOf(part)});
    const Rendered r = renderBoth(s, g, name);
    const std::size_t ref = countNonBackground(r.ref, s.background), gpu = countNonBackground(r.gpu, s.background);
    ASSERT_GT(ref, 300u) << "not a valuable test";
    expectBackgroundOrObjectColours(r.gpu, s, g, name);
    if (exact) {
        expectAgreement(r, name);
    } else {
        // The reference's depth (double, 2D homogeneous barycentrics) loses
        // precision near the far plane once a vertex is >= 1e20 away: it drops
        // a 40-pixel band at the horizon that it draws for the same wedge with
        // the vertex at 1e10 and that the compute pipeline draws. Not a
        // meaningful reference there: the coverage must agree within that band.
        EXPECT_NEAR(double(gpu), double(ref), 60.0) << name;
    }
}

TEST(Robust, OneVertexAt1e30) {
    for (Shading m : {Shading::Constant, Shading::Gouraud, Shading::Phong})
        for (Interpolation i : kModes) {
            renderFarVertex("up1e30", {0.3f, 1e30f, 0.0f}, m, i, true);
            renderFarVertex("away1e30", {0.4f, 0.2f, -1e30f}, m, i, false);
        }
    for (Shading m : kModels)
        for (Interpolation i : kModes)
            renderFarVertex("away1e10", {0.4f, 0.2f, -1e10f}, m, i, true);
}

// Was: flat shading of those triangles. Expected: agreement (the facet
// normal of a finite triangle is defined). Got: ambient only, e.g. "up1e30"
// 3770 of 6912 pixels differ, (19, 0) compute (58, 36, 36) vs reference
// (125, 83, 83): cross(p1 - p0, p2 - p0) is ~1e30 long and normalises to 0.
TEST(Robust, OneVertexAt1e30Flat) {
    for (Interpolation i : kModes) {
        renderFarVertex("up1e30", {0.3f, 1e30f, 0.0f}, Shading::Flat, i, true);
        renderFarVertex("away1e30", {0.4f, 0.2f, -1e30f}, Shading::Flat, i, false);
    }
}

// Vertices near FLT_MAX: clip coordinates overflow a float (the reference, in
// double, still draws them), so only finiteness and the colour range are
// asserted, under the point light and the directional light.
void renderNearFloatMax(Shading m, Interpolation i) {
    const MeshPart huge = triangles({
        {-1.0f, -1.0f, 0}, {1.0f, -1.0f, 0}, {0.0f, 3e38f, 0},
        {-3e38f, 0.5f, -1}, {3e38f, 0.5f, -1}, {0.0f, 0.7f, -1},
        {-1.0f, 0.0f, -3e38f}, {1.0f, 0.0f, -3e38f}, {0.0f, -0.5f, 1.0f},
    });
    const std::string name = std::string("floatmax_") + toString(m) + "_" + modeName(i);
    Scene s = sceneFor(m, i);
    const Geometry g = buildGeometry(s, std::vector<Mesh>{meshOf(huge)});
    const Image gpu = renderGpu(s, g);
    dumpImage(gpu, name + "_compute");
    EXPECT_EQ(firstNonFinite(gpu), "") << name;
    expectBackgroundOrObjectColours(gpu, s, g, name);
}

TEST(Robust, VerticesNearFloatMaxStayFinite) {
    for (Shading m : {Shading::Constant, Shading::Flat, Shading::Phong})
        for (Interpolation i : kModes)
            renderNearFloatMax(m, i);
}

// Was: Gouraud. Expected: finite pixels. Got: NaN on the 798 pixels the
// triangle with a vertex at y = 3e38 covers (from (0, 0) on): at that vertex
// d = length(light - P) = inf and the attenuation 1 / (c + l d + q d^2) with
// l = q = 0 is 1 / NaN; the NaN intensity is interpolated over the triangle.
TEST(Robust, VerticesNearFloatMaxStayFiniteGouraud) {
    for (Interpolation i : kModes)
        renderNearFloatMax(Shading::Gouraud, i);
}

} // namespace
} // namespace vkshade::test
