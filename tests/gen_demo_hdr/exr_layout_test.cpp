// The OpenEXR reader's layout checks (src/exr_layout.h) on files built byte by byte here: a sound
// uncompressed file (scanline, and as part 0 of a multi-part file) decodes to the halves written,
// and each hostile variant (huge, inverted or overflowing data windows, huge tiles, one very wide
// chunk, wrong chunk counts, truncated offset tables and chunks, entries outside the file, chunks
// for the wrong row or overlapping) is refused with its code and the byte offset of the field at
// fault, before anything is allocated for it; the command line then exits 1 and writes nothing.
#include <Imath/half.h>
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "scratch_dir.h"
#include "verve/gen_demo_hdr/exr.h"
#include "verve/gen_demo_hdr/load.h"
#include "verve/gen_demo_hdr/tool.h"

using namespace verve::ibl;
namespace fs = std::filesystem;

namespace {

struct ExrBytes {
    std::vector<std::uint8_t> b;
    void u8(unsigned v) { b.push_back(std::uint8_t(v)); }
    void i32(std::int64_t v) {
        for (int i = 0; i < 4; ++i) u8(unsigned(std::uint64_t(v) >> (8 * i)) & 0xffu);
    }
    void u64(std::uint64_t v) {
        for (int i = 0; i < 8; ++i) u8(unsigned(v >> (8 * i)) & 0xffu);
    }
    void str(std::string_view s) {
        b.insert(b.end(), s.begin(), s.end());
        u8(0);
    }
    void put_i32(std::size_t at, std::int64_t v) {
        for (int i = 0; i < 4; ++i) b[at + std::size_t(i)] = std::uint8_t(std::uint64_t(v) >> (8 * i));
    }
    void put_u64(std::size_t at, std::uint64_t v) {
        for (int i = 0; i < 8; ++i) b[at + std::size_t(i)] = std::uint8_t(v >> (8 * i));
    }
};

struct HandSpec {
    std::array<std::int64_t, 4> window{0, 0, 3, 2};          // min x, min y, max x, max y
    int compression = 0;                                     // NONE: one row a chunk
    std::vector<std::string> channels = {"B", "G", "R"};     // HALF, sampled 1 x 1, sorted
    std::uint32_t tile_w = 0, tile_h = 0;                    // tiled when > 0 (header only)
    bool multipart = false;                                  // one part, with name, type, chunkCount
    std::optional<std::int64_t> chunk_count = std::nullopt;  // the attribute (multi-part: the true count)
    std::size_t padding = 0;                                 // an opaque attribute of this many bytes
    std::string extra_type = {};                             // an attribute "extra" of this type, when set
    std::vector<std::uint8_t> extra_value = {};
    bool pixels = true;  // the offset table and the chunks (scanline)
};

struct HandFile {
    ExrBytes bytes;
    std::size_t window_at = 0, tiles_at = 0, count_at = 0, table_at = 0, extra_at = 0;
    std::vector<std::size_t> chunk_at;
};

// The half written for channel c of pixel (x, row).
float hand_pixel_value(std::int64_t x, std::int64_t row, std::size_t c) {
    return float(x) * 0.5f + float(row) + float(c) * 8;
}

HandFile build_exr(const HandSpec& s) {
    HandFile out;
    ExrBytes& b = out.bytes;
    for (const unsigned m : {0x76u, 0x2fu, 0x31u, 0x01u}) b.u8(m);
    const bool tiled = s.tile_w > 0;
    b.i32(2 | (tiled && !s.multipart ? 0x200 : 0) | (s.multipart ? 0x1000 : 0));
    auto attr = [&](std::string_view name, std::string_view type, const ExrBytes& value) {
        const std::size_t at = b.b.size();
        b.str(name);
        b.str(type);
        b.i32(std::int64_t(value.b.size()));
        b.b.insert(b.b.end(), value.b.begin(), value.b.end());
        return at;
    };
    ExrBytes channels;
    for (const std::string& c : s.channels) {
        channels.str(c);
        channels.i32(1);  // HALF
        for (int i = 0; i < 4; ++i) channels.u8(0);
        channels.i32(1);
        channels.i32(1);
    }
    channels.u8(0);
    attr("channels", "chlist", channels);
    ExrBytes compression;
    compression.u8(unsigned(s.compression));
    attr("compression", "compression", compression);
    ExrBytes box;
    for (const std::int64_t v : s.window) box.i32(v);
    out.window_at = attr("dataWindow", "box2i", box);
    attr("displayWindow", "box2i", box);
    ExrBytes zero_byte, one, center;
    zero_byte.u8(0);
    one.i32(0x3f800000);  // 1.0f
    center.i32(0);
    center.i32(0);
    attr("lineOrder", "lineOrder", zero_byte);
    attr("pixelAspectRatio", "float", one);
    attr("screenWindowCenter", "v2f", center);
    attr("screenWindowWidth", "float", one);
    if (tiled) {
        ExrBytes t;
        t.i32(s.tile_w);
        t.i32(s.tile_h);
        t.u8(0);  // ONE_LEVEL, rounding down
        out.tiles_at = attr("tiles", "tiledesc", t);
    }
    const std::int64_t w = s.window[2] - s.window[0] + 1, h = s.window[3] - s.window[1] + 1;
    if (s.multipart) {
        ExrBytes name, type;
        name.b = {'p', '0'};
        const std::string_view t = tiled ? "tiledimage" : "scanlineimage";
        type.b.assign(t.begin(), t.end());
        attr("name", "string", name);
        attr("type", "string", type);
    }
    if (s.chunk_count || s.multipart) {
        ExrBytes n;
        n.i32(s.chunk_count.value_or(h));
        out.count_at = attr("chunkCount", "int", n);
    }
    if (s.padding > 0) {
        ExrBytes pad;
        pad.b.resize(s.padding);
        attr("padding", "verveOpaque", pad);  // a type OpenEXR does not know: kept as opaque bytes
    }
    if (!s.extra_type.empty()) {
        ExrBytes extra;
        extra.b = s.extra_value;
        out.extra_at = attr("extra", s.extra_type, extra);
    }
    b.u8(0);
    if (s.multipart) b.u8(0);  // the empty header that ends the list
    if (!s.pixels) return out;
    out.table_at = b.b.size();
    for (std::int64_t i = 0; i < h; ++i) b.u64(0);
    for (std::int64_t row = 0; row < h; ++row) {
        out.chunk_at.push_back(b.b.size());
        b.put_u64(out.table_at + 8 * std::size_t(row), b.b.size());
        if (s.multipart) b.i32(0);
        b.i32(s.window[1] + row);
        b.i32(w * std::int64_t(s.channels.size()) * 2);
        for (std::size_t c = 0; c < s.channels.size(); ++c)
            for (std::int64_t x = 0; x < w; ++x) {
                const std::uint16_t bits = Imath::half(hand_pixel_value(x, row, c)).bits();
                b.u8(bits & 0xffu);
                b.u8(bits >> 8);
            }
    }
    return out;
}

// The refusal of `file`: its code and byte offset (REQUIREs that it is refused).
std::pair<std::string, std::uint64_t> exr_refusal(const ExrBytes& file) {
    const auto r = decode_exr(file.b, "hand.exr");
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().exit == verve::diag::ExitCode::InvalidInput);
    INFO(r.error().message);
    REQUIRE(r.error().offset.has_value());
    return {r.error().code, *r.error().offset};
}

