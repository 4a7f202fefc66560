// Base64 (RFC 4648, section 4) for the tests' data: URIs: one encoder and one decoder shared by the
// documents the tests write (test_gltf.h) and the independent reader that checks the compiler
// (reference_gltf.h). No gl_asset_gen code, so the reference stays independent.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace b64 {

inline constexpr const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

// `in` as padded base64.
inline std::string encode(const std::vector<std::uint8_t>& in) {
    const char* t = kAlphabet;
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const std::uint32_t v = (std::uint32_t{in[i]} << 16) | (std::uint32_t{in[i + 1]} << 8) | in[i + 2];
        out += t[(v >> 18) & 63];
        out += t[(v >> 12) & 63];
        out += t[(v >> 6) & 63];
        out += t[v & 63];
    }
    if (i + 1 == in.size()) {
        const std::uint32_t v = std::uint32_t{in[i]} << 16;
        out += t[(v >> 18) & 63];
        out += t[(v >> 12) & 63];
        out += "==";
    } else if (i + 2 == in.size()) {
        const std::uint32_t v = (std::uint32_t{in[i]} << 16) | (std::uint32_t{in[i + 1]} << 8);
        out += t[(v >> 18) & 63];
        out += t[(v >> 12) & 63];
        out += t[(v >> 6) & 63];
        out += '=';
    }
    return out;
}

// The bytes of base64 text, up to its padding (the tests only decode what they or a valid asset wrote).
inline std::vector<std::uint8_t> decode(const std::string& text) {
    const std::string tbl = kAlphabet;
    std::vector<std::uint8_t> bytes;
    std::uint32_t acc = 0;
    int bits = 0;
    for (char c : text) {
        if (c == '=') break;
        acc = (acc << 6) | static_cast<std::uint32_t>(tbl.find(c));
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            bytes.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xff));
        }
    }
    return bytes;
}

}  // namespace b64
