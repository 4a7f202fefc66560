// Errors of the runtime, as values: a stable code, a message and the exit code a tool returns.
#pragma once

#include <string>
#include <utility>

#include "verve/diag/diagnostics.h"
#include "verve/expected.h"
#include "verve/formats/error.h"

namespace verve::runtime {

// Stable codes (they appear in diagnostics and tests; never rename one):
//   format codes of verve::fmt (BadChecksum, ...) for files that fail to load, with the reader's
//   file and byte offset as they are (diag::to_error, verve/formats/error.h),
//   "IoError" when a file cannot be read or written,
//   "EglUnavailable", "GlContext" when no OpenGL ES 3.0 context can be made,
//   "ShaderCompile", "ShaderLink", "GlError" for failures of the GL replay (internal),
//   "BadOption" for an invalid option value, "MissingLtc" for an area light without tables.
// common/'s diag::Error: code, message, exit code (and a file where one is known); main prints
// it through diag::to_diagnostic, as "vpreview: error[CODE]: message" when it names no file.
using Error = diag::Error;
using diag::make_error;

// A value, or the runtime error that says why there is none.
template <class T>
using Result = verve::Expected<T, Error>;

}  // namespace verve::runtime
