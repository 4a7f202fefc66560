// Radiance RGBE decoding (see rgbe.h for the format and what is declined).
#include "verve/gen_demo_hdr/rgbe.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace verve::ibl {
namespace {

constexpr std::uint64_t kMaxTexels = std::uint64_t(1) << 27;  // 16k x 8k; larger: OpenImageIO decides

// Reads one '\n'-terminated line starting at `pos`; nullopt at the end of the data.
std::optional<std::string_view> next_line(std::span<const std::uint8_t> f, std::size_t& pos) {
    const std::size_t start = pos;
    while (pos < f.size() && f[pos] != '\n') ++pos;
    if (pos >= f.size()) return std::nullopt;
    ++pos;
    return std::string_view(reinterpret_cast<const char*>(f.data() + start), pos - 1 - start);
}

// A header value that must equal 1 (GAMMA, EXPOSURE): anything else is declined.
bool is_one(std::string_view value) {
    const std::string s(value);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    return end != s.c_str() && v == 1.0;
}

// "-Y H +X W" with 1 <= W, H; the only orientation accepted.
bool parse_resolution(std::string_view line, std::uint32_t& w, std::uint32_t& h) {
    const std::string s(line);
    unsigned long hh = 0, ww = 0;
    int used = 0;
    if (std::sscanf(s.c_str(), "-Y %lu +X %lu%n", &hh, &ww, &used) != 2 || std::size_t(used) != s.size()) return false;
    if (hh == 0 || ww == 0 || hh > 65535 || ww > 65535) return false;
    w = std::uint32_t(ww);
    h = std::uint32_t(hh);
    return true;
}

// One adaptive-RLE scanline of `width` pixels into `out` (4 planes of `width` bytes).
bool decode_rle_scanline(std::span<const std::uint8_t> f, std::size_t& pos, std::uint32_t width, std::uint8_t* out) {
    for (int c = 0; c < 4; ++c) {
        std::uint8_t* plane = out + std::size_t(c) * width;
        std::uint32_t x = 0;
        while (x < width) {
            if (pos >= f.size()) return false;
            std::uint32_t count = f[pos++];
            if (count > 128) {
                count -= 128;
                if (count > width - x || pos >= f.size()) return false;
                const std::uint8_t v = f[pos++];
                for (std::uint32_t k = 0; k < count; ++k) plane[x++] = v;
            } else {
                if (count == 0 || count > width - x || f.size() - pos < count) return false;
                for (std::uint32_t k = 0; k < count; ++k) plane[x++] = f[pos++];
            }
        }
    }
    return true;
}

}  // namespace

std::optional<Image> decode_rgbe(std::span<const std::uint8_t> f) {
    std::size_t pos = 0;
    const auto magic = next_line(f, pos);
    if (!magic || !magic->starts_with("#?")) return std::nullopt;
    for (;;) {
        const auto line = next_line(f, pos);
        if (!line) return std::nullopt;
        if (line->empty()) break;
        if (line->starts_with("FORMAT=")) {
            if (line->substr(7) != "32-bit_rle_rgbe") return std::nullopt;  // absent: RGBE, Radiance's default
        } else if (line->starts_with("GAMMA=")) {
            if (!is_one(line->substr(6))) return std::nullopt;
        } else if (line->starts_with("EXPOSURE=")) {
            if (!is_one(line->substr(9))) return std::nullopt;
        }
        // Other lines (comments, SOFTWARE, PRIMARIES, VIEW, ...) do not change the pixels, and
        // OpenImageIO ignores them too.
    }
    const auto res = next_line(f, pos);
    std::uint32_t w = 0, h = 0;
    if (!res || !parse_resolution(*res, w, h)) return std::nullopt;
    if (std::uint64_t(w) * h > kMaxTexels) return std::nullopt;
    // Each scanline takes at least 4 bytes, or with RLE 4 + 8 * ceil(w / 127): refuse a size the
    // data cannot hold before allocating for it.
    const std::uint64_t min_line =
        (w >= 8 && w < 32768) ? 4 + 8 * ((std::uint64_t(w) + 126) / 127) : 4 * std::uint64_t(w);
    if (std::uint64_t(h) * std::min<std::uint64_t>(min_line, 4 * std::uint64_t(w)) > f.size() - pos)
        return std::nullopt;

    // m * 2^(e - 136) is exact in float for every m, e (m has 8 bits; 2^-136 * m is a float subnormal
    // at worst, on the 2^-149 grid), so a table of the 256 factors gives the exact products.
    std::array<float, 256> scale{};
    for (int e = 1; e < 256; ++e) scale[std::size_t(e)] = std::ldexp(1.0f, e - 136);

    Image image(w, h);
    std::vector<std::uint8_t> planes(std::size_t(w) * 4);
    bool flat = false;  // once a scanline is flat, the rest of the file is (Ward's rule)
    for (std::uint32_t y = 0; y < h; ++y) {
        float* row = image.rgb.data() + std::size_t(y) * w * 3;
        const bool rle_possible = w >= 8 && w < 32768;
        if (!flat && rle_possible) {
            if (f.size() - pos < 4) return std::nullopt;
            const std::uint8_t* p = f.data() + pos;
            if (p[0] == 2 && p[1] == 2 && (p[2] & 0x80) == 0) {
                if ((std::uint32_t(p[2]) << 8 | p[3]) != w) return std::nullopt;
                pos += 4;
                if (!decode_rle_scanline(f, pos, w, planes.data())) return std::nullopt;
                for (std::uint32_t x = 0; x < w; ++x) {
                    const float s = scale[planes[3 * std::size_t(w) + x]];
                    row[x * 3] = float(planes[x]) * s;
                    row[x * 3 + 1] = float(planes[std::size_t(w) + x]) * s;
                    row[x * 3 + 2] = float(planes[2 * std::size_t(w) + x]) * s;
                }
                continue;
            }
        }
        flat = true;
        if ((f.size() - pos) / 4 < w) return std::nullopt;
        for (std::uint32_t x = 0; x < w; ++x) {
            const std::uint8_t* p = f.data() + pos + std::size_t(x) * 4;
            if (p[0] == 1 && p[1] == 1 && p[2] == 1) return std::nullopt;  // old-style run: declined
            const float s = scale[p[3]];
            row[x * 3] = float(p[0]) * s;
            row[x * 3 + 1] = float(p[1]) * s;
            row[x * 3 + 2] = float(p[2]) * s;
        }
        pos += std::size_t(w) * 4;
    }
    return image;
}

std::optional<Image> read_rgbe(const std::filesystem::path& path) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) return std::nullopt;
    std::vector<std::uint8_t> bytes(2);
    std::optional<Image> out;
    if (std::fread(bytes.data(), 1, 2, file) == 2 && bytes[0] == '#' && bytes[1] == '?') {
        // Read the rest in large blocks (the size is not trusted from a seek: pipes and
        // special files may not have one).
        std::size_t have = 2;
        for (;;) {
            bytes.resize(have + (std::size_t(1) << 20));
            const std::size_t got = std::fread(bytes.data() + have, 1, bytes.size() - have, file);
            have += got;
            if (got == 0) break;
        }
        bytes.resize(have);
        if (!std::ferror(file)) out = decode_rgbe(bytes);
    }
    std::fclose(file);
    return out;
}

}  // namespace verve::ibl
