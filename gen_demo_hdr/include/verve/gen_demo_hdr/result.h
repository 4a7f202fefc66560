// Errors as values for the gen_demo_hdr library: common/'s diag::Error (a stable code, the exit
// code it maps to, and a message a person can act on). Nothing in the library throws across its API.
#pragma once

#include <string>
#include <utility>

#include "verve/diag/diagnostics.h"
#include "verve/expected.h"

namespace verve::ibl {

// diag::Error, built with the exit code first as the library's call sites write it:
// Error{diag::ExitCode::Io, "UnreadableImage", message}. The message names the file as the user
// gave it, never an absolute path; the tool prints it through diag::to_diagnostic.
struct Error : diag::Error {
    Error(diag::ExitCode exit_code, std::string error_code, std::string text)
        : diag::Error{std::move(error_code), std::move(text), exit_code, {}, std::nullopt} {}
};

// A value, or the error that says why there is none.
template <class T>
using Result = verve::Expected<T, Error>;

}  // namespace verve::ibl
