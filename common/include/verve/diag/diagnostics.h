// Diagnostics shared by every tool (common/): what went wrong, how bad, where, and in words.
//
// A diagnostic carries a stable code (glTF-Validator's code where one exists, such as
// ACCESSOR_INDEX_OOB; ours otherwise, such as BadTexIndex), a severity, the file, a location (a
// JSON pointer into a glTF document or a byte offset into a binary file) and a message. Printed:
//
//   model.gltf: error[BadTexIndex]: /materials/2/normalTexture/index is 7, but the asset has 3 textures
//   model.vmesh: error[BadChecksum]: byte 1184: chunk VTXD checksum does not match
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "verve/diag/exit_code.h"

namespace verve::diag {

// Numeric values as in glTF-Validator's reports.
enum class Severity : std::uint8_t { Error = 0, Warning = 1, Info = 2, Hint = 3 };
std::string_view severity_name(Severity s);  // "error", "warning", "info", "hint"

struct Diagnostic {
    std::string code;
    Severity severity = Severity::Error;
    std::string file;                     // as the user named it; never made absolute
    std::string pointer;                  // JSON pointer ("" when the location is a byte offset)
    std::optional<std::uint64_t> offset;  // byte offset, when the location is in a binary file
    std::string message;
};

// "file: severity[code]: <location> message" (see the file comment).
std::string format(const Diagnostic& d);

// Prints `d` as one line ("file: severity[code]: ..." and a newline): the one printing path of
// every tool, for input errors, command-line refusals and internal errors alike.
void print(std::ostream& out, const Diagnostic& d);

// A diagnostic of severity error for `file` (a tool's name where no file is at fault) with no
// location, or at JSON pointer `pointer` ("" for none). The one builder of error diagnostics:
// every tool's library (gl_asset_gen's Expected errors, its batch commands, Reporter::error) makes
// its errors here; format errors come through from_format_error (verve/formats/error.h).
Diagnostic error(std::string code, std::string file, std::string message);
Diagnostic error(std::string code, std::string file, std::string pointer, std::string message);

// The error that ends a run of a tool's library, as a value: a diagnostic's code and message (and
// its file and location where the library knows them) and the exit code the tool returns.
// gen_demo_hdr's ibl::Error and the runtime's Error are this type; format readers return
// fmt::FormatError, which from_format_error (verve/formats/error.h) turns into a Diagnostic.
struct Error {
    std::string code;
    std::string message;
    ExitCode exit = ExitCode::Internal;
    std::string file;                     // "" when the library does not know the file
    std::optional<std::uint64_t> offset;  // byte offset in `file`, when known
};

inline Error make_error(std::string code, std::string message, ExitCode exit) {
    return Error{std::move(code), std::move(message), exit, {}, std::nullopt};
}

// The diagnostic to print for `e`: its file, or `tool` (the program's name) when it names none.
Diagnostic to_diagnostic(const Error& e, std::string_view tool);

// Escapes one reference token for a JSON pointer (RFC 6901: '~' -> "~0", '/' -> "~1").
std::string pointer_token(std::string_view token);

// Collects the diagnostics of one run. Not thread-safe: give each worker its own.
class Reporter {
  public:
    void add(Diagnostic d);
    void error(std::string code, std::string file, std::string pointer, std::string message);
    void warning(std::string code, std::string file, std::string pointer, std::string message);

    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
    std::size_t count(Severity s) const;
    bool has_errors() const { return count(Severity::Error) > 0; }

    // Prints every diagnostic, one per line, in the order they were added.
    void print(std::ostream& out) const;

  private:
    std::vector<Diagnostic> diagnostics_;
};

}  // namespace verve::diag
