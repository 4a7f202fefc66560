// OpenEXR's structure checked against the file's size (see exr_layout.h for what and why).
#include "exr_layout.h"

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace verve::ibl {
namespace {

constexpr std::array<std::uint32_t, 10> kLinesPerChunk = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
constexpr std::array<const char*, 10> kCompressionNames = {"none",  "rle", "zips", "zip",  "piz",
                                                           "pxr24", "b44", "b44a", "dwaa", "dwab"};
constexpr std::int64_t kMaxCoordinate = std::int64_t(1) << 30;  // OpenEXR's own data window limit
constexpr std::uint32_t kTiledFlag = 0x200, kLongNamesFlag = 0x400, kDeepFlag = 0x800, kMultiPartFlag = 0x1000;

Error refuse(std::string code, std::uint64_t offset, std::string text) {
    Error e{diag::ExitCode::InvalidInput, std::move(code), std::move(text)};
    e.offset = offset;
    return e;
}

std::uint64_t read_le(std::span<const std::uint8_t> file, std::uint64_t at, int bytes) {
    std::uint64_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | file[at + std::uint64_t(i)];
    return v;
}
std::int32_t read_i32(std::span<const std::uint8_t> file, std::uint64_t at) {
    return std::int32_t(std::uint32_t(read_le(file, at, 4)));
}

struct Channel {
    int type = 0;  // 0 UINT, 1 HALF, 2 FLOAT
    std::int64_t x_sampling = 1, y_sampling = 1;
};

// One part's header: the attributes this check needs, with where each one starts.
struct PartHeader {
    std::uint64_t at = 0;
    std::optional<std::uint64_t> channels_at, compression_at, window_at, tiles_at, type_at, count_at;
    std::vector<Channel> channels;
    int compression = 0;
    std::array<std::int32_t, 4> window{};  // min x, min y, max x, max y
    std::uint32_t tile_w = 0, tile_h = 0;
    int level_mode = 0, rounding = 0;  // 0 ONE_LEVEL, 1 MIPMAP, 2 RIPMAP; 0 down, 1 up
    std::string type;
    std::int32_t chunk_count = 0;
    bool tiled = false, deep = false;
};

// Reads a 0-terminated name of at most `limit` characters at `pos`; nullopt when unterminated.
std::optional<std::string_view> read_name(std::span<const std::uint8_t> file, std::uint64_t& pos, std::size_t limit) {
    const std::uint64_t end = std::min<std::uint64_t>(file.size(), pos + limit + 1);
    for (std::uint64_t i = pos; i < end; ++i)
        if (file[i] == 0) {
            std::string_view s(reinterpret_cast<const char*>(file.data() + pos), i - pos);
            pos = i + 1;
            return s;
        }
    return std::nullopt;
}

// OpenEXR 3.1 reads these types by their layout, not by the attribute's size: any other size would
// leave it reading the next attributes from the wrong place (and allocating what garbage claims).
constexpr std::array<std::pair<std::string_view, std::int32_t>, 24> kFixedSizeTypes = {{
    {"box2i", 16},
    {"box2f", 16},
    {"chromaticities", 32},
    {"compression", 1},
    {"deepImageState", 1},
    {"double", 8},
    {"envmap", 1},
    {"float", 4},
    {"int", 4},
    {"keycode", 28},
    {"lineOrder", 1},
    {"m33f", 36},
    {"m33d", 72},
    {"m44f", 64},
    {"m44d", 128},
    {"rational", 8},
    {"tiledesc", 9},
    {"timecode", 8},
    {"v2i", 8},
    {"v2f", 8},
    {"v2d", 16},
    {"v3i", 12},
    {"v3f", 12},
    {"v3d", 24},
}};

// The attribute value at [at, end) of a type OpenEXR reads by its own layout (fixed sizes, a channel
// list up to its empty name, a preview's w x h pixels, a string vector's lengths) fills exactly
// its size; nullopt when it does (or when the type is read by its size).
std::optional<std::string> value_misfit(std::span<const std::uint8_t> file, std::string_view type, std::uint64_t at,
                                        std::uint64_t end) {
    const std::uint64_t size = end - at;
    for (const auto& [name, bytes] : kFixedSizeTypes)
        if (type == name)
            return size == std::uint64_t(bytes)
                       ? std::nullopt
                       : std::optional<std::string>(" should be " + std::to_string(bytes) + " bytes");
    if (type == "preview") {
        if (size < 8) return " is shorter than a preview's size";
        const std::uint64_t w = read_le(file, at, 4), h = read_le(file, at + 4, 4);
        if ((size - 8) % 4 != 0 || w * h != (size - 8) / 4)
            return " does not hold the " + std::to_string(w) + " x " + std::to_string(h) + " preview it claims";
    } else if (type == "stringvector") {
        for (std::uint64_t pos = at; pos < end;) {
            if (end - pos < 4) return " ends inside a string's length";
            const std::int32_t n = read_i32(file, pos);
            pos += 4;
            if (n < 0 || std::uint64_t(n) > end - pos) return " has a string that runs past the attribute";
            pos += std::uint64_t(n);
        }
    }
    return std::nullopt;
}

// The channel list at [value, end) of the attribute starting at `at`.
Result<std::vector<Channel>> parse_channels(std::span<const std::uint8_t> file, std::uint64_t at, std::uint64_t value,
                                            std::uint64_t end) {
    std::vector<Channel> out;
    std::uint64_t pos = value;
    for (;;) {
        if (pos >= end) return refuse("BadExrHeader", at, "the channel list runs past its attribute");
        if (file[pos] == 0) {
            if (pos + 1 != end) return refuse("BadExrHeader", at, "the channel list ends before its attribute does");
            return out;
        }
        const std::uint64_t entry = pos;
        const auto name = read_name(file.first(end), pos, 255);
        if (!name || end - pos < 16) return refuse("BadExrHeader", entry, "a channel runs past its attribute");
        Channel c;
        c.type = read_i32(file, pos);
        c.x_sampling = read_i32(file, pos + 8);
        c.y_sampling = read_i32(file, pos + 12);
        if (c.type < 0 || c.type > 2)
            return refuse("BadExrHeader", entry,
                          "channel '" + std::string(*name) + "' has pixel type " + std::to_string(c.type) +
                              " (OpenEXR has 0 UINT, 1 HALF, 2 FLOAT)");
        if (c.x_sampling < 1 || c.y_sampling < 1)
            return refuse("BadExrHeader", entry, "channel '" + std::string(*name) + "' has a sampling below 1");
        out.push_back(c);
        pos += 16;
    }
}

// The attributes of one header from `pos` to its terminating 0 byte (pos ends after it).
Result<PartHeader> parse_header(std::span<const std::uint8_t> file, std::uint64_t& pos, std::size_t name_limit) {
    PartHeader h;
    h.at = pos;
    for (;;) {
        if (pos >= file.size()) return refuse("BadExrHeader", h.at, "the header runs past the end of the file");
        if (file[pos] == 0) {
            ++pos;
            return h;
        }
        const std::uint64_t at = pos;
        const auto name = read_name(file, pos, name_limit);
        const auto type = name ? read_name(file, pos, name_limit) : std::nullopt;
        if (!type || file.size() - pos < 4)
            return refuse("BadExrHeader", at, "an attribute runs past the end of the file");
        const std::int32_t size = read_i32(file, pos);
        pos += 4;
        const std::string what = "attribute '" + std::string(*name) + "' (" + std::string(*type) + ")";
        if (size < 0 || std::uint64_t(size) > file.size() - pos)
            return refuse("BadExrHeader", at,
                          what + " claims " + std::to_string(size) + " bytes; the file has " +
                              std::to_string(file.size() - pos) + " after it");
        const std::uint64_t value = pos, end = pos + std::uint64_t(size);
        pos = end;
        auto expect = [&](std::string_view t, std::int64_t bytes) -> std::optional<Error> {
            if (*type == t && (bytes < 0 || size == bytes)) return std::nullopt;
            return refuse("BadExrHeader", at,
                          what + " should be " + std::string(t) +
                              (bytes < 0 ? std::string() : " of " + std::to_string(bytes) + " bytes"));
        };
        if (auto misfit = value_misfit(file, *type, value, end)) return refuse("BadExrHeader", at, what + *misfit);
        if (*type == "chlist") {  // every one, as OpenEXR parses every one
            auto channels = parse_channels(file, at, value, end);
            if (!channels) return channels.error();
            if (*name == "channels") h.channels = std::move(*channels), h.channels_at = at;
        }
        if (*name == "channels") {
            if (auto bad = expect("chlist", -1)) return *bad;
        } else if (*name == "compression") {
            if (auto bad = expect("compression", 1)) return *bad;
            h.compression = file[value];
            h.compression_at = at;
        } else if (*name == "dataWindow") {
            if (auto bad = expect("box2i", 16)) return *bad;
            for (std::size_t i = 0; i < 4; ++i) h.window[i] = read_i32(file, value + 4 * i);
            h.window_at = at;
        } else if (*name == "tiles") {
            if (auto bad = expect("tiledesc", 9)) return *bad;
            h.tile_w = std::uint32_t(read_le(file, value, 4));
            h.tile_h = std::uint32_t(read_le(file, value + 4, 4));
            h.level_mode = file[value + 8] & 0xf;
            h.rounding = file[value + 8] >> 4;
            h.tiles_at = at;
        } else if (*name == "type") {
            if (auto bad = expect("string", -1)) return *bad;
            h.type.assign(reinterpret_cast<const char*>(file.data() + value), std::size_t(size));
            h.type_at = at;
        } else if (*name == "chunkCount") {
            if (auto bad = expect("int", 4)) return *bad;
            h.chunk_count = read_i32(file, value);
            h.count_at = at;
        }
    }
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    return a / b - ((a % b != 0) && ((a < 0) != (b < 0)));
}
// How many multiples of s lie in [lo, hi].
std::uint64_t multiples(std::int64_t lo, std::int64_t hi, std::int64_t s) {
    return std::uint64_t(floor_div(hi, s) - floor_div(lo - 1, s));
}
std::uint64_t sample_bytes(int type) {
    return type == 1 ? 2 : 4;
}

std::uint32_t level_count(std::uint64_t n, int rounding) {
    std::uint32_t floor_log = 0;
    while ((n >> (floor_log + 1)) != 0) ++floor_log;
    const bool exact = (std::uint64_t(1) << floor_log) == n;
    return floor_log + 1 + ((rounding == 1 && !exact) ? 1 : 0);
}
std::uint64_t level_size(std::uint64_t n, std::uint32_t level, int rounding) {
    const std::uint64_t s = rounding == 1 ? (n + (std::uint64_t(1) << level) - 1) >> level : n >> level;
    return std::max<std::uint64_t>(s, 1);
}

// A tiled part's tiles in table order: levels (ly major, lx minor for RIPMAP), then rows of tiles.
struct Tile {
    std::int32_t tx, ty, lx, ly;
    std::uint64_t w, h;  // clipped to the level
};
template <class F>
void for_each_tile(const PartHeader& p, std::uint64_t w, std::uint64_t h, F&& f) {
    const std::uint32_t nx = p.level_mode == 0 ? 1 : level_count(p.level_mode == 1 ? std::max(w, h) : w, p.rounding);
    const std::uint32_t ny = p.level_mode == 0 ? 1 : level_count(p.level_mode == 1 ? std::max(w, h) : h, p.rounding);
    for (std::uint32_t ly = 0; ly < ny; ++ly)
        for (std::uint32_t lx = 0; lx < nx; ++lx) {
            if (p.level_mode == 1 && lx != ly) continue;
            const std::uint64_t lw = level_size(w, lx, p.rounding), lh = level_size(h, ly, p.rounding);
            for (std::uint64_t y = 0; y < lh; y += p.tile_h)
                for (std::uint64_t x = 0; x < lw; x += p.tile_w)
                    if (!f(Tile{std::int32_t(x / p.tile_w), std::int32_t(y / p.tile_h), std::int32_t(lx),
                                std::int32_t(ly), std::min<std::uint64_t>(p.tile_w, lw - x),
                                std::min<std::uint64_t>(p.tile_h, lh - y)}))
                        return;
        }
}

// Checks one part's geometry against the file's size and returns its chunk count.
Result<std::uint64_t> check_part(PartHeader& p, std::size_t index, bool multipart, std::uint32_t version,
                                 std::uint64_t file_size) {
    const std::string part = "part " + std::to_string(index);
    if (multipart) {
        if (!p.type_at || !p.count_at)
            return refuse("BadExrHeader", p.at, part + " has no type or chunkCount attribute");
        if (p.type == "tiledimage" || p.type == "deeptile")
            p.tiled = true;
        else if (p.type != "scanlineimage" && p.type != "deepscanline")
            return refuse("BadExrHeader", *p.type_at, part + " has the unknown type '" + p.type + "'");
        p.deep = p.type.starts_with("deep");
    } else {
        p.tiled = (version & kTiledFlag) != 0 || p.type == "deeptile";
        p.deep = (version & kDeepFlag) != 0;
    }
    if (!p.channels_at || !p.compression_at || !p.window_at || (p.tiled && !p.tiles_at))
        return refuse(
            "BadExrHeader", p.at,
            part + " lacks a required attribute (channels, compression, dataWindow" + (p.tiled ? ", tiles)" : ")"));
    if (p.compression >= int(kLinesPerChunk.size()))
        return refuse("BadExrHeader", *p.compression_at,
                      part + " has compression " + std::to_string(p.compression) + ", unknown to this OpenEXR");
    const auto& wnd = p.window;
    for (const std::int32_t c : wnd)
        if (std::int64_t(c) >= kMaxCoordinate || std::int64_t(c) <= -kMaxCoordinate)
            return refuse("BadExrHeader", *p.window_at, part + "'s dataWindow has a coordinate beyond +-2^30");
    if (wnd[2] < wnd[0] || wnd[3] < wnd[1])
        return refuse("BadExrHeader", *p.window_at, part + "'s dataWindow is inverted (max below min)");
    const std::uint64_t w = std::uint64_t(wnd[2] - wnd[0]) + 1, h = std::uint64_t(wnd[3] - wnd[1]) + 1;
    const std::string size_text = std::to_string(w) + " x " + std::to_string(h);
    if (w * h > kMaxExrTexels)
        return refuse("ExrTooLarge", *p.window_at, part + "'s dataWindow is " + size_text + ", above 2^28 texels");
    // Everything the pixels need, against all the file could hold at the method's largest ratio.
    const std::uint64_t ratio = exr_max_ratio(p.compression);
    const char* method = kCompressionNames[std::size_t(p.compression)];
    std::uint64_t needed = 0, pixel_bytes = 0;
    for (const Channel& c : p.channels) {
        needed +=
            sample_bytes(c.type) * multiples(wnd[0], wnd[2], c.x_sampling) * multiples(wnd[1], wnd[3], c.y_sampling);
        pixel_bytes += sample_bytes(c.type);
    }
    if (p.deep) needed = 4 * w * h;  // one sample count a pixel
    if (needed > ratio * file_size)
        return refuse("ExrTooLarge", *p.window_at,
                      part + "'s " + size_text + " pixels need " + std::to_string(needed) + " bytes; a " +
                          std::to_string(file_size) + "-byte file holds at most " + std::to_string(ratio * file_size) +
                          " with " + method + " (" + std::to_string(ratio) + ":1)");
    std::uint64_t count = 0;
    if (!p.tiled) {
        count = (h + kLinesPerChunk[std::size_t(p.compression)] - 1) / kLinesPerChunk[std::size_t(p.compression)];
    } else {
        if (p.tile_w < 1 || p.tile_h < 1 || p.tile_w > 0x7fffffffu || p.tile_h > 0x7fffffffu || p.level_mode > 2 ||
            p.rounding > 1)
            return refuse("BadExrHeader", *p.tiles_at, part + "'s tile description is invalid");
        if (std::uint64_t(p.tile_w) * p.tile_h > kMaxExrTexels)
            return refuse("ExrTooLarge", *p.tiles_at,
                          part + "'s " + std::to_string(p.tile_w) + " x " + std::to_string(p.tile_h) +
                              " tiles are above 2^28 texels");
        const std::uint64_t tile_bytes = std::uint64_t(p.tile_w) * p.tile_h * std::max<std::uint64_t>(pixel_bytes, 1);
        if (tile_bytes > std::max(kExrTileAllowance, ratio * file_size))
            return refuse("ExrTooLarge", *p.tiles_at,
                          part + "'s " + std::to_string(p.tile_w) + " x " + std::to_string(p.tile_h) + " tiles need " +
                              std::to_string(tile_bytes) + " bytes each; the file could not hold one");
        for_each_tile(p, w, h, [&](const Tile&) { return ++count <= file_size / 8; });
    }
    // A count above file_size / 8 was not finished: the caller finds its table truncated.
    if (p.count_at && count <= file_size / 8 && std::uint64_t(std::int64_t(p.chunk_count)) != count)
        return refuse(
            "BadExrChunkCount", *p.count_at,
            part + " claims " + std::to_string(p.chunk_count) + " chunks; its geometry has " + std::to_string(count));
    return count;
}

}  // namespace

std::uint64_t exr_max_ratio(int compression) {
    constexpr std::array<std::uint64_t, 10> kRatio = {1, 64, 1032, 1032, 1024, 1376, 32, 32, 131072, 131072};
    return compression >= 0 && compression < int(kRatio.size()) ? kRatio[std::size_t(compression)] : 0;
}

Result<ExrLayout> check_exr_layout(std::span<const std::uint8_t> file) {
    if (file.size() < 8 || read_le(file, 0, 4) != 0x01312f76u)
        return refuse("BadExrHeader", 0, "no OpenEXR magic number");
    const std::uint32_t version = std::uint32_t(read_le(file, 4, 4));
    if ((version & 0xff) != 2 ||
        (version & ~std::uint32_t(0xff | kTiledFlag | kLongNamesFlag | kDeepFlag | kMultiPartFlag)))
        return refuse("BadExrHeader", 4, "version word " + std::to_string(version) + " is not OpenEXR 2's");
    const bool multipart = (version & kMultiPartFlag) != 0;
    const std::size_t name_limit = (version & kLongNamesFlag) ? 255 : 31;
    std::uint64_t pos = 8;
    std::vector<PartHeader> parts;
    do {
        auto header = parse_header(file, pos, name_limit);
        if (!header) return header.error();
        parts.push_back(std::move(*header));
    } while (multipart && pos < file.size() && file[pos] != 0);
    if (multipart) ++pos;  // the empty header that ends the list
    // Every part's table (they follow one another), before any of them is read.
    const std::uint64_t tables_at = pos;
    std::uint64_t entries = 0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        auto count = check_part(parts[i], i, multipart, version, file.size());
        if (!count) return count.error();
        if (pos > file.size() || *count > (file.size() - pos) / 8)
            return refuse("BadExrOffsets", std::min<std::uint64_t>(pos, file.size()),
                          "part " + std::to_string(i) + "'s offset table (" + std::to_string(*count) +
                              " entries) runs past the end of the file");
        if (i == 0) entries = *count;
        pos += 8 * *count;
    }
    const std::uint64_t chunks_at = pos;
    const PartHeader& p = parts[0];
    ExrLayout out;
    out.tiled = p.tiled;
    out.deep = p.deep;
    out.min_x = p.window[0], out.min_y = p.window[1], out.max_x = p.window[2], out.max_y = p.window[3];
    out.block_rows = p.tiled ? p.tile_h : kLinesPerChunk[std::size_t(p.compression)];
    const std::uint64_t w = std::uint64_t(out.max_x - out.min_x) + 1, h = std::uint64_t(out.max_y - out.min_y) + 1;
    out.level0_tiles_x = p.tiled ? std::uint32_t((w + p.tile_w - 1) / p.tile_w) : 0;
    out.chunk_offsets.resize(entries);
    for (std::uint64_t i = 0; i < entries; ++i) out.chunk_offsets[i] = read_le(file, tables_at + 8 * i, 8);
    if (p.deep) return out;  // declined by exr.h: its chunks are not read here

    // Part 0's chunks: each where its entry says, for the row or tile the entry stands for, whole.
    const std::uint64_t ratio = exr_max_ratio(p.compression);
    std::vector<std::pair<std::uint64_t, std::uint64_t>> spans;
    spans.reserve(entries);
    std::optional<Error> failure;
    std::uint64_t index = 0;
    auto check_chunk = [&](const std::array<std::int32_t, 4>& coords, int ncoords, std::uint64_t decoded) {
        const std::uint64_t entry_at = tables_at + 8 * index, at = out.chunk_offsets[index];
        const std::string name = "chunk " + std::to_string(index);
        const std::uint64_t head = (multipart ? 4 : 0) + 4 * std::uint64_t(ncoords) + 4;
        if (at < chunks_at || at >= file.size() || file.size() - at < head) {
            failure = refuse("BadExrOffsets", entry_at,
                             name + "'s offset " + std::to_string(at) + " is outside the chunks (bytes " +
                                 std::to_string(chunks_at) + " to " + std::to_string(file.size()) + ")");
            return false;
        }
        std::uint64_t q = at;
        if (multipart && read_i32(file, q) != 0) {
            failure = refuse("BadExrChunk", at, name + " belongs to part " + std::to_string(read_i32(file, q)));
            return false;
        }
        q += multipart ? 4 : 0;
        for (int k = 0; k < ncoords; ++k, q += 4)
            if (read_i32(file, q) != coords[std::size_t(k)]) {
                failure = refuse("BadExrChunk", at,
                                 name + " is for " + (p.tiled ? "tile coordinate " : "row ") +
                                     std::to_string(read_i32(file, q)) + ", its table entry for " +
                                     std::to_string(coords[std::size_t(k)]));
                return false;
            }
        const std::int32_t stored = read_i32(file, q);
        q += 4;
        if (stored < 0 || std::uint64_t(stored) > file.size() - q) {
            failure = refuse(stored < 0 ? "BadExrChunk" : "TruncatedExr", at,
                             name + "'s " + std::to_string(stored) + " stored bytes at byte " + std::to_string(q) +
                                 (stored < 0 ? " are negative" : " run past the end of the file"));
            return false;
        }
        if (decoded > ratio * std::uint64_t(stored)) {
            failure = refuse("ExrTooLarge", at,
                             name + " decodes to " + std::to_string(decoded) + " bytes; its " + std::to_string(stored) +
                                 " stored bytes hold at most " + std::to_string(ratio * std::uint64_t(stored)) +
                                 " with " + kCompressionNames[std::size_t(p.compression)]);
            return false;
        }
        spans.emplace_back(at, q + std::uint64_t(stored));
        ++index;
        return true;
    };
    if (p.tiled) {
        std::uint64_t pixel_bytes = 0;
        for (const Channel& c : p.channels) pixel_bytes += sample_bytes(c.type);
        for_each_tile(p, w, h, [&](const Tile& t) {
            return check_chunk({t.tx, t.ty, t.lx, t.ly}, 4, t.w * t.h * pixel_bytes);
        });
    } else {
        for (; index < entries && !failure;) {
            const std::int64_t y0 = out.min_y + std::int64_t(index) * out.block_rows;
            const std::int64_t y1 = std::min<std::int64_t>(out.max_y, y0 + out.block_rows - 1);
            std::uint64_t decoded = 0;
            for (const Channel& c : p.channels)
                decoded += sample_bytes(c.type) * multiples(out.min_x, out.max_x, c.x_sampling) *
                           multiples(y0, y1, c.y_sampling);
            check_chunk({std::int32_t(y0), 0, 0, 0}, 1, decoded);
        }
    }
    if (failure) return *failure;
    std::sort(spans.begin(), spans.end());
    for (std::size_t i = 1; i < spans.size(); ++i)
        if (spans[i].first < spans[i - 1].second)
            return refuse("BadExrOffsets", spans[i].first,
                          "the chunk at byte " + std::to_string(spans[i].first) + " overlaps the one at byte " +
                              std::to_string(spans[i - 1].first));
    return out;
}

}  // namespace verve::ibl
