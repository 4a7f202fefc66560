// Command-line options shared by gl_asset_gen's commands (compile, batch): the untrusted-input
// limits and the thread count. One definition, so every command spells and checks them alike.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "verve/gl_asset_gen/options.h"

namespace verve::gl_asset_gen::cli {

struct LimitFlags {
    std::vector<std::string> allow_roots;
    std::string max_memory = "8G";
    std::string max_data_uri = "256M";
    unsigned jobs = 0;
};

// --allow-root DIR (repeatable), --max-memory BYTES, --max-data-uri BYTES, --jobs N.
void add_limit_flags(CLI::App& app, LimitFlags& flags);

// "123", "64K", "512M", "8G" (binary multiples) to bytes; throws CLI::ValidationError otherwise.
std::uint64_t parse_bytes(const std::string& text);

// Copies the limits and the thread count into `options`.
void apply_limit_flags(const LimitFlags& flags, Options& options);

// The same flags as command-line words (for the actions batch --emit-ninja writes).
std::vector<std::string> limit_flag_words(const LimitFlags& flags);

}  // namespace verve::gl_asset_gen::cli
