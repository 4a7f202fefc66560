// Which chunks a format has, in which order, and which are required. Private to formats/.
#pragma once

#include <span>

#include "verve/formats/container.h"
#include "verve/formats/error.h"

namespace verve::fmt {

struct ChunkRule {
    FourCC type;
    bool required;
};

// Checks that the chunks of `file` follow `rules`: known chunks appear in rule order, required
// ones are present. A chunk type the rules do not name is an error in files of a minor version
// this reader knows (`known_minor` or older) and is skipped in newer minors, which may add chunks.
Result<void> check_chunk_rules(const ParsedContainer& file, std::span<const ChunkRule> rules,
                               std::uint16_t known_minor);

// A record table chunk: its size must be a whole number of records.
Result<std::size_t> record_count(const ChunkView& chunk, std::size_t record_size);

}  // namespace verve::fmt
