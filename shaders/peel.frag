#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_int64 : require
// Peel draw of the raster backend's transparency: a transparent triangle's
// fragment that passed the depth test against the opaque depth (strictly in
// front; tested before this shader runs) takes part in its pixel's minimum
// key when it lies behind the last layer. No colour is written.
#define VKSHADE_PEEL_DRAW
#include "draw.h"

layout(early_fragment_tests) in;
// The vertex stage's outputs, unused here but declared so that the interfaces match.
layout(location = 0) in vec4 inA;
layout(location = 1) in vec3 inB;
layout(location = 2) flat in vec3 inFlat;
layout(location = 3) flat in uint inTriangle;

void main() {
    uint index = pixelIndex(gl_FragCoord);
    uint64_t key = fragmentKey(gl_FragCoord.z, draw.triangle.x + inTriangle);
    if ((draw.triangle.y & kFirstLayer) == 0u && key <= prevKeys[index]) return;
    if (key < layerKeys[index]) atomicMin(layerKeys[index], key);
}
