// Errors as values inside gl_asset_gen: a value or the diagnostic that says why there is none.
#pragma once

#include <string>
#include <utility>

#include "verve/diag/diagnostics.h"
#include "verve/expected.h"

namespace verve::gl_asset_gen {

// A value or the diagnostic that says why there is none. The diagnostic carries the stable code,
// the file and the JSON pointer of the offending glTF property, so a caller only has to hand it to
// its Reporter. diag::error (verve/diag/diagnostics.h) builds one.
template <class T>
using Expected = verve::Expected<T, diag::Diagnostic>;

}  // namespace verve::gl_asset_gen
