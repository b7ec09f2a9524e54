// The CPU reference: docs/scene-format.md written out as plainly as possible.
//
// For each triangle in draw order: transform to clip space, clip against the near
// and far planes, snap to the 1/256-pixel grid, test every pixel centre in the
// bounding box with edge functions and the top-left rule, depth test, and call
// the fragment function of the triangle's shading model. Everything is double
// precision; only the view and projection matrices are shared with the GPU path.
#include "reference.h"

#include "config.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace vkshade {
namespace {

using glm::dmat4;
using glm::dvec3;
using glm::dvec4;

constexpr double kSubpixels = 256.0; // window coordinates snap to 1/256 pixel (8 fractional bits)
// Snapped coordinates are clamped to +-2^60 (2^52 pixels, far beyond any image): the
// conversion stays defined and the edge functions fit in 128 bits.
constexpr double kSnapLimit = 0x1p60;

// normalise(v), with normalise(0) = 0.
dvec3 normalizeOrZero(dvec3 v) {
    double length = glm::length(v);
    return length > 0.0 ? v / length : dvec3(0.0);
}

// ---------------------------------------------------------------------------
// Lighting (spec "Lighting"), per channel, at surface point p with unit normal n:
//   I = ka Ia + sum_i f_i I_i (kd max(N.L_i, 0) + ks S_i^n [N.L_i > 0])
// with the specular base S_i = max(R_i.V, 0), R_i = 2 (N.L_i) N - L_i (Phong) or
// S_i = max(N.H_i, 0), H_i = normalise(L_i + V) (Blinn), and f_i = s_i / (c + l d + q d^2)
// for a point or spot light, where the spot factor s_i = (-L_i.D)^e inside the cone
// (-L_i.D >= cos(cone)), 0 outside, and 1 for a point light. Two-sided: N = -N when N.V < 0.

// The spot factor of a spot light for the unit vector l from the surface to the light.
double spotFactor(const Light& light, dvec3 l) {
    if (light.type != Light::Type::Spot) return 1.0;
    double cosAngle = -glm::dot(l, glm::normalize(dvec3(light.direction)));
    if (!(cosAngle >= std::cos(glm::radians(double(light.coneDeg))))) return 0.0; // outside the cone
    return std::pow(std::max(cosAngle, 0.0), double(light.exponent));             // 0^0 = 1
}

dvec3 lighting(const Scene& scene, const Material& m, dvec3 p, dvec3 n) {
    dvec3 intensity = dvec3(m.ka) * dvec3(scene.ambient);
    dvec3 v = normalizeOrZero(dvec3(scene.camera.eye) - p);
    if (scene.twoSided && glm::dot(n, v) < 0.0) n = -n; // turned towards the viewer
    for (const Light& light : scene.lights) {
        dvec3 l;
        double f = 1.0;
        if (light.type != Light::Type::Directional) {
            dvec3 toLight = dvec3(light.position) - p;
            double d = glm::length(toLight);
            l = normalizeOrZero(toLight);
            f = spotFactor(light, l) /
                (light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d);
        } else {
            l = normalizeOrZero(-dvec3(light.direction));
        }
        double nl = glm::dot(n, l);
        if (!(nl > 0.0)) continue; // a light behind the surface adds neither diffuse nor specular
        double base = m.specular == Specular::Blinn ? std::max(glm::dot(n, normalizeOrZero(l + v)), 0.0)
                                                    : std::max(glm::dot(2.0 * nl * n - l, v), 0.0);
        double specular = std::pow(base, double(m.shininess)); // 0^0 = 1
        intensity += f * dvec3(light.intensity) * (dvec3(m.kd) * nl + dvec3(m.ks) * specular);
    }
    return intensity;
}

// ---------------------------------------------------------------------------
// One triangle as the rasterizer and the fragment functions see it.

struct Triangle {
    dvec4 clip[3];   // clip = P V (p, 1)
    dvec3 world[3];  // world-space positions
    dvec3 normal[3]; // world-space vertex normals (zero where undefined)
    const DrawItem* item;
};

Triangle setupTriangle(const Geometry& geometry, glm::uvec4 t, const dmat4& viewProjection) {
    Triangle tri{};
    for (int i = 0; i < 3; ++i) {
        std::size_t index = t[i];
        tri.world[i] = dvec3(geometry.positions.at(index));
        tri.normal[i] = index < geometry.normals.size() ? dvec3(geometry.normals[index]) : dvec3(0.0);
        tri.clip[i] = viewProjection * dvec4(tri.world[i], 1.0);
    }
    tri.item = &geometry.items.at(t.w);
    return tri;
}

// 2D homogeneous barycentrics at a point p = (X, Y, 1) of NDC: with M = [v0 v1 v2] the
// matrix whose columns are the vertices' clip-space (x, y, w), not divided by w,
//   q = M^-1 p,   perspective-correct  lambda_i = q_i / sum_j q_j,
//                 screen-linear        mu_i = w_i q_i  (sums to 1: the window-space barycentrics).
// No vertex is ever divided by its w, so this holds for vertices behind the eye too.
struct Barycentrics {
    dvec3 perspective; // lambda
    dvec3 screen;      // mu
};

Barycentrics barycentrics(const Triangle& tri, double ndcX, double ndcY) {
    dvec3 c0(tri.clip[0].x, tri.clip[0].y, tri.clip[0].w);
    dvec3 c1(tri.clip[1].x, tri.clip[1].y, tri.clip[1].w);
    dvec3 c2(tri.clip[2].x, tri.clip[2].y, tri.clip[2].w);
    // The rows of M^-1 are the cross products of pairs of columns over det M.
    dvec3 p(ndcX, ndcY, 1.0);
    double det = glm::dot(c0, glm::cross(c1, c2));
    dvec3 q = dvec3(glm::dot(glm::cross(c1, c2), p), glm::dot(glm::cross(c2, c0), p),
                    glm::dot(glm::cross(c0, c1), p)) /
              det;
    return {q / (q[0] + q[1] + q[2]), dvec3(c0.z, c1.z, c2.z) * q};
}

// Depth z_ndc = sum lambda_i z_i / sum lambda_i w_i (affine in window space), clamped to [0, 1].
double depthAt(const Triangle& tri, const Barycentrics& b) {
    double z = 0.0, w = 0.0;
    for (int i = 0; i < 3; ++i) {
        z += b.perspective[i] * tri.clip[i].z;
        w += b.perspective[i] * tri.clip[i].w;
    }
    return std::clamp(z / w, 0.0, 1.0); // NaN stays NaN and fails every depth test
}

// ---------------------------------------------------------------------------
// Clipping (Sutherland-Hodgman) in homogeneous clip space against the near plane z >= 0
// and the far plane z <= w. A polygon vertex is a point of the original triangle, kept as
// its clip-space barycentric weights lambda; its clip position is sum lambda_i v_i.

using Polygon = std::vector<dvec3>;

dvec4 clipPosition(const Triangle& tri, dvec3 lambda) {
    return lambda[0] * tri.clip[0] + lambda[1] * tri.clip[1] + lambda[2] * tri.clip[2];
}

// Keeps the part of the polygon where dot(plane, clip) >= 0.
Polygon clipAgainst(const Polygon& polygon, const Triangle& tri, dvec4 plane) {
    Polygon out;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        dvec3 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
        double da = glm::dot(plane, clipPosition(tri, a));
        double db = glm::dot(plane, clipPosition(tri, b));
        if (da >= 0.0) out.push_back(a);
        if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
}

Polygon clipTriangle(const Triangle& tri) {
    Polygon polygon = {dvec3(1, 0, 0), dvec3(0, 1, 0), dvec3(0, 0, 1)};
    polygon = clipAgainst(polygon, tri, dvec4(0, 0, 1, 0));  // near: z >= 0
    polygon = clipAgainst(polygon, tri, dvec4(0, 0, -1, 1)); // far:  w - z >= 0
    return polygon;
}

// ---------------------------------------------------------------------------
// Rasterization. Window coordinates (y down, row 0 at the top) in fixed point, 8 fractional bits:
// x = (ndc.x + 1) W / 2, y = (ndc.y + 1) H / 2, times 256, rounded half to even.
// Pixel (x, y) has its centre at (256 x + 128, 256 y + 128).

struct Fixed {
    std::int64_t x, y;
    bool operator==(const Fixed&) const = default;
};

// Edge functions of far-away vertices outgrow 64 bits; their products are exact in 128.
using Wide = __int128;

std::int64_t snap(double windowCoordinate) {
    if (std::isnan(windowCoordinate)) return 0;
    return std::int64_t(std::clamp(std::nearbyint(windowCoordinate * kSubpixels), -kSnapLimit, kSnapLimit));
}

Fixed snapToGrid(dvec4 clip, int width, int height) {
    double x = (clip.x / clip.w + 1.0) * width / 2.0;
    double y = (clip.y / clip.w + 1.0) * height / 2.0;
    return {snap(x), snap(y)};
}

// E(p) for the edge a -> b: twice the signed area of (a, b, p); positive inside a
// polygon of positive area.
Wide edgeFunction(Fixed a, Fixed b, Fixed p) {
    return Wide(b.x - a.x) * (p.y - a.y) - Wide(b.y - a.y) * (p.x - a.x);
}

// Top-left rule, for a polygon of positive area in y-down window coordinates: a "top"
// edge is horizontal and runs right, a "left" edge runs up. Pixel centres exactly on a
// top or left edge are covered; on a right or bottom edge they are not.
bool isTopLeft(Fixed a, Fixed b) {
    std::int64_t dx = b.x - a.x, dy = b.y - a.y;
    return (dy == 0 && dx > 0) || dy < 0;
}

struct Pixel {
    int x, y;
};

// The pixels whose centres the polygon covers. Front-facing (seen counter-clockwise,
// which is negative area with y down) or not, the polygon is turned to positive area
// before the edge tests; with Cull::Back, back faces cover nothing.
std::vector<Pixel> coveredPixels(const Triangle& tri, const Polygon& polygon, int width, int height,
                                 Cull cull) {
    std::vector<Fixed> v;
    for (dvec3 lambda : polygon) {
        Fixed f = snapToGrid(clipPosition(tri, lambda), width, height);
        if (v.empty() || f != v.back()) v.push_back(f); // a zero-length edge would cover nothing
    }
    while (v.size() > 1 && v.front() == v.back())
        v.pop_back();
    if (v.size() < 3) return {};

    Wide twiceArea = 0; // sum of x_i y_{i+1} - x_{i+1} y_i
    for (std::size_t i = 0; i < v.size(); ++i) {
        Fixed a = v[i], b = v[(i + 1) % v.size()];
        twiceArea += Wide(a.x) * b.y - Wide(b.x) * a.y;
    }
    if (twiceArea == 0) return {};                       // degenerate: covers nothing
    if (cull == Cull::Back && twiceArea > 0) return {};  // seen clockwise: a back face
    if (twiceArea < 0) std::reverse(v.begin(), v.end()); // front face: turn to positive area

    std::int64_t minX = v[0].x, maxX = v[0].x, minY = v[0].y, maxY = v[0].y;
    for (Fixed f : v) {
        minX = std::min(minX, f.x), maxX = std::max(maxX, f.x);
        minY = std::min(minY, f.y), maxY = std::max(maxY, f.y);
    }
    // A bounding box one pixel generous, clamped to the image; the edge tests are exact.
    auto first = [](std::int64_t lo, int size) {
        return int(std::clamp(std::floor(lo / kSubpixels) - 1.0, 0.0, size - 1.0));
    };
    auto last = [](std::int64_t hi, int size) {
        return int(std::clamp(std::ceil(hi / kSubpixels), 0.0, size - 1.0));
    };

    std::vector<Pixel> pixels;
    for (int y = first(minY, height); y <= last(maxY, height); ++y) {
        for (int x = first(minX, width); x <= last(maxX, width); ++x) {
            Fixed centre{256 * std::int64_t(x) + 128, 256 * std::int64_t(y) + 128};
            bool inside = true;
            for (std::size_t i = 0; i < v.size() && inside; ++i) {
                Fixed a = v[i], b = v[(i + 1) % v.size()];
                Wide e = edgeFunction(a, b, centre);
                inside = e > 0 || (e == 0 && isTopLeft(a, b));
            }
            if (inside) pixels.push_back({x, y});
        }
    }
    return pixels;
}

// ---------------------------------------------------------------------------
// Fragment functions, one per shading model (spec "Lighting" table). `b` holds the
// interpolation weights the scene asks for: screen-linear mu or perspective-correct lambda.

// constant: no lighting, I = kd.
dvec3 constantFragment(const Triangle& tri) {
    return dvec3(tri.item->material.kd);
}

// flat: the lighting once per facet, at its centroid with the facet normal; every pixel
// of the facet gets that one value.
dvec3 flatFragment(const Scene& scene, const Triangle& tri) {
    dvec3 centroid = (tri.world[0] + tri.world[1] + tri.world[2]) / 3.0;
    dvec3 n = normalizeOrZero(glm::cross(tri.world[1] - tri.world[0], tri.world[2] - tri.world[0]));
    return lighting(scene, tri.item->material, centroid, n);
}

// gouraud: the lighting at each vertex with its vertex normal, then the intensities
// interpolated: Ip = sum b_i I_i.
dvec3 gouraudFragment(const Scene& scene, const Triangle& tri, dvec3 b) {
    dvec3 intensity(0.0);
    for (int i = 0; i < 3; ++i)
        intensity += b[i] * lighting(scene, tri.item->material, tri.world[i], normalizeOrZero(tri.normal[i]));
    return intensity;
}

// phong: the normal and the position interpolated, then the lighting per pixel with
// N = normalise(sum b_i N_i) and P = sum b_i P_i.
dvec3 phongFragment(const Scene& scene, const Triangle& tri, dvec3 b) {
    dvec3 p = b[0] * tri.world[0] + b[1] * tri.world[1] + b[2] * tri.world[2];
    dvec3 n = normalizeOrZero(b[0] * tri.normal[0] + b[1] * tri.normal[1] + b[2] * tri.normal[2]);
    return lighting(scene, tri.item->material, p, n);
}

// ---------------------------------------------------------------------------
// Fast Phong (Bishop and Weimer; spec "Fast Phong").

constexpr double kFastPhongMaxSpreadDeg = 15.0;

// The smallest cosine between the directions of three vectors (-1 when one is zero).
double smallestCosine(dvec3 u0, dvec3 u1, dvec3 u2) {
    dvec3 a = normalizeOrZero(u0), b = normalizeOrZero(u1), c = normalizeOrZero(u2);
    if (a == dvec3(0.0) || b == dvec3(0.0) || c == dvec3(0.0)) return -1.0;
    return std::min({glm::dot(a, b), glm::dot(b, c), glm::dot(c, a)});
}

// The triangle falls back to exact Phong when its vertex normals, or the directions from
// its corners to the eye or to a point or spot light, differ by more than 15 degrees.
bool fastPhongFallback(const Scene& scene, const Triangle& tri) {
    const double minCos = std::cos(glm::radians(kFastPhongMaxSpreadDeg));
    if (!(smallestCosine(tri.normal[0], tri.normal[1], tri.normal[2]) >= minCos)) return true;
    auto spread = [&](dvec3 x) { return smallestCosine(x - tri.world[0], x - tri.world[1], x - tri.world[2]); };
    if (!(spread(dvec3(scene.camera.eye)) >= minCos)) return true;
    for (const Light& light : scene.lights)
        if (light.type != Light::Type::Directional && !(spread(dvec3(light.position)) >= minCos)) return true;
    return false;
}

// The second-order Taylor expansion of N / |N|, N = Nc + s A + t B, about the centroid
// s = t = 0, where (s, t) = (b1 - 1/3, b2 - 1/3).
dvec3 taylorNormal(const Triangle& tri, dvec3 b) {
    const dvec3 nc = (tri.normal[0] + tri.normal[1] + tri.normal[2]) / 3.0;
    const dvec3 A = tri.normal[1] - tri.normal[0], B = tri.normal[2] - tri.normal[0];
    const double m = glm::dot(nc, nc), a = glm::dot(nc, A), c = glm::dot(nc, B);
    const double s = b[1] - 1.0 / 3.0, t = b[2] - 1.0 / 3.0;
    // |N|^2 = m (1 + e), e = e1 + e2 with e1 = 2 (s a + t c) / m and e2 = |s A + t B|^2 / m;
    // 1 / sqrt(1 + e) = 1 - e / 2 + 3 e^2 / 8 - ...; keep the terms up to second order in (s, t).
    const dvec3 linear = s * A + t * B;
    const double e1 = 2.0 * (s * a + t * c) / m, e2 = glm::dot(linear, linear) / m;
    const dvec3 first = linear - nc * (e1 / 2.0);
    const dvec3 second = -linear * (e1 / 2.0) + nc * (-e2 / 2.0 + 3.0 * e1 * e1 / 8.0);
    return (nc + first + second) / std::sqrt(m);
}

// phong-fast: the lighting at the centroid with the expanded normal (not renormalised),
// or exact Phong for a triangle that falls back.
dvec3 phongFastFragment(const Scene& scene, const Triangle& tri, dvec3 b) {
    if (fastPhongFallback(scene, tri)) return phongFragment(scene, tri, b);
    const dvec3 centroid = (tri.world[0] + tri.world[1] + tri.world[2]) / 3.0;
    return lighting(scene, tri.item->material, centroid, taylorNormal(tri, b));
}

// ---------------------------------------------------------------------------
// The debug views and the wireframe (spec "Debug views").

// normals: the interpolated unit normal N = normalise(sum b_i N_i) as 0.5 N + 0.5.
dvec3 normalsFragment(const Triangle& tri, dvec3 b) {
    return 0.5 * normalizeOrZero(b[0] * tri.normal[0] + b[1] * tri.normal[1] + b[2] * tri.normal[2]) + 0.5;
}

// depth: the window depth z as the view distance d = n f / (f - z (f - n)), on a log
// scale from 1 at the near plane to 0 at the far plane.
dvec3 depthFragment(const Scene& scene, double z) {
    const double n = scene.camera.zNear, f = scene.camera.zFar;
    const double d = n * f / (f - z * (f - n));
    return dvec3(std::clamp(1.0 - std::log(d / n) / std::log(f / n), 0.0, 1.0));
}

// triangles: three bytes of the lowbias32 hash of the triangle's index, each in [0.25, 1].
dvec3 trianglesFragment(std::uint32_t index) {
    std::uint32_t h = index;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return 0.25 + 0.75 * dvec3(h & 255u, (h >> 8) & 255u, (h >> 16) & 255u) / 255.0;
}

// The wireframe: the pixel centre's distance in pixels to the nearest of the lines through
// the projected edges (the projective line cross(c_i, c_j) of the clip-space (x, y, w),
// so that vertices behind the eye need no division); white with weight max(1 - d, 0).
dvec3 wireframeOverlay(const Triangle& tri, dvec3 color, int x, int y, int width, int height) {
    double d = HUGE_VAL;
    for (int i = 0; i < 3; ++i) {
        const dvec4 a = tri.clip[i], b = tri.clip[(i + 1) % 3];
        dvec3 l = glm::cross(dvec3(a.x, a.y, a.w), dvec3(b.x, b.y, b.w));
        // In window coordinates (u, v): X = 2 u / width - 1, Y = 2 v / height - 1.
        dvec3 line(2.0 * l.x / width, 2.0 * l.y / height, l.z - l.x - l.y);
        double g = std::hypot(line.x, line.y);
        if (g > 0.0) d = std::min(d, std::abs(glm::dot(line, dvec3(x + 0.5, y + 0.5, 1.0))) / g);
    }
    double weight = std::clamp(1.0 - d, 0.0, 1.0);
    return color + (dvec3(1.0) - color) * weight;
}

dvec3 fragment(const Scene& scene, const Triangle& tri, const Barycentrics& bary, double z, std::uint32_t index) {
    dvec3 b = scene.interpolation == Interpolation::Screen ? bary.screen : bary.perspective;
    switch (tri.item->shading) {
    case Shading::Constant:
        return constantFragment(tri);
    case Shading::Flat:
        return flatFragment(scene, tri);
    case Shading::Gouraud:
        return gouraudFragment(scene, tri, b);
    case Shading::Phong:
        return phongFragment(scene, tri, b);
    case Shading::Normals:
        return normalsFragment(tri, b);
    case Shading::Depth:
        return depthFragment(scene, z);
    case Shading::Triangles:
        return trianglesFragment(index);
    case Shading::PhongFast:
        return phongFastFragment(scene, tri, b);
    }
    return dvec3(0.0);
}

} // namespace

