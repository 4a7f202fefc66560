// The chunked container (docs/formats/container.md).
#include "verve/formats/container.h"

#include <xxhash.h>

#include <algorithm>
#include <cctype>

#include "verve/formats/bytes.h"

namespace verve::fmt {

std::string fourcc_string(const FourCC& tag) {
    std::string out;
    for (char c : tag) {
        const auto u = static_cast<unsigned char>(c);
        if (std::isprint(u)) {
            out += c;
        } else {
            static const char* kHex = "0123456789abcdef";
            out += "\\x";
            out += kHex[u >> 4];
            out += kHex[u & 15];
        }
    }
    return out;
}

std::uint64_t checksum(std::span<const std::uint8_t> data) {
    return XXH64(data.data(), data.size(), 0);
}

const ChunkView* ParsedContainer::find(const FourCC& type) const {
    for (const ChunkView& c : chunks)
        if (c.type == type) return &c;
    return nullptr;
}

void ContainerWriter::add(FourCC type, std::vector<std::uint8_t> payload) {
    chunks_.emplace_back(type, std::move(payload));
}

namespace {

// The directory hash covers header bytes [0, 24) followed by the chunk table.
std::uint64_t directory_hash(std::span<const std::uint8_t> header_prefix, std::span<const std::uint8_t> table) {
    XXH64_state_t* state = XXH64_createState();
    XXH64_reset(state, 0);
    XXH64_update(state, header_prefix.data(), header_prefix.size());
    XXH64_update(state, table.data(), table.size());
    const std::uint64_t h = XXH64_digest(state);
    XXH64_freeState(state);
    return h;
}

constexpr std::size_t kHashedHeaderBytes = 24;

}  // namespace

std::vector<std::uint8_t> ContainerWriter::finish() const {
    const std::uint64_t table_end = kHeaderSize + kDirectoryEntrySize * chunks_.size();
    std::vector<std::uint64_t> offsets;
    std::uint64_t cursor = align16(table_end);
    for (const auto& [type, payload] : chunks_) {
        offsets.push_back(cursor);
        cursor = align16(cursor + payload.size());
    }
    const std::uint64_t file_size = cursor;

    ByteWriter header;
    header.raw({reinterpret_cast<const std::uint8_t*>(magic_.data()), 4});
    header.u16(version_.major);
    header.u16(version_.minor);
    header.u32(static_cast<std::uint32_t>(chunks_.size()));
    header.u32(0);  // flags, reserved
    header.u64(file_size);

    ByteWriter table;
    for (std::size_t i = 0; i < chunks_.size(); ++i) {
        const auto& [type, payload] = chunks_[i];
        table.raw({reinterpret_cast<const std::uint8_t*>(type.data()), 4});
        table.u32(0);  // flags, reserved
        table.u64(offsets[i]);
        table.u64(payload.size());
        table.u64(checksum(payload));
    }
    header.u64(directory_hash(header.bytes(), table.bytes()));

    std::vector<std::uint8_t> out;
    out.reserve(file_size);
    out.insert(out.end(), header.bytes().begin(), header.bytes().end());
    out.insert(out.end(), table.bytes().begin(), table.bytes().end());
    for (std::size_t i = 0; i < chunks_.size(); ++i) {
        out.resize(offsets[i], 0);
        out.insert(out.end(), chunks_[i].second.begin(), chunks_[i].second.end());
    }
    out.resize(file_size, 0);
    return out;
}

Result<ParsedContainer> parse_container(std::span<const std::uint8_t> file, FourCC magic,
                                        std::uint16_t supported_major) {
    const std::string want = fourcc_string(magic);
    if (file.size() < 4)
        return make_error(ErrorCode::Truncated, file.size(),
                          "file is " + std::to_string(file.size()) + " bytes, shorter than the " + want + " magic");
    if (!std::equal(magic.begin(), magic.end(), file.begin()))
        return make_error(ErrorCode::BadMagic, 0,
                          "not a " + want + " file (magic is '" +
                              fourcc_string({char(file[0]), char(file[1]), char(file[2]), char(file[3])}) + "')");
    if (file.size() < kHeaderSize)
        return make_error(ErrorCode::Truncated, file.size(),
                          "file ends inside the " + std::to_string(kHeaderSize) + "-byte header");

    ByteReader header(file.subspan(0, kHeaderSize));
    header.skip(4);
    ParsedContainer out;
    out.version.major = header.u16();
    out.version.minor = header.u16();
    const std::uint32_t chunk_count = header.u32();
    const std::uint32_t flags = header.u32();
    const std::uint64_t file_size = header.u64();
    const std::uint64_t stored_directory_hash = header.u64();

    if (out.version.major != supported_major)
        return make_error(ErrorCode::UnsupportedVersion, 4,
                          "format version " + std::to_string(out.version.major) + "." +
                              std::to_string(out.version.minor) + " is not supported (this reader knows major " +
                              std::to_string(supported_major) + ")");
    if (chunk_count > kMaxChunks)
        return make_error(
            ErrorCode::BadLayout, 8,
            "chunk count " + std::to_string(chunk_count) + " exceeds the limit of " + std::to_string(kMaxChunks));
    const std::uint64_t table_end = kHeaderSize + std::uint64_t{kDirectoryEntrySize} * chunk_count;
    if (file.size() < table_end)
        return make_error(ErrorCode::Truncated, file.size(),
                          "file ends inside the chunk directory (" + std::to_string(chunk_count) + " entries)");
    const auto table_bytes = file.subspan(kHeaderSize, table_end - kHeaderSize);
    if (directory_hash(file.subspan(0, kHashedHeaderBytes), table_bytes) != stored_directory_hash)
        return make_error(ErrorCode::BadChecksum, 24, "header and chunk directory do not match their checksum");
    if (flags != 0) return make_error(ErrorCode::BadValue, 12, "reserved header flags are not zero");
    if (file.size() < file_size)
        return make_error(
            ErrorCode::Truncated, file.size(),
            "file is " + std::to_string(file.size()) + " bytes but declares " + std::to_string(file_size));
    if (file.size() > file_size)
        return make_error(ErrorCode::TrailingBytes, file_size,
                          std::to_string(file.size() - file_size) + " bytes follow the declared end of the file");

    ByteReader table(table_bytes);
    std::uint64_t expected_offset = align16(table_end);
    std::uint64_t previous_end = table_end;
    for (std::uint32_t i = 0; i < chunk_count; ++i) {
        const std::uint64_t entry_at = kHeaderSize + std::uint64_t{kDirectoryEntrySize} * i;
        ChunkView chunk;
        chunk.type = table.fourcc();
        const std::uint32_t chunk_flags = table.u32();
        const std::uint64_t offset = table.u64();
        const std::uint64_t size = table.u64();
        const std::uint64_t hash = table.u64();
        const std::string name = fourcc_string(chunk.type);
        if (chunk_flags != 0)
            return make_error(ErrorCode::BadValue, entry_at + 4, "chunk " + name + " has reserved flags set");
        if (out.find(chunk.type))
            return make_error(ErrorCode::DuplicateChunk, entry_at, "chunk " + name + " appears twice");
        if (offset != expected_offset)
            return make_error(ErrorCode::BadLayout, entry_at + 8,
                              "chunk " + name + " is at offset " + std::to_string(offset) + ", expected " +
                                  std::to_string(expected_offset) + " (chunks are 16-byte aligned, in order)");
        if (size > file_size - offset)
            return make_error(ErrorCode::Truncated, entry_at + 16,
                              "chunk " + name + " (" + std::to_string(size) + " bytes at " + std::to_string(offset) +
                                  ") runs past the end of the file");
        // Padding between the previous structure and this chunk must be zero.
        for (std::uint64_t p = previous_end; p < offset; ++p)
            if (file[p] != 0) return make_error(ErrorCode::BadLayout, p, "padding byte is not zero");
        chunk.offset = offset;
        chunk.payload = file.subspan(offset, size);
        if (checksum(chunk.payload) != hash)
            return make_error(ErrorCode::BadChecksum, offset, "chunk " + name + " does not match its checksum");
        previous_end = offset + size;
        expected_offset = align16(previous_end);
        out.chunks.push_back(chunk);
    }
    if (expected_offset != file_size)
        return make_error(ErrorCode::BadLayout, 16,
                          "declared file size " + std::to_string(file_size) + " is not the end of the last chunk (" +
                              std::to_string(expected_offset) + ")");
    for (std::uint64_t p = previous_end; p < file_size; ++p)
        if (file[p] != 0) return make_error(ErrorCode::BadLayout, p, "padding byte is not zero");
    return out;
}

}  // namespace verve::fmt
