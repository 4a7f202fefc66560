// Where the bytes live: buffer and image URIs (RFC 3986 relative references and RFC 2397 data
// URIs), GLB-stored buffers, and image content against its declared type (magic bytes).
#include <algorithm>
#include <cctype>
#include <cstring>

#include "validate_internal.h"
#include "verve/formats/file_io.h"

namespace verve::gl_asset_gen::validation {
namespace {

struct DataUri {
    std::string media_type;  // lower case
    std::vector<std::uint8_t> bytes;
};

int base64_value(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
}

int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

// Percent-decoding (RFC 3986 section 2.1); nullopt on a broken escape.
std::optional<std::string> percent_decode(std::string_view s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] != '%') {
            out += s[i];
            continue;
        }
        if (i + 2 >= s.size()) return std::nullopt;
        const int hi = hex_value(s[i + 1]), lo = hex_value(s[i + 2]);
        if (hi < 0 || lo < 0) return std::nullopt;
        out += static_cast<char>(hi * 16 + lo);
        i += 2;
    }
    return out;
}

// RFC 2397: data:[<mediatype>][;base64],<data>. On failure `error` says why.
std::optional<DataUri> parse_data_uri(std::string_view uri, std::string& error) {
    const auto comma = uri.find(',');
    if (comma == std::string_view::npos) {
        error = "a data URI needs a ',' before its data";
        return std::nullopt;
    }
    std::string_view header = uri.substr(5, comma - 5);
    const std::string_view payload = uri.substr(comma + 1);
    bool base64 = false;
    if (header.size() >= 7 && header.substr(header.size() - 7) == ";base64") {
        base64 = true;
        header.remove_suffix(7);
    }
    DataUri out;
    const auto semi = header.find(';');
    out.media_type = std::string(header.substr(0, semi));
    std::transform(out.media_type.begin(), out.media_type.end(), out.media_type.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    // Parameters: attribute=value each.
    for (std::size_t at = semi; at != std::string_view::npos;) {
        const auto next = header.find(';', at + 1);
        const std::string_view param = header.substr(at + 1, next == std::string_view::npos ? next : next - at - 1);
        if (param.find('=') == std::string_view::npos || param.front() == '=') {
            error = "a data URI parameter needs the form attribute=value";
            return std::nullopt;
        }
        at = next;
    }
    if (base64) {
        std::uint32_t acc = 0;
        int bits = 0;
        std::size_t pad = 0;
        out.bytes.reserve(payload.size() / 4 * 3);
        for (std::size_t i = 0; i < payload.size(); ++i) {
            const char c = payload[i];
            if (c == '=') {
                ++pad;
                continue;
            }
            const int v = base64_value(c);
            if (v < 0 || pad > 0) {
                error = "invalid base64 data at character " + std::to_string(comma + 1 + i);
                return std::nullopt;
            }
            acc = (acc << 6) | static_cast<std::uint32_t>(v);
            bits += 6;
            if (bits >= 8) {
                bits -= 8;
                out.bytes.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xff));
            }
        }
        if (pad > 2 || (payload.size() % 4 != 0)) {
            error = "invalid base64 length";
            return std::nullopt;
        }
    } else {
        const auto text = percent_decode(payload);
        if (!text) {
            error = "a broken percent-escape in the data";
            return std::nullopt;
        }
        out.bytes.assign(text->begin(), text->end());
    }
    return out;
}

// The image format the first bytes show, "" when none we know.
std::string sniff(const std::vector<std::uint8_t>& b) {
    static const std::uint8_t png[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
    static const std::uint8_t ktx2[12] = {0xab, 'K', 'T', 'X', ' ', '2', '0', 0xbb, 0x0d, 0x0a, 0x1a, 0x0a};
    if (b.size() >= 8 && std::memcmp(b.data(), png, 8) == 0) return "image/png";
    if (b.size() >= 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff) return "image/jpeg";
    if (b.size() >= 12 && std::memcmp(b.data(), "RIFF", 4) == 0 && std::memcmp(b.data() + 8, "WEBP", 4) == 0)
        return "image/webp";
    if (b.size() >= 12 && std::memcmp(b.data(), ktx2, 12) == 0) return "image/ktx2";
    if (b.size() >= 12 && std::memcmp(b.data() + 4, "ftypavif", 8) == 0) return "image/avif";
    return "";
}

// A scheme ("http:"), per RFC 3986 section 3.1: letters first, before any '/', '?' or '#'.
bool has_scheme(const std::string& uri) {
    const auto colon = uri.find(':');
    if (colon == std::string::npos) return false;
    const auto slash = uri.find_first_of("/?#");
    return slash == std::string::npos || colon < slash;
}

}  // namespace

