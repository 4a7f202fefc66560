// Cube-map geometry, solid angles, mip chains and seamless sampling (see cube.h).
#include "verve/gen_demo_hdr/cube.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include "sphere_integral.h"

namespace verve::ibl {
namespace {

double corner_area(double a, double b) {
    return std::atan2(a * b, std::sqrt(a * a + b * b + 1.0));
}

}  // namespace

FaceCoord direction_to_face(const Vec3& d) {
    const float ax = std::fabs(d[0]);
    const float ay = std::fabs(d[1]);
    const float az = std::fabs(d[2]);
    if (ax >= ay && ax >= az) {
        const float inv = 1.0f / ax;
        return d[0] >= 0 ? FaceCoord{0, -d[2] * inv, -d[1] * inv} : FaceCoord{1, d[2] * inv, -d[1] * inv};
    }
    if (ay >= az) {
        const float inv = 1.0f / ay;
        return d[1] >= 0 ? FaceCoord{2, d[0] * inv, d[2] * inv} : FaceCoord{3, d[0] * inv, -d[2] * inv};
    }
    const float inv = 1.0f / az;
    return d[2] >= 0 ? FaceCoord{4, d[0] * inv, -d[1] * inv} : FaceCoord{5, -d[0] * inv, -d[1] * inv};
}

double texel_solid_angle(std::uint32_t n, std::uint32_t x, std::uint32_t y) {
    const double inv = 2.0 / double(n);
    const double a0 = double(x) * inv - 1.0;
    const double a1 = double(x + 1) * inv - 1.0;
    const double b0 = double(y) * inv - 1.0;
    const double b1 = double(y + 1) * inv - 1.0;
    return corner_area(a0, b0) - corner_area(a0, b1) - corner_area(a1, b0) + corner_area(a1, b1);
}

namespace {

// Every texel's solid angle of a face of size n, in double, row-major: computed once per size
// per process (the F terms on the (n + 1)^2 corner grid, each texel from its four corners: the
// same values as texel_solid_angle, with a quarter of the atan2 calls) and shared, since mips,
// integrals, the overflow spreading and the brute-force tables all ask for the same few sizes.
const std::vector<double>& cached_solid_angles(std::uint32_t n) {
    static std::mutex mutex;
    static std::map<std::uint32_t, std::unique_ptr<const std::vector<double>>> cache;
    const std::lock_guard<std::mutex> lock(mutex);
    auto& slot = cache[n];
    if (!slot) {
        const double inv = 2.0 / double(n);
        std::vector<double> corner(std::size_t(n + 1) * (n + 1));
        for (std::uint32_t y = 0; y <= n; ++y)
            for (std::uint32_t x = 0; x <= n; ++x)
                corner[std::size_t(y) * (n + 1) + x] = corner_area(double(x) * inv - 1.0, double(y) * inv - 1.0);
        auto out = std::make_unique<std::vector<double>>(std::size_t(n) * n);
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x) {
                const double* c0 = &corner[std::size_t(y) * (n + 1) + x];
                const double* c1 = c0 + (n + 1);
                (*out)[std::size_t(y) * n + x] = c0[0] - c1[0] - c0[1] + c1[1];
            }
        slot = std::move(out);
    }
    return *slot;
}

}  // namespace

const std::vector<double>& face_solid_angles_double(std::uint32_t n) {
    return cached_solid_angles(n);
}

std::vector<float> face_solid_angles(std::uint32_t n) {
    const std::vector<double>& omega = cached_solid_angles(n);
    return std::vector<float>(omega.begin(), omega.end());
}

std::array<double, 3> cube_integral(const CubeMap& cube) {
    const std::size_t face_texels = std::size_t(cube.size) * cube.size;
    return detail::sphere_integral(cube.size, [&](int f, std::size_t i, std::size_t c) {
        return cube.rgb[(std::size_t(f) * face_texels + i) * 3 + c];
    });
}

CubeMap downsample(const CubeMap& cube) {
    assert(cube.size >= 2 && cube.size % 2 == 0);
    const std::uint32_t n = cube.size;
    const std::uint32_t h = n / 2;
    const std::vector<float> omega = face_solid_angles(n);
    CubeMap out(h, kUninitialised);  // every texel written below
    // Texels are independent: rows in parallel (small levels are not worth a task each).
    const auto body = [&](std::size_t row) {
        const int f = int(row / h);
        const auto y = std::uint32_t(row % h);
        for (std::uint32_t x = 0; x < h; ++x) {
            double acc[3] = {0, 0, 0};
            double w = 0;
            for (std::uint32_t j = 0; j < 2; ++j)
                for (std::uint32_t i = 0; i < 2; ++i) {
                    const std::uint32_t cx = 2 * x + i;
                    const std::uint32_t cy = 2 * y + j;
                    const double o = omega[std::size_t(cy) * n + cx];
                    const float* p = &cube.rgb[cube.texel_index(f, cx, cy)];
                    for (int c = 0; c < 3; ++c) acc[c] += double(p[c]) * o;
                    w += o;
                }
            float* q = &out.rgb[out.texel_index(f, x, y)];
            for (int c = 0; c < 3; ++c) q[c] = float(acc[c] / w);
        }
    };
    const std::size_t rows = std::size_t(kFaces) * h;
    if (h >= 32) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 8), [&](const auto& r) {
            for (std::size_t row = r.begin(); row != r.end(); ++row) body(row);
        });
    } else {
        for (std::size_t row = 0; row < rows; ++row) body(row);
    }
    return out;
}

