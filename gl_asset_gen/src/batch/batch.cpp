// Batch mode (see batch.h).
#include "verve/gl_asset_gen/batch/batch.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <nlohmann/json.hpp>

#include "batch_internal.h"
#include "verve/gl_asset_gen/output/compile.h"

namespace verve::gl_asset_gen {
namespace fs = std::filesystem;
namespace {

bool is_asset(const fs::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext == ".gltf" || ext == ".glb";
}

// `rel` (an asset's path) as its output's: the extension replaced by .vmesh, or kept before it.
fs::path output_name(fs::path rel, bool keep_extension) {
    if (keep_extension) return rel += ".vmesh";
    return rel.replace_extension(".vmesh");
}

// Adds the assets of one source (no @LIST expansion inside a list).
Expected<void> add_source(const std::string& source, const fs::path& out_dir, bool allow_list, bool keep_extension,
                          std::vector<BatchItem>& items) {
    if (allow_list && !source.empty() && source[0] == '@') {
        const std::string list = source.substr(1);
        std::ifstream in(list);
        if (!in) return diag::error("BatchNoInput", list, "cannot read the list file");
        std::string line;
        while (std::getline(in, line)) {
            while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
            if (line.empty() || line[0] == '#') continue;
            if (auto ok = add_source(line, out_dir, false, keep_extension, items); !ok) return ok.error();
        }
        return {};
    }
    std::error_code ec;
    const fs::path path(source);
    if (fs::is_directory(path, ec)) {
        std::vector<fs::path> found;
        for (fs::recursive_directory_iterator it(path, fs::directory_options::skip_permission_denied, ec), end;
             !ec && it != end; it.increment(ec)) {
            if (it->is_regular_file(ec) && is_asset(it->path())) found.push_back(it->path());
        }
        if (ec) return diag::error("BatchNoInput", source, "cannot list the directory: " + ec.message());
        std::sort(found.begin(), found.end());
        for (const auto& f : found) {
            items.push_back({f, out_dir / output_name(f.lexically_relative(path), keep_extension)});
        }
        return {};
    }
    if (!fs::exists(path, ec)) return diag::error("BatchNoInput", source, "no such file or directory");
    items.push_back({path, out_dir / output_name(path.filename(), keep_extension)});
    return {};
}

BatchResult compile_one(const BatchItem& item, const Options& options) {
    const auto start = std::chrono::steady_clock::now();
    diag::Reporter reporter;
    BatchResult r;
    try {
        std::error_code ec;
        if (item.output.has_parent_path()) fs::create_directories(item.output.parent_path(), ec);
        const RunResult run_result = run(item.input, item.output, options, std::nullopt, reporter);
        r.exit = run_result.exit;
        if (r.exit == diag::ExitCode::Ok) r.output_bytes = run_result.stats.output_bytes;
        std::vector<std::string> files = run_result.files_read;
        if (files.empty()) files.push_back(item.input.string());
        for (const auto& f : files) {
            const auto size = fs::file_size(f, ec);
            if (!ec) r.input_bytes += size;
        }
    } catch (const std::exception& e) {  // one asset's failure never stops the others
        reporter.error("InternalError", item.input.string(), "", e.what());
        r.exit = diag::ExitCode::Internal;
    }
    r.diagnostics = reporter.diagnostics();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
}

// Ninja's escaping of a path in a build line ('$', ' ', ':') and of a variable value ('$').
Expected<std::string> ninja_escape(const std::string& s, bool path) {
    std::string out;
    for (const char c : s) {
        if (c == '\n' || c == '\r' || c == '\0') {
            return diag::error("NinjaUnrepresentable", s, "",
                               "a Ninja file cannot name a path holding a newline or NUL");
        }
        if (c == '$' || (path && (c == ' ' || c == ':'))) out += '$';
        out += c;
    }
    return out;
}

// `p` relative to `dir` (both made absolute, never resolving symlinks).
std::string relative_to(const fs::path& p, const fs::path& dir) {
    const fs::path abs = fs::absolute(p).lexically_normal();
    fs::path rel = abs.lexically_relative(dir);
    if (rel.empty()) return abs.string();
    return rel.string();
}

}  // namespace

Expected<std::vector<BatchItem>> plan_batch(const std::vector<std::string>& sources, const fs::path& out_dir,
                                            bool keep_extension) {
    std::vector<BatchItem> items;
    for (const auto& s : sources) {
        if (auto ok = add_source(s, out_dir, true, keep_extension, items); !ok) return ok.error();
    }
    if (items.empty()) {
        // Named after what was searched, not where the outputs would have gone.
        if (sources.size() == 1)
            return diag::error("BatchNoInput", sources.front(), "no .gltf or .glb asset to compile");
        return diag::error("BatchNoInput", "batch",
                           "no .gltf or .glb asset to compile in its " + std::to_string(sources.size()) + " inputs");
    }
    std::map<std::string, std::size_t> by_output;
    for (std::size_t i = 0; i < items.size(); ++i) {
        const auto [it, fresh] = by_output.emplace(items[i].output.lexically_normal().string(), i);
        if (!fresh) {
            return diag::error("BatchOutputCollision", items[i].input.string(),
                               "would write " + items[i].output.string() + ", as " + items[it->second].input.string() +
                                   " does (--keep-extension names outputs NAME.gltf.vmesh and NAME.glb.vmesh; "
                                   "files from different directories: name their directory, outputs then keep "
                                   "subdirectories)");
        }
    }
    return items;
}

std::vector<BatchResult> run_batch(const std::vector<BatchItem>& items, const Options& options,
                                   const std::function<void(std::size_t, const BatchResult&)>& on_done) {
    std::vector<BatchResult> results(items.size());
    std::mutex done_mutex;
    const int jobs = options.jobs == 0 ? tbb::task_arena::automatic : static_cast<int>(options.jobs);
    tbb::task_arena arena(jobs);
    Options each = options;
    each.jobs = 0;  // every asset works in the batch's arena, not in one of its own
    arena.execute([&] {
        // One asset per task; each asset's own parallel loops share the same arena's threads.
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, items.size(), 1),
            [&](const tbb::blocked_range<std::size_t>& range) {
                for (std::size_t i = range.begin(); i != range.end(); ++i) {
                    results[i] = compile_one(items[i], each);
                    if (on_done) {
                        const std::lock_guard<std::mutex> lock(done_mutex);
                        on_done(i, results[i]);
                    }
                }
            },
            tbb::simple_partitioner());
    });
    return results;
}

