// Helpers of the build-system tests (depfiles, batch, determinism, hostile input): fresh scratch
// directories, whole-file reads and writes, and running a command line with its output captured.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace verve::gl_asset_gen::test {

// An empty directory under the build tree, named after the test.
inline std::filesystem::path fresh_dir(const std::string& name) {
    const auto dir = std::filesystem::path(VERVE_BINARY_DIR) / "buildsys_tests" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

inline std::vector<std::uint8_t> read_bytes(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

inline std::string read_text(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
}

inline void write_bytes(const std::filesystem::path& p, const std::vector<std::uint8_t>& bytes) {
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                              static_cast<std::streamsize>(bytes.size()));
}

// One shell word.
inline std::string quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// Runs `command` through the shell in `cwd`; stdout and stderr together go to `output`.
inline int shell(const std::string& command, std::string* output = nullptr,
                 const std::filesystem::path& cwd = std::filesystem::path(VERVE_BINARY_DIR)) {
    static int counter = 0;
    const auto log = std::filesystem::path(VERVE_BINARY_DIR) / "buildsys_tests" /
                     ("shell." + std::to_string(::getpid()) + "." + std::to_string(counter++) + ".log");
    std::filesystem::create_directories(log.parent_path());
    const std::string cmd = "cd " + quote(cwd.string()) + " && (" + command + ") > " + quote(log.string()) + " 2>&1";
    const int status = std::system(cmd.c_str());
    if (output != nullptr) *output = read_text(log);
    std::filesystem::remove(log);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace verve::gl_asset_gen::test