using ExrRefusal = std::pair<std::string, std::uint64_t>;

void check_hand_decodes(const HandSpec& s) {
    const HandFile f = build_exr(s);
    const auto r = decode_exr(f.bytes.b, "hand.exr");
    REQUIRE(r.ok());
    REQUIRE(*r);
    const Image& im = (*r)->image;
    const std::int64_t w = s.window[2] - s.window[0] + 1, h = s.window[3] - s.window[1] + 1;
    REQUIRE(im.width == std::uint32_t(w));
    REQUIRE(im.height == std::uint32_t(h));
    for (std::int64_t y = 0; y < h; ++y)
        for (std::int64_t x = 0; x < w; ++x)
            for (std::size_t c = 0; c < 3; ++c)  // channels B, G, R in the file: R is index 2
                CHECK(im.rgb[std::size_t(y * w + x) * 3 + c] == hand_pixel_value(x, y, 2 - c));
}

}  // namespace

TEST_CASE("exr layout: files built byte by byte decode to the halves written", "[exr]") {
    check_hand_decodes({});
    check_hand_decodes({.window = {-3, 7, 4, 9}});
    check_hand_decodes({.multipart = true});
}

TEST_CASE("exr layout: hostile data windows are refused at the dataWindow attribute", "[exr]") {
    // 2^28 texels (16384 x 16384 half RGB: 1.5 GiB) claimed by a header of ~300 bytes.
    HandFile f = build_exr({.window = {0, 0, 16383, 16383}, .pixels = false});
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"ExrTooLarge", f.window_at});
    f = build_exr({.window = {0, 0, 16384, 16383}, .pixels = false});  // above 2^28 texels
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"ExrTooLarge", f.window_at});
    f = build_exr({.window = {0, 0, -1, 2}, .pixels = false});  // inverted
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"BadExrHeader", f.window_at});
    f = build_exr({.window = {-2147483647 - 1, 0, 2147483647, 0}, .pixels = false});  // width overflows int32
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"BadExrHeader", f.window_at});
    f = build_exr({.window = {0, 1073741824, 3, 1073741825}, .pixels = false});  // beyond +-2^30
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"BadExrHeader", f.window_at});
    // Tiled: 2^28 texels in 64 x 64 tiles; tiles too large for the file (ZIP: the data window's
    // 8 x 8 pixels fit it) or for 2^28 texels, and a tile width beyond int32.
    f = build_exr({.window = {0, 0, 16383, 16383}, .tile_w = 64, .tile_h = 64, .pixels = false});
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"ExrTooLarge", f.window_at});
    f = build_exr(
        {.window = {0, 0, 7, 7}, .compression = 3, .tile_w = 4096, .tile_h = 4096, .pixels = false});  // 96 MiB a tile
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"ExrTooLarge", f.tiles_at});
    f = build_exr({.window = {0, 0, 7, 7}, .compression = 3, .tile_w = 1u << 15, .tile_h = 1u << 15, .pixels = false});
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"ExrTooLarge", f.tiles_at});
    f = build_exr({.window = {0, 0, 7, 7}, .compression = 3, .tile_w = 0x80000000u, .tile_h = 1, .pixels = false});
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"BadExrHeader", f.tiles_at});
}

