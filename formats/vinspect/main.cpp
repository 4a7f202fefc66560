// vinspect: summarise, verify or dump any .vmesh, .venv or ltc.bin file.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "verve/cli.h"
#include "verve/diag/diagnostics.h"
#include "verve/diag/exit_code.h"
#include "verve/formats/file_io.h"
#include "verve/inspect/inspect.h"
#include "verve/inspect/texture_dump.h"

namespace {

using verve::diag::ExitCode;

// --textures DIR: each level as DIR/t<texture>_l<level>.png (the directory is created).
template <class Fail>
int write_textures(const std::vector<std::uint8_t>& bytes, const std::string& path, const std::string& dir,
                   Fail&& fail) {
    if (verve::inspect::detect(bytes) != verve::inspect::FileKind::Vmesh) {
        verve::diag::print(std::cerr, verve::diag::error("BadMagic", path, "--textures needs a .vmesh file"));
        return verve::diag::to_int(ExitCode::InvalidInput);
    }
    auto files = verve::inspect::texture_levels_png(bytes);
    if (!files) return fail(files.error());
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
        verve::diag::print(std::cerr,
                           verve::diag::error("IoError", dir, "cannot create the directory: " + ec.message()));
        return verve::diag::to_int(ExitCode::Io);
    }
    for (const auto& f : *files) {
        const auto target = std::filesystem::path(dir) / f.name;
        if (auto w = verve::fmt::write_file_atomic(target, f.bytes); !w) {
            verve::diag::print(std::cerr, verve::diag::from_format_error(w.error(), target.string()));
            return verve::diag::to_int(ExitCode::Io);
        }
    }
    std::cout << path << ": " << files->size() << " texture levels written to " << dir << "\n";
    return 0;
}

int run(int argc, char** argv) {
    CLI::App app{"vinspect: summarise, verify or dump a .vmesh, .venv or ltc.bin file.", "vinspect"};
    std::string path, textures_dir;
    bool verify = false, json = false, data = false, compact = false;
    app.add_option("FILE", path, "the file to inspect (its kind is read from its magic)")->required();
    app.add_flag("--verify", verify, "only check the file: exit 0 when valid, 1 when not");
    app.add_flag("--json", json, "print every header field and table as JSON");
    app.add_flag("--data", data, "with --json: add the arrays (vertex streams, indices, LTC tables, cube faces)");
    app.add_flag("--compact", compact, "with --json: print the JSON on one line");
    app.add_option("--textures", textures_dir,
                   "write every texture level of a .vmesh, decoded, to DIR as t<texture>_l<level>.png");
    app.footer(verve::diag::kExitCodeHelp);
    const auto parsed = verve::cli::parse(app, argc, argv, [&] {
        if (data && !json) throw CLI::ValidationError("--data", "needs --json");
        if (verify && json) throw CLI::ValidationError("--verify", "cannot be combined with --json");
        if (!textures_dir.empty() && (verify || json))
            throw CLI::ValidationError("--textures", "cannot be combined with --verify or --json");
    });
    if (parsed) return *parsed;

    auto bytes = verve::fmt::read_file(path);
    if (!bytes) {
        verve::diag::print(std::cerr, verve::diag::from_format_error(bytes.error(), path));
        return verve::diag::to_int(ExitCode::Io);
    }
    auto fail = [&](const verve::fmt::FormatError& e) {
        verve::diag::print(std::cerr, verve::diag::from_format_error(e, path));
        return verve::diag::to_int(ExitCode::InvalidInput);
    };
    if (verify) {
        auto ok = verve::inspect::verify(*bytes);
        if (!ok) return fail(ok.error());
        std::cout << path << ": valid " << verve::inspect::kind_name(verve::inspect::detect(*bytes)) << "\n";
        return 0;
    }
    if (!textures_dir.empty()) return write_textures(*bytes, path, textures_dir, fail);
    if (json) {
        auto j = verve::inspect::to_json(*bytes, {data});
        if (!j) return fail(j.error());
        std::cout << (compact ? j->dump() : j->dump(2)) << "\n";
        return 0;
    }
    auto text = verve::inspect::summary(*bytes);
    if (!text) return fail(text.error());
    std::cout << path << ": " << *text;
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    return verve::cli::run_guarded("vinspect", [&] { return run(argc, argv); });
}
