// The ltc_fit command; see tool.h.
#include "verve/ltc_fit/tool.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <optional>
#include <ostream>
#include <span>
#include <string>

#include "verve/cli.h"
#include "verve/diag/diagnostics.h"
#include "verve/expected.h"
#include "verve/formats/file_io.h"
#include "verve/formats/ltc.h"
#include "verve/ltc_fit/report.h"
#include "verve/ltc_fit/tables.h"

namespace verve::ltc_fit {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void print_error(std::ostream& err, const fmt::FormatError& e, const std::filesystem::path& file) {
    diag::print(err, diag::from_format_error(e, file.string()));
}

std::span<const std::uint8_t> as_bytes(const std::string& s) {
    return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

// An invalid --measure file: the error that ends the run, printed by run().
diag::Error invalid(const std::filesystem::path& file, std::string code, std::optional<std::uint64_t> offset,
                    std::string message) {
    diag::Error e = diag::make_error(std::move(code), std::move(message), diag::ExitCode::InvalidInput);
    e.file = file.string();
    e.offset = offset;
    return e;
}

float read_f32le(const std::uint8_t* p) {
    const std::uint32_t u =
        std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
}

// A cell read by --measure, or the error that says why it cannot be fitted by an LTC (its inverse
// matrix's determinant m00 m22 - m02 m20 is not positive), at `offset` where the file has one.
std::optional<diag::Error> check_measured_cell(const std::filesystem::path& file, std::size_t i, const CellFit& c,
                                               std::optional<std::uint64_t> offset) {
    if (Ltc::valid(c.params)) return std::nullopt;
    return invalid(
        file, "BadDeterminant", offset,
        "texel " + std::to_string(i) + ": the inverse matrix's determinant m00 m22 - m02 m20 is not positive");
}

// --measure of an ltc.bin (ours, or any writer's): ltc::read's errors pass through with their code
// and byte offset (Truncated, BadChecksum, ...).
verve::Expected<TableFit, diag::Error> read_measured_ltc(const std::filesystem::path& file,
                                                         std::span<const std::uint8_t> bytes, std::uint32_t n) {
    auto tables = ltc::read(bytes);
    if (!tables) return diag::to_error(tables.error(), file.string());
    if (tables->size != n) {
        return invalid(file, "BadTableSize", std::nullopt,
                       "holds " + std::to_string(tables->size) + " x " + std::to_string(tables->size) +
                           " tables; measure it with --size " + std::to_string(tables->size));
    }
    TableFit fit;
    fit.size = n;
    fit.cells.resize(tables->ltc1.size());
    fit.cell_seconds.assign(tables->ltc1.size(), 0.0);
    for (std::size_t i = 0; i < fit.cells.size(); ++i) {
        CellFit& c = fit.cells[i];
        const auto& t1 = tables->ltc1[i];
        c.params = {t1[0], t1[1], t1[2], t1[3]};
        c.magnitude = tables->ltc2[i][0];
        c.fresnel = tables->ltc2[i][1];
        if (auto bad = check_measured_cell(file, i, c, std::nullopt)) return *bad;
    }
    return fit;
}

// --measure: another program's tables as a TableFit (no fit statistics), or the error that says
// why not: an ltc.bin (by its magic), else raw float32 tables.
verve::Expected<TableFit, diag::Error> read_measured(const std::filesystem::path& file, std::uint32_t n) {
    auto bytes = fmt::read_file(file);
    if (!bytes) return diag::to_error(bytes.error(), file.string());
    if (bytes->size() >= 4 && std::equal(ltc::kMagic.begin(), ltc::kMagic.end(), bytes->begin()))
        return read_measured_ltc(file, *bytes, n);
    const std::size_t texels = std::size_t{n} * n, expected = 2 * texels * 4 * sizeof(float);
    if (bytes->size() != expected) {
        return invalid(file, "BadTableSize", std::nullopt,
                       "is " + std::to_string(bytes->size()) + " bytes; --size " + std::to_string(n) + " needs " +
                           std::to_string(expected) + " (two tables of N x N x 4 float32) or an ltc.bin");
    }
    TableFit fit;
    fit.size = n;
    fit.cells.resize(texels);
    fit.cell_seconds.assign(texels, 0.0);
    const std::uint8_t* t1 = bytes->data();
    const std::uint8_t* t2 = t1 + texels * 16;
    for (std::size_t i = 0; i < texels; ++i) {
        std::array<double, 6> v{};
        for (std::size_t k = 0; k < 4; ++k) v[k] = read_f32le(t1 + 16 * i + 4 * k);
        for (std::size_t k = 0; k < 2; ++k) v[4 + k] = read_f32le(t2 + 16 * i + 4 * k);
        CellFit& c = fit.cells[i];
        c.params = {v[0], v[1], v[2], v[3]};
        c.magnitude = v[4];
        c.fresnel = v[5];
        for (std::size_t k = 0; k < v.size(); ++k) {
            if (!std::isfinite(v[k])) {
                return invalid(file, "NonFiniteValue", (k < 4 ? 16 * i + 4 * k : texels * 16 + 16 * i + 4 * (k - 4)),
                               "texel " + std::to_string(i) + " holds a value that is not finite");
            }
        }
        if (auto bad = check_measured_cell(file, i, c, 16 * i)) return *bad;
    }
    return fit;
}

}  // namespace

diag::ExitCode run(const Options& o, std::ostream& out, std::ostream& err) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    TableFit fit;
    if (o.measure) {
        auto measured = read_measured(*o.measure, o.table.size);
        if (!measured) {
            diag::print(err, diag::to_diagnostic(measured.error(), "ltc_fit"));
            return measured.error().exit;
        }
        fit = std::move(*measured);
    } else {
        fit = fit_table(o.table);
    }
    const double fit_seconds = seconds_since(t0);
    // std::clock() is the process's CPU time over all its threads (POSIX): on a shared machine a
    // steadier measure of the work than the wall time.
    const double fit_cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;

