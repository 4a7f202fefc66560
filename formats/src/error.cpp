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