std::size_t fastPhongFallbacks(const Scene& scene, const Geometry& geometry) {
    const dmat4 viewProjection = dmat4(projectionMatrix(scene.camera, scene.width, scene.height)) *
                                 dmat4(viewMatrix(scene.camera));
    std::size_t count = 0;
    for (const glm::uvec4& t : geometry.triangles) {
        Triangle tri = setupTriangle(geometry, t, viewProjection);
        count += tri.item->shading == Shading::PhongFast && fastPhongFallback(scene, tri);
    }
    return count;
}

Image renderReference(const Scene& scene, const Geometry& geometry) {
    const int width = scene.width, height = scene.height;
    // Transparency (spec "Transparency"): every fragment of a transparent triangle, kept
    // per pixel and composited after the opaque surfaces are resolved.
    struct Fragment {
        double depth;
        std::size_t triangle;
        dvec3 color;
        double kt;
    };
    std::vector<std::vector<Fragment>> transparent(std::size_t(width) * height);
    Image image{width, height,
                std::vector<glm::vec4>(std::size_t(width) * height, glm::vec4(scene.background, 1.0f))};
    std::vector<double> depth(image.pixels.size(), 1.0); // a depth of exactly 1 is never drawn

    const dmat4 viewProjection =
        dmat4(projectionMatrix(scene.camera, width, height)) * dmat4(viewMatrix(scene.camera));

    for (std::size_t index = 0; index < geometry.triangles.size(); ++index) {
        Triangle tri = setupTriangle(geometry, geometry.triangles[index], viewProjection);
        for (Pixel px : coveredPixels(tri, clipTriangle(tri), width, height, scene.cull)) {
            // The pixel centre in NDC, where the original triangle's barycentrics are taken.
            double ndcX = 2.0 * (px.x + 0.5) / width - 1.0;
            double ndcY = 2.0 * (px.y + 0.5) / height - 1.0;
            Barycentrics b = barycentrics(tri, ndcX, ndcY);
            double z = depthAt(tri, b);
            const double kt = tri.item->material.transparency;
            if (kt > 0.0) {
                if (!(z < 1.0)) continue; // at or beyond the far plane
                dvec3 color = fragment(scene, tri, b, z, std::uint32_t(index));
                if (scene.wireframe) color = wireframeOverlay(tri, color, px.x, px.y, width, height);
                transparent[std::size_t(px.y) * width + px.x].push_back({z, index, color, kt});
                continue;
            }
            double& stored = depth[std::size_t(px.y) * width + px.x];
            if (!(z < stored)) continue; // smaller wins; on a tie the earlier triangle stays
            stored = z;
            dvec3 color = fragment(scene, tri, b, z, std::uint32_t(index));
            if (scene.wireframe) color = wireframeOverlay(tri, color, px.x, px.y, width, height);
            image.at(px.x, px.y) = glm::vec4(glm::vec3(color), 1.0f);
        }
    }
    // The transparent fragments strictly in front of the opaque surface, nearest first (equal
    // depth: draw order), at most kMaxTransparentLayers of them, front to back:
    // I = (1 - kt1) I1 + kt1 ((1 - kt2) I2 + kt2 (... I_behind)).
    for (std::size_t p = 0; p < transparent.size(); ++p) {
        std::vector<Fragment>& list = transparent[p];
        std::erase_if(list, [&](const Fragment& f) { return !(f.depth < depth[p]); });
        if (list.empty()) continue;
        std::sort(list.begin(), list.end(), [](const Fragment& a, const Fragment& b) {
            return a.depth != b.depth ? a.depth < b.depth : a.triangle < b.triangle;
        });
        if (list.size() > gpu::kMaxTransparentLayers) list.resize(gpu::kMaxTransparentLayers);
        dvec3 sum(0.0);
        double transmitted = 1.0;
        for (const Fragment& f : list) {
            sum += transmitted * (1.0 - f.kt) * f.color;
            transmitted *= f.kt;
        }
        glm::vec4& out = image.pixels[p];
        out = glm::vec4(glm::vec3(sum + transmitted * dvec3(glm::vec3(out))), 1.0f);
    }
    return image;
}

} // namespace vkshade
