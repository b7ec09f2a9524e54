// Fast Phong shading after Bishop and Weimer (SIGGRAPH 1986), written once
// for both backends (tests/reference.cpp computes the same in double).
//
// Phong lights every pixel with N = normalise(sum b_i N_i). Bishop and Weimer
// replace the per-pixel normalisation by a second-order Taylor expansion over
// the triangle and take the light and view directions as constant over it,
// so that each term N.L / |N| becomes a quadratic in the pixel position that
// forward differences evaluate with two additions a pixel. Here:
//
//   N(s, t) = Nc + s A + t B,  Nc = (N0 + N1 + N2) / 3,  A = N1 - N0,  B = N2 - N0,
//   (s, t) = (b1 - 1/3, b2 - 1/3) for the interpolation weights b of the pixel,
//
// and Ñ(s, t) is the second-order Taylor expansion of N / |N| about the
// centroid (s = t = 0). Every term of the lighting model is linear in the
// normal (N.L, N.V, N.H), so expanding each term is expanding the unit normal
// once: the pixel's colour is the lighting model (lighting.h) at the
// triangle's centroid Pc = (P0 + P1 + P2) / 3 (light and view directions,
// attenuation and spot factor) with the normal Ñ, not renormalised. With
// m = Nc.Nc, a = Nc.A, b = Nc.B, k = 1 / sqrt(m):
//
//   Ñ = k [ Nc + s (A - Nc a/m) + t (B - Nc b/m)
//           + s^2 (-A a/m + Nc (3a^2/(2m^2) - A.A/(2m)))
//           + t^2 (-B b/m + Nc (3b^2/(2m^2) - B.B/(2m)))
//           + s t (-(A b + B a)/m + Nc (3ab/m^2 - A.B/m)) ]
//
// The passes evaluate the polynomial at each pixel, which is what the forward
// differences along a scanline add up to (in screen mode b is affine in the
// window position, so Ñ is a quadratic in it); one invocation a pixel has no
// scanline walk to run them along.
//
// The expansion and the constant directions hold while the triangle is
// small in angle: a triangle whose unit vertex normals, or whose directions
// from its corners to the eye or to any point or spot light, differ by more
// than kFastPhongMaxSpreadDeg between two corners is shaded with exact Phong
// (fastPhongFallback; fastphong.comp decides it once per triangle and frame).
#ifndef VKSHADE_FAST_PHONG_H
#define VKSHADE_FAST_PHONG_H

// The smallest cosine between the directions of three vectors (-1 when one is zero).
float smallestCosine(vec3 u0, vec3 u1, vec3 u2) {
    vec3 a = safeNormalize(u0), b = safeNormalize(u1), c = safeNormalize(u2);
    if (a == vec3(0.0) || b == vec3(0.0) || c == vec3(0.0)) return -1.0;
    return min(min(dot(a, b), dot(b, c)), dot(c, a));
}

bool fastPhongFallback(vec3 P0, vec3 P1, vec3 P2, vec3 N0, vec3 N1, vec3 N2) {
    if (!(smallestCosine(N0, N1, N2) >= kFastPhongMinCos)) return true;
    vec3 E = frame.eye.xyz;
    if (!(smallestCosine(E - P0, E - P1, E - P2) >= kFastPhongMinCos)) return true;
    for (uint i = 0; i < VKSHADE_LIGHT_COUNT; ++i) {
        LightGpu light = VKSHADE_LIGHT(i);
        if (light.position.w == 0.0) continue; // a directional light: one direction everywhere
        vec3 X = light.position.xyz;
        if (!(smallestCosine(X - P0, X - P1, X - P2) >= kFastPhongMinCos)) return true;
    }
    return false;
}

// Ñ at the interpolation weights w (the header's formula).
vec3 taylorNormal(vec3 w, vec3 N0, vec3 N1, vec3 N2) {
    vec3 Nc = (N0 + N1 + N2) / 3.0, A = N1 - N0, B = N2 - N0;
    float m = dot(Nc, Nc), a = dot(Nc, A), b = dot(Nc, B);
    float AA = dot(A, A), AB = dot(A, B), BB = dot(B, B);
    float s = w.y - 1.0 / 3.0, t = w.z - 1.0 / 3.0;
    vec3 Gs = A - Nc * (a / m), Gt = B - Nc * (b / m);
    vec3 Gss = -A * (a / m) + Nc * (1.5 * a * a / (m * m) - 0.5 * AA / m);
    vec3 Gtt = -B * (b / m) + Nc * (1.5 * b * b / (m * m) - 0.5 * BB / m);
    vec3 Gst = -(A * b + B * a) / m + Nc * (3.0 * a * b / (m * m) - AB / m);
    return inversesqrt(m) * (Nc + s * Gs + t * Gt + s * s * Gss + t * t * Gtt + s * t * Gst);
}

// The colour of a phong-fast pixel with interpolation weights w: fast, or
// exact Phong where the triangle falls back (N = normalise(sum w_i N_i) at
// P = sum w_i P_i, as the phong model).
// (One evaluation of the lighting model: lavapipe would run both of two.)
vec3 fastPhongColor(vec3 w, vec3 P0, vec3 P1, vec3 P2, vec3 N0, vec3 N1, vec3 N2, ItemGpu m, bool exact) {
    vec3 P = exact ? w.x * P0 + w.y * P1 + w.z * P2 : (P0 + P1 + P2) / 3.0;
    vec3 N = exact ? safeNormalize(w.x * N0 + w.y * N1 + w.z * N2) : taylorNormal(w, N0, N1, N2);
    return lightingModel(P, N, m);
}

#endif
