// Test helper: the canonical-file check every format shares. `value` is written, the file read
// back and written again; the second file must be the first, byte for byte.
#pragma once

#include <catch2/catch.hpp>

#include <cstdint>
#include <span>
#include <vector>

#include "verve/formats/error.h"

namespace verve::samples {

// Returns the value read back from the first file, for the caller's own checks. `write` is found
// by argument-dependent lookup in T's format namespace; `read` is that format's reader.
template <class T>
T rewrite_identical(const T& value, fmt::Result<T> (*read)(std::span<const std::uint8_t>)) {
    auto first = write(value);
    REQUIRE(first.ok());
    auto back = read(*first);
    INFO((back.ok() ? "" : back.error().message));
    REQUIRE(back.ok());
    auto second = write(*back);
    REQUIRE(second.ok());
    CHECK(*second == *first);
    return std::move(*back);
}

}  // namespace verve::samples
