// Hand-checkable tests of the CPU reference itself (coverage, fill rule, depth, clipping,
// culling, shading, interpolation), of the sRGB encoder, image files and the comparison.
// Scenes and geometry are built in code; most triangles are placed by window position.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include <glm/glm.hpp>

#include "compare.h"
#include "error.h"
#include "geometry.h"
#include "image.h"
#include "reference.h"
#include "scene.h"

using namespace vkshade;

namespace {

const glm::vec3 kRed{1, 0, 0}, kGreen{0, 1, 0}, kWhite{1, 1, 1};

// A width x height scene, camera on +z looking at the origin, black background.
Scene makeScene(int width, int height) {
    Scene scene;
    scene.width = width;
    scene.height = height;
    scene.camera.eye = {0, 0, 3};
    scene.camera.target = {0, 0, 0};
    return scene;
}

// The world point that projects to window position (x, y) (pixels, y down) at NDC depth z.
glm::vec3 atWindow(const Scene& scene, double x, double y, double z = 0.5) {
    glm::dmat4 viewProjection = glm::dmat4(projectionMatrix(scene.camera, scene.width, scene.height)) *
                                glm::dmat4(viewMatrix(scene.camera));
    glm::dvec4 ndc(2.0 * x / scene.width - 1.0, 2.0 * y / scene.height - 1.0, z, 1.0);
    glm::dvec4 world = glm::inverse(viewProjection) * ndc;
    return glm::vec3(glm::dvec3(world) / world.w);
}

// Appends triangle (a, b, c) as a draw item of its own; vertex normals are the facet normal.
void addTriangle(Geometry& g, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 kd,
                 Shading shading = Shading::Constant) {
    auto first = std::uint32_t(g.positions.size());
    glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    g.positions.insert(g.positions.end(), {a, b, c});
    g.normals.insert(g.normals.end(), {n, n, n});
    DrawItem item;
    item.material.kd = kd;
    item.shading = shading;
    item.firstTriangle = std::uint32_t(g.triangles.size());
    item.triangleCount = 1;
    g.triangles.push_back({first, first + 1, first + 2, std::uint32_t(g.items.size())});
    g.items.push_back(item);
}

// A triangle given by its window positions, at NDC depth z.
void addWindowTriangle(Geometry& g, const Scene& s, glm::dvec2 a, glm::dvec2 b, glm::dvec2 c,
                       glm::vec3 kd = kWhite, double z = 0.5) {
    addTriangle(g, atWindow(s, a.x, a.y, z), atWindow(s, b.x, b.y, z), atWindow(s, c.x, c.y, z), kd);
}

// The image as rows of '#' (not background) and '.' (background), row 0 first.
std::string mask(const Image& image, glm::vec3 background = glm::vec3(0)) {
    std::string text;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x)
            text += glm::vec3(image.at(x, y)) == background ? '.' : '#';
        text += '\n';
    }
    return text;
}

} // namespace

// ---------------------------------------------------------------------------
// Coverage and the top-left rule

TEST(ReferenceCoverage, TriangleCoversTheHandCountedPixels) {
    // Centres (x + 0.5, y + 0.5) inside x > 1, y > 1, x + y < 8: x, y >= 1 and x + y <= 6.
    // The centres with x + y = 7 lie exactly on the hypotenuse, a right edge: not covered.
    const std::string expected = "........\n"
                                 ".#####..\n"
                                 ".####...\n"
                                 ".###....\n"
                                 ".##.....\n"
                                 ".#......\n"
                                 "........\n"
                                 "........\n";
    Scene scene = makeScene(8, 8);
    for (bool reversed : {false, true}) { // either winding, cull none
        Geometry g;
        if (reversed)
            addWindowTriangle(g, scene, {1, 1}, {1, 7}, {7, 1});
        else
            addWindowTriangle(g, scene, {1, 1}, {7, 1}, {1, 7});
        EXPECT_EQ(mask(renderReference(scene, g)), expected) << "reversed " << reversed;
    }
}

