// gl_asset_gen validate: glTF-Validator's checks and report, for CI and third-party models (see
// validate.h and docs/gl_asset_gen.md, "validate").
#include "validate_command.h"

#include <iostream>

#include <CLI/CLI.hpp>

#include "verve/cli.h"
#include "verve/diag/exit_code.h"
#include "verve/gl_asset_gen/output/validation_report.h"
#include "verve/gl_asset_gen/validate/validate.h"

namespace verve::gl_asset_gen::cli {

int validate_main(int argc, char** argv) {
    using diag::ExitCode;
    CLI::App app{
        "gl_asset_gen validate: check a glTF 2.0 asset (.gltf or .glb) with glTF-Validator's issue codes and\n"
        "severities: GLB structure, JSON schema and types, references, node graph, mesh primitives, buffer views\n"
        "and accessors (bounds, alignment), URIs and data URIs, image content, and every accessor's data (min/max,\n"
        "NaN/Inf, index range, unit normals and rotations), also inside Draco and meshopt data and on\n"
        "EXT_mesh_gpu_instancing accessors. Compilation runs the same checks first.",
        "gl_asset_gen validate"};
    app.footer(
        "Exit codes: 0 no error (warnings may have been printed), 1 an Error was reported, 2 command line, "
        "3 I/O error, 4 internal error.");
    std::string input;
    bool as_json = false;
    std::vector<std::string> ignore;
    std::size_t max_issues = 0;
    app.add_option("input", input, "the glTF asset (.gltf with external files or data: URIs, or .glb)")->required();
    app.add_flag("--json", as_json, "print glTF-Validator's JSON report on standard output");
    app.add_option("--ignore", ignore, "leave this issue code out of the report and the exit status (repeatable)")
        ->expected(1)
        ->take_all();
    app.add_option("--max-issues", max_issues, "keep at most N messages in the report (default: all)")
        ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 40));
    if (const auto parsed = verve::cli::parse(app, argc, argv)) return *parsed;
    ValidateOptions options;
    options.ignore = ignore;
    options.max_issues = max_issues;
    diag::Reporter reporter;
    try {
        const auto report = validate_file(input, options, reporter);
        if (!report) {
            reporter.print(std::cerr);
            return diag::to_int(ExitCode::Io);
        }
        if (as_json) {
            std::cout << validation_report_json(*report);
        } else {
            for (const auto& issue : report->issues) std::cout << diag::format(issue.diagnostic) << "\n";
            std::cout << input << ": " << report->errors << " errors, " << report->warnings << " warnings, "
                      << report->infos << " infos, " << report->hints << " hints"
                      << (report->truncated ? " (messages truncated by --max-issues)" : "") << "\n";
        }
        return diag::to_int(report->errors > 0 ? ExitCode::InvalidInput : ExitCode::Ok);
    } catch (const std::exception& e) {
        verve::cli::print_internal_error(std::cerr, input, e.what());
        return diag::to_int(ExitCode::Internal);
    }
}

}  // namespace verve::gl_asset_gen::cli
