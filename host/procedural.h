// Generated meshes for tests and benchmarks (CCW seen from outside).
#pragma once

#include <cstddef>

#include "mesh.h"

namespace vkshade {

// A UV sphere of radius r with `rings` latitude bands and `segments` longitude
// segments: 2 * segments * (rings - 1) triangles, positions shared within the mesh.
MeshPart makeSphere(float r, int rings, int segments);

// A torus (major radius R, minor radius r): 2 * rings * segments triangles.
MeshPart makeTorus(float R, float r, int rings, int segments);

// A sphere or torus with about `triangles` triangles (at least 8 or so).
MeshPart makeSphereWithTriangles(std::size_t triangles);
MeshPart makeTorusWithTriangles(std::size_t triangles);

// One mesh of one part.
Mesh meshOf(MeshPart part);

} // namespace vkshade
