// What batch.cpp (the local batch, its Ninja graph) and batch_shards.cpp (a cluster job's shards
// and merged report) share, defined once in batch.cpp.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace verve::gl_asset_gen {

// The batch summary's outer document: {generator, version, assets, succeeded, failed, results},
// the counts taken from `results` (an array of per-asset objects; a "status" other than "ok" is a
// failure). Two-space indented, newline-terminated: a local batch and a merged one write the same
// layout byte for byte.
std::string batch_report_document(const std::string& generator, const std::string& version,
                                  nlohmann::ordered_json results);

// `s` as one POSIX shell word (single-quoted).
std::string shell_quote(const std::string& s);

}  // namespace verve::gl_asset_gen
