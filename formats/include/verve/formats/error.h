// Errors of the format readers and writers, as values.
//
// Every reader returns Result<T>: either the decoded value or a FormatError that says what is
// wrong (a stable code), where (the byte offset in the file) and why (a message a person can act
// on). Nothing in formats/ throws across its API.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace verve::fmt {

// Stable codes: they appear in diagnostics and tests, so never renumber or rename one.
enum class ErrorCode : std::uint8_t {
    Truncated,           // the file ends before a structure it declares
    BadMagic,            // not a file of the expected format
    UnsupportedVersion,  // major version this reader does not know
    BadChecksum,         // a chunk or the chunk directory does not match its xxh64
    BadLayout,           // offsets, sizes, alignment, padding or chunk order are not canonical
    TrailingBytes,       // bytes after the declared end of the file
    MissingChunk,        // a chunk the format requires is absent
    DuplicateChunk,      // a chunk type appears twice
    BadValue,            // a field holds a value outside its documented domain
    BadReference,        // an index or range points outside the table it refers to
    IoError,             // the operating system refused a read or write
};

// The code's stable name, e.g. "BadChecksum".
std::string_view error_code_name(ErrorCode code);

struct FormatError {
    ErrorCode code;
    std::uint64_t offset = 0;  // byte offset in the file where the problem was found
    std::string message;
};

// A minimal expected<T, FormatError> (C++20 has no std::expected).
template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
    Result(FormatError error) : error_(std::move(error)) {}  // NOLINT

    bool ok() const { return value_.has_value(); }
    explicit operator bool() const { return ok(); }

    T& value() & { return *value_; }
    const T& value() const& { return *value_; }
    T&& value() && { return std::move(*value_); }
    T* operator->() { return &*value_; }
    const T* operator->() const { return &*value_; }
    T& operator*() { return *value_; }
    const T& operator*() const { return *value_; }

    // Only valid when !ok().
    const FormatError& error() const { return *error_; }

private:
    std::optional<T> value_;
    std::optional<FormatError> error_;
};

template <>
class [[nodiscard]] Result<void> {
public:
    Result() = default;
    Result(FormatError error) : error_(std::move(error)) {}  // NOLINT

    bool ok() const { return !error_.has_value(); }
    explicit operator bool() const { return ok(); }
    const FormatError& error() const { return *error_; }

private:
    std::optional<FormatError> error_;
};

inline FormatError make_error(ErrorCode code, std::uint64_t offset, std::string message) {
    return FormatError{code, offset, std::move(message)};
}

}  // namespace verve::fmt