TEST(ReferenceCoverage, CentresOnTopAndLeftEdgesAreCoveredOnBottomAndRightAreNot) {
    Scene scene = makeScene(8, 8);
    // Upper-left half of the square [2.5, 6.5]^2: its top edge y = 2.5 and left edge x = 2.5
    // pass through the centres of row 2 and column 2, which are covered; its hypotenuse
    // x + y = 9 is a right edge here, so (3, 5), (4, 4), (5, 3) are not.
    Geometry upper;
    addWindowTriangle(upper, scene, {2.5, 2.5}, {6.5, 2.5}, {2.5, 6.5});
    EXPECT_EQ(mask(renderReference(scene, upper)), "........\n"
                                                   "........\n"
                                                   "..####..\n"
                                                   "..###...\n"
                                                   "..##....\n"
                                                   "..#.....\n"
                                                   "........\n"
                                                   "........\n");
    // Lower-right half: its right edge x = 6.5 (column 6) and bottom edge y = 6.5 (row 6)
    // are not covered; the hypotenuse is a left edge here and is.
    Geometry lower;
    addWindowTriangle(lower, scene, {6.5, 2.5}, {6.5, 6.5}, {2.5, 6.5});
    EXPECT_EQ(mask(renderReference(scene, lower)), "........\n"
                                                   "........\n"
                                                   "........\n"
                                                   ".....#..\n"
                                                   "....##..\n"
                                                   "...###..\n"
                                                   "........\n"
                                                   "........\n");
}

TEST(ReferenceCoverage, TrianglesSharingAnEdgeCoverTheirUnionExactlyOnce) {
    // The square split along its diagonal: the halves above, 10 + 6 = 16 pixels.
    Scene scene = makeScene(8, 8);
    Geometry both;
    addWindowTriangle(both, scene, {2.5, 2.5}, {6.5, 2.5}, {2.5, 6.5}, kRed);
    addWindowTriangle(both, scene, {6.5, 2.5}, {6.5, 6.5}, {2.5, 6.5}, kGreen);
    EXPECT_EQ(mask(renderReference(scene, both)), "........\n"
                                                  "........\n"
                                                  "..####..\n"
                                                  "..####..\n"
                                                  "..####..\n"
                                                  "..####..\n"
                                                  "........\n"
                                                  "........\n");

    // Seeded random triangles with vertices on pixel centres, each split at a point of its
    // edge bc: the two halves are disjoint and together cover what the whole one covers.
    std::mt19937 rng{1337};
    std::uniform_int_distribution<int> coordinate(-4, 35);
    scene = makeScene(32, 32);
    std::size_t sharedEdgeCentres = 0;
    for (int trial = 0; trial < 200; ++trial) {
        auto centre = [&] { return glm::dvec2(coordinate(rng) + 0.5, coordinate(rng) + 0.5); };
        glm::dvec2 a = centre(), b = centre(), c = centre();
        glm::dvec2 d = (b + c) / 2.0; // on the 1/4-pixel grid, exactly on bc
        Geometry whole, first, second;
        addWindowTriangle(whole, scene, a, b, c);
        addWindowTriangle(first, scene, a, b, d);
        addWindowTriangle(second, scene, a, d, c);
        std::string w = mask(renderReference(scene, whole));
        std::string m1 = mask(renderReference(scene, first));
        std::string m2 = mask(renderReference(scene, second));
        std::string united = m1;
        for (std::size_t i = 0; i < united.size(); ++i) {
            ASSERT_FALSE(m1[i] == '#' && m2[i] == '#') << "trial " << trial << ": pixel " << i << " twice";
            if (m2[i] == '#') united[i] = '#';
        }
        ASSERT_EQ(united, w) << "trial " << trial;
        // Count the pixel centres that lie exactly on the shared edge a-d, to know the rule was hit.
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                glm::dvec2 p(x + 0.5, y + 0.5), e = d - a;
                double t = glm::dot(p - a, e) / glm::dot(e, e);
                if (e.x * (p.y - a.y) - e.y * (p.x - a.x) == 0.0 && t > 0.0 && t < 1.0) ++sharedEdgeCentres;
            }
    }
    EXPECT_GT(sharedEdgeCentres, 50u) << "the shared edges hardly meet pixel centres: not a valuable test";
}

