// The debug views and the wireframe overlay, written once for both backends
// (docs/scene-format.md, "Debug views"; tests/reference.cpp computes the same
// in double precision). The includer declares `frame` (FrameGpu).
//
//   normals    the interpolated unit normal N as the colour 0.5 N + 0.5
//              (Phong's normal, before any two-sided flip; a zero normal is grey)
//   depth      the window depth z that the depth test compares, as the view
//              distance d = n f / (f - z (f - n)) on a log scale: 1 (white) at
//              the near plane, 0 (black) at the far plane, every doubling of d
//              the same step down
//   triangles  a colour per triangle from a hash of its index in the uploaded
//              geometry (the visibility buffer's triangle in the compute backend)
//   wireframe  over any model: white, with weight max(1 - d_e, 0) for the pixel
//              centre's distance d_e in pixels to the nearest of its triangle's
//              three projected edges
// The colours are linear, like every model's (the PNG encodes them as sRGB).
#ifndef VKSHADE_DEBUG_H
#define VKSHADE_DEBUG_H

vec3 normalColor(vec3 N) {
    return 0.5 * N + 0.5;
}

vec3 depthColor(float z) {
    float n = frame.depthRange.x, f = frame.depthRange.y;
    float d = n * f / (f - z * (f - n));
    return vec3(clamp(1.0 - log(d / n) / log(f / n), 0.0, 1.0));
}

// Chris Wellons' lowbias32 integer hash: neighbouring indices get unrelated bits.
uint triangleHash(uint t) {
    t ^= t >> 16;
    t *= 0x7feb352du;
    t ^= t >> 15;
    t *= 0x846ca68bu;
    t ^= t >> 16;
    return t;
}

// Three bytes of the hash, each channel in [0.25, 1] (never near black).
vec3 triangleColor(uint t) {
    uint h = triangleHash(t);
    return 0.25 + 0.75 * (vec3(uvec3(h, h >> 8, h >> 16) & 255u) / 255.0);
}

// Distance in pixels from the window point p to the line through the
// projections of the clip-space points a and b: the line of the projective
// plane cross(a.xyw, b.xyw), so that a point behind the eye (w <= 0) still
// gives its edge's line; each point is scaled by its largest component first
// (the line does not change; huge coordinates do not overflow).
float edgeLineDistance(vec4 a, vec4 b, vec2 p) {
    vec3 A = a.xyw / max(max(max(abs(a.x), abs(a.y)), abs(a.w)), 1e-30);
    vec3 B = b.xyw / max(max(max(abs(b.x), abs(b.y)), abs(b.w)), 1e-30);
    vec3 l = cross(A, B); // l . (X, Y, 1) = 0 on the line, (X, Y) in NDC
    // In window coordinates: X = 2 u / width - 1, Y = 2 v / height - 1.
    vec3 L = vec3(2.0 * l.x / frame.viewport.x, 2.0 * l.y / frame.viewport.y, l.z - l.x - l.y);
    float g = length(L.xy);
    return g > 0.0 ? abs(dot(L, vec3(p, 1.0))) / g : 3.0e38;
}

// The wireframe overlay at the pixel centre p of a pixel the triangle (clip
// positions c0, c1, c2) won.
vec3 wireframeOverlay(vec3 color, vec4 c0, vec4 c1, vec4 c2, vec2 p) {
    float d = min(min(edgeLineDistance(c0, c1, p), edgeLineDistance(c1, c2, p)), edgeLineDistance(c2, c0, p));
    return mix(color, vec3(1.0), clamp(1.0 - d, 0.0, 1.0));
}

#endif
