// The string table chunk (STRS) of .vmesh: UTF-8 strings back to back, referenced by
// (offset, length) pairs from the records. Private to formats/.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace verve::fmt {

struct StringRef {
    std::uint32_t offset = 0;
    std::uint32_t length = 0;
};

class StringTableWriter {
  public:
    StringRef add(std::string_view s) {
        StringRef ref{static_cast<std::uint32_t>(bytes_.size()), static_cast<std::uint32_t>(s.size())};
        bytes_.insert(bytes_.end(), s.begin(), s.end());
        return ref;
    }
    std::vector<std::uint8_t> take() { return std::move(bytes_); }

  private:
    std::vector<std::uint8_t> bytes_;
};

// True when `bytes` is well-formed UTF-8 (no overlongs, no surrogates, at most U+10FFFF).
bool is_valid_utf8(std::span<const std::uint8_t> bytes);

}  // namespace verve::fmt
