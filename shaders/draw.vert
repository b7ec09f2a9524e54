#version 460
#extension GL_GOOGLE_include_directive : require
// Vertex stage of the raster backend. Gouraud evaluates the lighting model at
// the vertex with its normal and position; Phong passes both on; flat passes
// the facet colour of the stream; constant only transforms.
#include "draw.h"
#include "lighting.h"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inSecond; // normal, or flat's facet colour

layout(location = 0) out vec4 outA;
layout(location = 1) out vec3 outB;
layout(location = 2) flat out vec3 outFlat;

void main() {
    vec4 clip = frame.viewProj * vec4(inPosition, 1.0);
    if (kModel == kShadingFlat) {
        outFlat = inSecond;
    } else if (kModel == kShadingGouraud || kModel == kShadingPhong) {
        vec3 a = kModel == kShadingGouraud ? lightingModel(inPosition, inSecond, item) : inSecond;
        vec3 b = kModel == kShadingPhong ? inPosition : vec3(0.0);
        if (screenMode()) {
            outA = vec4(a * clip.w, clip.w);
            outB = b * clip.w;
        } else {
            outA = vec4(a, 1.0);
            outB = b;
        }
    }
    gl_Position = clip;
}