TEST(ReferenceCoverage, DegenerateTriangleCoversNothing) {
    Scene scene = makeScene(8, 8);
    Geometry g;
    addWindowTriangle(g, scene, {0.5, 0.5}, {4.5, 4.5}, {7.5, 7.5}); // collinear, through centres
    // The facet normal is undefined.
    g.normals.assign(g.positions.size(), glm::vec3(0));
    EXPECT_EQ(countNonBackground(renderReference(scene, g), scene.background), 0u);
}

// ---------------------------------------------------------------------------
// Depth

TEST(ReferenceDepth, OnEqualDepthTheFirstTriangleWins) {
    Scene scene = makeScene(8, 8);
    glm::vec3 a = atWindow(scene, 1, 1), b = atWindow(scene, 7, 1), c = atWindow(scene, 1, 7);
    Geometry redFirst, greenFirst; // the same coordinates twice: exactly equal depths
    addTriangle(redFirst, a, b, c, kRed);
    addTriangle(redFirst, a, b, c, kGreen);
    addTriangle(greenFirst, a, b, c, kGreen);
    addTriangle(greenFirst, a, b, c, kRed);
    Image red = renderReference(scene, redFirst), green = renderReference(scene, greenFirst);
    ASSERT_EQ(countNonBackground(red, scene.background), 15u);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            if (glm::vec3(red.at(x, y)) == scene.background) continue;
            EXPECT_EQ(glm::vec3(red.at(x, y)), kRed) << x << ", " << y;
            EXPECT_EQ(glm::vec3(green.at(x, y)), kGreen) << x << ", " << y;
        }
}

TEST(ReferenceDepth, TheNearerTriangleWinsWhateverTheOrder) {
    Scene scene = makeScene(8, 8);
    for (bool nearFirst : {false, true}) {
        Geometry g;
        if (nearFirst) addWindowTriangle(g, scene, {0, 0}, {8, 0}, {0, 8}, kGreen, 0.3);
        addWindowTriangle(g, scene, {0, 0}, {8, 0}, {0, 8}, kRed, 0.6);
        if (!nearFirst) addWindowTriangle(g, scene, {0, 0}, {8, 0}, {0, 8}, kGreen, 0.3);
        Image image = renderReference(scene, g);
        EXPECT_EQ(glm::vec3(image.at(1, 1)), kGreen) << "near first " << nearFirst;
        EXPECT_EQ(glm::vec3(image.at(6, 6)), scene.background);
    }
}

// ---------------------------------------------------------------------------
// Clipping against the near and far planes

// Eye at the origin looking down -z with a 90 degree field of view: a point of the floor
// y = -1 at distance d shows at NDC y = 1/d, below the horizon (window row 8 of 16).
Scene floorScene() {
    Scene scene = makeScene(16, 16);
    scene.camera.eye = {0, 0, 0};
    scene.camera.target = {0, 0, -1};
    scene.camera.fovY = 90.0f;
    scene.camera.zNear = 0.1f;
    scene.camera.zFar = 100.0f;
    return scene;
}

TEST(ReferenceClipping, TriangleCrossingTheNearPlaneRendersItsVisiblePart) {
    // A huge floor triangle, two vertices far behind the eye (w < 0) and one beyond the far
    // plane: every pixel below the horizon sees it (row 8 at distance 16, row 15 at 1.07).
    Scene scene = floorScene();
    Geometry g;
    addTriangle(g, {-1000, -1, 1000}, {1000, -1, 1000}, {0, -1, -1000}, kWhite);
    std::string expected;
    for (int y = 0; y < 16; ++y)
        expected += std::string(16, y < 8 ? '.' : '#') + "\n";
    EXPECT_EQ(mask(renderReference(scene, g)), expected);
}

