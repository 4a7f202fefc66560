// Errors as values for the gen_demo_hdr library: a stable code, the exit code it maps to, and a
// message a person can act on. Nothing in the library throws across its API.
#pragma once

#include <string>
#include <utility>

#include "verve/diag/exit_code.h"
#include "verve/expected.h"

namespace verve::ibl {

struct Error {
    diag::ExitCode exit = diag::ExitCode::Internal;
    std::string code;     // e.g. "UnreadableImage", "BadLayout", "UnknownColorSpace"
    std::string message;  // names the file as the user gave it, never an absolute path
};

// A value, or the error that says why there is none.
template <class T>
using Result = verve::Expected<T, Error>;

}  // namespace verve::ibl
