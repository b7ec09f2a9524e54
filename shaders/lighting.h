// The Phong lighting model of the spec, written once for every evaluation:
// per vertex (Gouraud), per facet (flat) and per pixel (Phong), in both
// backends. The includer declares `frame` (FrameGpu) and `lights[]` (LightGpu),
// or defines VKSHADE_LIGHT(i) to fetch light i from elsewhere and
// VKSHADE_LIGHT_COUNT for their count (lights.h).
//
//   I = ka*Ia + sum_i f_i * I_i * (kd * max(N.L_i, 0) + ks * S_i^n * [N.L_i > 0])
//
// L_i: unit vector from P to the light (or towards a directional light),
// V: unit vector from P to the eye. The specular base S_i is Phong's
// max(R_i.V, 0), R_i = 2 (N.L_i) N - L_i, or Blinn's max(N.H_i, 0),
// H_i = normalise(L_i + V) (the item's info.y). f_i = s_i / (c + l d + q d^2)
// for a point or spot light at distance d, 1 for a directional light; the spot
// factor s_i = (-L_i.D)^e when -L_i.D >= cos(cone) (inside the cone around
// the unit axis D), else 0, and 1 for a point light. 0^0 = 1. With two-sided
// lighting (frame.options.w) N is flipped first when N.V < 0.
#ifndef VKSHADE_LIGHTING_H
#define VKSHADE_LIGHTING_H

#ifndef VKSHADE_LIGHT
#define VKSHADE_LIGHT(i) lights[i]
#endif
#ifndef VKSHADE_LIGHT_COUNT
#define VKSHADE_LIGHT_COUNT frame.counts.z
#endif
#ifndef VKSHADE_LIGHT_MAY_BE_POSITIONAL
#define VKSHADE_LIGHT_MAY_BE_POSITIONAL(i) true
#endif

// The direction of a vector with infinite components: the infinite ones.
vec3 safeNormalizeInf(vec3 v) {
    vec3 d = vec3(isinf(v.x) ? sign(v.x) : 0.0, isinf(v.y) ? sign(v.y) : 0.0, isinf(v.z) ? sign(v.z) : 0.0);
    return d / length(d);
}

// normalize() that maps the zero vector to zero instead of NaN, and scales
// first so that vectors around 1e30 (whose squared length overflows) keep
// their direction.
vec3 safeNormalize(vec3 v) {
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if (!(m > 0.0) || isinf(m)) return m > 0.0 ? safeNormalizeInf(v) : vec3(0.0);
    v /= m;
    return v / length(v);
}

// The facet normal normalise(cross(p1 - p0, p2 - p0)), with the edges scaled
// first so that the cross product of huge edges does not overflow.
vec3 facetNormal(vec3 p0, vec3 p1, vec3 p2) {
    vec3 e1 = p1 - p0, e2 = p2 - p0;
    float m1 = max(max(abs(e1.x), abs(e1.y)), abs(e1.z)), m2 = max(max(abs(e2.x), abs(e2.y)), abs(e2.z));
    if (!(m1 > 0.0) || !(m2 > 0.0)) return vec3(0.0);
    return safeNormalize(cross(e1 / m1, e2 / m2));
}

vec3 lightingModel(vec3 P, vec3 N, ItemGpu m) {
    vec3 I = m.ka.xyz * frame.ambient.xyz;
    vec3 V = safeNormalize(frame.eye.xyz - P);
    // Two-sided: turn N towards the viewer.
    if ((kLightingFeatures & kLightingTwoSided) != 0u && frame.options.w != 0u && dot(N, V) < 0.0) N = -N;
    float n = m.ks.w;
    bool blinn = (kLightingFeatures & kLightingBlinn) != 0u && m.info.y == kSpecularBlinn;
    for (uint i = 0; i < VKSHADE_LIGHT_COUNT; ++i) {
        LightGpu light = VKSHADE_LIGHT(i);
        vec3 L = light.position.xyz;
        float f = 1.0;
        if (VKSHADE_LIGHT_MAY_BE_POSITIONAL(i) && light.position.w != 0.0) {
            vec3 toLight = light.position.xyz - P;
            float d = length(toLight);
            L = safeNormalize(toLight);
            // Terms with a zero coefficient are left out, so that d = inf gives f = 1/c, not NaN.
            float linear = light.attenuation.y != 0.0 ? light.attenuation.y * d : 0.0;
            float quadratic = light.attenuation.z != 0.0 ? light.attenuation.z * d * d : 0.0;
            f = 1.0 / (light.attenuation.x + linear + quadratic);
            // Spot factor; a point light's (0, 0, 0, -1) and e = 0 give exactly 1.
            if ((kLightingFeatures & kLightingSpot) != 0u) {
                float cosAngle = -dot(L, light.spot.xyz);
                float e = light.attenuation.w;
                f *= cosAngle >= light.spot.w ? (e == 0.0 ? 1.0 : pow(max(cosAngle, 0.0), e)) : 0.0;
            }
        }
        float NdotL = dot(N, L);
        if (NdotL > 0.0) {
            // Phong: R.V with R = 2 (N.L) N - L; Blinn: N.H with H = normalise(L + V).
            float base = dot(2.0 * NdotL * N - L, V);
            if ((kLightingFeatures & kLightingBlinn) != 0u) base = blinn ? dot(N, safeNormalize(L + V)) : base;
            float specular = n == 0.0 ? 1.0 : pow(max(base, 0.0), n);
            I += f * light.intensity.xyz * (m.kd.xyz * NdotL + m.ks.xyz * specular);
        }
    }
    return I;
}

// Flat shading's colour of the facet p0 p1 p2: the lighting model at its
// centroid with its facet normal (the setup pass's, the raster backend's
// facet pass's, and with kFacetsPerPixel the shade pass's).
vec3 facetColor(vec3 p0, vec3 p1, vec3 p2, ItemGpu m) {
    return lightingModel((p0 + p1 + p2) / 3.0, facetNormal(p0, p1, p2), m);
}

#endif
