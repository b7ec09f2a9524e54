// What the raster backend's vertex and fragment shaders share: the uniform
// part of the descriptor set (bindings in config.h), the draw's material in
// push constants, the pipeline's specialization, and the varyings.
//
// One pipeline per shading model, interpolation mode, light source, lighting
// features and wireframe (specialization constants 0, 1, 4, 5 and 6), so that
// a draw carries only its model's code: lavapipe pays for every instruction a
// shader contains, run or not.
//
// Interpolation: `perspective` is Vulkan's default perspective-correct
// interpolation of V. `screen` (linear in window coordinates) does not use
// `noperspective`, which Mesa 22.3 gets wrong on triangles clipped by two
// planes; instead the vertex outputs (V w, w) and the fragment divides:
// perspective-correct interpolation of V_i w_i and w_i gives
//     sum(b_i V_i w_i / w_i) / sum(b_i / w_i)  and  1 / sum(b_i / w_i)
// for window-space barycentrics b_i, whose quotient is sum(b_i V_i), the
// screen-linear value -- also over the vertices that clipping creates.
#ifndef VKSHADE_DRAW_H
#define VKSHADE_DRAW_H

#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

#include "config.h"
#include "types.h"

layout(constant_id = 0) const uint kModel = kShadingPhong;              // kShading*
layout(constant_id = 1) const uint kInterpolation = kInterpolationScreen; // kInterpolation*
// Constant 6: the wireframe overlay (debug.h) over the model.
layout(constant_id = 6) const bool kWireframe = false;
// Constant 7: transparency's depth peeling (docs/scene-format.md): an opaque
// draw, a peel draw (peel.frag: the layer's nearest fragment per pixel), or
// a layer draw (the fragment the peel found, blended into the accumulation).
const uint kOpaqueDraw = 0u, kPeelDraw = 1u, kLayerDraw = 2u;
layout(constant_id = 7) const uint kLayerPass = kOpaqueDraw;
// The triangles view, fast Phong and the wireframe need each fragment's triangle, which
// the shared vertices of an indexed draw cannot carry: those draws are not
// indexed, and pull.vert fetches each corner's vertex through the triangle
// list (flat draws are not indexed anyway). The host's pulledDraw() agrees.
const bool kPulled = (kModel == kShadingTriangles || kModel == kShadingPhongFast || kWireframe || kLayerPass != kOpaqueDraw) &&
                     kModel != kShadingFlat;

layout(set = 0, binding = kBindingFrame, std140) uniform Frame { FrameGpu frame; };
#include "lights.h" // specialization constant 4
// The draw item's material and model, and the batch's first triangle (DrawPushGpu), one push per draw.
layout(push_constant) uniform DrawPush { DrawPushGpu draw; };
// The batch's vertices and triangles, read by pulled draws and the wireframe.
layout(set = 0, binding = kBindingPositions, std430) readonly buffer Positions { vec4 positions[]; };
layout(set = 0, binding = kBindingNormals, std430) readonly buffer Normals { vec4 normals[]; };
layout(set = 0, binding = kBindingTriangles, std430) readonly buffer Triangles { uvec4 triangles[]; };
// Fast Phong's fallback bits (fastphong.comp), by global triangle index.
layout(set = 0, binding = kBindingFastPhong, std430) readonly buffer FastPhong {
    FastPhongCounts counts;
    uint exact[];
} fastPhong;
// Transparency: this layer's visibility key per pixel (peel draws take the
// minimum, layer draws read it) and the last layer's. Only peel.frag writes
// (defining VKSHADE_PEEL_DRAW): every other stage declares no writable buffer,
// so the other draws need neither fragmentStoresAndAtomics nor
// vertexPipelineStoresAndAtomics.
#ifdef VKSHADE_PEEL_DRAW
layout(set = 0, binding = kBindingLayerKeys, std430) buffer LayerKeys { uint64_t layerKeys[]; };
#else
layout(set = 0, binding = kBindingLayerKeys, std430) readonly buffer LayerKeys { uint64_t layerKeys[]; };
#endif
layout(set = 0, binding = kBindingPrevKeys, std430) readonly buffer PrevKeys { uint64_t prevKeys[]; };

// A fragment's visibility key, as the compute backend's (depth bits << 32 | triangle).
uint64_t fragmentKey(float depth, uint triangle) {
    return (uint64_t(floatBitsToUint(depth)) << 32) | uint64_t(triangle);
}

uint pixelIndex(vec4 fragCoord) {
    return uint(fragCoord.y) * frame.size.x + uint(fragCoord.x);
}

// Vertex inputs. Indexed draws (constant, Gouraud, Phong): location 0 the
// world position, location 1 the world normal. Flat draws are not indexed:
// the facet pass writes three corners per triangle (draw.vert's stream),
// location 0 the position and location 1 the facet's colour.
//
// Varyings. Location 0: xyz the Gouraud intensity or the Phong normal, w = 1
// (perspective) or xyz times w and w = clip w (screen). Location 1: xyz the
// Phong position, times w in screen mode. Location 2 (flat): the facet's colour,
// taken from the provoking (first) vertex, which the stream gives all three corners.
// Location 3 (flat, in pulled and flat draws): the triangle's index in the batch.
// The normals view carries the normal like Phong.

bool screenMode() { return kInterpolation == kInterpolationScreen; }

#endif
