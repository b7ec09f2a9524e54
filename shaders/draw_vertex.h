// What the raster backend's two vertex stages share: draw.vert (vertex
// attributes, indexed and flat draws) and pull.vert (corners fetched through
// the triangle list, draw.h's kPulled). Gouraud evaluates the lighting model
// at the vertex with its normal and position; Phong passes both on, the
// normals view the normal; flat passes the facet colour of the stream;
// constant, depth and triangles only transform.
#ifndef VKSHADE_DRAW_VERTEX_H
#define VKSHADE_DRAW_VERTEX_H

#include "draw.h"
#include "lighting.h"

layout(location = 0) out vec4 outA;
layout(location = 1) out vec3 outB;
layout(location = 2) flat out vec3 outFlat;
layout(location = 3) flat out uint outTriangle;

// One corner: its world position, its normal (or flat's facet colour), the
// index of its triangle in the batch and which corner of it (fast Phong
// interpolates the weights: corner k carries the k-th basis vector).
void emitVertex(vec3 position, vec3 second, uint triangle, uint corner) {
    vec4 clip = frame.viewProj * vec4(position, 1.0);
    outTriangle = triangle;
    if (kModel == kShadingFlat) {
        outFlat = second;
    } else if (kModel == kShadingGouraud || kModel == kShadingPhong || kModel == kShadingNormals ||
               kModel == kShadingPhongFast) {
        vec3 a = kModel == kShadingGouraud ? lightingModel(position, second, draw.item) : second;
        if (kModel == kShadingPhongFast) a = vec3(corner == 0u, corner == 1u, corner == 2u);
        vec3 b = kModel == kShadingPhong ? position : vec3(0.0);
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

#endif
