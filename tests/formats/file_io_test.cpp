// Whole-file reads and atomic writes.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "verve/formats/file_io.h"

using namespace verve::fmt;
namespace fs = std::filesystem;

namespace {

fs::path scratch_dir(const char* name) {
    const fs::path dir = fs::path(VERVE_BINARY_DIR) / "test-scratch" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::size_t entries(const fs::path& dir) {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

}  // namespace

TEST_CASE("file_io: atomic write replaces the file and leaves no temporary", "[file_io]") {
    const fs::path dir = scratch_dir("atomic");
    const fs::path out = dir / "out file.bin";
    const std::vector<std::uint8_t> a{1, 2, 3}, b{4, 5};
    REQUIRE(write_file_atomic(out, a).ok());
    REQUIRE(write_file_atomic(out, b).ok());
    CHECK(*read_file(out) == b);
    CHECK(entries(dir) == 1);
}

TEST_CASE("file_io: a failed write leaves the previous output untouched", "[file_io]") {
    const fs::path dir = scratch_dir("failed");
    // The target is a non-empty directory: the final rename fails after the data were written.
    const fs::path target = dir / "target";
    fs::create_directories(target / "keep");
    auto r = write_file_atomic(target, std::vector<std::uint8_t>{9});
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().code == ErrorCode::IoError);
    CHECK(fs::is_directory(target / "keep"));
    CHECK(entries(dir) == 1);  // no temporary left behind
    // A directory that does not exist.
    CHECK(write_file_atomic(dir / "missing" / "x.bin", std::vector<std::uint8_t>{1}).error().code ==
          ErrorCode::IoError);
}

TEST_CASE("file_io: reads are bounded and report missing files", "[file_io]") {
    const fs::path dir = scratch_dir("read");
    CHECK(read_file(dir / "nope").error().code == ErrorCode::IoError);
    const fs::path f = dir / "big";
    std::ofstream(f) << std::string(100, 'x');
    CHECK(read_file(f, 99).error().code == ErrorCode::IoError);
    CHECK(read_file(f, 100)->size() == 100);
    CHECK(read_file("/dev/zero", 1 << 16).error().code == ErrorCode::IoError);
}