    std::vector<CellQuality> quality, quality_float;
    double stats_seconds = 0;
    ltc::Tables tables = make_tables(fit, o.table, o.half);
    if (o.report) {
        const auto t1 = std::chrono::steady_clock::now();
        StatsSettings stats = o.stats;
        stats.jobs = o.table.jobs;
        quality = evaluate_cells(stored_params(tables), stored_magnitudes(tables), o.table, stats);
        if (o.half) {
            const ltc::Tables exact = make_tables(fit, o.table, false);
            quality_float = evaluate_cells(stored_params(exact), stored_magnitudes(exact), o.table, stats);
        }
        stats_seconds = seconds_since(t1);
        tables = make_tables(fit, o.table, o.half, quality);
    }

    if (auto v = ltc::validate(tables); !v) {
        diag::print(err,
                    diag::error("InternalError", "ltc_fit", "the fitted tables fail validation: " + v.error().message));
        return diag::ExitCode::Internal;
    }
    auto bytes = ltc::write(tables);
    if (!bytes) {
        print_error(err, bytes.error(), o.output);
        return diag::ExitCode::Internal;
    }
    if (auto w = fmt::write_file_atomic(o.output, *bytes); !w) {
        print_error(err, w.error(), o.output);
        return diag::ExitCode::Io;
    }
    if (o.report) {
        ReportInput in;
        in.settings = &o.table;
        in.stats = &o.stats;
        in.fit = &fit;
        in.tables = &tables;
        in.quality = quality;
        in.quality_float = quality_float;
        in.fit_seconds = fit_seconds;
        in.fit_cpu_seconds = fit_cpu_seconds;
        in.stats_seconds = stats_seconds;
        const std::string json = report_json(in);
        if (auto w = fmt::write_file_atomic(*o.report, as_bytes(json)); !w) {
            print_error(err, w.error(), *o.report);
            return diag::ExitCode::Io;
        }
    }
    out << "ltc_fit: wrote " << o.output.string() << " (" << o.table.size << "x" << o.table.size << ", "
        << (o.half ? "float16" : "float32") << "), ";
    if (o.measure) {
        out << "tables read from " << o.measure->string();
    } else {
        out << "fit in " << fit_seconds << " s (" << fit_cpu_seconds << " s of CPU)";
    }
    if (o.report) out << ", report " << o.report->string() << " in " << stats_seconds << " s";
    out << "\n";
    return diag::ExitCode::Ok;
}

int main_with_args(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
    Options o;
    std::string output, report;
    CLI::App app{"ltc_fit: fits the GGX Linearly Transformed Cosine tables (ltc.bin) of the verve.gl area lights",
                 "ltc_fit"};
    app.footer(diag::kExitCodeHelp);
    app.add_option("-o,--output", output, "the ltc.bin to write")->required();
    app.add_option("--size", o.table.size, "table size N (N x N cells)")
        ->check(CLI::Range(std::uint32_t{2}, ltc::kMaxSize))
        ->capture_default_str();
    app.add_option("--jobs", o.table.jobs, "worker threads (default: one per hardware thread)")
        ->check(CLI::Range(1, 1024));
    app.add_option("--report", report, "write a JSON report of the fit's quality and timings");
    app.add_flag("--half", o.half, "store float16 instead of float32");
    app.add_option("--samples", o.table.fit.samples, "error-integral samples per technique in the fit")
        ->check(CLI::Range(16, 1 << 20))
        ->capture_default_str();
    app.add_option("--max-evals", o.table.fit.max_evals, "objective evaluations per cell")
        ->check(CLI::Range(10, 1 << 20))
        ->capture_default_str();
    app.add_option("--report-samples", o.stats.samples, "reference error-integral samples per technique")
        ->check(CLI::Range(64, 1 << 22))
        ->capture_default_str();
    app.add_option("--min-alpha", o.table.min_alpha, "the smallest GGX alpha (the roughness axis' clamp)")
        ->check(CLI::Range(1e-7, 1e-2))
        ->capture_default_str();
    std::string measure;
    app.add_option("--measure", measure,
                   "no fit: read the tables from this ltc.bin, or raw float32 file (table 1 then table 2, N x N x 4 "
                   "each), and write and report them");
    if (const auto parsed = verve::cli::parse(
            app, argc, argv, [] {}, out, err))
        return *parsed;
    o.output = output;
    if (!report.empty()) o.report = report;
    if (!measure.empty()) o.measure = measure;
    return diag::to_int(run(o, out, err));
}

}  // namespace verve::ltc_fit
