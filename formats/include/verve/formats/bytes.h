// Little-endian encoding of the fixed-size fields of our formats.
//
// ByteWriter appends fields; ByteReader reads them from a span with every access bounds-checked,
// so a record parser can never read past the data it was given.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

namespace verve::fmt {

class ByteWriter {
  public:
    void u8(std::uint8_t v) { bytes_.push_back(v); }
    void u16(std::uint16_t v) { put_le(v); }
    void u32(std::uint32_t v) { put_le(v); }
    void i32(std::int32_t v) { put_le(static_cast<std::uint32_t>(v)); }
    void u64(std::uint64_t v) { put_le(v); }
    void f32(float v) { put_le(std::bit_cast<std::uint32_t>(v)); }
    void fourcc(std::string_view four) {
        for (std::size_t i = 0; i < 4; ++i) u8(i < four.size() ? static_cast<std::uint8_t>(four[i]) : 0);
    }
    void raw(std::span<const std::uint8_t> data) { bytes_.insert(bytes_.end(), data.begin(), data.end()); }
    void zeros(std::size_t count) { bytes_.insert(bytes_.end(), count, 0); }
    // Pads with zero bytes up to the next multiple of `alignment` (a power of two).
    void align(std::size_t alignment) {
        while (bytes_.size() % alignment != 0) bytes_.push_back(0);
    }
    template <std::size_t N>
    void f32s(const std::array<float, N>& values) {
        for (float v : values) f32(v);
    }

    // Bulk writes of whole streams: one copy on little-endian hosts instead of a push per byte.
    void f32_array(std::span<const float> values) { put_array(values); }
    void u32_array(std::span<const std::uint32_t> values) { put_array(values); }
    // 32-bit values that fit 16 bits (a u16 index buffer kept as u32 in memory), as u16s.
    void u16_array(std::span<const std::uint32_t> values) {
        const std::size_t at = bytes_.size();
        bytes_.resize(at + 2 * values.size());
        std::uint8_t* out = bytes_.data() + at;
        for (const std::uint32_t v : values) {
            *out++ = static_cast<std::uint8_t>(v);
            *out++ = static_cast<std::uint8_t>(v >> 8);
        }
    }

    std::size_t size() const { return bytes_.size(); }
    const std::vector<std::uint8_t>& bytes() const { return bytes_; }
    std::vector<std::uint8_t> take() { return std::move(bytes_); }

  private:
    template <class U>
    void put_le(U v) {
        std::uint8_t le[sizeof(U)];
        for (std::size_t i = 0; i < sizeof(U); ++i) le[i] = static_cast<std::uint8_t>(v >> (8 * i));
        bytes_.insert(bytes_.end(), le, le + sizeof(U));
    }
    template <class T>
    void put_array(std::span<const T> values) {
        if constexpr (std::endian::native == std::endian::little) {
            const std::size_t at = bytes_.size();
            bytes_.resize(at + values.size_bytes());
            if (!values.empty()) std::memcpy(bytes_.data() + at, values.data(), values.size_bytes());
        } else {
            for (T v : values) {
                if constexpr (std::is_same_v<T, float>)
                    f32(v);
                else
                    u32(v);
            }
        }
    }
    std::vector<std::uint8_t> bytes_;
};

// Reads little-endian fields from a fixed span. Callers check `remaining()` (or the record size)
// before reading; reading past the end is a programming error caught by the `ok()` flag, which
// makes every later read return 0 instead of touching memory outside the span.
class ByteReader {
  public:
    explicit ByteReader(std::span<const std::uint8_t> data) : data_(data) {}

    std::uint8_t u8() { return get_le<std::uint8_t>(); }
    std::uint16_t u16() { return get_le<std::uint16_t>(); }
    std::uint32_t u32() { return get_le<std::uint32_t>(); }
    std::int32_t i32() { return static_cast<std::int32_t>(get_le<std::uint32_t>()); }
    std::uint64_t u64() { return get_le<std::uint64_t>(); }
    float f32() { return std::bit_cast<float>(get_le<std::uint32_t>()); }
    std::array<char, 4> fourcc() {
        const std::uint32_t v = u32();  // the four bytes in file order
        return {static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff), static_cast<char>((v >> 16) & 0xff),
                static_cast<char>(v >> 24)};
    }
    template <std::size_t N>
    std::array<float, N> f32s() {
        std::array<float, N> out{};
        for (float& v : out) v = f32();
        return out;
    }
    // Fills `out` with consecutive little-endian floats (one copy on little-endian hosts).
    void f32_array(std::span<float> out) {
        if (out.size_bytes() > remaining()) {
            ok_ = false;
            pos_ = data_.size();
            std::fill(out.begin(), out.end(), 0.0f);
            return;
        }
        if constexpr (std::endian::native == std::endian::little) {
            if (!out.empty()) std::memcpy(out.data(), data_.data() + pos_, out.size_bytes());
            pos_ += out.size_bytes();
        } else {
            for (float& v : out) v = f32();
        }
    }
    void skip(std::size_t count) {
        if (count > remaining()) {
            ok_ = false;
            pos_ = data_.size();
        } else {
            pos_ += count;
        }
    }

    std::size_t position() const { return pos_; }
    std::size_t remaining() const { return data_.size() - pos_; }
    bool ok() const { return ok_; }

  private:
    template <class U>
    U get_le() {
        if (remaining() < sizeof(U)) {
            ok_ = false;
            pos_ = data_.size();
            return 0;
        }
        U v = 0;
        for (std::size_t i = 0; i < sizeof(U); ++i) v = static_cast<U>(v | (U(data_[pos_ + i]) << (8 * i)));
        pos_ += sizeof(U);
        return v;
    }
    std::span<const std::uint8_t> data_;
    std::size_t pos_ = 0;
    bool ok_ = true;
};

}  // namespace verve::fmt
