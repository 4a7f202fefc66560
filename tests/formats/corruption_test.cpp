// Every truncation and random byte corruption of a valid file of each format gives a typed
// error (never a crash, never a silently different model): the container checksums every byte
// that is not padding, and padding must be zero.
#include <catch2/catch.hpp>

#include <functional>
#include <random>

#include "samples.h"

using namespace verve;

namespace {

struct Format {
    const char* name;
    std::vector<std::uint8_t> file;
    std::function<bool(std::span<const std::uint8_t>, fmt::ErrorCode*)> read;
};

template <class Reader>
std::function<bool(std::span<const std::uint8_t>, fmt::ErrorCode*)> reader(Reader r) {
    return [r](std::span<const std::uint8_t> bytes, fmt::ErrorCode* code) {
        auto result = r(bytes);
        if (!result.ok()) *code = result.error().code;
        return result.ok();
    };
}

std::vector<Format> formats() {
    std::vector<Format> out;
    out.push_back({"vmesh", *vmesh::write(samples::sample_mesh()), reader([](auto b) { return vmesh::read(b); })});
    out.push_back({"venv", *venv::write(samples::sample_environment()), reader([](auto b) { return venv::read(b); })});
    out.push_back({"ltc", *ltc::write(samples::sample_ltc()), reader([](auto b) { return ltc::read(b); })});
    out.push_back({"ltc-half", *ltc::write(samples::sample_ltc(ltc::Encoding::Float16)),
                   reader([](auto b) { return ltc::read(b); })});
    return out;
}

}  // namespace

TEST_CASE("corruption: every prefix of a valid file is rejected as truncated", "[corruption]") {
    for (const Format& f : formats()) {
        INFO(f.name);
        fmt::ErrorCode code{};
        REQUIRE(f.read(f.file, &code));
        for (std::size_t n = 0; n < f.file.size(); ++n) {
            INFO("prefix length " << n);
            REQUIRE_FALSE(f.read(std::span(f.file).first(n), &code));
            REQUIRE(code == fmt::ErrorCode::Truncated);
        }
    }
}

TEST_CASE("corruption: 1000 seeded random byte changes are each detected", "[corruption]") {
    for (const Format& f : formats()) {
        INFO(f.name << " (" << f.file.size() << " bytes)");
        std::mt19937 rng(20261212);
        std::uniform_int_distribution<std::size_t> where(0, f.file.size() - 1);
        std::uniform_int_distribution<int> flip(1, 255);
        for (int i = 0; i < 1000; ++i) {
            auto bytes = f.file;
            const std::size_t at = where(rng);
            bytes[at] = static_cast<std::uint8_t>(bytes[at] ^ flip(rng));
            INFO("byte " << at);
            fmt::ErrorCode code{};
            REQUIRE_FALSE(f.read(bytes, &code));
        }
    }
}

TEST_CASE("corruption: trailing garbage is rejected", "[corruption]") {
    for (Format f : formats()) {
        INFO(f.name);
        f.file.push_back(0);
        fmt::ErrorCode code{};
        REQUIRE_FALSE(f.read(f.file, &code));
        CHECK(code == fmt::ErrorCode::TrailingBytes);
    }
}

TEST_CASE("corruption: an unknown major version is rejected before anything else", "[corruption]") {
    for (Format f : formats()) {
        INFO(f.name);
        f.file[4] = 9;
        fmt::ErrorCode code{};
        REQUIRE_FALSE(f.read(f.file, &code));
        CHECK(code == fmt::ErrorCode::UnsupportedVersion);
    }
}

TEST_CASE("corruption: another format's file is rejected by magic", "[corruption]") {
    const auto all = formats();
    fmt::ErrorCode code{};
    REQUIRE_FALSE(all[0].read(all[1].file, &code));
    CHECK(code == fmt::ErrorCode::BadMagic);
}
