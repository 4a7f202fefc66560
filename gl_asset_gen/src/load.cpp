// Stage 1, load: tinygltf parsing with our own image callback (bytes kept, decoded later).
#include "verve/gl_asset_gen/load.h"

#include <cstring>

#include "verve/formats/file_io.h"
#include "verve/gl_asset_gen/decompress.h"
#include "verve/gl_asset_gen/validate.h"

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

}  // namespace

std::optional<Document> load_from_memory(const std::vector<std::uint8_t>& bytes, const std::string& file,
                                         const std::filesystem::path& base_dir, diag::Reporter& reporter) {
    if (!preflight(bytes, file, reporter)) return std::nullopt;
    Document doc;
    doc.file = file;
    doc.binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;

    tinygltf::TinyGLTF loader;
    ImageSink sink{&doc.image_bytes};
    loader.SetImageLoader(&keep_image_bytes, &sink);
    loader.SetStoreOriginalJSONForExtrasAndExtensions(false);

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
        ok = loader.LoadASCIIFromString(&doc.model, &err, &warn, reinterpret_cast<const char*>(parsed.data()),
                                        length, base);
    }
    if (!warn.empty()) reporter.warning("GltfLoadWarning", file, "", first_line_trimmed(warn));
    if (!ok) {
        reporter.error(
            "GltfParseError", file, "",
            err.empty() ? std::string("tinygltf could not parse the file") : first_line_trimmed(err));
        return std::nullopt;
    }
    if (!decompress(doc, *fixups, reporter)) return std::nullopt;
    doc.image_bytes.resize(doc.model.images.size());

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

std::optional<Document> load(const std::filesystem::path& path, diag::Reporter& reporter,
                             LoadFailure& failure) {
    const std::string file = path.string();
    auto bytes = fmt::read_file(path);
    if (!bytes) {
        failure.exit = diag::ExitCode::Io;
        reporter.error("IoError", file, "", bytes.error().message);
        return std::nullopt;
    }
    auto doc = load_from_memory(*bytes, file, path.parent_path(), reporter);
    if (!doc) failure.exit = diag::ExitCode::InvalidInput;
    return doc;
}

}  // namespace verve::gl_asset_gen
