// The lecture's edge and scanline formulas (shaders/interpolation.h, the code
// the shade pass runs) against hand-computed values.
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "interpolation.h"

using namespace vkshade::gpu;

namespace {

Varying value(float a) { return Varying{vec3(a), vec3(2.0f * a), 1.0f}; }

TEST(Interpolation, EdgeFractionIsWhereTheScanlineMeetsTheEdge) {
    EXPECT_FLOAT_EQ(edgeFraction(10.0f, 20.0f, 15.0f), 0.5f);
    EXPECT_FLOAT_EQ(edgeFraction(10.0f, 20.0f, 12.5f), 0.25f);
    EXPECT_FLOAT_EQ(edgeFraction(20.0f, 10.0f, 12.5f), 0.75f); // edges run either way
    EXPECT_FLOAT_EQ(edgeFraction(10.0f, 20.0f, 10.0f), 0.0f);
    EXPECT_FLOAT_EQ(edgeFraction(10.0f, 20.0f, 20.0f), 1.0f);
}

TEST(Interpolation, I4AlongAnEdge) {
    // I1 = 0.2 at y1 = 10, I2 = 0.8 at y2 = 20; scanline ys = 12.5:
    // I4 = I1 + (I2 - I1) (ys - y1) / (y2 - y1) = 0.2 + 0.6 * 0.25 = 0.35.
    Varying i4 = edgeInterpolate(value(0.2f), value(0.8f), edgeFraction(10.0f, 20.0f, 12.5f));
    EXPECT_FLOAT_EQ(i4.a.x, 0.35f);
    EXPECT_FLOAT_EQ(i4.b.y, 0.7f);
}

TEST(Interpolation, IpAlongAScanline) {
    // I4 = 0.35 at x4 = 2, I5 = 0.75 at x5 = 10, xp = 4:
    // Ip = I4 + (I5 - I4) (xp - x4) / (x5 - x4) = 0.35 + 0.4 * 0.25 = 0.45.
    Varying ip = scanlineInterpolate(value(0.35f), 2.0f, value(0.75f), 10.0f, 4.0f);
    EXPECT_FLOAT_EQ(ip.a.z, 0.45f);
    // The ends of the span reproduce I4 and I5.
    EXPECT_FLOAT_EQ(scanlineInterpolate(value(0.35f), 2.0f, value(0.75f), 10.0f, 2.0f).a.x, 0.35f);
    EXPECT_FLOAT_EQ(scanlineInterpolate(value(0.35f), 2.0f, value(0.75f), 10.0f, 10.0f).a.x, 0.75f);
    // A span of zero length gives I4.
    EXPECT_FLOAT_EQ(scanlineInterpolate(value(0.3f), 5.0f, value(0.9f), 5.0f, 5.0f).a.x, 0.3f);
}

TEST(Interpolation, LectureTriangleByHand) {
    // Triangle V1 (0, 0) I = 0, V2 (8, 8) I = 0.8, V3 (0, 8) I = 0.4 (y down).
    // Scanline y = 4 meets V1V2 at x4 = 4 with I4 = 0.4 and V1V3 at x5 = 0 with
    // I5 = 0.2; at xp = 1, Ip = I5 + (I4 - I5) (1 - 0) / (4 - 0) = 0.25.
    float t12 = edgeFraction(0.0f, 8.0f, 4.0f), t13 = edgeFraction(0.0f, 8.0f, 4.0f);
    Varying i4 = edgeInterpolate(value(0.0f), value(0.8f), t12);
    Varying i5 = edgeInterpolate(value(0.0f), value(0.4f), t13);
    EXPECT_FLOAT_EQ(i4.a.x, 0.4f);
    EXPECT_FLOAT_EQ(i5.a.x, 0.2f);
    EXPECT_FLOAT_EQ(scanlineInterpolate(i5, 0.0f, i4, 4.0f, 1.0f).a.x, 0.25f);
}

TEST(Interpolation, EdgeThenScanlineIsTheLinearFunction) {
    // For any triangle and any interior point, edge-then-scanline interpolation
    // equals the plane through the three vertex values (seeded random cases).
    std::mt19937 rng{1337};
    std::uniform_real_distribution<float> coord(0.0f, 100.0f), val(-1.0f, 1.0f), u(0.05f, 0.95f);
    for (int trial = 0; trial < 1000; ++trial) {
        vec3 x(coord(rng), coord(rng), coord(rng)), y(coord(rng), coord(rng), coord(rng)), v(val(rng), val(rng), val(rng));
        // Sort by y so the scanline crosses edges 0-2 and then 0-1 or 1-2.
        for (int i = 0; i < 3; ++i)
            for (int j = i + 1; j < 3; ++j)
                if (y[j] < y[i]) { std::swap(y[i], y[j]); std::swap(x[i], x[j]); std::swap(v[i], v[j]); }
        if (y[2] - y[0] < 1.0f) continue;
        float ys = y[0] + (y[2] - y[0]) * u(rng);
        float ta = edgeFraction(y[0], y[2], ys);
        Varying va = edgeInterpolate(value(v[0]), value(v[2]), ta);
        float xa = x[0] + (x[2] - x[0]) * ta;
        int i = ys < y[1] ? 0 : 1;
        float tb = edgeFraction(y[i], y[i + 1], ys);
        Varying vb = edgeInterpolate(value(v[i]), value(v[i + 1]), tb);
        float xb = x[i] + (x[i + 1] - x[i]) * tb;
        float xp = xa + (xb - xa) * u(rng);
        float ip = scanlineInterpolate(va, xa, vb, xb, xp).a.x;
        // The plane through (x_i, y_i, v_i), by Cramer's rule in double.
        double det = double(x[1] - x[0]) * (y[2] - y[0]) - double(x[2] - x[0]) * (y[1] - y[0]);
        if (std::abs(det) < 50.0) continue;
        double a = (double(v[1] - v[0]) * (y[2] - y[0]) - double(v[2] - v[0]) * (y[1] - y[0])) / det;
        double b = (double(x[1] - x[0]) * (v[2] - v[0]) - double(x[2] - x[0]) * (v[1] - v[0])) / det;
        double expected = v[0] + a * (xp - x[0]) + b * (ys - y[0]);
        EXPECT_NEAR(ip, expected, 2e-3) << "trial " << trial;
    }
}

TEST(Interpolation, PlanesGiveTheEdgeScanlineValues) {
    // The incremental form (planeGradientX/Y, planeValue) of the same seeded
    // triangles: at points inside each well-conditioned one, within 1e-5 of
    // the plane in double (the edge-scanline form above is allowed 2e-3);
    // thin and degenerate triangles are not well-conditioned.
    std::mt19937 rng{1337};
    std::uniform_real_distribution<float> coord(0.0f, 4000.0f), val(-1.0f, 1.0f), u(0.0f, 1.0f);
    int checked = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const vec2 p[3] = {{coord(rng), coord(rng)}, {coord(rng), coord(rng)}, {coord(rng), coord(rng)}};
        const vec3 v[3] = {vec3(val(rng), val(rng), val(rng)), vec3(val(rng), val(rng), val(rng)),
                           vec3(val(rng), val(rng), val(rng))};
        const vec2 e1 = p[1] - p[0], e2 = p[2] - p[0];
        const float det = planeDeterminant(e1, e2);
        if (!planeWellConditioned(e1, e2, det)) continue;
        const vec3 dx = planeGradientX(v[1] - v[0], v[2] - v[0], e1, e2, det);
        const vec3 dy = planeGradientY(v[1] - v[0], v[2] - v[0], e1, e2, det);
        // A point inside: barycentric weights (a, b, 1 - a - b).
        float a = u(rng), b = u(rng);
        if (a + b > 1.0f) a = 1.0f - a, b = 1.0f - b;
        const glm::dvec2 q = glm::dvec2(e1) * double(a) + glm::dvec2(e2) * double(b);
        const vec3 got = planeValue(v[0], dx, dy, vec2(q));
        for (int c = 0; c < 3; ++c) {
            const double expected = v[0][c] + a * double(v[1][c] - v[0][c]) + b * double(v[2][c] - v[0][c]);
            EXPECT_NEAR(got[c], expected, 1e-5) << "trial " << trial;
        }
        ++checked;
    }
    EXPECT_GT(checked, 1500);
    // A sliver (height 1 over 300), a triangle of three collinear corners,
    // one of two coincident corners, one of three, one beyond float range.
    for (auto [a, b, c] : {std::tuple{vec2(0, 0), vec2(300, 0), vec2(300, 1)},
                           std::tuple{vec2(0, 0), vec2(100, 50), vec2(200, 100)},
                           std::tuple{vec2(5, 5), vec2(5, 5), vec2(9, 1)},
                           std::tuple{vec2(7, 3), vec2(7, 3), vec2(7, 3)},
                           std::tuple{vec2(0, 0), vec2(3e38f, 0), vec2(0, 3e38f)}}) {
        const float det = planeDeterminant(b - a, c - a);
        EXPECT_FALSE(planeWellConditioned(b - a, c - a, det)) << a.x << "," << a.y << " " << b.x << " " << c.x;
    }
    // A right triangle of 1/200 aspect ratio still is.
    EXPECT_TRUE(planeWellConditioned(vec2(200, 0), vec2(0, 1), planeDeterminant(vec2(200, 0), vec2(0, 1))));
}

} // namespace