TEST_CASE("exr layout: one very wide chunk must be able to hold its pixels", "[exr]") {
    // 65536 x 16 half RGB (6 MiB) in one ZIP chunk (16 rows): the whole file must hold at least
    // 6 MiB / 1032 bytes, and so must the chunk.
    HandSpec s{.window = {0, 0, 65535, 15}, .compression = 3, .pixels = false};
    HandFile f = build_exr(s);
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"ExrTooLarge", f.window_at});
    s.padding = 8000;  // now the file is large enough; the chunk keeps 10 stored bytes
    f = build_exr(s);
    const std::size_t table = f.bytes.b.size(), chunk = table + 8;
    f.bytes.u64(chunk);
    f.bytes.i32(0);   // y
    f.bytes.i32(10);  // stored size
    for (int i = 0; i < 10; ++i) f.bytes.u8(0);
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"ExrTooLarge", chunk});
}

TEST_CASE("exr layout: chunk counts, offset tables and chunks are checked where they are", "[exr]") {
    HandFile f = build_exr({.multipart = true, .chunk_count = 5});  // the geometry has 3 chunks
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"BadExrChunkCount", f.count_at});
    f = build_exr({.chunk_count = 2});  // a single-part file's optional attribute
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"BadExrChunkCount", f.count_at});
    f = build_exr({.multipart = true, .chunk_count = -1});
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"BadExrChunkCount", f.count_at});

    const HandFile whole = build_exr({});
    ExrBytes cut = whole.bytes;  // the offset table cut short
    cut.b.resize(whole.table_at + 12);
    CHECK(exr_refusal(cut) == ExrRefusal{"BadExrOffsets", whole.table_at});
    cut = whole.bytes;  // the last chunk one byte short
    cut.b.pop_back();
    CHECK(exr_refusal(cut) == ExrRefusal{"TruncatedExr", whole.chunk_at.back()});
    cut.b.resize(whole.chunk_at.back() + 6);  // inside the last chunk's header
    CHECK(exr_refusal(cut) == ExrRefusal{"BadExrOffsets", whole.table_at + 16});
    ExrBytes bad = whole.bytes;  // an entry beyond the end, and one inside the table
    bad.put_u64(whole.table_at + 8, std::uint64_t(1) << 40);
    CHECK(exr_refusal(bad) == ExrRefusal{"BadExrOffsets", whole.table_at + 8});
    bad = whole.bytes;
    bad.put_u64(whole.table_at + 8, whole.table_at);
    CHECK(exr_refusal(bad) == ExrRefusal{"BadExrOffsets", whole.table_at + 8});
    bad = whole.bytes;  // chunk 1 claims row 99
    bad.put_i32(whole.chunk_at[1], 99);
    CHECK(exr_refusal(bad) == ExrRefusal{"BadExrChunk", whole.chunk_at[1]});
    bad = whole.bytes;  // chunk 0's stored size reaches into chunk 1
    bad.put_i32(whole.chunk_at[0] + 4, 24 + 4);
    CHECK(exr_refusal(bad) == ExrRefusal{"BadExrOffsets", whole.chunk_at[1]});
    bad = whole.bytes;  // a negative stored size
    bad.put_i32(whole.chunk_at[2] + 4, -1);
    CHECK(exr_refusal(bad) == ExrRefusal{"BadExrChunk", whole.chunk_at[2]});
    const HandFile parts = build_exr({.multipart = true});  // a chunk of another part
    bad = parts.bytes;
    bad.put_i32(parts.chunk_at[1], 1);
    CHECK(exr_refusal(bad) == ExrRefusal{"BadExrChunk", parts.chunk_at[1]});
    bad = whole.bytes;  // an attribute claiming more bytes than the file has
    bad.put_i32(8 + std::string_view("channels").size() + 1 + std::string_view("chlist").size() + 1, 1 << 30);
    CHECK(exr_refusal(bad) == ExrRefusal{"BadExrHeader", 8});
}

