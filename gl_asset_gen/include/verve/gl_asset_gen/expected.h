// Errors as values inside gl_asset_gen: a value or the diagnostic that says why there is none.
#pragma once

#include <optional>
#include <utility>

#include "verve/diag/diagnostics.h"

namespace verve::gl_asset_gen {

// A minimal expected<T, Diagnostic>. The diagnostic carries the stable code, the file and the JSON
// pointer of the offending glTF property, so a caller only has to hand it to its Reporter.
template <class T>
class [[nodiscard]] Expected {
  public:
    Expected(T value) : value_(std::move(value)) {}                 // NOLINT: implicit by design
    Expected(diag::Diagnostic error) : error_(std::move(error)) {}  // NOLINT

    bool ok() const { return value_.has_value(); }
    explicit operator bool() const { return ok(); }
    T& value() & { return *value_; }
    const T& value() const& { return *value_; }
    T&& value() && { return std::move(*value_); }
    T* operator->() { return &*value_; }
    const T* operator->() const { return &*value_; }
    T& operator*() { return *value_; }
    const T& operator*() const { return *value_; }
    // Only valid when !ok().
    const diag::Diagnostic& error() const { return *error_; }

  private:
    std::optional<T> value_;
    std::optional<diag::Diagnostic> error_;
};

// An error diagnostic (severity Error) for `file` at JSON pointer `pointer`.
inline diag::Diagnostic make_error(std::string code, std::string file, std::string pointer,
                                   std::string message) {
    diag::Diagnostic d;
    d.code = std::move(code);
    d.severity = diag::Severity::Error;
    d.file = std::move(file);
    d.pointer = std::move(pointer);
    d.message = std::move(message);
    return d;
}

}  // namespace verve::gl_asset_gen
