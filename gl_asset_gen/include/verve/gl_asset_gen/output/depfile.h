// Make / Ninja depfiles (--depfile): one rule "OUTPUT: INPUT...", naming the output and every file
// the compilation read, so a build system reruns the compiler when any of them changes.
//
// Escaping follows GCC's -MD output, which both GNU Make and Ninja (deps = gcc) read: a space is
// "\ ", '#' is "\#", ':' is "\:", '$' is "$$". Newlines, tabs, carriage returns, backslashes and
// NUL cannot be written so that both read them back (Make and Ninja disagree on backslashes), so
// a path holding one is refused (DepfileUnrepresentable) rather than written wrong.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/expected.h"

namespace verve::gl_asset_gen {

// One path escaped for a depfile; an error for the characters above.
Expected<std::string> depfile_escape(const std::string& path);

// "target: dep1 dep2 ...\n", with continuation lines (" \\\n ") between dependencies and each
// dependency once, in order.
Expected<std::string> depfile_text(const std::string& target, const std::vector<std::string>& dependencies);

// Writes depfile_text to `depfile` atomically (formats' write_file_atomic, flushed to disk as
// `flush` says). Codes: DepfileUnrepresentable, IoError.
Expected<void> write_depfile(const std::filesystem::path& depfile, const std::string& target,
                             const std::vector<std::string>& dependencies, fmt::Flush flush = fmt::Flush::None);

}  // namespace verve::gl_asset_gen
