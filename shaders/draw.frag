#version 460
#extension GL_GOOGLE_include_directive : require
// Fragment stage of the raster backend: the constant colour comes with the
// draw, the flat colour and the Gouraud intensity arrive as varyings, and
// Phong evaluates the lighting model with N = normalise(interpolated normal)
// at the interpolated position. Screen mode divides out w (see draw.h). The
// debug views (debug.h): the normal as Phong's, the depth the depth test
// compares, the triangle of a pulled draw; the wireframe reads its
// triangle's three vertices.
#include "draw.h"
#include "debug.h"
#include "lighting.h"
#include "fastphong.h"

layout(location = 0) in vec4 inA;
layout(location = 1) in vec3 inB;
layout(location = 2) flat in vec3 inFlat;
layout(location = 3) flat in uint inTriangle;

layout(location = 0) out vec4 outColor;

vec4 clipPosition(uint vertex) {
    return frame.viewProj * vec4(positions[vertex].xyz, 1.0);
}

void main() {
    // A layer draw shades the one fragment its peel draw found (the same key).
    if (kLayerPass == kLayerDraw &&
        fragmentKey(gl_FragCoord.z, draw.triangle.x + inTriangle) != layerKeys[pixelIndex(gl_FragCoord)])
        discard;
    vec3 color;
    if (kModel == kShadingConstant) {
        color = draw.item.kd.xyz;
    } else if (kModel == kShadingFlat) {
        color = inFlat;
    } else if (kModel == kShadingDepth) {
        color = depthColor(gl_FragCoord.z);
    } else if (kModel == kShadingTriangles) {
        color = triangleColor(draw.triangle.x + inTriangle);
    } else {
        vec3 a = inA.xyz, b = inB;
        if (screenMode()) {
            a /= inA.w;
            b /= inA.w;
        }
        if (kModel == kShadingGouraud) {
            color = a;
        } else if (kModel == kShadingPhong) {
            color = lightingModel(b, safeNormalize(a), draw.item);
        } else if (kModel == kShadingNormals) {
            color = normalColor(safeNormalize(a));
        } else { // fast Phong: a holds the interpolation weights
            uvec4 t = triangles[inTriangle];
            uint g = draw.triangle.x + inTriangle;
            bool exact = (fastPhong.exact[g / 32u] & (1u << (g % 32u))) != 0u;
            color = fastPhongColor(a, positions[t.x].xyz, positions[t.y].xyz, positions[t.z].xyz, normals[t.x].xyz,
                                   normals[t.y].xyz, normals[t.z].xyz, draw.item, exact);
        }
    }
    if (kWireframe) {
        uvec4 t = triangles[inTriangle];
        color = wireframeOverlay(color, clipPosition(t.x), clipPosition(t.y), clipPosition(t.z), gl_FragCoord.xy);
    }
    if (kLayerPass == kLayerDraw) { // blended front to back: C += (1 - a) (1 - kt) I, a += (1 - a) (1 - kt)
        float opacity = 1.0 - draw.item.kd.w;
        outColor = vec4(opacity * color, opacity);
        return;
    }
    outColor = vec4(color, 1.0);
}
