// Damaged copies of a verve container file (.vmesh, .venv, ltc.bin), for the tests that check that
// a tool passes the format reader's own error through (its code, file and byte offset) instead of
// a generic one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "verve/formats/error.h"

namespace verve::test_support {

struct DamagedCopy {
    std::string name;  // a file name for it, "<stem>_truncated.bin" ...
    std::vector<std::uint8_t> bytes;
    fmt::ErrorCode code;  // what the reader reports (the tests check the reader agrees)
};

// `file` cut in half (Truncated: shorter than its header declares), and with one byte of its last
// chunk's payload flipped (BadChecksum: the payload no longer matches the directory's hash).
inline std::vector<DamagedCopy> damaged_copies(const std::vector<std::uint8_t>& file, const std::string& stem) {
    std::vector<std::uint8_t> corrupt = file;
    corrupt[corrupt.size() - 8] ^= 0x40;
    return {{stem + "_truncated.bin",
             {file.begin(), file.begin() + static_cast<std::ptrdiff_t>(file.size() / 2)},
             fmt::ErrorCode::Truncated},
            {stem + "_corrupt.bin", std::move(corrupt), fmt::ErrorCode::BadChecksum}};
}

}  // namespace verve::test_support