TEST(ReferenceClipping, TriangleBehindTheEyeOrBeyondTheFarPlaneRendersNothing) {
    Scene scene = floorScene();
    Geometry behind, beyond;
    addTriangle(behind, {-1, -1, 1}, {1, -1, 1}, {0, 1, 1}, kWhite);               // z_eye = +1
    addTriangle(beyond, {-50, -50, -200}, {50, -50, -200}, {0, 50, -200}, kWhite); // past far = 100
    EXPECT_EQ(countNonBackground(renderReference(scene, behind), scene.background), 0u);
    EXPECT_EQ(countNonBackground(renderReference(scene, beyond), scene.background), 0u);
    // The same facets brought in front of the eye do show: the scene itself is valuable.
    Geometry inFront;
    addTriangle(inFront, {-1, -1, -1}, {1, -1, -1}, {0, 1, -1}, kWhite);
    EXPECT_GT(countNonBackground(renderReference(scene, inFront), scene.background), 0u);
}

TEST(ReferenceClipping, VertexExactlyOnTheNearPlane) {
    // With near 1 and far 9 the plane z_eye = -1 has clip z = 0 exactly. A lies on it and B is
    // behind the eye, so clipping meets A twice; the visible part is the triangle A, X, C with
    // X = (0, 0, -1) where BC crosses the near plane, and it renders as that triangle does.
    Scene scene = floorScene();
    scene.camera.zNear = 1.0f;
    scene.camera.zFar = 9.0f;
    const glm::vec3 a{-1, -1, -1}, b{1, -1, 3}, c{-1, 1, -5}, x{0, 0, -1};
    Geometry clippedHere, clippedByHand;
    addTriangle(clippedHere, a, b, c, kWhite);
    addTriangle(clippedByHand, a, x, c, kWhite);
    std::string expected = mask(renderReference(scene, clippedByHand));
    EXPECT_GT(std::count(expected.begin(), expected.end(), '#'), 5) << "not a valuable test";
    EXPECT_EQ(mask(renderReference(scene, clippedHere)), expected);
}

// ---------------------------------------------------------------------------
// Culling

TEST(ReferenceCulling, BackFaceCullingDropsTheTriangleSeenClockwise) {
    Scene scene = makeScene(16, 16); // eye on +z
    Geometry ccw, cw;
    addTriangle(ccw, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, kWhite); // counter-clockwise from +z
    addTriangle(cw, {-1, -1, 0}, {0, 1, 0}, {1, -1, 0}, kWhite);  // clockwise from +z
    scene.cull = Cull::None;
    std::size_t drawn = countNonBackground(renderReference(scene, ccw), scene.background);
    ASSERT_GT(drawn, 0u);
    EXPECT_EQ(countNonBackground(renderReference(scene, cw), scene.background), drawn);
    scene.cull = Cull::Back;
    EXPECT_EQ(countNonBackground(renderReference(scene, ccw), scene.background), drawn);
    EXPECT_EQ(countNonBackground(renderReference(scene, cw), scene.background), 0u);
}

// ---------------------------------------------------------------------------
// Shading

TEST(ReferenceShading, ConstantShadingGivesKdUnclamped) {
    Scene scene = makeScene(16, 16);
    scene.background = {0.1f, 0.2f, 0.3f};
    scene.ambient = glm::vec3(1.0f);
    scene.lights.push_back(Light{}); // ignored by constant shading
    const glm::vec3 kd{1.5f, 0.25f, 0.0f};
    Geometry g;
    addTriangle(g, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, kd);
    Image image = renderReference(scene, g);
    ASSERT_GT(countNonBackground(image, scene.background), 0u) << "not a valuable test";
    for (const glm::vec4& p : image.pixels) {
        if (glm::vec3(p) != scene.background) {
            EXPECT_EQ(glm::vec3(p), kd);
        }
        EXPECT_EQ(p.a, 1.0f);
    }
}

