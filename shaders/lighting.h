// The Phong lighting model of the spec, written once for every evaluation:
// per vertex (Gouraud), per facet (flat) and per pixel (Phong), in both
// backends. The includer declares `frame` (FrameGpu) and `lights[]` (LightGpu).
//
//   I = ka*Ia + sum_i f_i * I_i * (kd * max(N.L_i, 0) + ks * max(R_i.V, 0)^n * [N.L_i > 0])
//
// L_i: unit vector from P to the light (or towards a directional light),
// V: unit vector from P to the eye, R_i = 2 (N.L_i) N - L_i, f_i = 1 / (c + l d + q d^2)
// for a point light at distance d, 1 for a directional light. 0^0 = 1.
#ifndef VKSHADE_LIGHTING_H
#define VKSHADE_LIGHTING_H

// normalize() that maps the zero vector to zero instead of NaN.
vec3 safeNormalize(vec3 v) {
    float len = length(v);
    return len > 0.0 ? v / len : vec3(0.0);
}

vec3 lightingModel(vec3 P, vec3 N, ItemGpu m) {
    vec3 I = m.ka.xyz * frame.ambient.xyz;
    vec3 V = safeNormalize(frame.eye.xyz - P);
    float n = m.ks.w;
    for (uint i = 0; i < frame.counts.z; ++i) {
        LightGpu light = lights[i];
        vec3 L = light.position.xyz;
        float f = 1.0;
        if (light.position.w != 0.0) {
            vec3 toLight = light.position.xyz - P;
            float d = length(toLight);
            L = safeNormalize(toLight);
            f = 1.0 / (light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d);
        }
        float NdotL = dot(N, L);
        if (NdotL > 0.0) {
            vec3 R = 2.0 * NdotL * N - L;
            float RdotV = max(dot(R, V), 0.0);
            float specular = n == 0.0 ? 1.0 : pow(RdotV, n);
            I += f * light.intensity.xyz * (m.kd.xyz * NdotL + m.ks.xyz * specular);
        }
    }
    return I;
}

#endif
