#version 460
#extension GL_GOOGLE_include_directive : require
// Planes pass, one invocation per triangle of the batch, after its vertex
// pass in frames whose shade pass (and raster pass, shading lone tiles)
// evaluates planes (shading.h's kPlanes; the compute backend's usesPlanes):
// the triangle's window-space corners
// and the values they carry (shading.h's corner and cornerValue, as the
// shade pass would derive them at each pixel), turned into interpolation.h's
// incremental form, V0 and the changes per pixel along x and y, once for
// all the triangle's pixels. Where that form does not hold (a corner at or
// behind the eye, a thin triangle) the record says so, and the shade pass
// leaves the triangle's pixels to the homogeneous pass, which takes the
// corners.
#include "texels.h"

layout(local_size_x_id = 0) in;

// Specialization constant 12: the frame's interpolation mode (as shade.comp's).
layout(constant_id = 12) const uint kShadeInterpolation = kEitherInterpolation;
const bool kDeferHomogeneous = true, kPair = false, kWireframe = false, kPlanes = false;

#include "shading.h"

void main() {
    uint t = linearIndex();
    if (t >= push.count) return;
    uvec4 tri = triangleAt(t);
    uint shading = itemModel(itemAt(tri.w));
    bool perspective = perspectiveMode();
    // The planes start from the corner farthest from the eye (the largest
    // w): a corner just in front of the eye, which the clip pass cuts off,
    // has huge V/w and 1/w, which the gradients would have to cancel at
    // every pixel; the order of the corners changes nothing else.
    uvec3 v = tri.xyz;
    vec4 c0 = vertexClipAt(v.x), c1 = vertexClipAt(v.y), c2 = vertexClipAt(v.z);
    if (c1.w > c0.w && c1.w >= c2.w) {
        v = v.yzx;
        vec4 c = c0;
        c0 = c1;
        c1 = c2;
        c2 = c;
    } else if (c2.w > c0.w && c2.w > c1.w) {
        v = v.zxy;
        vec4 c = c0;
        c0 = c2;
        c2 = c1;
        c1 = c;
    }
    Corner k0 = corner(c0, cornerValue(v.x, vec3(1, 0, 0), shading), perspective);
    Corner k1 = corner(c1, cornerValue(v.y, vec3(0, 1, 0), shading), perspective);
    Corner k2 = corner(c2, cornerValue(v.z, vec3(0, 0, 1), shading), perspective);
    vec2 e1 = k1.win - k0.win, e2 = k2.win - k0.win;
    float det = planeDeterminant(e1, e2);
    bool holds = c0.w > 0.0 && c1.w > 0.0 && c2.w > 0.0 && planeWellConditioned(e1, e2, det);
    // A record that does not hold is never evaluated (plane2.w = 0 sends its
    // pixels to the homogeneous pass); det = 1 spares it a division by zero,
    // though a corner at w = 0 leaves its values infinite or NaN.
    det = holds ? det : 1.0;
    Varying d1, d2; // V1 - V0, V2 - V0
    d1.a = k1.v.a - k0.v.a;
    d2.a = k2.v.a - k0.v.a;
    d1.b = k1.v.b - k0.v.b;
    d2.b = k2.v.b - k0.v.b;
    d1.w = k1.v.w - k0.v.w;
    d2.w = k2.v.w - k0.v.w;
    uint i = kPlaneTexels * (push.base + t); // by global index: one buffer for every batch
    planes[i] = vec4(k0.win, k0.v.w, planeGradientX(d1.w, d2.w, e1, e2, det));
    planes[i + 1u] = vec4(k0.v.a, planeGradientY(d1.w, d2.w, e1, e2, det));
    planes[i + 2u] = vec4(planeGradientX(d1.a, d2.a, e1, e2, det), holds ? 1.0 : 0.0);
    planes[i + 3u] = vec4(planeGradientY(d1.a, d2.a, e1, e2, det), uintBitsToFloat(tri.w));
    if (frameMayUse(kShadingPhong)) {
        planes[i + 4u] = vec4(k0.v.b, 0.0);
        planes[i + 5u] = vec4(planeGradientX(d1.b, d2.b, e1, e2, det), 0.0);
        planes[i + 6u] = vec4(planeGradientY(d1.b, d2.b, e1, e2, det), 0.0);
    }
}
