// The scalar CPU reference renderer: the image docs/scene-format.md defines,
// computed in double precision, one triangle and one pixel at a time.
#pragma once

#include "geometry.h"
#include "image.h"
#include "scene.h"

namespace vkshade {

// Renders scene.width x scene.height pixels of the geometry (world space, in
// depth-tie order) with the scene's camera, lights, interpolation and cull mode;
// each triangle is shaded by its draw item's material and shading model.
// Uncovered pixels are scene.background; alpha is 1. Meant for small images.
Image renderReference(const Scene& scene, const Geometry& geometry);

// Fast Phong: how many of the geometry's phong-fast triangles fall back to
// exact Phong for the scene's camera and lights (docs/scene-format.md).
std::size_t fastPhongFallbacks(const Scene& scene, const Geometry& geometry);

} // namespace vkshade
