#include "verve/formats/error.h"

namespace verve::fmt {

std::string_view error_code_name(ErrorCode code) {
    switch (code) {
        case ErrorCode::Truncated: return "Truncated";
        case ErrorCode::BadMagic: return "BadMagic";
        case ErrorCode::UnsupportedVersion: return "UnsupportedVersion";
        case ErrorCode::BadChecksum: return "BadChecksum";
        case ErrorCode::BadLayout: return "BadLayout";
        case ErrorCode::TrailingBytes: return "TrailingBytes";
        case ErrorCode::MissingChunk: return "MissingChunk";
        case ErrorCode::DuplicateChunk: return "DuplicateChunk";
        case ErrorCode::BadValue: return "BadValue";
        case ErrorCode::BadReference: return "BadReference";
        case ErrorCode::IoError: return "IoError";
    }
    return "Unknown";
}

}  // namespace verve::fmt

namespace verve::diag {

Diagnostic from_format_error(const fmt::FormatError& error, std::string file) {
    Diagnostic d = diag::error(std::string(fmt::error_code_name(error.code)), std::move(file), error.message);
    if (error.code != fmt::ErrorCode::IoError) d.offset = error.offset;
    return d;
}

Error to_error(const fmt::FormatError& error, std::string file) {
    const bool io = error.code == fmt::ErrorCode::IoError;
    Error e = make_error(std::string(fmt::error_code_name(error.code)), error.message,
                         io ? ExitCode::Io : ExitCode::InvalidInput);
    e.file = std::move(file);
    if (!io) e.offset = error.offset;
    return e;
}

}  // namespace verve::diag
