// Radiance RGBE decoding (see rgbe.h for the format and what is declined).
#include "verve/gen_demo_hdr/rgbe.h"

#include <tbb/task_group.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <sys/stat.h>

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

// Skips one adaptive-RLE scanline of `width` pixels (4 planes) from `pos`, checking it as
// decode_rle_scanline's bounds need, without decoding: one step a run, not one a pixel, and one
// rarely taken branch a step (the run/literal choice by selects). The serial part of decoding:
// it finds where every scanline starts, so that the scanlines decode in parallel.
bool skip_rle_scanline(std::span<const std::uint8_t> f, std::size_t& pos, std::uint32_t width) {
    for (int c = 0; c < 4; ++c) {
        std::uint32_t x = 0;
        while (x < width) {
            if (pos >= f.size()) return false;
            const std::uint32_t code = f[pos];
            const bool run = code > 128;
            // A run: code - 128 copies of the next byte; else `code` literal bytes follow.
            const std::uint32_t count = run ? code - 128 : code;
            const std::size_t step = run ? 2 : 1 + std::size_t(code);
            if (count == 0 || count > width - x || f.size() - pos < step) return false;
            pos += step;
            x += count;
        }
    }
    return true;
}

// One adaptive-RLE scanline of `width` pixels at `p` into `out` (4 planes of `width` bytes).
// Its bounds were checked by skip_rle_scanline.
void decode_rle_scanline(const std::uint8_t* p, std::uint32_t width, std::uint8_t* out) {
    for (int c = 0; c < 4; ++c) {
        std::uint8_t* plane = out + std::size_t(c) * width;
        std::uint32_t x = 0;
        while (x < width) {
            std::uint32_t count = *p++;
            if (count > 128) {
                count -= 128;
                std::memset(plane + x, *p++, count);
            } else {
                std::memcpy(plane + x, p, count);
                p += count;
            }
            x += count;
        }
    }
}

// Where scanline y starts, and whether it is run-length encoded.
struct Scanline {
    std::size_t start;
    bool rle;
};

// Scanlines [y0, y1) into their rows of `image`; false when a flat one holds an old-style run
// (1, 1, 1, n), which is declined.
bool decode_scanlines(std::span<const std::uint8_t> f, const std::vector<Scanline>& lines, std::uint32_t y0,
                      std::uint32_t y1, const std::array<float, 256>& scale, Image& image) {
    const std::uint32_t w = image.width;
    std::vector<std::uint8_t> planes(std::size_t(w) * 4);
    bool old = false;
    for (std::uint32_t y = y0; y != y1; ++y) {
        float* row = image.rgb.data() + std::size_t(y) * w * 3;
        if (lines[y].rle) {
            decode_rle_scanline(f.data() + lines[y].start, w, planes.data());
            for (std::uint32_t x = 0; x < w; ++x) {
                const float s = scale[planes[3 * std::size_t(w) + x]];
                row[x * 3] = float(planes[x]) * s;
                row[x * 3 + 1] = float(planes[std::size_t(w) + x]) * s;
                row[x * 3 + 2] = float(planes[2 * std::size_t(w) + x]) * s;
            }
            continue;
        }
        for (std::uint32_t x = 0; x < w; ++x) {
            const std::uint8_t* p = f.data() + lines[y].start + std::size_t(x) * 4;
            old |= p[0] == 1 && p[1] == 1 && p[2] == 1;
            const float s = scale[p[3]];
            row[x * 3] = float(p[0]) * s;
            row[x * 3 + 1] = float(p[1]) * s;
            row[x * 3 + 2] = float(p[2]) * s;
        }
    }
    return !old;
}

// Scanlines per decoding task: a 1k equirect's 512 in 32 tasks.
constexpr std::uint32_t kBandLines = 16;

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

    // Every texel is written below, or the image is dropped: no zero-fill (float_buffer.h).
    Image image(w, h, kUninitialised);
    // This thread finds where the scanlines start (a scanline's length is known only once parsed);
    // every band of kBandLines found goes to a task that decodes it meanwhile. Each texel is the
    // same float whatever the split, and the checks are those of a serial decoder: a structural
    // error stops the scan, an old-style run fails its band; either declines the file.
    std::vector<Scanline> lines(h);
    std::atomic<bool> declined{false};
    tbb::task_group bands;
    const auto decode_band = [&](std::uint32_t y0, std::uint32_t y1) {
        bands.run([&, y0, y1] {
            if (!decode_scanlines(f, lines, y0, y1, scale, image)) declined.store(true, std::memory_order_relaxed);
        });
    };
    const bool rle_possible = w >= 8 && w < 32768;
    bool flat = false;  // once a scanline is flat, the rest of the file is (Ward's rule)
    bool ok = true;
    std::uint32_t band = 0;
    for (std::uint32_t y = 0; y < h && ok; ++y) {
        if (!flat && rle_possible) {
            if (f.size() - pos < 4) {
                ok = false;
                break;
            }
            const std::uint8_t* p = f.data() + pos;
            if (p[0] == 2 && p[1] == 2 && (p[2] & 0x80) == 0) {
                lines[y] = {pos + 4, true};
                pos += 4;
                ok = (std::uint32_t(p[2]) << 8 | p[3]) == w && skip_rle_scanline(f, pos, w);
            } else {
                flat = true;
            }
        } else {
            flat = true;
        }
        if (ok && flat) {
            if ((f.size() - pos) / 4 < w) {
                ok = false;
                break;
            }
            lines[y] = {pos, false};
            pos += std::size_t(w) * 4;
        }
        if (ok && y + 1 - band == kBandLines) {
            decode_band(band, y + 1);
            band = y + 1;
        }
    }
    if (ok && band < h) decode_band(band, h);
    bands.wait();  // also on a decline: the tasks read `f` and `lines`
    if (!ok || declined.load()) return std::nullopt;
    return image;
}

std::optional<Image> read_rgbe(const std::filesystem::path& path) {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) return std::nullopt;
    // Uninitialised (float_buffer.h): fread writes what is kept.
    std::vector<std::uint8_t, DefaultInitAllocator<std::uint8_t>> bytes(2);
    std::optional<Image> out;
    if (std::fread(bytes.data(), 1, 2, file) == 2 && bytes[0] == '#' && bytes[1] == '?') {
        // The size is a hint only (pipes and special files have none, a file may grow): a first
        // block one byte larger than the rest of a regular file, so that it is read in one call
        // (fread returns less than asked only at the end or on an error), then 1 MB blocks.
        struct stat st {};
        const bool sized = ::fstat(::fileno(file), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 2;
        std::size_t have = 2;
        for (std::size_t block = sized ? std::size_t(st.st_size) - 1 : std::size_t(1) << 20;;
             block = std::size_t(1) << 20) {
            bytes.resize(have + block);
            const std::size_t got = std::fread(bytes.data() + have, 1, block, file);
            have += got;
            if (got < block) break;
        }
        bytes.resize(have);
        if (!std::ferror(file)) out = decode_rgbe(bytes);
    }
    std::fclose(file);
    return out;
}

}  // namespace verve::ibl
