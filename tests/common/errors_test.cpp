// common/'s error plumbing: diag::Error printed as a diagnostic, the command-line refusal and the
// internal error in the same form, the module search naming every path it tried.
#include <catch2/catch.hpp>

#include <sstream>
#include <string>

#include "verve/cli.h"
#include "verve/diag/diagnostics.h"
#include "verve/module_loader.h"

using namespace verve;

TEST_CASE("diag::Error: printed with the tool's name when it names no file", "[common][diag]") {
    std::ostringstream out;
    diag::print(
        out, diag::to_diagnostic(diag::make_error("BadOption", "--size 0x0", diag::ExitCode::CommandLine), "vpreview"));
    CHECK(out.str() == "vpreview: error[BadOption]: --size 0x0\n");
    diag::Error e =
        diag::make_error("NonFiniteValue", "texel 3 holds a value that is not finite", diag::ExitCode::InvalidInput);
    e.file = "tables.f32";
    e.offset = 48;
    out.str("");
    diag::print(out, diag::to_diagnostic(e, "ltc_fit"));
    CHECK(out.str() == "tables.f32: error[NonFiniteValue]: byte 48: texel 3 holds a value that is not finite\n");
}

TEST_CASE("cli: a refused command line and an internal error read like every diagnostic", "[common][cli]") {
    CLI::App app{"a tool", "tool"};
    int size = 0;
    app.add_option("--size", size)->required();
    const char* argv[] = {"/some/dir/tool"};
    std::ostringstream out, err;
    const auto code = cli::parse(
        app, 1, argv, [] {}, out, err);
    REQUIRE(code.has_value());
    CHECK(*code == 2);
    CHECK(err.str() == "tool: error[CommandLine]: --size is required\nRun with --help for more information.\n");

    // An app named after argv[0] keeps only the file name.
    CLI::App unnamed{"a tool"};
    unnamed.add_option("--size", size)->required();
    err.str("");
    CHECK(cli::parse(
              unnamed, 1, argv, [] {}, out, err) == 2);
    CHECK(err.str().rfind("tool: error[CommandLine]: ", 0) == 0);

    err.str("");
    cli::print_internal_error(err, "model.gltf", "bad_alloc");
    CHECK(err.str() == "model.gltf: error[InternalError]: bad_alloc\n");
}

TEST_CASE("module loader: a module that is nowhere names each path it tried", "[common][modules]") {
    const LoadedModule m = load_module("VERVE_NO_SUCH_MODULE_FOR_TESTS", "libverve_no_such_module.so",
                                       "/nonexistent/libverve_no_such_module.so", {"verve_symbol"}, "test module");
    CHECK(m.symbols.empty());
    CHECK(m.error.rfind("cannot load the test module (libverve_no_such_module.so):", 0) == 0);
    CHECK(m.error.find("/nonexistent/libverve_no_such_module.so") != std::string::npos);
}
