#version 460
#extension GL_GOOGLE_include_directive : require
// Fragment stage of the raster backend: constant and flat colours are looked
// up, the Gouraud intensity arrives interpolated, and Phong evaluates the
// lighting model with N = normalise(interpolated normal) at the interpolated
// position. Screen mode divides out w (see draw.h).
#include "draw.h"
#include "lighting.h"

layout(location = 0) in vec4 inA;
layout(location = 1) in vec3 inB;
layout(location = 2) flat in uvec2 inIds;

layout(location = 0) out vec4 outColor;

void main() {
    ItemGpu m = items[inIds.y];
    uint shading = m.info.x;
    vec3 color;
    if (shading == kShadingConstant) {
        color = m.kd.xyz;
    } else if (shading == kShadingFlat) {
        color = faceColor[inIds.x].xyz;
    } else {
        vec3 a = inA.xyz, b = inB;
        if (frame.options.x == kInterpolationScreen) {
            a /= inA.w;
            b /= inA.w;
        }
        color = shading == kShadingGouraud ? a : lightingModel(b, safeNormalize(a), m);
    }
    outColor = vec4(color, 1.0);
}