std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (const char c : s) {
        if (c == '\'')
            out += "'\\''";
        else
            out += c;
    }
    return out + "'";
}

std::string batch_report_document(const std::string& generator, const std::string& version,
                                  nlohmann::ordered_json results) {
    std::size_t failed = 0;
    for (const auto& r : results) failed += r.value("status", "") == "ok" ? 0 : 1;
    nlohmann::ordered_json j;
    j["generator"] = generator;
    j["version"] = version;
    j["assets"] = results.size();
    j["succeeded"] = results.size() - failed;
    j["failed"] = failed;
    j["results"] = std::move(results);
    return j.dump(2) + "\n";
}

std::string batch_report_json(const std::vector<BatchItem>& items, const std::vector<BatchResult>& results) {
    auto list = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < items.size() && i < results.size(); ++i) {
        const BatchResult& r = results[i];
        const bool ok = r.exit == diag::ExitCode::Ok;
        auto codes = nlohmann::ordered_json::array();
        std::vector<std::string> seen;
        auto diags = nlohmann::ordered_json::array();
        std::size_t errors = 0, warnings = 0;
        for (const auto& d : r.diagnostics) {
            if (std::find(seen.begin(), seen.end(), d.code) == seen.end()) {
                seen.push_back(d.code);
                codes.push_back(d.code);
            }
            if (d.severity == diag::Severity::Error) ++errors;
            if (d.severity == diag::Severity::Warning) ++warnings;
            diags.push_back({{"code", d.code},
                             {"severity", std::string(diag::severity_name(d.severity))},
                             {"pointer", d.pointer},
                             {"message", d.message}});
        }
        list.push_back({{"input", items[i].input.string()},
                        {"output", items[i].output.string()},
                        {"status", ok ? "ok" : "failed"},
                        {"exit_code", diag::to_int(r.exit)},
                        {"codes", codes},
                        {"errors", errors},
                        {"warnings", warnings},
                        {"input_bytes", r.input_bytes},
                        {"output_bytes", r.output_bytes},
                        {"seconds", r.seconds},
                        {"diagnostics", diags}});
    }
    return batch_report_document(kGeneratorName, kGeneratorVersion, std::move(list));
}

