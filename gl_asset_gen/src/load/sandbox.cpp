// Untrusted glTF URIs and the sandboxed reads (see sandbox.h).
#include "verve/gl_asset_gen/load/sandbox.h"

#include <algorithm>
#include <system_error>

#include "verve/formats/file_io.h"

namespace verve::gl_asset_gen {
namespace fs = std::filesystem;
namespace {

unsigned char hex_value(unsigned char c) {
    if (c >= '0' && c <= '9') return static_cast<unsigned char>(c - '0');
    if (c >= 'a' && c <= 'f') return static_cast<unsigned char>(c - 'a' + 10);
    if (c >= 'A' && c <= 'F') return static_cast<unsigned char>(c - 'A' + 10);
    return 0;  // tinygltf's from_hex: a bad digit counts as 0
}

// RFC 3986 section 3.1: scheme = ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) followed by ':'.
bool has_scheme(const std::string& uri) {
    const std::size_t colon = uri.find(':');
    if (colon == std::string::npos || colon == 0) return false;
    const auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
    if (!alpha(uri[0])) return false;
    return std::all_of(uri.begin(), uri.begin() + static_cast<std::ptrdiff_t>(colon),
                       [&](char c) { return alpha(c) || (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.'; });
}

// tinygltf's JoinPath.
std::string join(const std::string& base, const std::string& rel) {
    if (base.empty()) return rel;
    return base.back() == '/' ? base + rel : base + "/" + rel;
}

// `path` lies in `root` (both absolute and normalised): root's components are a prefix of path's.
bool inside(const fs::path& path, const fs::path& root) {
    auto p = path.begin();
    for (auto r = root.begin(); r != root.end(); ++r, ++p) {
        if (r->empty()) continue;  // the empty last component of a root ending in '/'
        if (p == path.end() || *p != *r) return false;
    }
    return true;
}

bool inside_any(const fs::path& path, const std::vector<fs::path>& roots) {
    return std::any_of(roots.begin(), roots.end(), [&](const fs::path& r) { return inside(path, r); });
}

fs::path absolute_normal(const fs::path& p) {
    std::error_code ec;
    fs::path a = fs::absolute(p.empty() ? fs::path(".") : p, ec);
    return (ec ? p : a).lexically_normal();
}

fs::path canonical_or_normal(const fs::path& p) {
    std::error_code ec;
    fs::path c = fs::canonical(p.empty() ? fs::path(".") : p, ec);
    return ec ? absolute_normal(p) : c;
}

// The roots a URI may resolve into: the asset's directory first, then --allow-root ones.
std::vector<fs::path> roots_of(const fs::path& base_dir, const Options& options, bool canonical) {
    std::vector<fs::path> roots;
    roots.push_back(canonical ? canonical_or_normal(base_dir) : absolute_normal(base_dir));
    for (const auto& r : options.allowed_roots)
        roots.push_back(canonical ? canonical_or_normal(r) : absolute_normal(r));
    return roots;
}

std::string describe(fs::file_type t) {
    switch (t) {
        case fs::file_type::directory: return "a directory";
        case fs::file_type::fifo: return "a FIFO";
        case fs::file_type::socket: return "a socket";
        case fs::file_type::block:
        case fs::file_type::character: return "a device";
        default: return "not a regular file";
    }
}

}  // namespace

std::string decode_uri_like_tinygltf(const std::string& uri) {
    std::string out;
    out.reserve(uri.size());
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') {
            out += ' ';
        } else if (uri[i] == '%' && uri.size() > i + 2) {
            out += static_cast<char>((hex_value(static_cast<unsigned char>(uri[i + 1])) << 4) |
                                     hex_value(static_cast<unsigned char>(uri[i + 2])));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

Expected<ResolvedUri> resolve_uri(const std::string& uri, const fs::path& base_dir, const Options& options,
                                  const std::string& file, const std::string& pointer) {
    ResolvedUri r;
    if (uri.rfind("data:", 0) == 0) {
        if (uri.size() > options.max_data_uri) {
            return diag::error("DataUriTooLong", file, pointer,
                               "the data: URI is " + std::to_string(uri.size()) + " characters, over the limit of " +
                                   std::to_string(options.max_data_uri) + " (--max-data-uri)");
        }
        if (!tinygltf::IsDataURI(uri)) {
            return diag::error("UriScheme", file, pointer,
                               "a data: URI must be base64 of application/octet-stream, application/gltf-buffer, "
                               "image/png or image/jpeg (\"" +
                                   uri.substr(0, std::min<std::size_t>(uri.size(), 40)) + "...\")");
        }
        r.data = true;
        return r;
    }
    if (has_scheme(uri)) {
        return diag::error("UriScheme", file, pointer,
                           "\"" + uri.substr(0, uri.find(':') + 1) +
                               "\" URIs are not read; only relative file references and data: URIs are");
    }
    const std::string decoded = decode_uri_like_tinygltf(uri);
    if (decoded.find('\0') != std::string::npos) {
        return diag::error("UriInvalid", file, pointer, "the URI holds a NUL byte (%00)");
    }
    if (decoded.empty()) return diag::error("UriInvalid", file, pointer, "the URI is empty");
    if (decoded.front() == '/' || uri.front() == '/') {
        return diag::error("UriAbsolute", file, pointer,
                           "\"" + uri + "\" is an absolute path; an asset may only name files relative to itself");
    }
    const fs::path lexical = (absolute_normal(base_dir) / decoded).lexically_normal();
    if (!inside_any(lexical, roots_of(base_dir, options, false))) {
        return diag::error("UriEscapesRoot", file, pointer,
                           "\"" + uri + "\" leaves the asset's directory (allow another directory with --allow-root)");
    }
    r.open_path = join(base_dir.string(), decoded);
    std::error_code ec;
    const fs::file_status status = fs::status(r.open_path, ec);
    if (ec || !fs::exists(status)) return r;  // missing: the loader says so
    const fs::path real = fs::canonical(r.open_path, ec);
    if (ec || !inside_any(real, roots_of(base_dir, options, true))) {
        return diag::error("UriEscapesRoot", file, pointer,
                           "\"" + uri +
                               "\" resolves, through a symlink, outside the asset's directory "
                               "(allow another directory with --allow-root)");
    }
    if (!fs::is_regular_file(status)) {
        return diag::error("UriNotAFile", file, pointer, "\"" + uri + "\" is " + describe(status.type()));
    }
    r.file_bytes = fs::file_size(real, ec);
    if (ec) r.file_bytes = 0;
    return r;
}

SandboxedFiles::SandboxedFiles(const fs::path& base_dir, const Options& options, std::uint64_t max_bytes)
    : canonical_roots_(roots_of(base_dir, options, true)), max_bytes_(max_bytes) {}

tinygltf::FsCallbacks SandboxedFiles::callbacks() {
    return tinygltf::FsCallbacks{&SandboxedFiles::exists, &SandboxedFiles::expand, &SandboxedFiles::read,
                                 &SandboxedFiles::write, this};
}

bool SandboxedFiles::still_inside(const std::string& path, std::string& why) const {
    std::error_code ec;
    const fs::path real = fs::canonical(path, ec);
    if (ec) {
        why = "cannot resolve: " + ec.message();
        return false;
    }
    if (!inside_any(real, canonical_roots_)) {
        why = "resolves outside the allowed directories";
        return false;
    }
    if (!fs::is_regular_file(real, ec)) {
        why = "is not a regular file";
        return false;
    }
    return true;
}

bool SandboxedFiles::exists(const std::string& path, void* self) {
    auto* s = static_cast<SandboxedFiles*>(self);
    std::error_code ec;
    return s->allowed_.count(path) > 0 && fs::is_regular_file(path, ec);
}

std::string SandboxedFiles::expand(const std::string& path, void*) {
    return path;  // tinygltf's default runs wordexp(3) on the URI: never on untrusted text
}

bool SandboxedFiles::read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* self) {
    auto* s = static_cast<SandboxedFiles*>(self);
    std::string why;
    if (s->allowed_.count(path) == 0) why = "was not accepted by the URI check";
    if (why.empty()) s->still_inside(path, why);
    if (!why.empty()) {
        if (err != nullptr) *err = path + " " + why;
        return false;
    }
    auto bytes = fmt::read_file(path, s->max_bytes_);
    if (!bytes) {
        if (err != nullptr) *err = bytes.error().message;
        return false;
    }
    *out = std::move(*bytes);
    const std::string normal = fs::path(path).lexically_normal().string();
    if (std::find(s->read_.begin(), s->read_.end(), normal) == s->read_.end()) s->read_.push_back(normal);
    return true;
}

bool SandboxedFiles::write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err != nullptr) *err = "gl_asset_gen never writes through tinygltf";
    return false;
}

}  // namespace verve::gl_asset_gen
