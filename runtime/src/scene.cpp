#include "verve/runtime/scene.h"

#include "verve/formats/file_io.h"
#include "verve/formats/half.h"

namespace verve::runtime {

namespace {

// The format's own error (its stable code, the file and the byte offset) passes through as it is.
template <class T, class ReadFn>
Result<T> load(const std::filesystem::path& path, ReadFn read) {
    auto bytes = fmt::read_file(path);
    if (!bytes) return diag::to_error(bytes.error(), path.string());
    auto model = read(*bytes);
    if (!model) return diag::to_error(model.error(), path.string());
    return std::move(*model);
}

}  // namespace

Result<vmesh::Mesh> load_mesh(const std::filesystem::path& path) {
    return load<vmesh::Mesh>(path, [](std::span<const std::uint8_t> b) { return vmesh::read(b); });
}
Result<venv::Environment> load_environment(const std::filesystem::path& path) {
    return load<venv::Environment>(path, [](std::span<const std::uint8_t> b) { return venv::read(b); });
}
Result<ltc::Tables> load_ltc(const std::filesystem::path& path) {
    return load<ltc::Tables>(path, [](std::span<const std::uint8_t> b) { return ltc::read(b); });
}

venv::Environment constant_environment(float radiance, std::uint32_t face_size) {
    venv::Environment env;
    env.face_size = face_size;
    std::uint32_t levels = 1;
    while ((face_size >> levels) > 0) ++levels;
    const std::uint16_t value = fmt::float_to_half(radiance), one = fmt::float_to_half(1.0f);
    for (std::uint32_t i = 0; i < levels; ++i) {
        venv::Level level;
        level.size = std::max(1u, face_size >> i);
        level.roughness = levels > 1 ? static_cast<float>(i) / static_cast<float>(levels - 1) : 0.0f;
        level.samples = 0;  // exact: a constant stays constant under any filter
        const std::size_t texels = venv::kFaceCount * level.size * level.size;
        level.texels.reserve(texels * 4);
        for (std::size_t t = 0; t < texels; ++t) level.texels.insert(level.texels.end(), {value, value, value, one});
        env.levels.push_back(std::move(level));
    }
    // lambert_radiance: radiance L everywhere gives L = sh[0] * Y0 with Y0 = 0.282095.
    const float dc = radiance / 0.2820948f;
    env.sh[0] = {dc, dc, dc};
    env.source.width = 1;
    env.source.height = 1;
    env.source.max_luminance = radiance;
    env.source.mean_luminance = radiance;
    return env;
}

}  // namespace verve::runtime
