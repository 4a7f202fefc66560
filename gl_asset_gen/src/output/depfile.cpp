// Depfiles (see depfile.h).
#include "verve/gl_asset_gen/output/depfile.h"

#include <algorithm>

#include "verve/formats/file_io.h"

namespace verve::gl_asset_gen {

Expected<std::string> depfile_escape(const std::string& path) {
    std::string out;
    out.reserve(path.size() + 8);
    for (const char c : path) {
        switch (c) {
            case ' ':
            case '#':
            case ':':
                out += '\\';
                out += c;
                break;
            case '$': out += "$$"; break;
            case '\n':
            case '\r':
            case '\t':
            case '\\':
            case '\0':
                return diag::error("DepfileUnrepresentable", path, "",
                                   "a depfile cannot name a path holding a newline, tab, carriage return, "
                                   "backslash or NUL so that both Make and Ninja read it back");
            default: out += c;
        }
    }
    return out;
}

Expected<std::string> depfile_text(const std::string& target, const std::vector<std::string>& dependencies) {
    auto t = depfile_escape(target);
    if (!t) return t.error();
    std::string text = *t + ":";
    std::vector<std::string> seen;
    for (const auto& d : dependencies) {
        if (std::find(seen.begin(), seen.end(), d) != seen.end()) continue;
        seen.push_back(d);
        auto e = depfile_escape(d);
        if (!e) return e.error();
        text += " \\\n  " + *e;
    }
    return text + "\n";
}

Expected<void> write_depfile(const std::filesystem::path& depfile, const std::string& target,
                             const std::vector<std::string>& dependencies, fmt::Flush flush) {
    auto text = depfile_text(target, dependencies);
    if (!text) return text.error();
    const std::vector<std::uint8_t> bytes(text->begin(), text->end());
    if (auto w = fmt::write_file_atomic(depfile, bytes, flush); !w) {
        return diag::error("IoError", depfile.string(), "", w.error().message);
    }
    return {};
}

}  // namespace verve::gl_asset_gen