std::vector<CubeMap> build_mip_chain(CubeMap base) {
    std::vector<CubeMap> mips;
    mips.push_back(std::move(base));
    while (mips.back().size > 1) mips.push_back(downsample(mips.back()));
    return mips;
}

CubeSampler::CubeSampler(const std::vector<CubeMap>& mips) {
    for (const CubeMap& m : mips) {
        const std::uint32_t n = m.size;
        const std::uint32_t b = n + 2;
        FloatBuffer data(std::size_t(6) * b * b * 3);  // every element written below
        // Faces in parallel: each writes only its own bordered copy.
        tbb::parallel_for(0, kFaces, [&](int f) {
            for (std::uint32_t y = 0; y < b; ++y)
                for (std::uint32_t x = 0; x < b; ++x) {
                    const bool inside = x >= 1 && x <= n && y >= 1 && y <= n;
                    std::size_t src;
                    if (inside) {
                        src = m.texel_index(f, x - 1, y - 1);
                    } else {
                        // The border texel's centre extrapolated on this face's plane lands on
                        // the centre of the neighbouring face's edge texel (to first order).
                        const float inv = 2.0f / float(n);
                        const float a = (float(x) - 0.5f) * inv - 1.0f;
                        const float bb = (float(y) - 0.5f) * inv - 1.0f;
                        const FaceCoord fc = direction_to_face(face_direction(f, a, bb));
                        const auto tx = std::uint32_t(std::clamp(int((fc.a + 1.0f) * 0.5f * float(n)), 0, int(n) - 1));
                        const auto ty = std::uint32_t(std::clamp(int((fc.b + 1.0f) * 0.5f * float(n)), 0, int(n) - 1));
                        src = m.texel_index(fc.face, tx, ty);
                    }
                    float* dst = &data[((std::size_t(f) * b + y) * b + x) * 3];
                    for (int c = 0; c < 3; ++c) dst[c] = m.rgb[src + c];
                }
        });
        sizes_.push_back(n);
        bordered_.push_back(std::move(data));
    }
}

Vec3 CubeSampler::bilinear(const Vec3& d, int level) const {
    return bilinear_at(direction_to_face(d), level);
}

Vec3 CubeSampler::bilinear_at(const FaceCoord& fc, int level) const {
    const std::uint32_t n = sizes_[std::size_t(level)];
    const std::uint32_t b = n + 2;
    // Texel-centre coordinates in the bordered face: centre of interior texel i is at i + 1.
    const float px = std::clamp((fc.a + 1.0f) * 0.5f * float(n) + 0.5f, 0.5f, float(n) + 0.5f);
    const float py = std::clamp((fc.b + 1.0f) * 0.5f * float(n) + 0.5f, 0.5f, float(n) + 0.5f);
    const auto x0 = std::uint32_t(std::min(px, float(n)));
    const auto y0 = std::uint32_t(std::min(py, float(n)));
    const float fx = px - float(x0);
    const float fy = py - float(y0);
    const float* base = bordered_[std::size_t(level)].data() + std::size_t(fc.face) * b * b * 3;
    const float* p00 = base + (std::size_t(y0) * b + x0) * 3;
    const float* p01 = p00 + 3;
    const float* p10 = p00 + std::size_t(b) * 3;
    const float* p11 = p10 + 3;
    Vec3 out;
    for (int c = 0; c < 3; ++c) {
        const float top = p00[c] + (p01[c] - p00[c]) * fx;
        const float bot = p10[c] + (p11[c] - p10[c]) * fx;
        out[std::size_t(c)] = top + (bot - top) * fy;
    }
    return out;
}

Vec3 CubeSampler::trilinear(const Vec3& d, float lod) const {
    const float max_lod = float(levels() - 1);
    lod = std::clamp(lod, 0.0f, max_lod);
    const int l0 = int(lod);
    const float f = lod - float(l0);
    const FaceCoord fc = direction_to_face(d);  // the same face and (a, b) at every level
    const Vec3 a = bilinear_at(fc, l0);
    if (f <= 0.0f || l0 + 1 >= levels()) return a;
    const Vec3 b = bilinear_at(fc, l0 + 1);
    return {a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f};
}

}  // namespace verve::ibl