void check_image_content(const ImageFacts& im, Issues& issues) {
    const std::string p = "/images/" + std::to_string(im.index);
    const std::string found = sniff(im.bytes);
    if (found.empty()) {
        issues.add("IMAGE_UNRECOGNIZED_FORMAT", p, "Image format not recognized.");
        return;
    }
    if (found == "image/png" && im.bytes.size() < 33) {
        issues.add("IMAGE_UNEXPECTED_EOS", p, "Unexpected end of image stream.");
    } else {
        check_image_data(im, found, issues);  // validate_images.cpp
    }
    if (!im.data_uri_type.empty() && im.data_uri_type != "application/octet-stream" &&
        im.data_uri_type != "application/gltf-buffer" && im.data_uri_type != found) {
        issues.add("INVALID_URI", p + "/uri",
                   "Invalid URI '" + im.uri.substr(0, 64) +
                       "'. Parser output: The declared mediatype does not match the embedded content.");
    } else if (!im.declared.empty() && im.declared != found) {
        issues.add(
            "IMAGE_MIME_TYPE_INVALID", im.uri.empty() ? p : p + "/uri",
            "Recognized image format '" + found + "' does not match declared image format '" + im.declared + "'.");
    }
    if ((found == "image/webp" || im.declared == "image/webp") && !im.webp_enabled) {
        issues.add("IMAGE_NON_ENABLED_MIME_TYPE", p, "'image/webp' MIME type requires an extension.");
    }
}

std::string data_uri_media_type(std::string_view uri) {
    if (uri.rfind("data:", 0) != 0) return "";
    const auto end = uri.find_first_of(";,");
    std::string t(uri.substr(5, end == std::string_view::npos ? std::string_view::npos : end - 5));
    std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return t;
}

namespace {

struct Uris {
    Context& ctx;

    // Reads a relative file reference inside base_dir; nullopt with IO_ERROR reported otherwise.
    std::optional<std::vector<std::uint8_t>> read_relative(const std::string& uri, const std::string& p) {
        const auto path = percent_decode(uri);
        if (!path) {
            ctx.issues.add("INVALID_URI", p, "Invalid URI '" + uri + "'. Parser output: a broken percent-escape.");
            return std::nullopt;
        }
        const std::filesystem::path rel(*path);
        // Absolute paths and escapes from the asset's directory are not read (the compiler's URI
        // sandbox refuses them; the validator leaves their data unchecked).
        if (rel.is_absolute() || rel.lexically_normal().string().rfind("..", 0) == 0) return std::nullopt;
        if (!ctx.read_files) return std::nullopt;
        auto bytes = fmt::read_file(ctx.base_dir / rel);
        if (!bytes) {
            ctx.issues.add("IO_ERROR", p, "Resource not found (" + *path + ").");
            return std::nullopt;
        }
        return std::move(*bytes);
    }

    // The bytes a URI names (data or file), or nullopt after reporting why not.
    std::optional<std::vector<std::uint8_t>> resolve(const std::string& uri, const std::string& p, bool image,
                                                     std::string* media_type) {
        if (uri.rfind("data:", 0) == 0) {
            std::string error;
            auto data = parse_data_uri(uri, error);
            if (!data) {
                ctx.issues.add("INVALID_URI", p,
                               "Invalid URI '" + uri.substr(0, 64) + "'. Parser output: " + error + ".");
                return std::nullopt;
            }
            if (ctx.glb) ctx.issues.add("DATA_URI_GLB", p, "Data URI is used in GLB container.");
            if (media_type) *media_type = data->media_type;
            if (!image && data->media_type != "application/octet-stream" &&
                data->media_type != "application/gltf-buffer") {
                ctx.issues.add(
                    "BUFFER_DATA_URI_MIME_TYPE_INVALID", p,
                    "Data URI media type must be 'application/octet-stream' or 'application/gltf-buffer'. Found '" +
                        data->media_type + "' instead.");
            }
            return std::move(data->bytes);
        }
        if (uri.empty() || uri[0] == ':' || (has_scheme(uri) && !std::isalpha(static_cast<unsigned char>(uri[0])))) {
            ctx.issues.add("INVALID_URI", p, "Invalid URI '" + uri + "'. Parser output: an empty or malformed scheme.");
            return std::nullopt;
        }
        if (has_scheme(uri)) {
            ctx.issues.add("NON_RELATIVE_URI", p, "Non-relative URI found: '" + uri + "'.");
            return std::nullopt;
        }
        if (ctx.glb) ctx.issues.add("URI_GLB", p, "URI is used in GLB container.");
        return read_relative(uri, p);
    }

