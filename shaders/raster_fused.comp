#version 460
#extension GL_GOOGLE_include_directive : require
// The raster pass with the shading of lone tiles (raster_pass.h's
// kFusedShading), in a module of its own.
#define VKSHADE_FUSED_SHADING
#include "raster_pass.h"