Expected<std::string> ninja_file(const std::vector<BatchItem>& items, const fs::path& tool,
                                 const std::vector<std::string>& compile_args, const fs::path& ninja_dir,
                                 const Options& options) {
    const fs::path dir = fs::absolute(ninja_dir.empty() ? fs::path(".") : ninja_dir).lexically_normal();
    std::string tool_rel = relative_to(tool, dir);
    if (tool_rel.find('/') == std::string::npos) tool_rel = "./" + tool_rel;  // never a PATH lookup
    auto tool_path = ninja_escape(tool_rel, true);
    if (!tool_path) return tool_path.error();
    std::string flags;
    for (const auto& a : compile_args) flags += (flags.empty() ? "" : " ") + shell_quote(a);
    auto flags_value = ninja_escape(flags, false);
    auto tool_value = ninja_escape(shell_quote(tool_rel), false);
    if (!flags_value) return flags_value.error();
    if (!tool_value) return tool_value.error();

    std::string text =
        "# Generated by `gl_asset_gen batch --emit-ninja`: one action per asset. Each reads only the files its\n"
        "# build line names (the depfile it writes confirms them) and writes only its output and depfile.\n"
        "# Run it from this directory: ninja -f <this file>.\n"
        "ninja_required_version = 1.10\n\n"
        "tool = " +
        *tool_value +
        "\n"
        "flags = " +
        *flags_value +
        "\n\n"
        "rule gl_asset_gen\n"
        "  command = $tool $in_q -o $out_q --depfile $out_q.d $flags\n"
        "  description = gl_asset_gen $in\n"
        "  depfile = $out.d\n"
        "  deps = gcc\n";
    for (const auto& item : items) {
        const std::string in = relative_to(item.input, dir), out = relative_to(item.output, dir);
        auto in_e = ninja_escape(in, true), out_e = ninja_escape(out, true);
        auto in_q = ninja_escape(shell_quote(in), false), out_q = ninja_escape(shell_quote(out), false);
        if (!in_e) return in_e.error();
        if (!out_e) return out_e.error();
        if (!in_q) return in_q.error();
        if (!out_q) return out_q.error();
        std::string implicit;
        diag::Reporter ignored;  // a refused asset reports its errors when its action runs
        if (const auto files = referenced_files(item.input, options, ignored)) {
            for (const auto& f : *files) {
                std::error_code ec;
                if (!fs::exists(f, ec)) continue;  // a missing file fails that action, not the graph
                auto e = ninja_escape(relative_to(f, dir), true);
                if (!e) return e.error();
                implicit += " " + *e;
            }
        }
        text += "\nbuild " + *out_e + ": gl_asset_gen " + *in_e + " |" + implicit + " " + *tool_path + "\n" +
                "  in_q = " + *in_q + "\n  out_q = " + *out_q + "\n";
    }
    return text;
}

}  // namespace verve::gl_asset_gen
