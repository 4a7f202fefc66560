// Textures (see textures.h).
#include "verve/gl_asset_gen/textures/textures.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include <tbb/parallel_for.h>

#include "image_decode_direct.h"
#include "image_module.h"
#include "module_loader.h"
#include "verve/formats/texture_codec.h"
#include "verve/formats/texture_mips.h"
#include "verve/gl_asset_gen/textures/texture_encode.h"

namespace verve::gl_asset_gen {
namespace {

std::uint64_t fnv1a(const std::vector<std::uint8_t>& bytes) {
    std::uint64_t h = 1469598103934665603ull;
    for (auto b : bytes) h = (h ^ b) * 1099511628211ull;
    return h;
}

// Working texels (4 floats) resampled from sw x sh to dw x dh, separably (rows, then columns).
std::vector<float> resample(const std::vector<float>& src, std::uint32_t sw, std::uint32_t sh, std::uint32_t dw,
                            std::uint32_t dh) {
    const auto tx = vmesh::box_taps(sw, dw), ty = vmesh::box_taps(sh, dh);
    std::vector<float> rows(std::size_t{dw} * sh * 4, 0.0f);
    for (std::uint32_t y = 0; y < sh; ++y) {
        for (std::uint32_t x = 0; x < dw; ++x) {
            float* o = &rows[(std::size_t{y} * dw + x) * 4];
            for (const vmesh::BoxTap& t : tx[x]) {
                const float* i = &src[(std::size_t{y} * sw + t.src) * 4];
                for (int c = 0; c < 4; ++c) o[c] += t.weight * i[c];
            }
        }
    }
    std::vector<float> out(std::size_t{dw} * dh * 4, 0.0f);
    for (std::uint32_t y = 0; y < dh; ++y) {
        for (const vmesh::BoxTap& t : ty[y]) {
            const float* i = &rows[std::size_t{t.src} * dw * 4];
            float* o = &out[std::size_t{y} * dw * 4];
            for (std::size_t k = 0; k < std::size_t{dw} * 4; ++k) o[k] += t.weight * i[k];
        }
    }
    return out;
}

// The image resampled to dw x dh in working values (linear light for sRGB, vectors 2c - 1 for
// normals, alpha as is), as resample() of the whole image converted, but without its image-sized
// float copies (16 bytes a texel: 4 GiB for a 16384^2 source): each source row is converted and
// filtered horizontally on its own, then added into the destination rows it covers. The sums run
// in the same order with the same weights, so the result is bit-identical; memory is the output
// plus two rows.
std::vector<float> resample_image(const Image& image, ColorRole role, std::uint32_t dw, std::uint32_t dh) {
    const std::uint32_t sw = image.width, sh = image.height;
    const auto tx = vmesh::box_taps(sw, dw), ty = vmesh::box_taps(sh, dh);
    // The destination rows each source row feeds, with its weight (in increasing destination order).
    std::vector<std::vector<std::pair<std::uint32_t, float>>> feeds(sh);
    for (std::uint32_t y = 0; y < dh; ++y)
        for (const vmesh::BoxTap& t : ty[y]) feeds[t.src].emplace_back(y, t.weight);
    // 8-bit sources: the working value of each code (c = q / 255 in float, then as below).
    float lut_rgb[256], lut_alpha[256];
    for (int q = 0; q < 256; ++q) {
        const float c = static_cast<float>(q) / 255.0f;
        lut_alpha[q] = c;
        lut_rgb[q] = role == ColorRole::Srgb     ? vmesh::srgb_to_linear(c)
                     : role == ColorRole::Normal ? c * 2.0f - 1.0f
                                                 : c;
    }
    std::vector<float> src_row(std::size_t{sw} * 4), row(std::size_t{dw} * 4);
    std::vector<float> out(std::size_t{dw} * dh * 4, 0.0f);
    for (std::uint32_t y = 0; y < sh; ++y) {
        if (feeds[y].empty()) continue;
        const std::size_t base = std::size_t{y} * sw * 4;
        if (!image.rgba8.empty()) {
            for (std::size_t i = 0; i < src_row.size(); ++i)
                src_row[i] = (i % 4 == 3 ? lut_alpha : lut_rgb)[image.rgba8[base + i]];
        } else {
            for (std::size_t i = 0; i < src_row.size(); ++i) {
                const float c = image.rgba[base + i];
                src_row[i] = i % 4 == 3                  ? c
                             : role == ColorRole::Srgb   ? vmesh::srgb_to_linear(c)
                             : role == ColorRole::Normal ? c * 2.0f - 1.0f
                                                         : c;
            }
        }
        std::fill(row.begin(), row.end(), 0.0f);
        for (std::uint32_t x = 0; x < dw; ++x) {
            float* o = &row[std::size_t{x} * 4];
            for (const vmesh::BoxTap& t : tx[x]) {
                const float* i = &src_row[std::size_t{t.src} * 4];
                for (int c = 0; c < 4; ++c) o[c] += t.weight * i[c];
            }
        }
        for (const auto& [dy, weight] : feeds[y]) {
            float* o = &out[std::size_t{dy} * dw * 4];
            for (std::size_t k = 0; k < row.size(); ++k) o[k] += weight * row[k];
        }
    }
    return out;
}

vmesh::MipFilter filter_of(ColorRole role) {
    return role == ColorRole::Srgb     ? vmesh::MipFilter::Srgb
           : role == ColorRole::Normal ? vmesh::MipFilter::UnitVector
                                       : vmesh::MipFilter::Linear;
}

std::vector<std::uint8_t> encode(const std::vector<float>& working, ColorRole role) {
    std::vector<std::uint8_t> out(working.size());
    vmesh::encode_working_row(working.data(), working.size() / 4, filter_of(role), out.data());
    return out;
}

struct ImageModule {
    VerveDecodeImageFn decode = nullptr;
    VerveFreeImageFn release = nullptr;
    std::string error;
};

// The OpenImageIO module, loaded once (thread-safe static initialisation); see module_loader.h for
// where it is searched.
const ImageModule& image_module() {
    static const ImageModule module = [] {
        ImageModule m;
        const LoadedModule loaded =
            load_module("VERVE_GL_ASSET_GEN_IMAGE_MODULE", kVerveImageModuleName, kImageModuleBuildPath,
                        {kVerveDecodeImageSymbol, kVerveFreeImageSymbol}, "OpenImageIO image module");
        m.error = loaded.error;
        if (!loaded.symbols.empty()) {
            m.decode = reinterpret_cast<VerveDecodeImageFn>(loaded.symbols[0]);
            m.release = reinterpret_cast<VerveFreeImageFn>(loaded.symbols[1]);
        }
        return m;
    }();
    return module;
}

std::uint32_t filter_or(int gl, std::uint32_t fallback) {
    return gl > 0 ? static_cast<std::uint32_t>(gl) : fallback;
}

}  // namespace

int texture_image(const tinygltf::Model& model, const tinygltf::Texture& tex) {
    const auto it = tex.extensions.find("EXT_texture_webp");
    if (it != tex.extensions.end() && it->second.IsObject() && it->second.Has("source")) {
        const tinygltf::Value& v = it->second.Get("source");
        if (v.IsInt() && v.GetNumberAsInt() >= 0 && static_cast<std::size_t>(v.GetNumberAsInt()) < model.images.size())
            return v.GetNumberAsInt();
    }
    return tex.source;
}

ColorRole role_of(vmesh::TextureSlot slot) {
    switch (slot) {
        case vmesh::TextureSlot::Base:
        case vmesh::TextureSlot::Emissive: return ColorRole::Srgb;
        case vmesh::TextureSlot::Normal: return ColorRole::Normal;
        default: return ColorRole::Linear;
    }
}

Expected<Image> decode_image(const std::vector<std::uint8_t>& bytes, const std::string& file,
                             const std::string& pointer) {
    const bool webp = bytes.size() >= 12 && std::memcmp(bytes.data(), "RIFF", 4) == 0 &&
                      std::memcmp(bytes.data() + 8, "WEBP", 4) == 0;
    if (webp) {  // EXT_texture_webp: libwebp, already linked for the vmesh WebP levels
        auto decoded = vmesh::decode_webp_file(bytes);
        if (!decoded) return diag::error("ImageDecodeError", file, pointer, decoded.error().message);
        Image img;
        img.width = decoded->width;
        img.height = decoded->height;
        img.rgba8 = std::move(decoded->rgba);
        return img;
    }
    const bool png = bytes.size() >= 8 && std::memcmp(bytes.data(), "\x89PNG\r\n\x1a\n", 8) == 0;
    const bool jpeg = bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff;
    if (!png && !jpeg) {
        return diag::error(
            "UnsupportedImage", file, pointer,
            bytes.empty() ? std::string("the image could not be loaded (missing file or empty data)")
                          : std::string("the image is neither PNG, JPEG nor WebP; gl_asset_gen decodes only those"));
    }
    if (auto direct = decode_direct(bytes, png)) {
        if (!direct->error.empty()) return diag::error("ImageDecodeError", file, pointer, direct->error);
        Image img;
        img.width = direct->width;
        img.height = direct->height;
        img.rgba8 = std::move(direct->rgba);
        return img;
    }
    const ImageModule& module = image_module();
    if (module.decode == nullptr) return diag::error("ImageDecodeError", file, pointer, module.error);
    VerveDecodedImage out{0, 0, nullptr};
    char error[512] = {0};
    if (module.decode(bytes.data(), bytes.size(), png ? 1 : 0, &out, error, sizeof error) != 0) {
        return diag::error("ImageDecodeError", file, pointer, error);
    }
    Image img;
    img.width = out.width;
    img.height = out.height;
    img.rgba.assign(out.rgba, out.rgba + std::size_t{out.width} * out.height * 4);
    module.release(&out);
    return img;
}

// The stored size of an image: downscaled so that its larger edge is `max_size` (0: no limit).
static bool downscaled_size(const Image& image, std::uint32_t max_size, std::uint32_t& nw, std::uint32_t& nh) {
    nw = image.width;
    nh = image.height;
    if (max_size == 0 || std::max(nw, nh) <= max_size) return false;
    const double s = static_cast<double>(max_size) / std::max(nw, nh);
    nw = std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::lround(image.width * s)));
    nh = std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::lround(image.height * s)));
    return true;
}

