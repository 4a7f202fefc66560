#include "limits_flags.h"

#include <cctype>
#include <limits>

namespace verve::gl_asset_gen::cli {

std::uint64_t parse_bytes(const std::string& text) {
    std::size_t used = 0;
    unsigned long long value = 0;
    try {
        value = std::stoull(text, &used);
    } catch (const std::exception&) {
        throw CLI::ValidationError("byte size", "'" + text + "' is not a byte count (e.g. 1048576, 512M, 8G)");
    }
    if (text.empty() || !std::isdigit(static_cast<unsigned char>(text[0])))
        throw CLI::ValidationError("byte size", "'" + text + "' is not a byte count (e.g. 1048576, 512M, 8G)");
    const std::string suffix = text.substr(used);
    unsigned shift = 0;
    if (suffix == "K" || suffix == "k")
        shift = 10;
    else if (suffix == "M" || suffix == "m")
        shift = 20;
    else if (suffix == "G" || suffix == "g")
        shift = 30;
    else if (suffix == "T" || suffix == "t")
        shift = 40;
    else if (!suffix.empty())
        throw CLI::ValidationError("byte size", "'" + text + "': the suffix must be K, M, G or T");
    if (shift > 0 && value > (std::numeric_limits<std::uint64_t>::max() >> shift))
        throw CLI::ValidationError("byte size", "'" + text + "' is too large");
    return static_cast<std::uint64_t>(value) << shift;
}

void add_limit_flags(CLI::App& app, LimitFlags& flags) {
    app.add_option("--allow-root", flags.allow_roots,
                   "a directory besides the asset's own that its URIs may name files in (repeatable)")
        ->check(CLI::ExistingDirectory);
    const auto bytes = CLI::Validator(
        [](std::string& s) {
            try {
                parse_bytes(s);
            } catch (const CLI::ValidationError& e) {
                return std::string(e.what());
            }
            return std::string();
        },
        "BYTES");
    app.add_option("--max-memory", flags.max_memory,
                   "refuse an asset whose estimated peak memory exceeds BYTES (K, M, G suffixes; 0: no "
                   "limit; default 8G)")
        ->check(bytes);
    app.add_option("--max-data-uri", flags.max_data_uri,
                   "refuse data: URIs longer than BYTES characters (default 256M)")
        ->check(bytes);
    app.add_option("-j,--jobs", flags.jobs,
                   "worker threads (1..1024; default: every core); the output does not depend on it")
        ->check(CLI::Range(1u, 1024u));
}

void apply_limit_flags(const LimitFlags& flags, Options& options) {
    options.allowed_roots.assign(flags.allow_roots.begin(), flags.allow_roots.end());
    options.max_memory = parse_bytes(flags.max_memory);
    options.max_data_uri = parse_bytes(flags.max_data_uri);
    options.jobs = flags.jobs;
}

std::vector<std::string> limit_flag_words(const LimitFlags& flags) {
    std::vector<std::string> words;
    for (const auto& r : flags.allow_roots) words.insert(words.end(), {"--allow-root", r});
    words.insert(words.end(), {"--max-memory", flags.max_memory, "--max-data-uri", flags.max_data_uri});
    return words;
}

}  // namespace verve::gl_asset_gen::cli
