// A std::vector whose copies share one buffer until one of them is changed (copy on write).
//
// vmesh::read() gives every record that shares another's data (a 1.2 texture record pointing at an
// earlier texture's levels, a submesh using an earlier submesh's streams) the same buffers, so a
// file's decoded memory is bounded by its distinct data however many records share it. Everything
// else reads and writes it like the vector it wraps: const access never copies, converts to
// `const std::vector<T>&` and to `std::span<const T>`; a non-const access (operator[], data(),
// begin(), push_back, edit(), ...) first gives this object its own buffer when another object
// shares the current one, so a change never shows through another copy.
//
// Contract: like std::vector, not for concurrent use of one object; different objects that share
// a buffer may be read from any threads, and changed from one thread each. A pointer or reference
// taken through a non-const access stays this object's only until the object is copied.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <memory>
#include <utility>
#include <vector>

namespace verve::fmt {

template <class T>
class SharedVector {
  public:
    using value_type = T;
    using size_type = std::size_t;
    using iterator = T*;
    using const_iterator = const T*;

    SharedVector() = default;
    // Implicit, like the conversion back: a SharedVector stands where a vector stood.
    SharedVector(std::vector<T> v) : data_(v.empty() ? nullptr : std::make_shared<std::vector<T>>(std::move(v))) {}
    SharedVector(std::initializer_list<T> v) : SharedVector(std::vector<T>(v)) {}

    // Read access: never copies.
    const std::vector<T>& get() const { return data_ ? *data_ : empty_vector(); }
    operator const std::vector<T>&() const { return get(); }
    std::size_t size() const { return data_ ? data_->size() : 0; }
    bool empty() const { return size() == 0; }
    const T* data() const { return data_ ? data_->data() : nullptr; }
    const T* begin() const { return data(); }
    const T* end() const { return data() + size(); }
    const T& operator[](std::size_t i) const { return (*data_)[i]; }
    const T& front() const { return data_->front(); }
    const T& back() const { return data_->back(); }

    // Write access: this object's own buffer (a copy of the shared one, if another object shares it).
    std::vector<T>& edit() {
        if (!data_)
            data_ = std::make_shared<std::vector<T>>();
        else if (data_.use_count() > 1)
            data_ = std::make_shared<std::vector<T>>(*data_);
        return *data_;
    }
    T* data() { return data_ ? edit().data() : nullptr; }
    T* begin() { return data(); }
    T* end() { return data() + size(); }
    T& operator[](std::size_t i) { return edit()[i]; }
    T& front() { return edit().front(); }
    T& back() { return edit().back(); }
    template <class... A>
    void assign(A&&... a) {
        edit().assign(std::forward<A>(a)...);
    }
    template <class... A>
    void resize(A&&... a) {
        edit().resize(std::forward<A>(a)...);
    }
    void reserve(std::size_t n) { edit().reserve(n); }
    void push_back(const T& v) { edit().push_back(v); }
    void push_back(T&& v) { edit().push_back(std::move(v)); }
    template <class... A>
    T& emplace_back(A&&... a) {
        return edit().emplace_back(std::forward<A>(a)...);
    }
    template <class It>
    void insert(const T* at, It first, It last) {
        const auto k = static_cast<std::ptrdiff_t>(at - data());
        std::vector<T>& v = edit();
        v.insert(v.begin() + k, first, last);
    }
    void insert(const T* at, std::initializer_list<T> values) { insert(at, values.begin(), values.end()); }
    void clear() { data_.reset(); }
    void swap(SharedVector& other) noexcept { data_.swap(other.data_); }

    // Whether both hold the same non-empty buffer (what read() shares; tests and memory counts).
    bool shares_buffer_with(const SharedVector& other) const { return data_ != nullptr && data_ == other.data_; }

    friend bool operator==(const SharedVector& a, const SharedVector& b) {
        return a.data_ == b.data_ || a.get() == b.get();
    }
    friend bool operator==(const SharedVector& a, const std::vector<T>& b) { return a.get() == b; }

  private:
    static const std::vector<T>& empty_vector() {
        static const std::vector<T> kEmpty;
        return kEmpty;
    }
    std::shared_ptr<std::vector<T>> data_;
};

}  // namespace verve::fmt
