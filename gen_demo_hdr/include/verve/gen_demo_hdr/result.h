// Errors as values for the gen_demo_hdr library: a stable code, the exit code it maps to, and a
// message a person can act on. Nothing in the library throws across its API.
#pragma once

#include <string>
#include <utility>
#include <variant>

#include "verve/diag/exit_code.h"

namespace verve::ibl {

struct Error {
    diag::ExitCode exit = diag::ExitCode::Internal;
    std::string code;     // e.g. "UnreadableImage", "BadLayout", "UnknownColorSpace"
    std::string message;  // names the file as the user gave it, never an absolute path
};

template <class T>
class [[nodiscard]] Result {
  public:
    Result(T value) : v_(std::move(value)) {}      // NOLINT: implicit by design
    Result(Error error) : v_(std::move(error)) {}  // NOLINT
    bool ok() const { return v_.index() == 0; }
    explicit operator bool() const { return ok(); }
    T& value() & { return std::get<0>(v_); }
    const T& value() const& { return std::get<0>(v_); }
    T&& value() && { return std::get<0>(std::move(v_)); }
    T* operator->() { return &std::get<0>(v_); }
    const Error& error() const { return std::get<1>(v_); }

  private:
    std::variant<T, Error> v_;
};

}  // namespace verve::ibl