TEST(ReferenceShading, FlatShadingFollowsTheLightingFormulaByHand) {
    // A facet facing the eye on +z, centroid at the origin: V = N = (0, 0, 1). A light along
    // -z gives L = N, R = N, so N.L = 1 and R.V = 1: I = ka Ia + f I (kd + ks).
    Scene scene = makeScene(16, 16);
    scene.ambient = glm::vec3(0.5f);
    Geometry g;
    addTriangle(g, {-1, -1, 0}, {1, -1, 0}, {0, 2, 0}, kWhite, Shading::Flat);
    Material& m = g.items[0].material;
    m.ka = glm::vec3(0.1f), m.kd = glm::vec3(0.3f), m.ks = glm::vec3(0.2f), m.shininess = 7.0f;

    Light directional;
    directional.type = Light::Type::Directional;
    directional.direction = {0, 0, -2}; // normalised by the renderer
    scene.lights = {directional};
    EXPECT_NEAR(renderReference(scene, g).at(8, 8).g, 0.1 * 0.5 + 0.3 + 0.2, 1e-6);

    Light point; // at distance 2 on the normal: f = 1 / (1 + 0 * 2 + 1 * 4) = 0.2
    point.position = {0, 0, 2};
    point.attenuation = {1, 0, 1};
    scene.lights = {point};
    EXPECT_NEAR(renderReference(scene, g).at(8, 8).g, 0.1 * 0.5 + 0.2 * (0.3 + 0.2), 1e-6);

    point.position = {0, 0, -2}; // behind the facet: ambient only
    scene.lights = {point};
    EXPECT_NEAR(renderReference(scene, g).at(8, 8).g, 0.1 * 0.5, 1e-6);
}

TEST(ReferenceShading, InterpolationIsScreenLinearOrPerspectiveCorrect) {
    // Gouraud with I_0 = 1 at vertex 0 and I = 0 at the others (their normals are
    // perpendicular to the light), so each pixel shows vertex 0's interpolation weight.
    // The triangle is slanted in depth, so the two interpolations differ.
    Scene scene = makeScene(32, 32);
    Light light;
    light.type = Light::Type::Directional;
    light.direction = {0, 0, -1};
    scene.lights = {light};
    Geometry g;
    addTriangle(g, {-0.6f, -0.5f, 1}, {0.9f, -0.6f, -2}, {0, 0.7f, -1}, kWhite, Shading::Gouraud);
    g.items[0].material.ka = glm::vec3(0), g.items[0].material.ks = glm::vec3(0);
    g.normals = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};

    // The vertices in window coordinates, and their w.
    glm::dmat4 viewProjection =
        glm::dmat4(projectionMatrix(scene.camera, 32, 32)) * glm::dmat4(viewMatrix(scene.camera));
    glm::dvec2 v[3];
    double w[3];
    for (int i = 0; i < 3; ++i) {
        glm::dvec4 clip = viewProjection * glm::dvec4(glm::dvec3(g.positions[i]), 1.0);
        v[i] = (glm::dvec2(clip) / clip.w + 1.0) * 16.0;
        w[i] = clip.w;
    }
    auto area = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
        return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    };

    std::size_t checked = 0;
    for (Interpolation interpolation : {Interpolation::Screen, Interpolation::Perspective}) {
        scene.interpolation = interpolation;
        Image image = renderReference(scene, g);
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                if (glm::vec3(image.at(x, y)) == scene.background) continue;
                glm::dvec2 p(x + 0.5, y + 0.5);
                double total = area(v[0], v[1], v[2]);
                glm::dvec3 mu(area(p, v[1], v[2]) / total, area(v[0], p, v[2]) / total,
                              area(v[0], v[1], p) / total); // window-space barycentrics
                glm::dvec3 lambda = mu / glm::dvec3(w[0], w[1], w[2]);
                lambda /= lambda.x + lambda.y + lambda.z;
                double expected = interpolation == Interpolation::Screen ? mu.x : lambda.x;
                ASSERT_NEAR(image.at(x, y).r, expected, 1e-5) << x << ", " << y;
                ++checked;
            }
    }
    EXPECT_GT(checked, 100u) << "not a valuable test";
}

TEST(ReferenceShading, ZeroNormalStaysZero) {
    // Phong with zero vertex normals: N = normalise(0) = 0, so only the ambient term is left.
    Scene scene = makeScene(16, 16);
    scene.ambient = glm::vec3(1.0f);
    scene.lights = {Light{}};
    scene.lights[0].position = {0, 0, 5};
    Geometry g;
    addTriangle(g, {-1, -1, 0}, {1, -1, 0}, {0, 2, 0}, kWhite, Shading::Phong);
    g.normals.assign(3, glm::vec3(0));
    EXPECT_EQ(renderReference(scene, g).at(8, 8), glm::vec4(g.items[0].material.ka, 1.0f));
}

