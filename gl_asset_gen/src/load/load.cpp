// Load: tinygltf parsing with our own image callback (bytes kept, decoded later), behind
// the URI sandbox and the memory estimate (see load.h).
#include "verve/gl_asset_gen/load/load.h"

#include <algorithm>
#include <cstring>
#include <string_view>

#include <nlohmann/json.hpp>

#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/load/decompress.h"
#include "verve/gl_asset_gen/load/memory_estimate.h"
#include "verve/gl_asset_gen/load/sandbox.h"
#include "verve/gl_asset_gen/validate/validate.h"

namespace verve::gl_asset_gen {
namespace {

struct ImageSink {
    std::vector<std::vector<std::uint8_t>>* images;
};

// tinygltf's LoadImageDataFunction: keep the encoded bytes, decode nothing (textures.cpp decodes
// with OpenImageIO, and only the images a kept submesh uses).
bool keep_image_bytes(tinygltf::Image* image, const int image_idx, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void* user) {
    auto* sink = static_cast<ImageSink*>(user);
    if (image_idx < 0) return false;
    const auto index = static_cast<std::size_t>(image_idx);
    if (sink->images->size() <= index) sink->images->resize(index + 1);
    if (bytes != nullptr && size > 0) (*sink->images)[index].assign(bytes, bytes + size);
    image->as_is = true;
    return true;
}

bool is_data_uri(const std::string& uri) {
    return uri.rfind("data:", 0) == 0;
}

std::string first_line_trimmed(const std::string& text) {
    std::string s = text;
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
    return s;
}

// The JSON text of a .gltf, or of a .glb's JSON chunk (the whole bytes when the header is broken:
// the parser reports that).
std::string_view json_text(const std::vector<std::uint8_t>& bytes) {
    std::string_view json(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    if (bytes.size() >= 20 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
        std::uint32_t length = 0;
        std::memcpy(&length, bytes.data() + 12, 4);
        if (length <= bytes.size() - 20) json = json.substr(20, length);
    }
    return json;
}

std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) {
    return b > UINT64_MAX - a ? UINT64_MAX : a + b;
}

// Before tinygltf, on the parsed JSON `j` of a file of `file_size` bytes: every buffer and image
// URI through resolve_uri (the accepted files are allowed in `files`), and what loading will hold
// against the memory limit. False when it reported an error. JSON that does not parse (not an
// object) is left to tinygltf: `files` then allows nothing.
bool check_before_loading(const nlohmann::json& j, std::uint64_t file_size, const std::string& file,
                          const std::filesystem::path& base_dir, const Options& options, SandboxedFiles& files,
                          diag::Reporter& reporter) {
    if (!j.is_object()) return true;
    bool ok = true;
    std::uint64_t loading = file_size;
    for (const char* kind : {"buffers", "images"}) {
        const auto list = j.find(kind);
        if (list == j.end() || !list->is_array()) continue;
        for (std::size_t i = 0; i < list->size(); ++i) {
            const nlohmann::json& item = (*list)[i];
            if (!item.is_object()) continue;
            const auto length = item.find("byteLength");
            if (length != item.end() && length->is_number_unsigned())
                loading = saturating_add(loading, length->get<std::uint64_t>());
            const auto uri = item.find("uri");
            if (uri == item.end() || !uri->is_string()) continue;
            const std::string pointer = std::string("/") + kind + "/" + std::to_string(i) + "/uri";
            auto resolved = resolve_uri(uri->get<std::string>(), base_dir, options, file, pointer);
            if (!resolved) {
                reporter.add(resolved.error());
                ok = false;
                continue;
            }
            if (resolved->data) continue;
            files.allow(resolved->open_path);
            if (std::string_view(kind) == "images") loading = saturating_add(loading, resolved->file_bytes);
        }
    }
    if (ok && options.max_memory != 0 && loading > options.max_memory) {
        reporter.error("MemoryLimit", file, "",
                       "loading the asset would hold " + std::to_string(loading) +
                           " bytes (the file, its declared buffers and image files), over --max-memory " +
                           std::to_string(options.max_memory));
        ok = false;
    }
    return ok;
}

}  // namespace

std::optional<Document> load_from_memory(const std::vector<std::uint8_t>& bytes, const std::string& file,
                                         const std::filesystem::path& base_dir, diag::Reporter& reporter) {
    return load_from_memory(bytes, file, base_dir, Options{}, reporter);
}

std::optional<Document> load_from_memory(const std::vector<std::uint8_t>& bytes, const std::string& file,
                                         const std::filesystem::path& base_dir, const Options& options,
                                         diag::Reporter& reporter) {
    nlohmann::json root;  // parsed once, by the validator's passes
    if (!preflight(bytes, file, reporter, &root, options.strict)) return std::nullopt;
    // No external file is read past the memory limit (nor past 4 GiB, the glTF byteLength range
    // tinygltf handles).
    constexpr std::uint64_t k4GiB = std::uint64_t{4} << 30;
    SandboxedFiles files(base_dir, options, options.max_memory == 0 ? k4GiB : std::min(options.max_memory, k4GiB));
    if (!check_before_loading(root, bytes.size(), file, base_dir, options, files, reporter)) return std::nullopt;
    root = nlohmann::json();  // freed before tinygltf's own parse
    Document doc;
    doc.file = file;
    doc.binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;

    tinygltf::TinyGLTF loader;
    ImageSink sink{&doc.image_bytes};
    loader.SetImageLoader(&keep_image_bytes, &sink);
    loader.SetStoreOriginalJSONForExtrasAndExtensions(false);
    loader.SetFsCallbacks(files.callbacks());

    std::string err;
    std::string warn;
    bool ok = false;
    const std::string base = base_dir.string();
    if (bytes.size() > 0xffffffffu) {
        reporter.error("GltfParseError", file, "", "the file is larger than 4 GiB");
        return std::nullopt;
    }
    // Compressed assets (decompress.h): a JSON tinygltf can parse, decoded right after.
    const auto fixups = prepare_compressed(bytes, file, reporter);
    if (!fixups) return std::nullopt;
    const auto& parsed = fixups->bytes.empty() ? bytes : fixups->bytes;
    const auto length = static_cast<unsigned int>(parsed.size());
    if (doc.binary) {
        ok = loader.LoadBinaryFromMemory(&doc.model, &err, &warn, parsed.data(), length, base);
    } else {
        ok = loader.LoadASCIIFromString(&doc.model, &err, &warn, reinterpret_cast<const char*>(parsed.data()), length,
                                        base);
    }
    if (!warn.empty()) reporter.warning("GltfLoadWarning", file, "", first_line_trimmed(warn));
    if (!ok) {
        reporter.error("GltfParseError", file, "",
                       err.empty() ? std::string("tinygltf could not parse the file") : first_line_trimmed(err));
        return std::nullopt;
    }
    if (!decompress(doc, *fixups, reporter)) return std::nullopt;
    doc.image_bytes.resize(doc.model.images.size());
    doc.files_read = files.files_read();
    if (options.max_memory != 0) {
        const MemoryEstimate estimate = estimate_memory(doc, bytes.size(), options.max_texture_size);
        if (estimate.total() > options.max_memory) {
            reporter.error("MemoryLimit", file, "",
                           "compiling the asset would take an estimated " + describe(estimate) +
                               ", over --max-memory " + std::to_string(options.max_memory));
            return std::nullopt;
        }
    }

    doc.source_bytes = bytes.size();
    for (const auto& buffer : doc.model.buffers) {
        if (!buffer.uri.empty() && !is_data_uri(buffer.uri)) doc.source_bytes += buffer.data.size();
    }
    for (std::size_t i = 0; i < doc.model.images.size(); ++i) {
        const auto& image = doc.model.images[i];
        if (image.bufferView < 0 && !image.uri.empty() && !is_data_uri(image.uri)) {
            doc.source_bytes += doc.image_bytes[i].size();
        }
    }
    return doc;
}

std::optional<Document> load(const std::filesystem::path& path, diag::Reporter& reporter, LoadFailure& failure) {
    return load(path, Options{}, reporter, failure);
}

std::optional<std::vector<std::string>> referenced_files(const std::filesystem::path& path, const Options& options,
                                                         diag::Reporter& reporter) {
    auto bytes = fmt::read_file(path);
    if (!bytes) {
        reporter.error("IoError", path.string(), "", bytes.error().message);
        return std::nullopt;
    }
    Options no_memory_limit = options;  // only the URIs matter here
    no_memory_limit.max_memory = 0;
    SandboxedFiles files(path.parent_path(), no_memory_limit, 0);
    const std::string_view text = json_text(*bytes);
    const auto root = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
    if (!check_before_loading(root, bytes->size(), path.string(), path.parent_path(), no_memory_limit, files, reporter))
        return std::nullopt;
    std::vector<std::string> out;
    for (const auto& f : files.allowed()) out.push_back(std::filesystem::path(f).lexically_normal().string());
    return out;
}

std::optional<Document> load(const std::filesystem::path& path, const Options& options, diag::Reporter& reporter,
                             LoadFailure& failure) {
    const std::string file = path.string();
    auto bytes = fmt::read_file(path);  // an input over the memory limit is refused with MemoryLimit
    if (!bytes) {
        failure.exit = diag::ExitCode::Io;
        reporter.error("IoError", file, "", bytes.error().message);
        return std::nullopt;
    }
    auto doc = load_from_memory(*bytes, file, path.parent_path(), options, reporter);
    if (!doc) {
        failure.exit = diag::ExitCode::InvalidInput;
        return doc;
    }
    doc->files_read.insert(doc->files_read.begin(), file);
    return doc;
}

}  // namespace verve::gl_asset_gen
