#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
// The binned raster pass with the shading of fresh tiles (bins_pass.h,
// fused.h's kFusedShading), in a module of its own.
#define VKSHADE_FUSED_BINS
#include "bins_pass.h"
