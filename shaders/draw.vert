#version 460
#extension GL_GOOGLE_include_directive : require
// Vertex stage of the raster backend's indexed draws and flat draws, from
// vertex attributes (draw.h). A flat draw's corners are three a triangle in
// triangle order, so its triangle is gl_VertexIndex / 3.
#include "draw_vertex.h"

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inSecond; // normal, or flat's facet colour

void main() {
    emitVertex(inPosition, inSecond, kModel == kShadingFlat ? uint(gl_VertexIndex) / 3u : 0u, 0u);
}
