#version 460
#extension GL_GOOGLE_include_directive : require
// Shade pass, one invocation per pixel: the visibility buffer names the
// winning triangle; constant and flat colours are looked up, Gouraud
// intensities and Phong normals/positions are interpolated along the two
// polygon edges the scanline crosses (I4, I5) and then along the scanline (Ip).
// The debug views take the same paths (debug.h): the normal as Phong's, the
// depth and the triangle from the visibility key. Fast Phong (fastphong.h)
// interpolates the weights b themselves, the corners carrying (1, 0, 0),
// (0, 1, 0) and (0, 0, 1).
#include "bindings.h"
#include "debug.h"
#include "lighting.h"
#include "fastphong.h"
#include "interpolation.h"

layout(local_size_x_id = 0, local_size_y_id = 1) in;

// Specialization constant 6: which pixels this pipeline shades (kShade*).
layout(constant_id = 6) const uint kShadeMode = kShadeEveryPixel;
// Specialization constant 7: the wireframe overlay (debug.h) over every model.
layout(constant_id = 7) const bool kWireframe = false;

// The covered-tile pass has no homogeneous interpolation code (lavapipe
// would pay for it at every pixel: Gouraud's shade pass at 1920x1080 took
// 14.3 ms with it, 12.5 without); it lists the pixels that need it
// (gHomogeneous) for the kShadeHomogeneous pass, which has it.
const bool kDeferHomogeneous = kShadeMode == kShadeCoveredTiles;
bool gHomogeneous = false;

// The vertex values of the original triangle's corner with this vertex and
// unit vector (corner k: the k-th basis vector).
Varying cornerValue(uint vertex, vec3 basis, uint shading) {
    Varying v;
    if (shading == kShadingPhongFast) {
        v.a = basis;
        v.b = vec3(0.0);
    } else if (shading == kShadingGouraud) {
        v.a = vertexOut[vertex].color.xyz;
        v.b = vec3(0.0);
    } else {
        v.a = normals[vertex].xyz;
        v.b = positions[vertex].xyz;
    }
    v.w = 1.0;
    return v;
}

// A corner of the triangle in window space with the value it carries.
struct Corner {
    vec2 win;
    Varying v;
};

// The scanline ys against the edge c1 -> c2: where it crosses, the edge value
// (I4 or I5) and x; keeps the leftmost (x4, v4) and rightmost (x5, v5) crossing.
void crossEdge(Corner c1, Corner c2, float ys, inout float x4, inout Varying v4, inout float x5, inout Varying v5) {
    float y1 = c1.win.y, y2 = c2.win.y;
    if (y1 == y2 || ys < min(y1, y2) || ys > max(y1, y2)) return;
    float t = edgeFraction(y1, y2, ys);
    float x = c1.win.x + (c2.win.x - c1.win.x) * t;
    Varying v = edgeInterpolate(c1.v, c2.v, t);
    if (x < x4) { x4 = x; v4 = v; }
    if (x > x5) { x5 = x; v5 = v; }
}

Corner corner(vec4 c, Varying a, bool perspective) {
    Corner k;
    k.win = (c.xy / c.w + 1.0) * 0.5 * frame.viewport.xy;
    k.v = a;
    if (perspective) { // carry V/w and 1/w
        k.v.a /= c.w;
        k.v.b /= c.w;
        k.v.w = 1.0 / c.w;
    }
    return k;
}

// The same values from the 2D homogeneous barycentrics of the unclipped
// triangle (the spec's definition, valid with vertices behind the eye):
// q = M^-1 (X, Y, 1) with M's columns the clip-space (x, y, w); screen-linear
// weights mu_i = w_i q_i, perspective-correct lambda_i = q_i / sum q. Each
// column is scaled by its largest component first (huge coordinates).
Varying homogeneousInterpolate(vec4 c0, vec4 c1, vec4 c2, Varying A0, Varying A1, Varying A2, ivec2 pixel,
                               bool perspective) {
    vec3 s = vec3(max(max(abs(c0.x), abs(c0.y)), abs(c0.w)), max(max(abs(c1.x), abs(c1.y)), abs(c1.w)),
                  max(max(abs(c2.x), abs(c2.y)), abs(c2.w)));
    s = max(s, vec3(1e-30));
    mat3 M = mat3(c0.xyw / s.x, c1.xyw / s.y, c2.xyw / s.z);
    vec2 ndc = (vec2(pixel) + 0.5) / frame.viewport.xy * 2.0 - 1.0;
    vec3 q = inverse(M) * vec3(ndc, 1.0);
    vec3 l = perspective ? q / (s / max(max(s.x, s.y), s.z)) : vec3(M[0].z, M[1].z, M[2].z) * q;
    l /= l.x + l.y + l.z;
    Varying r;
    r.a = l.x * A0.a + l.y * A1.a + l.z * A2.a;
    r.b = l.x * A0.b + l.y * A1.b + l.z * A2.b;
    r.w = 1.0;
    return r;
}

