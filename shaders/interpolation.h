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

#ifdef __cplusplus
} // namespace vkshade::gpu
#endif
#undef VKSHADE_FN

#endif