// ---------------------------------------------------------------------------
// sRGB encoding, image files, the comparison

TEST(Srgb, EncoderAtKnownPoints) {
    EXPECT_EQ(encodeSrgb8(0.0f), 0);
    EXPECT_EQ(encodeSrgb8(1.0f), 255);
    EXPECT_EQ(encodeSrgb8(0.5f), 188);      // 1.055 * 0.5^(1/2.4) - 0.055 = 0.73536 -> 187.52
    EXPECT_EQ(encodeSrgb8(0.0031308f), 10); // 12.92 * 0.0031308 = 0.04045 -> 10.31
    EXPECT_EQ(encodeSrgb8(-1.0f), 0);
    EXPECT_EQ(encodeSrgb8(2.0f), 255);
    EXPECT_EQ(encodeSrgb8(std::nanf("")), 0);
    Image image{2, 1, {glm::vec4(1, 0.5f, 0, 1), glm::vec4(0, 0, 1, 0)}};
    EXPECT_EQ(toSrgb8(image), (std::vector<std::uint8_t>{255, 188, 0, 0, 0, 255}));
}

TEST(ImageFile, WritesWholeFilesAndReportsErrors) {
    namespace fs = std::filesystem;
    fs::path dir =
        fs::temp_directory_path() / ("vkshade-test-image-" + std::to_string(std::random_device{}()));
    fs::create_directories(dir);
    Image image{4, 3, std::vector<glm::vec4>(12, glm::vec4(0.25f, 0.5f, 2.0f, 1.0f))};

    for (const char* name : {"out.png", "out.exr", "out.JPG"}) {
        writeImage(image, dir / name);
        EXPECT_TRUE(fs::is_regular_file(dir / name)) << name;
        EXPECT_GT(fs::file_size(dir / name), 0u) << name;
    }
    try {
        writeImage(image, dir / "out.xyz");
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), (dir / "out.xyz").string() + ": unsupported image format 'xyz'");
    }
    // A folder that does not exist is a bad name (checkImagePath), refused before writing.
    EXPECT_THROW(writeImage(image, dir / "missing-folder" / "out.png"), InputError);
    EXPECT_THROW(checkImagePath(dir / "missing-folder" / "out.png"), InputError);
    EXPECT_NO_THROW(checkImagePath(dir / "fine.exr"));
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir))
        ++files;
    EXPECT_EQ(files, 3u) << "a temporary file was left behind";
    fs::remove_all(dir);
}

TEST(Compare, AgreementRule) {
    // 20 x 10 = 200 pixels: 0.5 % of them is one pixel.
    Image a{20, 10, std::vector<glm::vec4>(200, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f))};
    Image b = a;
    Comparison same = compareImages(a, b);
    EXPECT_TRUE(same.agrees) << same.report;
    EXPECT_EQ(same.differing, 0u);
    EXPECT_EQ(same.pixels, 200u);

    b.at(3, 4).g = 0.6f; // one channel of one pixel off by more than 2 levels
    const int levels = encodeSrgb8(0.6f) - encodeSrgb8(0.5f);
    ASSERT_GT(levels, 2);
    Comparison one = compareImages(a, b);
    EXPECT_EQ(one.differing, 1u);
    EXPECT_EQ(one.over2, 1u);
    EXPECT_DOUBLE_EQ(one.meanAbs, levels / 600.0);
    EXPECT_TRUE(one.agrees) << one.report;
    EXPECT_NE(one.report.find("(3, 4)"), std::string::npos) << one.report;

    b.at(7, 1).r = 0.6f; // a second such pixel is over the 0.5 % limit
    Comparison two = compareImages(a, b);
    EXPECT_EQ(two.over2, 2u);
    EXPECT_FALSE(two.agrees) << two.report;
    EXPECT_NE(two.report.find("first at (7, 1)"), std::string::npos) << two.report;

    Image small{2, 2, std::vector<glm::vec4>(4)};
    EXPECT_FALSE(compareImages(a, small).agrees);
    EXPECT_EQ(countNonBackground(b, glm::vec3(0.5f)), 2u);
}