// Interpolated value at the pixel centre. The lecture's form: the scanline
// through the centre crosses two edges of the triangle, giving I4 and I5, and
// Ip follows along the scanline between them; perspective mode carries V/w and
// 1/w. The linear function is the same over the whole triangle, so clipping
// does not change it. A triangle with a vertex at or behind the eye has no
// window-space corners: it uses the equivalent homogeneous form.
// (No local arrays here: lavapipe initialises every local array of a shader
// for each invocation.)
Varying interpolatePixel(uvec4 tri, uint shading, ivec2 pixel) {
    vec4 c0 = vertexOut[tri.x].clip, c1 = vertexOut[tri.y].clip, c2 = vertexOut[tri.z].clip;
    Varying A0 = cornerValue(tri.x, vec3(1, 0, 0), shading), A1 = cornerValue(tri.y, vec3(0, 1, 0), shading),
            A2 = cornerValue(tri.z, vec3(0, 0, 1), shading);
    bool perspective = frame.options.x == kInterpolationPerspective;
    float ys = float(pixel.y) + 0.5, xp = float(pixel.x) + 0.5;
    float x4 = 3.0e38, x5 = -3.0e38;
    Varying v4 = A0, v5 = A0;
    bool inFront = c0.w > 0.0 && c1.w > 0.0 && c2.w > 0.0;
    if (inFront) {
        Corner k0 = corner(c0, A0, perspective), k1 = corner(c1, A1, perspective), k2 = corner(c2, A2, perspective);
        crossEdge(k0, k1, ys, x4, v4, x5, v5);
        crossEdge(k1, k2, ys, x4, v4, x5, v5);
        crossEdge(k2, k0, ys, x4, v4, x5, v5);
    }
    Varying r = scanlineInterpolate(v4, x4, v5, x5, xp);
    if (perspective) {
        r.a /= r.w;
        r.b /= r.w;
    }
    // A loop, not a branch, so that lavapipe skips it when no lane needs it.
    uint homogeneous = !inFront || x4 > x5 ? 1u : 0u;
    if (kDeferHomogeneous) {
        gHomogeneous = homogeneous != 0u;
    } else {
        for (uint once = 0u; once < homogeneous; ++once)
            r = homogeneousInterpolate(c0, c1, c2, A0, A1, A2, pixel, perspective);
    }
    return r;
}

