// Test helper: a test's own scratch folder under the build tree (created, kept after the run for
// inspection). Every test writes there, never into the sources or the current directory.
#pragma once

#include <filesystem>
#include <string>

namespace verve::test_support {

// VERVE_BINARY_DIR/<name>, created if absent.
inline std::filesystem::path scratch_dir(const std::string& name) {
    const std::filesystem::path d = std::filesystem::path(VERVE_BINARY_DIR) / name;
    std::filesystem::create_directories(d);
    return d;
}

}  // namespace verve::test_support