std::vector<std::uint8_t> base_level(Image image, ColorRole role, std::uint32_t max_size, std::uint32_t& width,
                                     std::uint32_t& height) {
    if (downscaled_size(image, max_size, width, height))
        return encode(resample_image(image, role, width, height), role);
    if (!image.rgba8.empty()) return std::move(image.rgba8);  // level 0 keeps the source texels exactly
    std::vector<std::uint8_t> level(image.rgba.size());
    for (std::size_t i = 0; i < level.size(); ++i) level[i] = vmesh::quantize_unorm8(image.rgba[i]);
    return level;
}

vmesh::Texture build_texture(const Image& image, ColorRole role, std::uint32_t max_size) {
    vmesh::Texture t;
    t.srgb = role == ColorRole::Srgb;
    t.unit_vectors = role == ColorRole::Normal;
    std::uint32_t w = image.width, h = image.height;
    std::vector<float> working;  // the level above in working values; empty: level 0 is the image itself
    std::uint32_t sw = 0, sh = 0;
    if (downscaled_size(image, max_size, sw, sh)) {
        working = resample_image(image, role, sw, sh);
        w = sw;
        h = sh;
        t.mips.push_back(encode(working, role));
    } else {
        // Level 0 keeps the source texels exactly.
        std::vector<std::uint8_t> level(image.rgba8);
        if (level.empty()) {
            level.resize(image.rgba.size());
            for (std::size_t i = 0; i < level.size(); ++i) level[i] = vmesh::quantize_unorm8(image.rgba[i]);
        }
        t.mips.push_back(std::move(level));
    }
    t.width = w;
    t.height = h;
    while (w > 1 || h > 1) {
        const std::uint32_t nw = std::max<std::uint32_t>(1, w >> 1), nh = std::max<std::uint32_t>(1, h >> 1);
        working = working.empty() ? resample_image(image, role, nw, nh) : resample(working, w, h, nw, nh);
        if (role == ColorRole::Normal) {  // renormalise the filtered vectors before the next level
            for (std::size_t i = 0; i < working.size(); i += 4) {
                const double len = std::sqrt(double{working[i]} * working[i] + double{working[i + 1]} * working[i + 1] +
                                             double{working[i + 2]} * working[i + 2]);
                if (len > 1e-12) {
                    for (int c = 0; c < 3; ++c) working[i + c] = static_cast<float>(working[i + c] / len);
                }
            }
        }
        t.mips.push_back(encode(working, role));
        w = nw;
        h = nh;
    }
    return t;
}