    void buffers() {
        const std::size_t n = collection_size(ctx.root, "buffers");
        ctx.buffers.assign(n, std::nullopt);
        for (std::size_t i = 0; i < n; ++i) {
            const json* b = element(ctx.root, "buffers", i);
            if (!b) continue;
            const std::string p = "/buffers/" + std::to_string(i);
            const std::uint64_t length = b->contains("byteLength") ? as_index((*b)["byteLength"]).value_or(0) : 0;
            std::optional<std::vector<std::uint8_t>> data;
            const auto uri = b->find("uri");
            if (uri != b->end() && uri->is_string()) {
                data = resolve(uri->get<std::string>(), child(p, "uri"), false, nullptr);
            } else if (uri == b->end() && ctx.glb && i == 0) {
                if (!ctx.bin) {
                    ctx.issues.add("BUFFER_MISSING_GLB_DATA", p, "Buffer refers to an unresolved GLB binary chunk.");
                    continue;
                }
                data.emplace(ctx.bin->begin(), ctx.bin->end());
                if (length != 0 && ctx.bin->size() >= length + 4) {
                    ctx.issues.add("BUFFER_GLB_CHUNK_TOO_BIG", p,
                                   "GLB-stored BIN chunk contains " + std::to_string(ctx.bin->size() - length) +
                                       " extra padding byte(s).");
                }
            }
            if (!data) continue;
            if (data->size() < length) {
                ctx.issues.add("BUFFER_BYTE_LENGTH_MISMATCH", p,
                               "Actual data byte length (" + std::to_string(data->size()) +
                                   ") is less than the declared buffer byte length (" + std::to_string(length) + ").");
                continue;  // its views are not trusted
            }
            ctx.buffers[i] = std::move(data);
        }
    }

    // The bytes of buffer view `v`, when its buffer resolved and it fits.
    std::optional<std::vector<std::uint8_t>> view_bytes(std::size_t v) {
        const json* view = element(ctx.root, "bufferViews", v);
        if (!view) return std::nullopt;
        const auto b = view->contains("buffer") ? as_index((*view)["buffer"]) : std::nullopt;
        if (!b || *b >= ctx.buffers.size() || !ctx.buffers[*b]) return std::nullopt;
        const auto offset = view->contains("byteOffset") ? as_index((*view)["byteOffset"]).value_or(0) : 0;
        const auto length = view->contains("byteLength") ? as_index((*view)["byteLength"]) : std::nullopt;
        const auto& data = *ctx.buffers[*b];
        if (!length || offset > data.size() || *length > data.size() - offset) return std::nullopt;
        return std::vector<std::uint8_t>(data.begin() + static_cast<std::ptrdiff_t>(offset),
                                         data.begin() + static_cast<std::ptrdiff_t>(offset + *length));
    }

    void images() {
        bool webp = false;
        if (const auto u = ctx.root.find("extensionsUsed"); u != ctx.root.end() && u->is_array()) {
            for (const auto& e : *u) webp = webp || e == "EXT_texture_webp";
        }
        const std::size_t n = collection_size(ctx.root, "images");
        for (std::size_t i = 0; i < n; ++i) {
            const json* im = element(ctx.root, "images", i);
            if (!im) continue;
            const std::string p = "/images/" + std::to_string(i);
            std::optional<std::vector<std::uint8_t>> bytes;
            std::string uri_type;
            const auto uri = im->find("uri");
            const bool has_uri = uri != im->end() && uri->is_string();
            if (has_uri) {
                bytes = resolve(uri->get<std::string>(), child(p, "uri"), true, &uri_type);
            } else if (const auto v = im->find("bufferView"); v != im->end() && as_index(*v)) {
                const json* view = element(ctx.root, "bufferViews", *as_index(*v));
                if (view && view->contains("byteStride")) {
                    ctx.issues.add("IMAGE_BUFFER_VIEW_WITH_BYTESTRIDE", child(p, "bufferView"),
                                   "bufferView.byteStride must not be defined for buffer views containing image data.");
                }
                bytes = view_bytes(*as_index(*v));
            }
            const std::string declared = im->contains("mimeType") && (*im)["mimeType"].is_string()
                                             ? (*im)["mimeType"].get<std::string>()
                                             : std::string();
            if (!bytes) {
                if (declared == "image/webp" && !webp)
                    ctx.issues.add("IMAGE_NON_ENABLED_MIME_TYPE", p, "'image/webp' MIME type requires an extension.");
                continue;
            }
            const bool data_uri = has_uri && uri->get<std::string>().rfind("data:", 0) == 0;
            check_image_content(ImageFacts{i, *bytes, declared, has_uri ? uri->get<std::string>() : std::string(),
                                           data_uri ? uri_type : std::string(), webp},
                                ctx.issues);
        }
    }
};

}  // namespace

void check_uris(Context& ctx) {
    if (!ctx.root.is_object()) return;
    Uris u{ctx};
    u.buffers();
    u.images();
}

}  // namespace verve::gl_asset_gen::validation
