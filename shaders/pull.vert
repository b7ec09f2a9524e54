#version 460
#extension GL_GOOGLE_include_directive : require
// Vertex stage of the raster backend's pulled draws (draw.h's kPulled): not
// indexed, no vertex attributes; corner gl_VertexIndex % 3 of triangle
// gl_VertexIndex / 3 is fetched through the batch's triangle list.
#include "draw_vertex.h"

void main() {
    uint t = uint(gl_VertexIndex) / 3u;
    uint v = triangles[t][uint(gl_VertexIndex) % 3u];
    emitVertex(positions[v].xyz, normals[v].xyz, t, uint(gl_VertexIndex) % 3u);
}
