// The one way a test runs a program: through the shell, in a directory, its standard output and
// standard error captured together (or discarded). Every test that runs a tool takes the tool's
// path from CMake ($<TARGET_FILE:tool> as a compile definition) and fails, never skips, when the
// run fails. Header-only; safe for ctest's parallel processes (each log is named after the
// process and a counter).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace verve::test_support {

// One shell word: `s` in single quotes, its own single quotes escaped.
inline std::string quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// Runs `command` through the shell in `cwd`. With `output`, standard output and standard error
// together land in *output; without, both are discarded. Returns the exit status, or -1 when the
// command did not exit (a signal).
inline int shell(const std::string& command, std::string* output = nullptr,
                 const std::filesystem::path& cwd = std::filesystem::path(VERVE_BINARY_DIR)) {
    static std::atomic<int> counter{0};
    const auto log = std::filesystem::path(VERVE_BINARY_DIR) / "test-logs" /
                     ("shell." + std::to_string(::getpid()) + "." + std::to_string(counter++) + ".log");
    std::filesystem::create_directories(log.parent_path());
    const std::string sink = output != nullptr ? quote(log.string()) : std::string("/dev/null");
    const std::string cmd = "cd " + quote(cwd.string()) + " && (" + command + ") > " + sink + " 2>&1";
    const int status = std::system(cmd.c_str());
    if (output != nullptr) {
        std::ifstream in(log, std::ios::binary);
        std::stringstream text;
        text << in.rdbuf();
        *output = text.str();
        std::filesystem::remove(log);
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The shell command that runs `tool` with `args` (already shell words).
inline std::string command(const std::filesystem::path& tool, const std::string& args) {
    return quote(tool.string()) + " " + args;
}

}  // namespace verve::test_support
