// Errors as values inside gl_asset_gen: a value or the diagnostic that says why there is none.
#pragma once

#include <string>
#include <utility>

#include "verve/diag/diagnostics.h"
#include "verve/expected.h"

namespace verve::gl_asset_gen {

// A value or the diagnostic that says why there is none. The diagnostic carries the stable code,
// the file and the JSON pointer of the offending glTF property, so a caller only has to hand it to
// its Reporter.
template <class T>
using Expected = verve::Expected<T, diag::Diagnostic>;

// An error diagnostic (severity Error) for `file` at JSON pointer `pointer`.
inline diag::Diagnostic make_error(std::string code, std::string file, std::string pointer, std::string message) {
    diag::Diagnostic d;
    d.code = std::move(code);
    d.severity = diag::Severity::Error;
    d.file = std::move(file);
    d.pointer = std::move(pointer);
    d.message = std::move(message);
    return d;
}

}  // namespace verve::gl_asset_gen
