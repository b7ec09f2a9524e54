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

#include "config.h"
#include "types.h"

layout(constant_id = 0) const uint kModel = kShadingPhong;              // kShading*
layout(constant_id = 1) const uint kInterpolation = kInterpolationScreen; // kInterpolation*
// Constant 6: the wireframe overlay (debug.h) over the model.
layout(constant_id = 6) const bool kWireframe = false;
// The triangles view, fast Phong and the wireframe need each fragment's triangle, which
// the shared vertices of an indexed draw cannot carry: those draws are not
// indexed, and pull.vert fetches each corner's vertex through the triangle
// list (flat draws are not indexed anyway). The host's pulledDraw() agrees.
const bool kPulled = (kModel == kShadingTriangles || kModel == kShadingPhongFast || kWireframe) && kModel != kShadingFlat;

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
