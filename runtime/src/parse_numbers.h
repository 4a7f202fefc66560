// Private: strict number-list parsing for command-line values (no silent clamping or skipping).
#pragma once

#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "verve/runtime/error.h"

namespace verve::runtime::detail {

// The command-line error of option `option` given `text`: "BadOption", exit code 2.
inline Error bad_option(std::string_view option, std::string_view text, const std::string& why) {
    return make_error("BadOption", std::string(option) + " '" + std::string(text) + "': " + why,
                      diag::ExitCode::CommandLine);
}

// "a,b,c" -> floats; nullopt on an empty field, trailing garbage or a non-finite value.
inline std::optional<std::vector<float>> split_floats(std::string_view text) {
    std::vector<float> out;
    if (text.empty()) return out;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = text.find(',', start);
        const std::string_view field = text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
        float v = 0;
        const char* first = field.data();
        const char* last = field.data() + field.size();
        if (!field.empty() && *first == '+') ++first;
        const auto [ptr, ec] = std::from_chars(first, last, v);
        if (field.empty() || ec != std::errc{} || ptr != last || !std::isfinite(v)) return std::nullopt;
        out.push_back(v);
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    return out;
}

}  // namespace verve::runtime::detail
