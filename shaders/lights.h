// The lights of a frame, as every pass that evaluates the lighting model
// reads them: from the uniform array (binding kBindingUniformLights) unless
// the frame has more than it holds, in which case the pipeline is specialized
// to read the storage buffer (binding kBindingLights) instead.
#ifndef VKSHADE_LIGHTS_H
#define VKSHADE_LIGHTS_H

#include "config.h"
#include "types.h"

// Specialization constant 4: more than kMaxUniformLights lights this frame.
layout(constant_id = 4) const bool kStorageLights = false;
// Specialization constant 5: the lighting features (kLighting*) the frame may
// use; lighting.h leaves out the others' code. kLightingAll is the reference.
layout(constant_id = 5) const uint kLightingFeatures = kLightingAll;

layout(set = 0, binding = kBindingLights, std430) readonly buffer Lights { LightGpu lights[]; };
layout(set = 0, binding = kBindingUniformLights, std140) uniform UniformLights {
    LightGpu uniformLights[kMaxUniformLights];
};

// Member by member: the std140 and std430 structs are different SPIR-V types.
LightGpu lightAt(uint i) {
    LightGpu l;
    if (kStorageLights) {
        l.position = lights[i].position;
        l.intensity = lights[i].intensity;
        l.attenuation = lights[i].attenuation;
        l.spot = lights[i].spot;
    } else {
        l.position = uniformLights[i].position;
        l.intensity = uniformLights[i].intensity;
        l.attenuation = uniformLights[i].attenuation;
        l.spot = uniformLights[i].spot;
    }
    return l;
}

// Specialization constant 11: read through the uniform texel buffer views
// (config.h's kBinding*Texels) rather than the storage or uniform buffers
// they view; here the lights, in texels.h the compute pipeline's hot reads.
layout(constant_id = 11) const bool kTexelLoads = false;
layout(set = 0, binding = kBindingLightsTexels) uniform usamplerBuffer lightsTexels;

// Texel k of a view (a buffer element of 16 or 8 bytes), as 32-bit words.
uvec4 texel(usamplerBuffer view, uint k) {
    return texelFetch(view, int(k));
}

// Light i through the texel view of the storage buffer's lights rather than
// the uniform array: lavapipe 22.3 inlines the uniform values at constant
// offsets that a shader's branches test (a light's w, its attenuation terms;
// the light loop unrolled by constant 10 below reads them at such offsets)
// and, when that shrinks the shader enough, specializes the pipeline again at
// every bind: a compile, or with Mesa's disk cache a hit that cost the
// compute pipeline's Gouraud vertex pass about 2 ms a frame, its Phong shade
// pass more, and the raster backend's lit draws as much. A texel fetch is no
// uniform load, and at a constant index still one gather.
LightGpu texelLightAt(uint i) {
    if (!kTexelLoads || kStorageLights) return lightAt(i);
    LightGpu l;
    l.position = uintBitsToFloat(texel(lightsTexels, 4u * i));
    l.intensity = uintBitsToFloat(texel(lightsTexels, 4u * i + 1u));
    l.attenuation = uintBitsToFloat(texel(lightsTexels, 4u * i + 2u));
    l.spot = uintBitsToFloat(texel(lightsTexels, 4u * i + 3u));
    return l;
}
#define VKSHADE_LIGHT(i) texelLightAt(i)

// Specialization constant 10: 0, or the frame's light count (1 to
// kMaxUnrolledLights, not from the storage buffer). A loop of constant count
// is unrolled, and each light is read at constant offsets, which lavapipe
// 22.3 does with one scalar load from the uniform array (one gather from the
// texel view, texelLightAt) where a loop index makes every lane load on its
// own (measured with the uniform array, 1M triangles at 1920x1080, two
// lights: Gouraud's vertex pass 20 -> 15 ms, flat's setup pass 88 -> 74,
// Phong's shade pass 40 -> 39).
layout(constant_id = 10) const uint kLightCount = 0u;
#define VKSHADE_LIGHT_COUNT (kLightCount != 0u ? kLightCount : frame.counts.z)

// Specialization constant 13: bit i clear when light i of the unrolled loop
// is directional, which folds the point and spot code out of its evaluation
// (lavapipe runs both sides of the branch on the light's w). All bits set:
// read the kind from the light (the reference, and every loop by index).
layout(constant_id = 13) const uint kPositionalLights = 0xffffffffu;
#define VKSHADE_LIGHT_MAY_BE_POSITIONAL(i) ((i) >= 32u || ((kPositionalLights >> (i)) & 1u) != 0u)

#endif