std::int32_t TextureBaker::use(int texture, ColorRole role, const std::string& pointer) {
    const auto& tex = doc_.model.textures[static_cast<std::size_t>(texture)];
    Job job;
    job.image = texture_image(doc_.model, tex);
    job.role = role;
    job.pointer = pointer;
    if (tex.sampler >= 0) {
        const auto& s = doc_.model.samplers[static_cast<std::size_t>(tex.sampler)];
        job.sampler.mag_filter = filter_or(s.magFilter, job.sampler.mag_filter);
        job.sampler.min_filter = filter_or(s.minFilter, job.sampler.min_filter);
        job.sampler.wrap_s = filter_or(s.wrapS, job.sampler.wrap_s);
        job.sampler.wrap_t = filter_or(s.wrapT, job.sampler.wrap_t);
    }
    std::uint64_t hash = 0;
    std::size_t size = 0;
    if (job.image >= 0) {
        const auto& bytes = doc_.image_bytes[static_cast<std::size_t>(job.image)];
        hash = fnv1a(bytes);
        size = bytes.size();
    }
    const auto key = std::make_tuple(hash, size, static_cast<int>(role), job.sampler.mag_filter, job.sampler.min_filter,
                                     job.sampler.wrap_s, job.sampler.wrap_t);
    const auto it = index_.find(key);
    if (it != index_.end()) {
        ++stats_.deduplicated;
        return it->second;
    }
    const auto index = static_cast<std::int32_t>(jobs_.size());
    index_.emplace(key, index);
    jobs_.push_back(std::move(job));
    return index;
}

