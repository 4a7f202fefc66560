// Errors of the format readers and writers, as values.
//
// Every reader returns Result<T>: either the decoded value or a FormatError that says what is
// wrong (a stable code), where (the byte offset in the file) and why (a message a person can act
// on). Nothing in formats/ throws across its API.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "verve/diag/diagnostics.h"
#include "verve/expected.h"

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

// What every format reader and writer returns.
template <class T>
using Result = Expected<T, FormatError>;

inline FormatError make_error(ErrorCode code, std::uint64_t offset, std::string message) {
    return FormatError{code, offset, std::move(message)};
}

}  // namespace verve::fmt

namespace verve::diag {

// The diagnostic of a format reader's or writer's error about `file` (the byte offset as its
// location, except for IoError, where the operating system's message says it all).
Diagnostic from_format_error(const fmt::FormatError& error, std::string file);

// The same, as the error that ends a tool's run (a library's Expected<T, diag::Error>): the
// format's code and message, `file`, the byte offset (not for IoError), and exit 3 (I/O) for
// IoError, else 1 (invalid input).
Error to_error(const fmt::FormatError& error, std::string file);

}  // namespace verve::diag
