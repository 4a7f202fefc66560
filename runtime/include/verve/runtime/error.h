// Errors of the runtime, as values: a stable code, a message and the exit code a tool returns.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "verve/diag/exit_code.h"
#include "verve/formats/error.h"

namespace verve::runtime {

// Stable codes (they appear in diagnostics and tests; never rename one):
//   format codes of verve::fmt (BadChecksum, ...) for files that fail to load,
//   "IoError" when a file cannot be read or written,
//   "EglUnavailable", "GlContext" when no OpenGL ES 3.0 context can be made,
//   "ShaderCompile", "ShaderLink", "GlError" for failures of the GL replay (internal),
//   "BadOption" for an invalid option value, "MissingLtc" for an area light without tables.
struct Error {
    std::string code;
    std::string message;
    diag::ExitCode exit = diag::ExitCode::Internal;
};

inline Error make_error(std::string code, std::string message, diag::ExitCode exit) {
    return Error{std::move(code), std::move(message), exit};
}

// A minimal expected<T, Error>.
template <class T>
class [[nodiscard]] Result {
  public:
    Result(T value) : value_(std::move(value)) {}      // NOLINT: implicit by design
    Result(Error error) : error_(std::move(error)) {}  // NOLINT

    bool ok() const { return value_.has_value(); }
    explicit operator bool() const { return ok(); }
    T& value() & { return *value_; }
    const T& value() const& { return *value_; }
    T&& value() && { return std::move(*value_); }
    T* operator->() { return &*value_; }
    const T* operator->() const { return &*value_; }
    T& operator*() { return *value_; }
    const T& operator*() const { return *value_; }
    const Error& error() const { return *error_; }  // only valid when !ok()

  private:
    std::optional<T> value_;
    std::optional<Error> error_;
};

template <>
class [[nodiscard]] Result<void> {
  public:
    Result() = default;
    Result(Error error) : error_(std::move(error)) {}  // NOLINT
    bool ok() const { return !error_.has_value(); }
    explicit operator bool() const { return ok(); }
    const Error& error() const { return *error_; }

  private:
    std::optional<Error> error_;
};

}  // namespace verve::runtime