TEST_CASE("exr layout: attributes OpenEXR reads by their own layout must fill their size", "[exr]") {
    // A channel list that ends early: OpenEXR would read the next attribute from inside it (the
    // fuzzer's finding: a garbage size then made it allocate ~2 GiB for an opaque attribute).
    HandFile f = build_exr(
        {.extra_type = "chlist", .extra_value = {'Y', 0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 7, 7, 7}});
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"BadExrHeader", f.extra_at});
    // A preview claiming 65536 x 65536 pixels (16 GiB) in 8 bytes; a fixed-size type of another size;
    // a string vector whose string runs past the attribute.
    f = build_exr({.extra_type = "preview", .extra_value = {0, 0, 1, 0, 0, 0, 1, 0}});
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"BadExrHeader", f.extra_at});
    f = build_exr({.extra_type = "v2f", .extra_value = {0, 0, 0, 0}});
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"BadExrHeader", f.extra_at});
    f = build_exr({.extra_type = "stringvector", .extra_value = {2, 0, 0, 0, 'a', 'b', 0x40, 0, 0, 0, 'c'}});
    CHECK(exr_refusal(f.bytes) == ExrRefusal{"BadExrHeader", f.extra_at});
    // The same types filling their sizes are read.
    const HandFile good =
        build_exr({.extra_type = "stringvector", .extra_value = {2, 0, 0, 0, 'a', 'b', 1, 0, 0, 0, 'c'}});
    const auto r = decode_exr(good.bytes.b, "hand.exr");
    CHECK((r.ok() && *r));
}

TEST_CASE("exr layout: a refused file ends the command with exit 1 and no output", "[exr][tool]") {
    const fs::path dir = verve::test_support::scratch_dir("gen_demo_hdr_exr_layout_test");
    const fs::path in = dir / "huge.exr", out = dir / "huge.venv";
    fs::remove(out);
    const HandFile f = build_exr({.window = {0, 0, 16383, 16383}, .pixels = false});
    std::ofstream(in, std::ios::binary)
        .write(reinterpret_cast<const char*>(f.bytes.b.data()), std::streamsize(f.bytes.b.size()));
    const auto loaded = load_image(in);  // refused here, not handed to OpenImageIO
    REQUIRE_FALSE(loaded.ok());
    CHECK(loaded.error().code == "ExrTooLarge");
    ToolRequest req;
    req.options.input = in;
    req.options.input_display = "huge.exr";
    req.output = out;
    std::ostringstream so, se;
    CHECK(run_tool(req, so, se) == 1);
    CHECK(se.str().find("huge.exr: error[ExrTooLarge]: byte " + std::to_string(f.window_at) + ": ") == 0);
    CHECK_FALSE(fs::exists(out));
}
