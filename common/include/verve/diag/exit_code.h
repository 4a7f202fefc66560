// The one exit-code table of every verve-assets tool (README, each tool's --help).
#pragma once

namespace verve::diag {

enum class ExitCode : int {
    Ok = 0,            // success (warnings may have been printed)
    InvalidInput = 1,  // the input is malformed or fails validation
    CommandLine = 2,   // unknown option, missing argument, invalid option value
    Io = 3,            // a file could not be read or written
    Internal = 4,      // a bug in the tool: please report it
};

inline int to_int(ExitCode c) {
    return static_cast<int>(c);
}

// The table as printed at the end of every tool's --help.
inline constexpr const char* kExitCodeHelp =
    "Exit codes: 0 ok, 1 invalid input, 2 command line, 3 I/O error, 4 internal error.";

}  // namespace verve::diag
