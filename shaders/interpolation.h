// The shading lecture's interpolation formulas, written once for the GLSL
// passes and the C++ unit tests. Along an edge from vertex 1 to vertex 2 the
// scanline ys meets it at t = (ys - y1) / (y2 - y1), where
//     I4 = I1 + (I2 - I1) * t        (and x4 = x1 + (x2 - x1) * t);
// along the scanline from (x4, I4) to (x5, I5) the pixel at xp gets
//     Ip = I4 + (I5 - I4) * (xp - x4) / (x5 - x4).
// The same formulas carry normals (N4, N5, Np) and positions. For
// perspective-correct interpolation they are applied to V/w and 1/w, and the
// pixel's value is (V/w)p / (1/w)p.
#ifndef VKSHADE_INTERPOLATION_H
#define VKSHADE_INTERPOLATION_H

#ifdef __cplusplus
#include <glm/glm.hpp>
#define VKSHADE_FN inline
namespace vkshade::gpu {
using glm::abs;
using glm::max;
using glm::vec2;
using glm::vec3;
#else
#define VKSHADE_FN
#endif

// The values carried along edges and scanlines: a (Gouraud intensity or Phong
// normal), b (Phong position) and w (1/w in perspective mode, 1 in screen mode).
struct Varying {
    vec3 a;
    vec3 b;
    float w;
};

// Where scanline ys meets the edge from y1 to y2, as a fraction of the edge.
VKSHADE_FN float edgeFraction(float y1, float y2, float ys) {
    return (ys - y1) / (y2 - y1);
}

// I4 = I1 + (I2 - I1) * t, for every component.
VKSHADE_FN Varying edgeInterpolate(Varying v1, Varying v2, float t) {
    Varying r;
    r.a = v1.a + (v2.a - v1.a) * t;
    r.b = v1.b + (v2.b - v1.b) * t;
    r.w = v1.w + (v2.w - v1.w) * t;
    return r;
}

// Ip = I4 + (I5 - I4) * (xp - x4) / (x5 - x4); a zero-length span gives I4.
VKSHADE_FN Varying scanlineInterpolate(Varying v4, float x4, Varying v5, float x5, float xp) {
    float s = x5 != x4 ? (xp - x4) / (x5 - x4) : 0.0f;
    return edgeInterpolate(v4, v5, s);
}

// The incremental form of the same interpolation. Over a triangle the value
// is one linear function of the pixel position (what edge-then-scanline
// interpolation evaluates), so from corner 0 at p0 = (x0, y0)
//     V(x, y) = V0 + dV/dx (x - x0) + dV/dy (y - y0),
// dV/dx being the lecture's change per pixel along a scanline and dV/dy the
// change from one scanline to the next. With e1 = p1 - p0, e2 = p2 - p0 and
// det = e1.x e2.y - e2.x e1.y (twice the signed area):
//     dV/dx = ((V1 - V0) e2.y - (V2 - V0) e1.y) / det,
//     dV/dy = ((V2 - V0) e1.x - (V1 - V0) e2.x) / det.
// The same function, rounded differently: the bits differ from
// scanlineInterpolate's in the last places. Its rounding error grows as the
// triangle thins (the gradients divide by det), so a triangle whose det is
// small against its longest edge squared keeps the edge-scanline form
// (planeWellConditioned).
VKSHADE_FN float planeDeterminant(vec2 e1, vec2 e2) {
    return e1.x * e2.y - e2.x * e1.y;
}

// dV/dx and dV/dy from d1 = V1 - V0 and d2 = V2 - V0.
VKSHADE_FN vec3 planeGradientX(vec3 d1, vec3 d2, vec2 e1, vec2 e2, float det) {
    return (d1 * e2.y - d2 * e1.y) / det;
}
VKSHADE_FN vec3 planeGradientY(vec3 d1, vec3 d2, vec2 e1, vec2 e2, float det) {
    return (d2 * e1.x - d1 * e2.x) / det;
}
VKSHADE_FN float planeGradientX(float d1, float d2, vec2 e1, vec2 e2, float det) {
    return (d1 * e2.y - d2 * e1.y) / det;
}
VKSHADE_FN float planeGradientY(float d1, float d2, vec2 e1, vec2 e2, float det) {
    return (d2 * e1.x - d1 * e2.x) / det;
}

// V at offset q = (x, y) - p0 from the plane's corner.
VKSHADE_FN vec3 planeValue(vec3 v0, vec3 dx, vec3 dy, vec2 q) {
    return v0 + dx * q.x + dy * q.y;
}
VKSHADE_FN float planeValue(float v0, float dx, float dy, vec2 q) {
    return v0 + dx * q.x + dy * q.y;
}

// Whether a triangle is fat enough for its planes: |det| at least
// kPlaneMinSine of its longest edge squared (det = |e1| |e2| sin(angle at p0),
// so this bounds the sine of its smallest angle from below, up to a factor of
// 2), not zero, and finite.
VKSHADE_FN bool planeWellConditioned(vec2 e1, vec2 e2, float det) {
    const float kPlaneMinSine = 1.0f / 256.0f;
    vec2 e3 = e2 - e1;
    float longest = max(e1.x * e1.x + e1.y * e1.y, max(e2.x * e2.x + e2.y * e2.y, e3.x * e3.x + e3.y * e3.y));
    return abs(det) > 0.0f && abs(det) >= kPlaneMinSine * longest && abs(det) < 3.0e38f && longest < 3.0e38f;
}

#ifdef __cplusplus
} // namespace vkshade::gpu
#endif
#undef VKSHADE_FN

#endif
