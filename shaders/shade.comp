#version 460
#extension GL_GOOGLE_include_directive : require
// Shade pass, one invocation per pixel: the visibility buffer names the
// winning triangle; constant and flat colours are looked up, Gouraud
// intensities and Phong normals/positions are interpolated along the two
// polygon edges the scanline crosses (I4, I5) and then along the scanline (Ip).
#include "bindings.h"
#include "lighting.h"
#include "raster.h"
#include "interpolation.h"

layout(local_size_x_id = 0, local_size_y_id = 1) in;

// The vertex values of the original triangle's corner k.
Varying cornerValue(uint vertex, uint shading) {
    Varying v;
    if (shading == kShadingGouraud) {
        v.a = vertexOut[vertex].color.xyz;
        v.b = vec3(0.0);
    } else {
        v.a = normals[vertex].xyz;
        v.b = positions[vertex].xyz;
    }
    v.w = 1.0;
    return v;
}

// Interpolated value at the pixel centre by edge-then-scanline interpolation
// over the clipped polygon. A clipped vertex takes its value from the linear
// function the mode defines: screen-linear barycentrics mu_i = lambda_i w_i / w
// (the unclipped triangle's 2D homogeneous barycentrics), or for perspective
// mode the clip-space lambda with V/w and 1/w carried instead of V.
Varying interpolatePixel(uvec4 tri, uint shading, ivec2 pixel) {
    vec4 c0 = vertexOut[tri.x].clip, c1 = vertexOut[tri.y].clip, c2 = vertexOut[tri.z].clip;
    Varying A0 = cornerValue(tri.x, shading), A1 = cornerValue(tri.y, shading), A2 = cornerValue(tri.z, shading);
    vec3 cornerW = vec3(c0.w, c1.w, c2.w);
    bool perspective = frame.options.x == kInterpolationPerspective;

    Polygon p;
    clipTriangle(c0, c1, c2, p);
    vec2 win[kMaxPolygon];
    Varying val[kMaxPolygon];
    for (int k = 0; k < p.n; ++k) {
        win[k] = vec2(snapWindow(p.clip[k])) / float(kSubpixelOne);
        vec3 l = perspective ? p.bary[k] / p.clip[k].w : p.bary[k] * cornerW / p.clip[k].w;
        val[k].a = l.x * A0.a + l.y * A1.a + l.z * A2.a;
        val[k].b = l.x * A0.b + l.y * A1.b + l.z * A2.b;
        val[k].w = perspective ? 1.0 / p.clip[k].w : 1.0;
    }

    float ys = float(pixel.y) + 0.5, xp = float(pixel.x) + 0.5;
    float x4 = 1e30, x5 = -1e30;
    Varying v4 = val[0], v5 = val[0];
    for (int k = 0; k < p.n; ++k) {
        int j = k + 1 == p.n ? 0 : k + 1;
        float y1 = win[k].y, y2 = win[j].y;
        if (y1 == y2 || ys < min(y1, y2) || ys > max(y1, y2)) continue;
        float t = edgeFraction(y1, y2, ys);
        float x = win[k].x + (win[j].x - win[k].x) * t;
        Varying v = edgeInterpolate(val[k], val[j], t);
        if (x < x4) { x4 = x; v4 = v; }
        if (x > x5) { x5 = x; v5 = v; }
    }
    if (x4 > x5) { // the scanline passes a vertex only by rounding: take the nearest vertex
        int nearest = 0;
        for (int k = 1; k < p.n; ++k)
            if (abs(win[k].y - ys) < abs(win[nearest].y - ys)) nearest = k;
        x4 = x5 = win[nearest].x;
        v4 = v5 = val[nearest];
    }
    Varying r = scanlineInterpolate(v4, x4, v5, x5, clamp(xp, x4, x5));
    if (perspective) {
        r.a /= r.w;
        r.b /= r.w;
    }
    return r;
}

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (pixel.x >= int(frame.size.x) || pixel.y >= int(frame.size.y)) return;
    uint index = uint(pixel.y) * frame.size.x + uint(pixel.x);
    uint64_t key = visibility[index];
    vec3 color = frame.background.xyz;
    if (key != ~uint64_t(0)) {
        uint t = uint(key & 0xffffffffUL);
        uvec4 tri = triangles[t];
        ItemGpu m = items[tri.w];
        uint shading = m.info.x;
        if (shading == kShadingConstant) {
            color = m.kd.xyz;
        } else if (shading == kShadingFlat) {
            color = faceColor[t].xyz;
        } else {
            Varying v = interpolatePixel(tri, shading, pixel);
            color = shading == kShadingGouraud ? v.a : lightingModel(v.b, safeNormalize(v.a), m);
        }
    }
    colorOut[index] = vec4(color, 1.0);
}
