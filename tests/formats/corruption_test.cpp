// Every truncation and random byte corruption of a valid file of each format gives a typed
// error (never a crash, never a silently different model): the container checksums every byte
// that is not padding, and padding must be zero.
#include <catch2/catch.hpp>

#include <functional>
#include <random>

#include "repair_checksums.h"
#include "samples.h"

using namespace verve;

namespace {

// Reads `bytes`; on success also writes the model back and reports whether that reproduced the
// input exactly (what a reader accepts must be canonical).
using ReadFn = std::function<bool(std::span<const std::uint8_t>, fmt::ErrorCode*, bool* canonical)>;

struct Format {
    const char* name;
    std::vector<std::uint8_t> file;
    ReadFn read_checked;
    bool read(std::span<const std::uint8_t> bytes, fmt::ErrorCode* code) const {
        bool canonical = false;
        return read_checked(bytes, code, &canonical);
    }
};

template <class Reader, class Writer>
ReadFn reader(Reader r, Writer w) {
    return [r, w](std::span<const std::uint8_t> bytes, fmt::ErrorCode* code, bool* canonical) {
        auto result = r(bytes);
        if (!result.ok()) {
            *code = result.error().code;
            return false;
        }
        auto again = w(*result);
        *canonical = again.ok() && std::equal(again->begin(), again->end(), bytes.begin(), bytes.end());
        return true;
    };
}

// meshopt's codecs have many codings of the same data: a flipped bit inside a coded stream that
// still decodes is rewritten in the encoder's own coding. What the reader accepts must then be a
// fixed point after one rewrite (the layout around the streams stays canonical).
ReadFn coded_vmesh_reader() {
    return [](std::span<const std::uint8_t> bytes, fmt::ErrorCode* code, bool* canonical) {
        auto result = vmesh::read(bytes);
        if (!result.ok()) {
            *code = result.error().code;
            return false;
        }
        auto again = vmesh::write(*result);
        *canonical = again.ok() && std::equal(again->begin(), again->end(), bytes.begin(), bytes.end());
        if (again.ok() && !*canonical) {
            auto reread = vmesh::read(*again);
            auto rewritten = reread.ok() ? vmesh::write(*reread) : decltype(again)(reread.error());
            *canonical = rewritten.ok() && *rewritten == *again;
        }
        return true;
    };
}

std::vector<Format> formats() {
    std::vector<Format> out;
    auto vmesh_io = reader([](auto b) { return vmesh::read(b); }, [](const auto& m) { return vmesh::write(m); });
    auto venv_io = reader([](auto b) { return venv::read(b); }, [](const auto& e) { return venv::write(e); });
    auto ltc_io = reader([](auto b) { return ltc::read(b); }, [](const auto& t) { return ltc::write(t); });
    out.push_back({"vmesh", *vmesh::write(samples::sample_mesh()), vmesh_io});
    out.push_back({"venv", *venv::write(samples::sample_environment()), venv_io});
    out.push_back({"ltc", *ltc::write(samples::sample_ltc()), ltc_io});
    out.push_back({"ltc-half", *ltc::write(samples::sample_ltc(ltc::Encoding::Float16)), ltc_io});
    out.push_back({"vmesh-quantized", *vmesh::write(samples::compact_sample_mesh(false)), vmesh_io});
    out.push_back({"vmesh-meshopt", *vmesh::write(samples::compact_sample_mesh(true)), coded_vmesh_reader()});
    out.push_back({"vmesh-coded-morph", *vmesh::write(samples::coded_morph_sample_mesh()), coded_vmesh_reader()});
    out.push_back({"vmesh-textures", *vmesh::write(samples::encoded_texture_sample_mesh()), vmesh_io});
    out.push_back({"vmesh-shared-textures", *vmesh::write(samples::shared_texture_sample_mesh()), vmesh_io});
    out.push_back(
        {"vmesh-shared-geometry", *vmesh::write(samples::shared_geometry_sample_mesh()), coded_vmesh_reader()});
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

TEST_CASE("corruption: with checksums repaired, changed files are rejected or accepted as canonical", "[corruption]") {
    // Past the checksums, the structural and semantic checks must hold on their own: every change
    // is either rejected with a typed error or yields a model that writes back to the same bytes.
    for (const Format& f : formats()) {
        INFO(f.name);
        std::mt19937 rng(7);
        std::uniform_int_distribution<std::size_t> where(0, f.file.size() - 1);
        std::uniform_int_distribution<int> flip(1, 255);
        int rejected = 0;
        for (int i = 0; i < 1000; ++i) {
            auto bytes = f.file;
            const std::size_t at = where(rng);
            bytes[at] = static_cast<std::uint8_t>(bytes[at] ^ flip(rng));
            samples::repair_checksums(bytes);
            INFO("byte " << at);
            fmt::ErrorCode code{};
            bool canonical = false;
            if (f.read_checked(bytes, &code, &canonical)) {
                // Another minor version is read (a newer one's unknown chunks skipped, an older
                // one's layout upgraded) and written as ours.
                const bool other_minor = (bytes[6] | (bytes[7] << 8)) != (f.file[6] | (f.file[7] << 8));
                REQUIRE((canonical || other_minor));
            } else {
                ++rejected;
            }
        }
        CHECK(rejected > 0);
    }
}
