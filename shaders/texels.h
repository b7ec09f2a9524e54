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

#include "bindings.h" // lights.h: constant 11 (kTexelLoads) and texel()

layout(set = 0, binding = kBindingVisibilityTexels) uniform usamplerBuffer visibilityTexels;
layout(set = 0, binding = kBindingTrianglesTexels) uniform usamplerBuffer trianglesTexels;
layout(set = 0, binding = kBindingItemsTexels) uniform usamplerBuffer itemsTexels;
layout(set = 0, binding = kBindingVertexOutTexels) uniform usamplerBuffer vertexOutTexels;
layout(set = 0, binding = kBindingNormalsTexels) uniform usamplerBuffer normalsTexels;
layout(set = 0, binding = kBindingPositionsTexels) uniform usamplerBuffer positionsTexels;
layout(set = 0, binding = kBindingFaceColorTexels) uniform usamplerBuffer faceColorTexels;
layout(set = 0, binding = kBindingTileListTexels) uniform usamplerBuffer tileListTexels;
layout(set = 0, binding = kBindingCountersTexels) uniform usamplerBuffer countersTexels;
layout(set = 0, binding = kBindingPlanesTexels) uniform usamplerBuffer planesTexels;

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

// Texel k of triangle t's planes (planes.comp; t global).
vec4 planeAt(uint t, uint k) {
    uint i = kPlaneTexels * t + k;
    return kTexelLoads ? uintBitsToFloat(texel(planesTexels, i)) : planes[i];
}

// The covered tiles' list and count (written by tiles.comp before the shade pass).
uint tileAt(uint i) {
    return kTexelLoads ? texel(tileListTexels, i).x : tileList[i];
}

uint tileCount() {
    return kTexelLoads ? texel(countersTexels, kTileCountWord).x : counters.tileCount;
}


#endif
