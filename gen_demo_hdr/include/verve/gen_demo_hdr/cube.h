// Cube maps in the GL convention: face order, texel directions, exact texel solid angles,
// solid-angle-weighted mip chains and a seamless bilinear/trilinear sampler.
//
// Face order and orientation follow the OpenGL specification (4.6, table 8.19, "Selection of cube
// map images"): faces +X, -X, +Y, -Y, +Z, -Z; for a direction d with major axis ma, the face
// coordinates are s = (sc / |ma| + 1) / 2 and t = (tc / |ma| + 1) / 2 with
//   +X: sc = -z, tc = -y    -X: sc = +z, tc = -y    +Y: sc = +x, tc = +z
//   -Y: sc = +x, tc = -z    +Z: sc = +x, tc = -y    -Z: sc = -x, tc = -y
// Texel (x, y) of a face of size n covers s in [x/n, (x+1)/n] and t in [y/n, (y+1)/n]; row y = 0
// is the first row GL uploads (t = 0). Colours are linear RGB floats, three per texel.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "verve/gen_demo_hdr/float_buffer.h"

namespace verve::ibl {

using Vec3 = std::array<float, 3>;

inline constexpr int kFaces = 6;

// A cube map: 6 faces of size * size RGB float texels, face-major, rows top (t = 0) first.
struct CubeMap {
    std::uint32_t size = 0;
    FloatBuffer rgb;  // 6 * size * size * 3

    CubeMap() = default;
    explicit CubeMap(std::uint32_t face_size)
        : size(face_size), rgb(std::size_t{6} * face_size * face_size * 3, 0.0f) {}
    // The texels uninitialised: for a stage that writes every one (float_buffer.h).
    CubeMap(std::uint32_t face_size, Uninitialised)
        : size(face_size), rgb(std::size_t{6} * face_size * face_size * 3) {}

    std::size_t texel_index(int face, std::uint32_t x, std::uint32_t y) const {
        return ((std::size_t(face) * size + y) * size + x) * 3;
    }
    std::size_t texel_count() const { return std::size_t{6} * size * size; }
};

// The unit direction through face coordinates (a, b) in [-1, 1]^2, a = 2s - 1, b = 2t - 1.
// Coordinates outside [-1, 1] extrapolate on the face's plane (used to build borders).
// Inline, with texel_direction: the per-texel passes (centroids, SH, mips, the brute force)
// call them once per texel, and the call cost about as much as the arithmetic.
namespace detail {
inline Vec3 unit_vector(const Vec3& v) {
    const float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return {v[0] / len, v[1] / len, v[2] / len};
}
}  // namespace detail
inline Vec3 face_direction(int face, float a, float b) {
    // The inverse of the table above: sc = a |ma|, tc = b |ma| with |ma| = 1.
    switch (face) {
        case 0: return detail::unit_vector({1.0f, -b, -a});
        case 1: return detail::unit_vector({-1.0f, -b, a});
        case 2: return detail::unit_vector({a, 1.0f, b});
        case 3: return detail::unit_vector({a, -1.0f, -b});
        case 4: return detail::unit_vector({a, -b, 1.0f});
        default: return detail::unit_vector({-a, -b, -1.0f});
    }
}

// The unit direction through the centre of texel (x, y) of a face of size n.
inline Vec3 texel_direction(int face, std::uint32_t n, std::uint32_t x, std::uint32_t y) {
    const float inv = 2.0f / float(n);
    return face_direction(face, (float(x) + 0.5f) * inv - 1.0f, (float(y) + 0.5f) * inv - 1.0f);
}

// Where a (not necessarily unit, non-zero) direction meets the cube: face and (a, b) in [-1, 1].
struct FaceCoord {
    int face;
    float a;
    float b;
};
FaceCoord direction_to_face(const Vec3& d);

// The exact solid angle (steradians) of texel (x, y) of a face of size n: the integral of the
// area element dA / (1 + a^2 + b^2)^(3/2) over the texel, in closed form
//   Omega = F(a0, b0) - F(a0, b1) - F(a1, b0) + F(a1, b1),  F(a, b) = atan2(a b, sqrt(a^2 + b^2 + 1))
// (the standard projected-area result; the 6 n^2 texels sum to 4 pi up to rounding).
double texel_solid_angle(std::uint32_t n, std::uint32_t x, std::uint32_t y);

// The solid angles of every texel of one face of size n, row-major (identical for all faces).
std::vector<float> face_solid_angles(std::uint32_t n);
// The same in double, computed once per size per process and shared (thread-safe): what
// cube_integral weights by.
const std::vector<double>& face_solid_angles_double(std::uint32_t n);

// Sum over the sphere of value * solid angle, per channel, in double precision, in a fixed order
// (deterministic).
std::array<double, 3> cube_integral(const CubeMap& cube);

// Halves a cube map (size must be >= 2 and even): each texel becomes the solid-angle-weighted
// mean of its 2 x 2 children, so the integral over the sphere is preserved exactly (up to
// rounding).
CubeMap downsample(const CubeMap& cube);

// The mip chain: level 0 is `base`, each next level is `downsample` of the previous one, down to
// size 1. `base.size` must be a power of two.
std::vector<CubeMap> build_mip_chain(CubeMap base);

// Seamless filtered lookups into a cube mip chain. Each face of each level is stored with a
// one-texel border copied from the neighbouring faces, so bilinear filtering crosses face edges
// without seams (corner border texels take the nearest neighbouring texel). Immutable after
// construction and therefore safe to share between threads.
class CubeSampler {
  public:
    CubeSampler() = default;  // no levels
    explicit CubeSampler(const std::vector<CubeMap>& mips);

    std::uint32_t base_size() const { return sizes_.empty() ? 0 : sizes_[0]; }
    int levels() const { return int(sizes_.size()); }

    // Bilinear lookup at one level; `d` need not be normalised but must be non-zero.
    Vec3 bilinear(const Vec3& d, int level) const;
    // The same at a point already projected onto the cube.
    Vec3 bilinear_at(const FaceCoord& fc, int level) const;
    // Trilinear lookup; `lod` is clamped to [0, levels() - 1].
    Vec3 trilinear(const Vec3& d, float lod) const;

  private:
    std::vector<std::uint32_t> sizes_;
    std::vector<FloatBuffer> bordered_;  // per level: 6 * (n + 2)^2 * 3
};

}  // namespace verve::ibl
