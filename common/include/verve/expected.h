// A minimal std::expected (C++20 has none): a value, or the error that says why there is none.
// Every module returns its errors as values through it; exceptions never cross a module boundary.
#pragma once

#include <optional>
#include <utility>

namespace verve {

template <class T, class E>
class [[nodiscard]] Expected {
  public:
    Expected(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
    Expected(E error) : error_(std::move(error)) {}  // NOLINT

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
    const E& error() const { return *error_; }

  private:
    std::optional<T> value_;
    std::optional<E> error_;
};

template <class E>
class [[nodiscard]] Expected<void, E> {
  public:
    Expected() = default;
    Expected(E error) : error_(std::move(error)) {}  // NOLINT

    bool ok() const { return !error_.has_value(); }
    explicit operator bool() const { return ok(); }
    // Only valid when !ok().
    const E& error() const { return *error_; }

  private:
    std::optional<E> error_;
};

}  // namespace verve
