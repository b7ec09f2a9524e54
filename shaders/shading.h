// The shading of one pixel, shared by the shade pass (shade.comp) and the
// raster pass's fused lone tiles (raster_fused.comp): constant and flat colours
// are looked up, Gouraud intensities and Phong normals/positions are
// interpolated along the two polygon edges the scanline crosses (I4, I5) and
// then along the scanline (Ip). The debug views take the same paths
// (debug.h): the normal as Phong's, the depth and the triangle from the
// visibility key. Fast Phong (fastphong.h) interpolates the weights b
// themselves, the corners carrying (1, 0, 0), (0, 1, 0) and (0, 0, 1).
// The includer declares the pass's constants first: kShadeInterpolation (the
// interpolation mode, or kEitherInterpolation: read from the frame),
// kDeferHomogeneous, kPair, kWireframe and kPlanes (Gouraud and Phong from
// the triangle's planes, planes.comp, in the incremental form of
// interpolation.h, instead of from its corners: a pass that defers, for one
// of those two models, without the overlay).
#ifndef VKSHADE_SHADING_H
#define VKSHADE_SHADING_H

#include "texels.h"
#include "debug.h"
#include "lighting.h"
#include "fastphong.h"
#include "interpolation.h"

bool perspectiveMode() {
    return kShadeInterpolation == kEitherInterpolation ? frame.options.x == kInterpolationPerspective
                                                       : kShadeInterpolation == kInterpolationPerspective;
}

