#version 460
#extension GL_GOOGLE_include_directive : require
// Transparency's last pass, in both backends: the layers accumulated front to
// back (xyz: colour C, w: 1 - T) over the opaque colour behind them, one
// invocation per pixel of the band.
#include "bindings.h"

layout(local_size_x_id = 0, local_size_y_id = 1) in;

void main() {
    uvec2 local = gl_GlobalInvocationID.xy;
    if (local.x >= frame.size.x || local.y >= push.bandRows) return;
    uint index = local.y * frame.size.x + local.x;
    vec4 a = accum[index];
    colorOut[index] = vec4(a.xyz + (1.0 - a.w) * colorOut[index].xyz, 1.0);
}
