#include "chunk_rules.h"

#include <string>

namespace verve::fmt {

Result<void> check_chunk_rules(const ParsedContainer& file, std::span<const ChunkRule> rules,
                               std::uint16_t known_minor) {
    std::size_t next_rule = 0;
    for (std::size_t i = 0; i < file.chunks.size(); ++i) {
        const ChunkView& chunk = file.chunks[i];
        const std::uint64_t entry_at = kHeaderSize + kDirectoryEntrySize * i;
        std::size_t r = 0;
        while (r < rules.size() && rules[r].type != chunk.type) ++r;
        if (r == rules.size()) {
            if (file.version.minor > known_minor) continue;  // a newer minor's chunk: skip it
            return make_error(ErrorCode::BadLayout, entry_at,
                              "unknown chunk " + fourcc_string(chunk.type) + " in a version " +
                                  std::to_string(file.version.major) + "." + std::to_string(file.version.minor) +
                                  " file");
        }
        if (r < next_rule)
            return make_error(ErrorCode::BadLayout, entry_at,
                              "chunk " + fourcc_string(chunk.type) + " is out of order");
        next_rule = r + 1;
    }
    for (const ChunkRule& rule : rules)
        if (rule.required && !file.find(rule.type))
            return make_error(ErrorCode::MissingChunk, 8, "required chunk " + fourcc_string(rule.type) + " is missing");
    return {};
}

Result<std::size_t> record_count(const ChunkView& chunk, std::size_t record_size) {
    if (chunk.payload.size() % record_size != 0)
        return make_error(ErrorCode::BadLayout, chunk.offset,
                          "chunk " + fourcc_string(chunk.type) + " is " + std::to_string(chunk.payload.size()) +
                              " bytes, not a whole number of " + std::to_string(record_size) + "-byte records");
    return chunk.payload.size() / record_size;
}

}  // namespace verve::fmt