bool TextureBaker::bake(diag::Reporter& reporter) {
    textures_.assign(jobs_.size(), vmesh::Texture{});
    std::vector<std::optional<diag::Diagnostic>> errors(jobs_.size());
    std::vector<TextureReport> reports(jobs_.size());
    // Textures of one image content in one role bake the same texels: each is baked once, by the
    // first (its "owner"), and the others take its levels with their own sampler, so that the
    // writer stores the data once (vmesh 1.2, shared texture data).
    std::vector<std::size_t> owner(jobs_.size());
    std::vector<std::size_t> owners;
    {
        std::map<std::tuple<std::uint64_t, std::size_t, int>, std::size_t> first;
        for (std::size_t i = 0; i < jobs_.size(); ++i) {
            if (jobs_[i].image < 0) {  // fails on its own, with its own pointer
                owner[i] = i;
                owners.push_back(i);
                continue;
            }
            const auto& bytes = doc_.image_bytes[static_cast<std::size_t>(jobs_[i].image)];
            const auto [it, added] =
                first.emplace(std::make_tuple(fnv1a(bytes), bytes.size(), static_cast<int>(jobs_[i].role)), i);
            owner[i] = it->second;
            if (added) owners.push_back(i);
        }
    }
    tbb::parallel_for(std::size_t{0}, owners.size(), [&](std::size_t k) {
        const std::size_t i = owners[k];
        const Job& job = jobs_[i];
        if (job.image < 0) {
            errors[i] = diag::error("UnsupportedImage", doc_.file, job.pointer,
                                    "the texture has no source image gl_asset_gen can decode");
            return;
        }
        const std::string image_pointer = "/images/" + std::to_string(job.image);
        auto img = decode_image(doc_.image_bytes[static_cast<std::size_t>(job.image)], doc_.file, image_pointer);
        if (!img) {
            errors[i] = img.error();
            return;
        }
        if (options_.texture_codec == TextureCodec::Raw) {
            textures_[i] = build_texture(*img, job.role, options_.max_texture_size);
            reports[i].role = job.role == ColorRole::Srgb     ? "srgb"
                              : job.role == ColorRole::Normal ? "normal"
                                                              : "linear";
            reports[i].encoding = "rgba8";
            reports[i].width = textures_[i].width;
            reports[i].height = textures_[i].height;
            reports[i].levels = textures_[i].mip_count();
            for (const auto& m : textures_[i].mips) reports[i].bytes += m.size();
            reports[i].reason = "--texture-encoding raw";
        } else {
            // The raw chain is built only to measure against; the default path keeps level 0 alone.
            std::optional<vmesh::Texture> raw;
            std::uint32_t w = 0, h = 0;
            std::vector<std::uint8_t> level0;
            if (options_.measure_textures) {
                raw = build_texture(*img, job.role, options_.max_texture_size);
                w = raw->width;
                h = raw->height;
                level0 = raw->mips[0];
            } else {
                level0 = base_level(std::move(*img), job.role, options_.max_texture_size, w, h);
            }
            img = Image{};  // the float image is the largest buffer: gone before encoding
            auto encoded = encode_texture(level0, w, h, job.role, options_, reports[i]);
            if (!encoded) {
                errors[i] = diag::error("TextureEncodeError", doc_.file, image_pointer, encoded.error().message);
                return;
            }
            if (raw) measure_levels(*encoded, *raw, reports[i]);
            textures_[i] = std::move(*encoded);
        }
        textures_[i].sampler = job.sampler;
    });
    for (std::size_t i = 0; i < jobs_.size(); ++i) {
        const std::size_t o = owner[i];
        if (o == i) continue;
        errors[i] = errors[o];
        if (errors[i]) continue;
        textures_[i] = textures_[o];
        textures_[i].sampler = jobs_[i].sampler;
        reports[i] = reports[o];
        reports[i].bytes = 0;  // stored once, counted at its owner
        reports[i].reason = "shares the data of texture " + std::to_string(o) + " (same image and role)";
    }
    bool ok = true;
    std::vector<bool> image_used(doc_.model.images.size(), false);
    std::map<std::pair<std::uint64_t, std::size_t>, bool> counted;  // distinct image contents
    for (std::size_t i = 0; i < jobs_.size(); ++i) {
        if (errors[i]) {
            reporter.add(*errors[i]);
            ok = false;
            continue;
        }
        stats_.stored_bytes += reports[i].bytes;
        const auto image = static_cast<std::size_t>(jobs_[i].image);
        const auto& bytes = doc_.image_bytes[image];
        if (counted.emplace(std::make_pair(fnv1a(bytes), bytes.size()), true).second)
            stats_.source_bytes += bytes.size();
        image_used[image] = true;
    }
    stats_.textures = static_cast<std::uint32_t>(jobs_.size());
    stats_.reports = std::move(reports);
    stats_.images_unused = static_cast<std::uint32_t>(std::count(image_used.begin(), image_used.end(), false));
    return ok;
}

}  // namespace verve::gl_asset_gen