void main() {
    // Rows of the image band (push.bandFirst, push.bandRows); its buffers start at its first row.
    // Every pixel: a 2D dispatch over the band. Covered
    // tiles: one 16x16 workgroup per tile of the tile list (an indirect
    // dispatch folded into y beyond push.stride / kGroupSize1D groups across).
    uvec2 local = gl_GlobalInvocationID.xy;
    const bool layer = kShadeMode == kShadeLayer || kShadeMode == kShadeLayerTiles;
    if (kShadeMode == kShadeCoveredTiles || kShadeMode == kShadeLayerTiles ||
        kShadeMode == kShadeMoveKeysTiles) {
        uint group = gl_WorkGroupID.x + gl_WorkGroupID.y * (push.stride / kGroupSize1D);
        if (group >= counters.tileCount) return;
        uint tile = tileList[group];
        local = uvec2(tile % frame.size.z, tile / frame.size.z) * kTileSize + gl_LocalInvocationID.xy;
    }
    if (kShadeMode == kShadeHomogeneous) { // a pixel the covered-tile pass listed
        uint i = linearIndex();
        if (i >= counters.homogeneous.x) return;
        uint listed = homogeneousList[i];
        local = uvec2(listed % frame.size.x, listed / frame.size.x);
    }
    ivec2 pixel = ivec2(local) + ivec2(0, int(push.bandFirst));
    if (pixel.x >= int(frame.size.x) || local.y >= push.bandRows) return;
    uint index = local.y * frame.size.x + uint(pixel.x);
    if (kShadeMode == kShadeMoveKeys || kShadeMode == kShadeMoveKeysTiles) { // the next layer peels past this one
        prevKeys[index] = layerKeys[index];
        layerKeys[index] = ~uint64_t(0);
        return;
    }
    if (kShadeMode == kShadeComposite) { // the transparent layers over what lies behind them
        vec4 a = accum[index];
        colorOut[index] = vec4(a.xyz + (1.0 - a.w) * colorOut[index].xyz, 1.0);
        return;
    }
    // A layer pass shades the transparent surface its peel pass found.
    uint64_t key = layer ? layerKeys[index] : visibility[index];
    vec3 color = frame.background.xyz;
    float kt = 0.0;
    // One dispatch per batch: it shades the pixels its triangles won (and, for
    // the first batch, the uncovered ones); the other pixels belong to others.
    uint t = uint(key & 0xffffffffUL) - push.base;
    if (key == ~uint64_t(0) ? (push.flags & kShadeBackground) == 0u : t >= push.count) return;
    if (key != ~uint64_t(0)) {
        uvec4 tri = triangles[t];
        ItemGpu m = items[tri.w];
        kt = m.kd.w;
        uint shading = itemModel(m);
        // Each model's code under frameMayUse (folded away in a pipeline for
        // one model) and, for the passes of any model, in a loop that runs
        // once or not at all: lavapipe skips a loop no lane enters, not an
        // untaken branch.
        if (shading == kShadingConstant) {
            color = m.kd.xyz;
        } else if (frameMayUse(kShadingFlat) && shading == kShadingFlat) {
            color = faceColor[t].xyz;
        }
        if (frameMayUse(kShadingDepth))
            for (uint once = shading == kShadingDepth ? 1u : 0u; once > 0u; --once)
                color = depthColor(uintBitsToFloat(uint(key >> 32)));
        if (frameMayUse(kShadingTriangles))
            for (uint once = shading == kShadingTriangles ? 1u : 0u; once > 0u; --once)
                color = triangleColor(uint(key & 0xffffffffUL));
        // Interpolation, then the per-pixel lighting.
        const bool mayInterpolate = frameMayUse(kShadingGouraud) || frameMayUse(kShadingPhong) ||
                                    frameMayUse(kShadingNormals) || frameMayUse(kShadingPhongFast);
        uint interpolated = shading == kShadingGouraud || shading == kShadingPhong || shading == kShadingNormals ||
                                    shading == kShadingPhongFast
                                ? 1u
                                : 0u;
        if (mayInterpolate) {
            for (uint once = 0u; once < interpolated; ++once) {
                Varying v = interpolatePixel(tri, shading, pixel);
                if (kDeferHomogeneous && gHomogeneous) { // left to the homogeneous pass
                    homogeneousList[atomicAdd(counters.homogeneous.x, 1u)] = index;
                    continue;
                }
                if (shading == kShadingGouraud) color = v.a;
                if (frameMayUse(kShadingNormals))
                    for (uint normal = shading == kShadingNormals ? 1u : 0u; normal > 0u; --normal)
                        color = normalColor(safeNormalize(v.a));
                if (frameMayUse(kShadingPhong))
                    for (uint phong = shading == kShadingPhong ? 1u : 0u; phong > 0u; --phong)
                        color = lightingModel(v.b, safeNormalize(v.a), m);
                if (frameMayUse(kShadingPhongFast)) {
                    for (uint fast = shading == kShadingPhongFast ? 1u : 0u; fast > 0u; --fast) {
                        uint g = push.base + t;
                        bool exact = (fastPhong.exact[g / 32u] & (1u << (g % 32u))) != 0u;
                        color = fastPhongColor(v.a, positions[tri.x].xyz, positions[tri.y].xyz, positions[tri.z].xyz,
                                               normals[tri.x].xyz, normals[tri.y].xyz, normals[tri.z].xyz, m, exact);
                    }
                }
            }
        }
        if (kWireframe)
            color = wireframeOverlay(color, vertexOut[tri.x].clip, vertexOut[tri.y].clip, vertexOut[tri.z].clip,
                                     vec2(pixel) + 0.5);
    }
    if (kDeferHomogeneous && gHomogeneous) return;
    if (layer) { // front to back: C += T (1 - kt) I, T *= kt
        vec4 a = accum[index];
        float T = 1.0 - a.w;
        accum[index] = vec4(a.xyz + T * (1.0 - kt) * color, 1.0 - T * kt);
        return;
    }
    colorOut[index] = vec4(color, 1.0);
}
