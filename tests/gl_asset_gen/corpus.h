// Access to ../shared/corpus for the conformance tests: they skip with a clear message when it
// is absent.
#pragma once

#include <filesystem>
#include <string>

namespace verve::gl_asset_gen::test {

inline std::filesystem::path corpus() {
    return std::filesystem::path(VERVE_CORPUS_DIR);
}

inline bool corpus_present(const std::filesystem::path& sub) {
    return std::filesystem::exists(corpus() / sub);
}

}  // namespace verve::gl_asset_gen::test

// Skips the current test case when `sub` is missing from the corpus.
#define VERVE_REQUIRE_CORPUS(sub)                                                                        \
    do {                                                                                                 \
        if (!::verve::gl_asset_gen::test::corpus_present(sub)) {                                         \
            WARN("SKIPPED: " << (::verve::gl_asset_gen::test::corpus() / (sub)).string()                 \
                             << " is absent (the shared corpus is not checked out beside the project)"); \
            return;                                                                                      \
        }                                                                                                \
    } while (0)
