// The compute pipeline's hot reads, each from its storage buffer (the
// reference: bindings.h's declarations say what the data is) or, where
// specialization constant 11 says so, through a uniform texel buffer view of
// the same buffer (config.h's kBinding*Texels): the same bits, read
// differently. On lavapipe 22.3 a storage-buffer load is a loop over the 8
// SIMD lanes, each with its mask and bounds test, and a texel fetch one
// gather for all of them: six vec4 reads per invocation over 1920x1080
// invocations cost 12.7 ms from a storage buffer and 3.5 ms as texel
// fetches, one 64-bit key 1.45 ms and 0.35 ms. The host turns the views on
// where every one covers its whole buffer (maxTexelBufferElements).
#ifndef VKSHADE_TEXELS_H
#define VKSHADE_TEXELS_H

#include "bindings.h"

layout(constant_id = 11) const bool kTexelLoads = false;

layout(set = 0, binding = kBindingVisibilityTexels) uniform usamplerBuffer visibilityTexels;
layout(set = 0, binding = kBindingTrianglesTexels) uniform usamplerBuffer trianglesTexels;
layout(set = 0, binding = kBindingItemsTexels) uniform usamplerBuffer itemsTexels;
layout(set = 0, binding = kBindingVertexOutTexels) uniform usamplerBuffer vertexOutTexels;
layout(set = 0, binding = kBindingNormalsTexels) uniform usamplerBuffer normalsTexels;
layout(set = 0, binding = kBindingPositionsTexels) uniform usamplerBuffer positionsTexels;
layout(set = 0, binding = kBindingFaceColorTexels) uniform usamplerBuffer faceColorTexels;
layout(set = 0, binding = kBindingTileListTexels) uniform usamplerBuffer tileListTexels;
layout(set = 0, binding = kBindingCountersTexels) uniform usamplerBuffer countersTexels;
layout(set = 0, binding = kBindingLightsTexels) uniform usamplerBuffer lightsTexels;

// Texel k of a view (a buffer element of 16 or 8 bytes), as 32-bit words.
uvec4 texel(usamplerBuffer view, uint k) {
    return texelFetch(view, int(k));
}

uint64_t keyAt(uint pixel) {
    return kTexelLoads ? pack64(texel(visibilityTexels, pixel).xy) : visibility[pixel];
}

uvec4 triangleAt(uint t) {
    return kTexelLoads ? texel(trianglesTexels, t) : triangles[t];
}

ItemGpu itemAt(uint i) {
    if (!kTexelLoads) return items[i];
    ItemGpu m;
    m.ka = uintBitsToFloat(texel(itemsTexels, 4u * i));
    m.kd = uintBitsToFloat(texel(itemsTexels, 4u * i + 1u));
    m.ks = uintBitsToFloat(texel(itemsTexels, 4u * i + 2u));
    m.info = texel(itemsTexels, 4u * i + 3u);
    return m;
}

// VertexOut's members: texels 3v, 3v + 1 and 3v + 2 (types.h).
vec4 vertexClipAt(uint v) {
    return kTexelLoads ? uintBitsToFloat(texel(vertexOutTexels, 3u * v)) : vertexOut[v].clip;
}

vec4 vertexColorAt(uint v) {
    return kTexelLoads ? uintBitsToFloat(texel(vertexOutTexels, 3u * v + 1u)) : vertexOut[v].color;
}

ivec4 vertexWindowAt(uint v) {
    return kTexelLoads ? ivec4(texel(vertexOutTexels, 3u * v + 2u)) : vertexOut[v].window;
}

vec4 normalAt(uint v) {
    return kTexelLoads ? uintBitsToFloat(texel(normalsTexels, v)) : normals[v];
}

vec4 positionAt(uint v) {
    return kTexelLoads ? uintBitsToFloat(texel(positionsTexels, v)) : positions[v];
}

vec4 faceColorAt(uint t) {
    return kTexelLoads ? uintBitsToFloat(texel(faceColorTexels, t)) : faceColor[t];
}

// The covered tiles' list and count (written by tiles.comp before the shade pass).
uint tileAt(uint i) {
    return kTexelLoads ? texel(tileListTexels, i).x : tileList[i];
}

uint tileCount() {
    return kTexelLoads ? texel(countersTexels, kTileCountWord).x : counters.tileCount;
}

// Light i of the passes specialized to the light count (lights.h). Through
// the texel view of the storage buffer's lights rather than the uniform
// array: lavapipe 22.3 inlines the uniform values at constant offsets that a
// shader's branches test (a light's w, its attenuation terms) and, when that
// shrinks the shader enough, specializes the pipeline again at every bind:
// a compile, or with Mesa's disk cache a hit that cost the Gouraud vertex
// pass about 2 ms a frame and Phong's shade pass more. A texel fetch is no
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
#undef VKSHADE_LIGHT
#define VKSHADE_LIGHT(i) texelLightAt(i)

#endif
