#version 460
#extension GL_GOOGLE_include_directive : require
// Fragment stage of the raster backend: the constant colour comes with the
// draw, the flat colour and the Gouraud intensity arrive as varyings, and
// Phong evaluates the lighting model with N = normalise(interpolated normal)
// at the interpolated position. Screen mode divides out w (see draw.h).
#include "draw.h"
#include "lighting.h"

layout(location = 0) in vec4 inA;
layout(location = 1) in vec3 inB;
layout(location = 2) flat in vec3 inFlat;

layout(location = 0) out vec4 outColor;

void main() {
    vec3 color;
    if (kModel == kShadingConstant) {
        color = item.kd.xyz;
    } else if (kModel == kShadingFlat) {
        color = inFlat;
    } else {
        vec3 a = inA.xyz, b = inB;
        if (screenMode()) {
            a /= inA.w;
            b /= inA.w;
        }
        color = kModel == kShadingGouraud ? a : lightingModel(b, safeNormalize(a), item);
    }
    outColor = vec4(color, 1.0);
}
