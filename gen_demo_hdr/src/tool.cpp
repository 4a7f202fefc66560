// The gen_demo_hdr command after flag parsing (see tool.h).
#include "verve/gen_demo_hdr/tool.h"

#include <iomanip>
#include <ostream>
#include <string_view>

#include "verve/formats/file_io.h"
#include "verve/gen_demo_hdr/load.h"
#include "verve/gen_demo_hdr/report.h"

namespace verve::ibl {
namespace {

void print_error(std::ostream& err, const std::string& file, const Error& e) {
    diag::print(err, diag::to_diagnostic(e, file));
}

}  // namespace

int run_tool(const ToolRequest& request, std::ostream& out, std::ostream& err) {
    const std::string in_name = request.options.input ? request.options.input_display : std::string("studio");
    Options options = request.options;
    options.keep_image = request.write_source.has_value();  // else freed once the cube is made
    auto built = build_environment(options);
    if (!built) {
        print_error(err, in_name, built.error());
        return diag::to_int(built.error().exit);
    }
    for (const diag::Diagnostic& d : built->diagnostics) diag::print(err, d);

    auto bytes = venv::write(built->env);
    if (!bytes) {
        // The environment is ours: a rejected one is a bug, not bad input.
        diag::print(err, diag::from_format_error(bytes.error(), request.output.string()));
        return diag::to_int(diag::ExitCode::Internal);
    }
    if (auto ok = fmt::write_file_atomic(request.output, *bytes); !ok) {
        diag::print(err, diag::from_format_error(ok.error(), request.output.string()));
        return diag::to_int(diag::ExitCode::Io);
    }
    if (request.report) {
        const std::string text = report_json(built->report);
        const std::span<const std::uint8_t> view(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
        if (auto ok = fmt::write_file_atomic(*request.report, view); !ok) {
            diag::print(err, diag::from_format_error(ok.error(), request.report->string()));
            return diag::to_int(diag::ExitCode::Io);
        }
    }
    if (request.write_source) {
        if (auto ok = save_image(*request.write_source, built->source); !ok) {
            print_error(err, request.write_source->string(), ok.error());
            return diag::to_int(ok.error().exit);
        }
    }
    if (!request.quiet) {
        const Report& r = built->report;
        out << request.output.string() << ": " << r.levels.size() << " levels, face " << built->env.face_size << ", "
            << (r.fast ? "fast" : "full") << " quality, from " << in_name << " (" << r.layout << " " << r.width << "x"
            << r.height << ") in " << std::fixed << std::setprecision(2) << r.total_seconds << " s\n";
    }
    return diag::to_int(diag::ExitCode::Ok);
}

}  // namespace verve::ibl