// The vertex values of the original triangle's corner with this vertex and
// unit vector (corner k: the k-th basis vector).
Varying cornerValue(uint vertex, vec3 basis, uint shading) {
    Varying v;
    if (shading == kShadingPhongFast) {
        v.a = basis;
        v.b = vec3(0.0);
    } else if (shading == kShadingGouraud) {
        v.a = vertexColorAt(vertex).xyz;
        v.b = vec3(0.0);
    } else {
        v.a = normalAt(vertex).xyz;
        v.b = positionAt(vertex).xyz;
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

// Whether this pipeline's items may have a model that interpolates (a
// constant once the pipeline is specialized).
bool frameMayInterpolate() {
    return frameMayUse(kShadingGouraud) || frameMayUse(kShadingPhong) || frameMayUse(kShadingNormals) ||
           frameMayUse(kShadingPhongFast);
}

// What shading a triangle's pixels reads from memory, read once for all the
// pixels of that triangle an invocation shades: its corners (clip position and
// the value each carries) when the model interpolates or the wireframe is on.
// With kPlanes, its planes instead of the corners (planes.comp writes them):
// plane0 = (x0, y0, 1/w at p0, d(1/w)/dx), plane1 = (a at p0, d(1/w)/dy),
// plane2 = (da/dx, 1 where the planes hold, else 0), plane3 = (da/dy, the
// draw item's bits), plane4-6 = b at p0, db/dx, db/dy (Phong's position);
// a and b are divided by w in perspective mode, as the corners' are.
struct TriangleData {
    uvec4 tri;
    ItemGpu m;
    uint shading;
    vec4 c0, c1, c2;
    Varying A0, A1, A2;
    vec4 plane0, plane1, plane2, plane3, plane4, plane5, plane6;
};

TriangleData loadTriangle(uint t) {
    TriangleData d;
    if (kPlanes) { // the draw item from the planes: no triangle read
        uint g = push.base + t; // the planes are by global index
        d.plane0 = planeAt(g, 0u);
        d.plane1 = planeAt(g, 1u);
        d.plane2 = planeAt(g, 2u);
        d.plane3 = planeAt(g, 3u);
        if (frameMayUse(kShadingPhong)) {
            d.plane4 = planeAt(g, 4u);
            d.plane5 = planeAt(g, 5u);
            d.plane6 = planeAt(g, 6u);
        }
        d.tri = uvec4(0u, 0u, 0u, floatBitsToUint(d.plane3.w));
        d.m = itemAt(d.tri.w);
        d.shading = itemModel(d.m);
        return d;
    }
    const bool mayInterpolate = frameMayInterpolate();
    // Without corners only the draw item is read (from the storage buffer,
    // one component, not four; a texel fetch reads the whole texel at once).
    if (mayInterpolate || kWireframe || (kFacetsPerPixel && frameMayUse(kShadingFlat)))
        d.tri = triangleAt(t);
    else
        d.tri = uvec4(0u, 0u, 0u, kTexelLoads ? triangleAt(t).w : triangles[t].w);
    d.m = itemAt(d.tri.w);
    d.shading = itemModel(d.m);
    if (mayInterpolate || kWireframe) {
        d.c0 = vertexClipAt(d.tri.x);
        d.c1 = vertexClipAt(d.tri.y);
        d.c2 = vertexClipAt(d.tri.z);
    }
    if (mayInterpolate) {
        d.A0 = cornerValue(d.tri.x, vec3(1, 0, 0), d.shading);
        d.A1 = cornerValue(d.tri.y, vec3(0, 1, 0), d.shading);
        d.A2 = cornerValue(d.tri.z, vec3(0, 0, 1), d.shading);
    }
    return d;
}

// The interpolated value at a pixel centre, in two halves. The lecture's form: the scanline
// through the centre crosses two edges of the triangle, giving I4 and I5, and
// Ip follows along the scanline between them; perspective mode carries V/w and
// 1/w. The linear function is the same over the whole triangle, so clipping
// does not change it. A triangle with a vertex at or behind the eye has no
// window-space corners: it uses the equivalent homogeneous form, or, in the
// covered-tile passes, leaves the pixel to the homogeneous pass (homogeneous
// true).
// (No local arrays here: lavapipe initialises every local array of a shader
// for each invocation.)
// The first half: where the scanline ys crosses the triangle's edges (x4, I4
// and x5, I5), the same for every pixel of the row (a pixel pair shares it).
struct RowCrossings {
    float x4, x5;
    Varying v4, v5;
    bool inFront; // every corner in front of the eye (else no window-space corners)
};

RowCrossings rowCrossings(TriangleData d, float ys) {
    RowCrossings r;
    bool perspective = perspectiveMode();
    r.x4 = 3.0e38;
    r.x5 = -3.0e38;
    r.v4 = d.A0;
    r.v5 = d.A0;
    r.inFront = d.c0.w > 0.0 && d.c1.w > 0.0 && d.c2.w > 0.0;
    if (r.inFront) {
        Corner k0 = corner(d.c0, d.A0, perspective), k1 = corner(d.c1, d.A1, perspective),
               k2 = corner(d.c2, d.A2, perspective);
        crossEdge(k0, k1, ys, r.x4, r.v4, r.x5, r.v5);
        crossEdge(k1, k2, ys, r.x4, r.v4, r.x5, r.v5);
        crossEdge(k2, k0, ys, r.x4, r.v4, r.x5, r.v5);
    }
    return r;
}

// The second half: Ip at the pixel of that row.
Varying pixelValue(TriangleData d, RowCrossings c, ivec2 pixel, out bool homogeneous) {
    bool perspective = perspectiveMode();
    float xp = float(pixel.x) + 0.5;
    Varying r = scanlineInterpolate(c.v4, c.x4, c.v5, c.x5, xp);
    if (perspective) {
        r.a /= r.w;
        r.b /= r.w;
    }
    bool needed = !c.inFront || c.x4 > c.x5;
    homogeneous = kDeferHomogeneous && needed;
    // A loop, not a branch, so that lavapipe skips it when no lane needs it.
    if (!kDeferHomogeneous)
        for (uint once = needed ? 1u : 0u; once > 0u; --once)
            r = homogeneousInterpolate(d.c0, d.c1, d.c2, d.A0, d.A1, d.A2, pixel, perspective);
    return r;
}

// Whether a triangle's planes hold (plane2.w, planes.comp's mark).
bool planesHoldFor(vec4 plane2) {
    return plane2.w != 0.0;
}

// The first value (Gouraud's intensity, Phong's normal) at a pixel centre
// from the triangle's first four planes: planePixelValue's .a, and the
// fused binned pass's Gouraud, which reads the planes record by record
// (bins_pass.h).
vec3 planeIntensity(vec4 plane0, vec4 plane1, vec4 plane2, vec4 plane3, ivec2 pixel) {
    vec2 q = vec2(pixel) + 0.5 - plane0.xy;
    vec3 a = planeValue(plane1.xyz, plane2.xyz, plane3.xyz, q);
    if (perspectiveMode()) a /= planeValue(plane0.z, plane0.w, plane1.w, q);
    return a;
}

// The value at a pixel centre from the triangle's planes (kPlanes); fails
// (homogeneous: the pixel is left to the homogeneous pass, which takes the
// corners) where the planes do not hold: a corner at or behind the eye, or
// a thin triangle (interpolation.h's planeWellConditioned).
Varying planePixelValue(TriangleData d, ivec2 pixel, out bool homogeneous) {
    vec2 q = vec2(pixel) + 0.5 - d.plane0.xy;
    Varying r;
    r.a = planeIntensity(d.plane0, d.plane1, d.plane2, d.plane3, pixel); // divided by w in perspective mode
    r.b = vec3(0.0);
    if (frameMayUse(kShadingPhong)) r.b = planeValue(d.plane4.xyz, d.plane5.xyz, d.plane6.xyz, q);
    r.w = 1.0;
    if (perspectiveMode()) {
        r.w = planeValue(d.plane0.z, d.plane0.w, d.plane1.w, q);
        r.b /= r.w;
    }
    homogeneous = !planesHoldFor(d.plane2);
    return r;
}

// The colours of triangle d at pixel p0 and (kPair) p1, with their visibility
// keys; h0, h1: the pixel is left to the homogeneous pass. rowGiven (a
// constant at each call): `given` holds rowCrossings of p0's row, which a
// walk along the row computes once (raster_pass.h's fused tiles); else they
// are computed here.
void shadeTriangleRow(TriangleData d, RowCrossings given, bool rowGiven, uint64_t key0, uint64_t key1, ivec2 p0,
                      ivec2 p1, out vec3 color0, out vec3 color1, out bool h0, out bool h1) {
    uint shading = d.shading;
    h0 = false;
    h1 = false;
    color0 = vec3(0.0);
    color1 = vec3(0.0);
    // Each model's code under frameMayUse (folded away in a pipeline for
    // one model) and, for the passes of any model, in a loop that runs
    // once or not at all: lavapipe skips a loop no lane enters, not an
    // untaken branch.
    if (shading == kShadingConstant) {
        color0 = d.m.kd.xyz;
        color1 = color0;
    }
    if (frameMayUse(kShadingFlat))
        for (uint once = shading == kShadingFlat ? 1u : 0u; once > 0u; --once) {
            // The facet's colour from the setup pass, or (kFacetsPerPixel) evaluated here.
            if (kFacetsPerPixel)
                color0 = facetColor(positionAt(d.tri.x).xyz, positionAt(d.tri.y).xyz, positionAt(d.tri.z).xyz, d.m);
            else
                color0 = faceColorAt(uint(key0 & 0xffffffffUL) - push.base).xyz;
            color1 = color0;
        }
    if (frameMayUse(kShadingDepth))
        for (uint once = shading == kShadingDepth ? 1u : 0u; once > 0u; --once) {
            color0 = depthColor(uintBitsToFloat(uint(key0 >> 32)));
            if (kPair) color1 = depthColor(uintBitsToFloat(uint(key1 >> 32)));
        }
    if (frameMayUse(kShadingTriangles))
        for (uint once = shading == kShadingTriangles ? 1u : 0u; once > 0u; --once) {
            color0 = triangleColor(uint(key0 & 0xffffffffUL));
            color1 = color0;
        }
    // Interpolation, then the per-pixel lighting.
    const bool mayInterpolate = frameMayInterpolate();
    uint interpolated = shading == kShadingGouraud || shading == kShadingPhong || shading == kShadingNormals ||
                                shading == kShadingPhongFast
                            ? 1u
                            : 0u;
    if (mayInterpolate) {
        for (uint once = 0u; once < interpolated; ++once) {
            // A pair's pixels are neighbours in one row: its edge crossings serve both.
            Varying v0, v1;
            if (kPlanes) {
                v0 = planePixelValue(d, p0, h0);
                if (kPair) v1 = planePixelValue(d, p1, h1);
            } else {
                RowCrossings row = rowGiven ? given : rowCrossings(d, float(p0.y) + 0.5);
                v0 = pixelValue(d, row, p0, h0);
                if (kPair) v1 = pixelValue(d, row, p1, h1);
            }
            if (shading == kShadingGouraud) {
                color0 = v0.a;
                color1 = v1.a;
            }
            if (frameMayUse(kShadingNormals))
                for (uint normal = shading == kShadingNormals ? 1u : 0u; normal > 0u; --normal) {
                    color0 = normalColor(safeNormalize(v0.a));
                    if (kPair) color1 = normalColor(safeNormalize(v1.a));
                }
            if (frameMayUse(kShadingPhong))
                for (uint phong = shading == kShadingPhong ? 1u : 0u; phong > 0u; --phong) {
                    color0 = lightingModel(v0.b, safeNormalize(v0.a), d.m);
                    if (kPair) color1 = lightingModel(v1.b, safeNormalize(v1.a), d.m);
                }
            if (frameMayUse(kShadingPhongFast)) {
                for (uint fast = shading == kShadingPhongFast ? 1u : 0u; fast > 0u; --fast) {
                    uint g = uint(key0 & 0xffffffffUL);
                    bool exact = (fastPhong.exact[g / 32u] & (1u << (g % 32u))) != 0u;
                    uvec4 tri = d.tri;
                    vec3 P0 = positionAt(tri.x).xyz, P1 = positionAt(tri.y).xyz, P2 = positionAt(tri.z).xyz;
                    vec3 N0 = normalAt(tri.x).xyz, N1 = normalAt(tri.y).xyz, N2 = normalAt(tri.z).xyz;
                    color0 = fastPhongColor(v0.a, P0, P1, P2, N0, N1, N2, d.m, exact);
                    if (kPair) color1 = fastPhongColor(v1.a, P0, P1, P2, N0, N1, N2, d.m, exact);
                }
            }
        }
    }
    if (kWireframe) {
        color0 = wireframeOverlay(color0, d.c0, d.c1, d.c2, vec2(p0) + 0.5);
        if (kPair) color1 = wireframeOverlay(color1, d.c0, d.c1, d.c2, vec2(p1) + 0.5);
    }
}

void shadeTriangle(TriangleData d, uint64_t key0, uint64_t key1, ivec2 p0, ivec2 p1, out vec3 color0,
                   out vec3 color1, out bool h0, out bool h1) {
    RowCrossings none;
    shadeTriangleRow(d, none, false, key0, key1, p0, p1, color0, color1, h0, h1);
}

#endif
