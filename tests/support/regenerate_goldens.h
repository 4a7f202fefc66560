// The one switch that rewrites golden references instead of comparing with them:
// VERVE_REGENERATE_GOLDENS=1 in the environment (then review the diff and commit it). Every golden
// test reads it through this function, so that one name regenerates them all.
#pragma once

#include <cstdlib>
#include <string_view>

namespace verve::test_support {

inline constexpr const char* kRegenerateGoldensVariable = "VERVE_REGENERATE_GOLDENS";

inline bool regenerate_goldens() {
    const char* value = std::getenv(kRegenerateGoldensVariable);
    return value != nullptr && std::string_view(value) == "1";
}

}  // namespace verve::test_support
