// The chunked container: canonical layout, checksums, chunk rules.
#include <catch2/catch.hpp>

#include "../../formats/src/chunk_rules.h"
#include "verve/formats/bytes.h"
#include "verve/formats/container.h"

using namespace verve::fmt;

namespace {
constexpr FourCC kTest = fourcc("TEST");

std::vector<std::uint8_t> three_chunks(std::uint16_t minor = 0) {
    ContainerWriter w(kTest, {1, minor});
    w.add(fourcc("AAAA"), {1, 2, 3});
    w.add(fourcc("BBBB"), {});
    w.add(fourcc("CCCC"), std::vector<std::uint8_t>(33, 7));
    return w.finish();
}
}  // namespace

TEST_CASE("container: chunks are 16-byte aligned, in order, padded with zeros", "[container]") {
    const auto file = three_chunks();
    REQUIRE(file.size() % 16 == 0);
    auto parsed = parse_container(file, kTest, 1);
    REQUIRE(parsed.ok());
    REQUIRE(parsed->chunks.size() == 3);
    std::uint64_t end = kHeaderSize + 3 * kDirectoryEntrySize;
    for (const ChunkView& c : parsed->chunks) {
        CHECK(c.offset % 16 == 0);
        CHECK(c.offset == align16(end));
        for (std::uint64_t p = end; p < c.offset; ++p) CHECK(file[p] == 0);
        end = c.offset + c.payload.size();
    }
    CHECK(file.size() == align16(end));
    CHECK(parsed->find(fourcc("CCCC"))->payload.size() == 33);
    CHECK(parsed->find(fourcc("DDDD")) == nullptr);
}

TEST_CASE("container: header fields are little-endian at their documented offsets", "[container]") {
    const auto file = three_chunks(7);
    ByteReader r(file);
    CHECK(r.fourcc() == kTest);
    CHECK(r.u16() == 1);
    CHECK(r.u16() == 7);
    CHECK(r.u32() == 3);
    CHECK(r.u32() == 0);
    CHECK(r.u64() == file.size());
    // Entry 0: type, flags, offset, size, checksum of its payload.
    r.skip(8);
    CHECK(r.fourcc() == fourcc("AAAA"));
    CHECK(r.u32() == 0);
    CHECK(r.u64() == 128);
    CHECK(r.u64() == 3);
    const std::uint8_t payload[] = {1, 2, 3};
    CHECK(r.u64() == checksum(payload));
}

TEST_CASE("container: rejections carry a typed error and an offset", "[container]") {
    auto file = three_chunks();
    SECTION("wrong magic") {
        CHECK(parse_container(file, fourcc("XXXX"), 1).error().code == ErrorCode::BadMagic);
    }
    SECTION("unknown major version") {
        file[4] = 2;
        auto r = parse_container(file, kTest, 1);
        CHECK(r.error().code == ErrorCode::UnsupportedVersion);
        CHECK(r.error().offset == 4);
    }
    SECTION("trailing bytes") {
        file.push_back(0);
        CHECK(parse_container(file, kTest, 1).error().code == ErrorCode::TrailingBytes);
    }
    SECTION("payload corruption is a checksum error at the chunk") {
        file[128] ^= 0x40;
        auto r = parse_container(file, kTest, 1);
        CHECK(r.error().code == ErrorCode::BadChecksum);
        CHECK(r.error().offset == 128);
    }
    SECTION("directory corruption is a checksum error") {
        file[40] ^= 1;
        CHECK(parse_container(file, kTest, 1).error().code == ErrorCode::BadChecksum);
    }
    SECTION("non-zero padding") {
        file[131] = 9;
        CHECK(parse_container(file, kTest, 1).error().code == ErrorCode::BadLayout);
    }
}

TEST_CASE("container: duplicate chunk types are rejected", "[container]") {
    ContainerWriter w(kTest, {1, 0});
    w.add(fourcc("AAAA"), {1});
    w.add(fourcc("AAAA"), {2});
    CHECK(parse_container(w.finish(), kTest, 1).error().code == ErrorCode::DuplicateChunk);
}

TEST_CASE("container: chunk rules enforce order, presence, and skip newer minors' chunks", "[container]") {
    const ChunkRule rules[] = {{fourcc("AAAA"), true}, {fourcc("CCCC"), false}, {fourcc("BBBB"), true}};
    const auto file = three_chunks();  // AAAA BBBB CCCC: CCCC after BBBB is out of order
    auto parsed = parse_container(file, kTest, 1);
    REQUIRE(parsed.ok());
    CHECK(check_chunk_rules(*parsed, rules, 0).error().code == ErrorCode::BadLayout);

    const ChunkRule known[] = {{fourcc("AAAA"), true}, {fourcc("BBBB"), true}, {fourcc("DDDD"), true}};
    CHECK(check_chunk_rules(*parsed, known, 0).error().code == ErrorCode::BadLayout);  // CCCC unknown in 1.0
    const auto newer = three_chunks(1);
    auto parsed_newer = parse_container(newer, kTest, 1);
    REQUIRE(parsed_newer.ok());
    CHECK(check_chunk_rules(*parsed_newer, known, 0).error().code == ErrorCode::MissingChunk);  // DDDD
    const ChunkRule two[] = {{fourcc("AAAA"), true}, {fourcc("BBBB"), true}};
    CHECK(check_chunk_rules(*parsed_newer, two, 0).ok());  // CCCC of minor 1 is skipped
}
