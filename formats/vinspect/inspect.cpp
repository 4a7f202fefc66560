#include "verve/inspect/inspect.h"

#include <algorithm>

#include "json_parts.h"

namespace verve::inspect {

namespace {

bool has_magic(std::span<const std::uint8_t> file, const fmt::FourCC& magic) {
    return file.size() >= 4 && std::equal(magic.begin(), magic.end(), file.begin(),
                                          [](char m, std::uint8_t b) { return static_cast<std::uint8_t>(m) == b; });
}

fmt::FormatError unknown_kind(std::span<const std::uint8_t> file) {
    return fmt::make_error(file.size() < 4 ? fmt::ErrorCode::Truncated : fmt::ErrorCode::BadMagic, 0,
                           "not a .vmesh, .venv or ltc.bin file");
}

// Reads the file with the reader of its kind and hands the model to `f`.
template <class F>
auto with_model(std::span<const std::uint8_t> file, F&& f) -> fmt::Result<decltype(f(vmesh::Mesh{}))> {
    switch (detect(file)) {
        case FileKind::Vmesh: {
            auto m = vmesh::read(file);
            if (!m) return m.error();
            return f(*m);
        }
        case FileKind::Venv: {
            auto e = venv::read(file);
            if (!e) return e.error();
            return f(*e);
        }
        case FileKind::Ltc: {
            auto t = ltc::read(file);
            if (!t) return t.error();
            return f(*t);
        }
        case FileKind::Unknown: break;
    }
    return unknown_kind(file);
}

struct JsonOf {
    const Options& options;
    Json operator()(const vmesh::Mesh& m) const { return vmesh_json(m, options); }
    Json operator()(const venv::Environment& e) const { return venv_json(e, options); }
    Json operator()(const ltc::Tables& t) const { return ltc_json(t, options); }
};

struct SummaryOf {
    std::string operator()(const vmesh::Mesh& m) const { return vmesh_summary(m); }
    std::string operator()(const venv::Environment& e) const { return venv_summary(e); }
    std::string operator()(const ltc::Tables& t) const { return ltc_summary(t); }
};

}  // namespace

FileKind detect(std::span<const std::uint8_t> file) {
    if (has_magic(file, vmesh::kMagic)) return FileKind::Vmesh;
    if (has_magic(file, venv::kMagic)) return FileKind::Venv;
    if (has_magic(file, ltc::kMagic)) return FileKind::Ltc;
    return FileKind::Unknown;
}

const char* kind_name(FileKind kind) {
    switch (kind) {
        case FileKind::Vmesh: return "vmesh";
        case FileKind::Venv: return "venv";
        case FileKind::Ltc: return "ltc";
        case FileKind::Unknown: break;
    }
    return "unknown";
}

// The file's bytes by chunk (payload sizes; the header, directory and padding are the rest).
static Json bytes_by_chunk(std::span<const std::uint8_t> file, std::uint16_t major, const fmt::FourCC& magic) {
    Json chunks = Json::object();
    auto parsed = fmt::parse_container(file, magic, major);
    if (!parsed) return chunks;
    for (const fmt::ChunkView& c : parsed->chunks) chunks[fmt::fourcc_string(c.type)] = c.payload.size();
    return chunks;
}

fmt::Result<Json> to_json(std::span<const std::uint8_t> file, const Options& options) {
    auto j = with_model(file, JsonOf{options});
    if (j && detect(file) == FileKind::Vmesh) {
        (*j)["file_bytes"] = file.size();
        (*j)["bytes_by_chunk"] = bytes_by_chunk(file, vmesh::kVersion.major, vmesh::kMagic);
    }
    return j;
}

fmt::Result<std::string> summary(std::span<const std::uint8_t> file) {
    return with_model(file, SummaryOf{});
}

fmt::Result<void> verify(std::span<const std::uint8_t> file) {
    auto r = with_model(file, [](const auto&) { return true; });
    if (!r) return r.error();
    return {};
}

}  // namespace verve::inspect
