// What the raster backend's vertex and fragment shaders share: the read-only
// part of the descriptor set (bindings in config.h; the graphics stages write
// no buffer) and the varyings between them.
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

layout(set = 0, binding = kBindingFrame, std140) uniform Frame { FrameGpu frame; };
layout(set = 0, binding = kBindingPositions, std430) readonly buffer Positions { vec4 positions[]; };
layout(set = 0, binding = kBindingNormals, std430) readonly buffer Normals { vec4 normals[]; };
layout(set = 0, binding = kBindingTriangles, std430) readonly buffer Triangles { uvec4 triangles[]; };
layout(set = 0, binding = kBindingItems, std430) readonly buffer Items { ItemGpu items[]; };
layout(set = 0, binding = kBindingLights, std430) readonly buffer Lights { LightGpu lights[]; };
layout(set = 0, binding = kBindingFaceColor, std430) readonly buffer FaceColors { vec4 faceColor[]; };

// Location 0: xyz the Gouraud intensity or the Phong normal, w = 1
// (perspective) or xyz times w and w = clip w (screen).
// Location 1: xyz the Phong position, times w in screen mode.
// Location 2: triangle and draw item.

#endif
