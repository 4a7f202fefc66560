// The command-line rules every tool's main shares, so that the exit-code table (exit_code.h,
// README) is applied in one place: how CLI11's parse outcomes map to exit codes, and what an
// exception escaping a tool means. Header-only; the includer links CLI11::CLI11.
#pragma once

#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "verve/diag/diagnostics.h"
#include "verve/diag/exit_code.h"

namespace verve::cli {

// The exit code of a CLI11 parse outcome, after CLI11 has printed it (App::exit: the help on
// `out` for --help, the failure message on `err` otherwise): 0 (Ok) for --help, 2 (CommandLine)
// for every error: unknown option, missing argument, invalid value, a rule a tool checks itself.
inline int parse_exit_code(const CLI::App& app, const CLI::ParseError& e, std::ostream& out = std::cout,
                           std::ostream& err = std::cerr) {
    return app.exit(e, out, err) == 0 ? diag::to_int(diag::ExitCode::Ok) : diag::to_int(diag::ExitCode::CommandLine);
}

// A refused command line in the form of every other diagnostic, "TOOL: error[CommandLine]: WHAT"
// (TOOL: the app's name; an app without one is named after argv[0], of which the file name is
// kept), then CLI11's hint line.
inline std::string failure_message(const CLI::App* app, const CLI::Error& e) {
    std::string tool = app->get_name();
    if (const auto slash = tool.rfind('/'); slash != std::string::npos) tool.erase(0, slash + 1);
    return diag::format(diag::error("CommandLine", tool, e.what())) + "\nRun with --help for more information.\n";
}

// Parses argv into `app`, then runs `check` (rules between options; it throws a CLI::ParseError
// such as CLI::ValidationError to refuse). nullopt: go on; otherwise the exit code to return now
// (parse_exit_code), the help or the error (failure_message) already printed on `out` or `err`.
template <class Check>
std::optional<int> parse(CLI::App& app, int argc, const char* const* argv, Check&& check, std::ostream& out = std::cout,
                         std::ostream& err = std::cerr) {
    app.failure_message(failure_message);
    try {
        app.parse(argc, argv);
        check();
    } catch (const CLI::ParseError& e) {
        return parse_exit_code(app, e, out, err);
    }
    return std::nullopt;
}

inline std::optional<int> parse(CLI::App& app, int argc, const char* const* argv) {
    return parse(app, argc, argv, [] {});
}

// Prints an internal error (a bug: an exception where none was expected) about `file` (the
// input being worked on, or the tool's name) as every tool does: "FILE: error[InternalError]: WHAT".
inline void print_internal_error(std::ostream& err, std::string_view file, std::string_view what) {
    diag::print(err, diag::error("InternalError", std::string(file),
                                 what.empty() ? std::string("unknown exception") : std::string(what)));
}

// Runs `body` (returning the exit code) and turns an exception that escapes it into
// "TOOL: error[InternalError]: WHAT" on standard error (print_internal_error) and exit code 4
// (Internal): it is a bug.
template <class Body>
int run_guarded(std::string_view tool, Body&& body) {
    try {
        return body();
    } catch (const std::exception& e) {
        print_internal_error(std::cerr, tool, e.what());
    } catch (...) {
        print_internal_error(std::cerr, tool, "");
    }
    return diag::to_int(diag::ExitCode::Internal);
}

}  // namespace verve::cli
