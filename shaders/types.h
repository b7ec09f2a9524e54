// Structs shared by the host and the shaders (std140/std430 with vec4-sized
// members only, so both layouts agree with C++ without padding rules).
#ifndef VKSHADE_TYPES_H
#define VKSHADE_TYPES_H

#include "config.h"

#ifdef __cplusplus
#include <cstddef>
#include <glm/glm.hpp>
namespace vkshade::gpu {
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using ivec4 = glm::ivec4;
using mat4 = glm::mat4;
#endif

struct FrameGpu {
    mat4 viewProj;
    vec4 eye;        // xyz: camera position in world space
    vec4 ambient;    // xyz: Ia
    vec4 background; // xyz: linear RGB of uncovered pixels
    vec4 viewport;   // x, y: width and height in pixels; z, w: guard band in NDC (x, y)
    uvec4 size;      // x, y: width, height; z, w: tiles across and down
    uvec4 counts;    // x: vertices, y: triangles, z: lights, w: work-item capacity
    uvec4 options;   // x: interpolation, y: cull, z: first triangle of this batch, w: two-sided (0, 1)
    vec4 depthRange; // x, y: the camera's near and far distances (the depth view, debug.h)
};

struct LightGpu {
    vec4 position;    // point and spot: xyz, w = 1; directional: xyz = unit vector towards the light, w = 0
    vec4 intensity;   // xyz: I_i
    vec4 attenuation; // xyz: c, l, q; w: spot exponent e (0 for a point light)
    // xyz: the spot's unit axis D, w: cos(cone_deg). A point light is the
    // spot (0, 0, 0, -1) with e = 0: every direction is inside, s = 0^0 = 1.
    vec4 spot;
};

struct ItemGpu {
    vec4 ka;
    vec4 kd;   // w: transparency kt (0: opaque)
    vec4 ks;   // w: shininess n
    uvec4 info; // x: shading model, y: specular term (kSpecular*)
};

// The raster backend's push constants of one draw (draw.h).
struct DrawPushGpu {
    ItemGpu item;
    uvec4 triangle; // x: global index of the batch's triangle 0; y: kFirstLayer (peel draws)
};

// The head of fast Phong's buffer (binding kBindingFastPhong); the bits follow.
struct FastPhongCounts {
    uint triangles; // phong-fast triangles of the frame
    uint fallbacks; // of which shaded with exact Phong
    uint unused0;
    uint unused1;
};

struct VertexOut {
    vec4 clip;  // clip-space position
    vec4 color; // xyz: Gouraud intensity (lighting at the vertex)
    ivec4 window; // raster.h's projectVertex: snapped window x, y; NDC depth bits; outcode
};

struct Counters {
    uint workCount;    // work items appended by setup (may exceed the capacity)
    uint clippedFirst; // the first of the clip pass's work items (the setup pass's count; args.comp)
    uint clipCount;    // triangles the setup pass left to the clip pass (clipList)
    uint tileCount;    // covered tiles of the band (tileList)
    uvec4 rasterArgs;  // VkDispatchIndirectCommand for the raster pass
    uvec4 clipArgs;    // VkDispatchIndirectCommand for the clip pass
    uvec4 shadeArgs;   // VkDispatchIndirectCommand for the shade pass over covered tiles
    uvec4 homogeneous; // x: pixels the shade pass listed for the homogeneous pass (homogeneousList)
    uvec4 homogeneousArgs; // VkDispatchIndirectCommand for that pass
    uvec4 bins;        // this setup range's binning (bins.comp): x, tiles with binned items; y, unbinned items
                       // listed; z, binned items
    uvec4 binArgs;     // VkDispatchIndirectCommand for the binned raster pass, a workgroup per
                       // kBinnedTilesPerGroup tiles
    uvec4 clippedArgs; // VkDispatchIndirectCommand for the raster pass over the clip pass's items
};

#ifdef __cplusplus
static_assert(sizeof(FrameGpu) == 192);
static_assert(sizeof(LightGpu) == 64);
// The uniform light array must fit the 16 KiB maxUniformBufferRange every device has.
static_assert(kMaxUniformLights * sizeof(LightGpu) <= 16384);
static_assert(sizeof(ItemGpu) == 64);
static_assert(sizeof(VertexOut) == 48);
static_assert(sizeof(FastPhongCounts) == 16);
static_assert(sizeof(DrawPushGpu) == 80);
static_assert(sizeof(Counters) == 144);
static_assert(offsetof(Counters, tileCount) == 4 * kTileCountWord);
static_assert(offsetof(Counters, bins) == 4 * kBinsWord);
} // namespace vkshade::gpu
#endif

#endif
