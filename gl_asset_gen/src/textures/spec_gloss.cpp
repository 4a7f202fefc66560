// KHR_materials_pbrSpecularGlossiness to metallic-roughness (the math and its derivation are in
// spec_gloss.h).
#include "verve/gl_asset_gen/textures/spec_gloss.h"

#include <tbb/parallel_for.h>
#include <algorithm>
#include <cmath>

#include "verve/gl_asset_gen/textures/png_encode.h"
#include "verve/gl_asset_gen/textures/textures.h"

namespace verve::gl_asset_gen {
namespace {

constexpr const char* kExtension = "KHR_materials_pbrSpecularGlossiness";
constexpr double kDielectricF0 = 0.04;

double clamp01(double v) {
    return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
}

double brightness(double r, double g, double b) {
    return std::sqrt(0.299 * r * r + 0.587 * g * g + 0.114 * b * b);
}

// IEC 61966-2-1 in double (the texels converted here are re-encoded, so the round trip of an
// untouched value must be exact to 8 bits).
double srgb_decode(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double srgb_encode(double c) {
    return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

const tinygltf::Value* spec_gloss_of(const tinygltf::Material& m) {
    const auto it = m.extensions.find(kExtension);
    return it == m.extensions.end() || !it->second.IsObject() ? nullptr : &it->second;
}

std::array<double, 4> numbers_or(const tinygltf::Value& obj, const char* key, std::array<double, 4> fallback,
                                 std::size_t count) {
    if (!obj.Has(key)) return fallback;
    const auto& v = obj.Get(key);
    if (!v.IsArray() || v.ArrayLen() != count) return fallback;
    for (std::size_t i = 0; i < count; ++i) {
        if (!v.Get(static_cast<int>(i)).IsNumber()) return fallback;
        fallback[i] = v.Get(static_cast<int>(i)).GetNumberAsDouble();
    }
    return fallback;
}

// A textureInfo inside the extension object, as tinygltf's TextureInfo.
std::optional<tinygltf::TextureInfo> texture_info(const tinygltf::Value& ext, const char* key, int textures) {
    if (!ext.Has(key) || !ext.Get(key).IsObject()) return std::nullopt;
    const auto& v = ext.Get(key);
    if (!v.Has("index") || !v.Get("index").IsInt()) return std::nullopt;
    tinygltf::TextureInfo info;
    info.index = v.Get("index").GetNumberAsInt();
    if (info.index < 0 || info.index >= textures) return std::nullopt;  // UNRESOLVED_REFERENCE already
    if (v.Has("texCoord") && v.Get("texCoord").IsInt()) info.texCoord = v.Get("texCoord").GetNumberAsInt();
    if (v.Has("extensions") && v.Get("extensions").IsObject()) {
        const auto& e = v.Get("extensions");
        for (const auto& key_name : e.Keys()) info.extensions[key_name] = e.Get(key_name);
    }
    return info;
}

bool same_mapping(const tinygltf::TextureInfo& a, const tinygltf::TextureInfo& b) {
    const auto ta = a.extensions.find("KHR_texture_transform"), tb = b.extensions.find("KHR_texture_transform");
    const bool ha = ta != a.extensions.end(), hb = tb != b.extensions.end();
    return a.texCoord == b.texCoord && ha == hb && (!ha || ta->second == tb->second);
}

// A decoded image sampled bilinearly at (u, v) in [0, 1] over texel centres, edges clamped.
std::array<double, 4> sample(const Image& im, double u, double v) {
    const double x = std::clamp(u * im.width - 0.5, 0.0, im.width - 1.0);
    const double y = std::clamp(v * im.height - 0.5, 0.0, im.height - 1.0);
    const auto x0 = static_cast<std::uint32_t>(x), y0 = static_cast<std::uint32_t>(y);
    const std::uint32_t x1 = std::min(x0 + 1, im.width - 1), y1 = std::min(y0 + 1, im.height - 1);
    const double fx = x - x0, fy = y - y0;
    std::array<double, 4> out{};
    // 8-bit sources come decoded as stored (rgba8), the others as floats (textures.h).
    auto at = [&](std::uint32_t xx, std::uint32_t yy, std::size_t c) {
        const std::size_t i = (static_cast<std::size_t>(yy) * im.width + xx) * 4 + c;
        return im.rgba.empty() ? im.rgba8[i] / 255.0 : static_cast<double>(im.rgba[i]);
    };
    for (std::size_t c = 0; c < 4; ++c) {
        out[c] = (at(x0, y0, c) * (1 - fx) + at(x1, y0, c) * fx) * (1 - fy) +
                 (at(x0, y1, c) * (1 - fx) + at(x1, y1, c) * fx) * fy;
    }
    return out;
}

struct Converter {
    const Document& in;
    Document& out;
    diag::Reporter& reporter;

    Expected<Image> decode(int texture, const std::string& pointer) {
        const int source = in.model.textures[static_cast<std::size_t>(texture)].source;
        if (source < 0 || static_cast<std::size_t>(source) >= in.image_bytes.size()) {
            return diag::error("UnsupportedImage", in.file, pointer, "the texture has no source image to convert");
        }
        return decode_image(in.image_bytes[static_cast<std::size_t>(source)], in.file,
                            "/images/" + std::to_string(source));
    }

    // A new image (PNG bytes) and a texture over it with `like`'s sampler; returns the texture.
    int add_texture(std::vector<std::uint8_t> png, int like) {
        tinygltf::Image image;
        image.mimeType = "image/png";
        image.name = "converted from KHR_materials_pbrSpecularGlossiness";
        out.model.images.push_back(std::move(image));
        out.image_bytes.push_back(std::move(png));
        tinygltf::Texture t;
        t.source = static_cast<int>(out.model.images.size() - 1);
        t.sampler = in.model.textures[static_cast<std::size_t>(like)].sampler;
        out.model.textures.push_back(std::move(t));
        return static_cast<int>(out.model.textures.size() - 1);
    }

    bool convert(std::size_t index) {
        tinygltf::Material& m = out.model.materials[index];
        const tinygltf::Value& ext = *spec_gloss_of(in.model.materials[index]);
        const std::string ptr = "/materials/" + std::to_string(index) + "/extensions/" + kExtension;
        const int textures = static_cast<int>(in.model.textures.size());
        SpecGlossValue factor;
        factor.diffuse = numbers_or(ext, "diffuseFactor", {1, 1, 1, 1}, 4);
        const auto s = numbers_or(ext, "specularFactor", {1, 1, 1, 0}, 3);
        factor.specular = {s[0], s[1], s[2]};
        factor.glossiness = ext.Has("glossinessFactor") && ext.Get("glossinessFactor").IsNumber()
                                ? ext.Get("glossinessFactor").GetNumberAsDouble()
                                : 1.0;
        const auto diffuse_tex = texture_info(ext, "diffuseTexture", textures);
        const auto sg_tex = texture_info(ext, "specularGlossinessTexture", textures);
        for (const auto* t : {&diffuse_tex, &sg_tex}) {
            if (*t && (*t)->texCoord > 1) {
                reporter.error("UnsupportedTexCoord", in.file, ptr,
                               "a texture samples TEXCOORD_" + std::to_string((*t)->texCoord) +
                                   ", but vmesh stores TEXCOORD_0 and TEXCOORD_1 only");
                return false;
            }
        }
        auto& pbr = m.pbrMetallicRoughness;
        pbr = tinygltf::PbrMetallicRoughness();
        m.extensions.erase(kExtension);
        const double max_spec = std::max({factor.specular[0], factor.specular[1], factor.specular[2]});
        const bool dielectric = max_spec <= kDielectricF0 && factor.specular[0] == factor.specular[1] &&
                                factor.specular[1] == factor.specular[2];
        if (!sg_tex && (!diffuse_tex || dielectric)) {
            // Factors only (a diffuse texture scales linearly when nothing is metal).
            const MetalRoughValue v = to_metal_rough(factor);
            pbr.baseColorFactor = {v.base[0], v.base[1], v.base[2], v.base[3]};
            pbr.metallicFactor = v.metallic;
            pbr.roughnessFactor = v.roughness;
            if (diffuse_tex) pbr.baseColorTexture = *diffuse_tex;
            return true;
        }
        // Texel by texel.
        std::optional<Image> diffuse, sg;
        if (diffuse_tex) {
            auto d = decode(diffuse_tex->index, ptr + "/diffuseTexture");
            if (!d) return fail(d.error());
            diffuse = std::move(*d);
        }
        if (sg_tex) {
            auto d = decode(sg_tex->index, ptr + "/specularGlossinessTexture");
            if (!d) return fail(d.error());
            sg = std::move(*d);
        }
        if (diffuse_tex && sg_tex && !same_mapping(*diffuse_tex, *sg_tex)) {
            reporter.warning("SpecGlossTexturesMisaligned", in.file, ptr,
                             "diffuseTexture and specularGlossinessTexture differ in texCoord or "
                             "KHR_texture_transform; both are sampled with the diffuse texture's mapping");
        }
        const std::uint32_t w = std::max(diffuse ? diffuse->width : 1u, sg ? sg->width : 1u);
        const std::uint32_t h = std::max(diffuse ? diffuse->height : 1u, sg ? sg->height : 1u);
        std::vector<std::uint8_t> base(static_cast<std::size_t>(w) * h * 4), mr(base.size());
        tbb::parallel_for(std::uint32_t{0}, h, [&](std::uint32_t y) {
            for (std::uint32_t x = 0; x < w; ++x) {
                const double u = (x + 0.5) / w, v = (y + 0.5) / h;
                SpecGlossValue t = factor;
                if (diffuse) {
                    const auto d = sample(*diffuse, u, v);
                    for (std::size_t c = 0; c < 3; ++c) t.diffuse[c] *= srgb_decode(d[c]);
                    t.diffuse[3] *= d[3];
                }
                if (sg) {
                    const auto g = sample(*sg, u, v);
                    for (std::size_t c = 0; c < 3; ++c) t.specular[c] *= srgb_decode(g[c]);
                    t.glossiness *= g[3];
                }
                const MetalRoughValue r = to_metal_rough(t);
                const std::size_t o = (static_cast<std::size_t>(y) * w + x) * 4;
                auto byte = [](double c) { return static_cast<std::uint8_t>(std::lround(clamp01(c) * 255.0)); };
                for (std::size_t c = 0; c < 3; ++c) base[o + c] = byte(srgb_encode(r.base[c]));
                base[o + 3] = byte(r.base[3]);
                mr[o] = 255;
                mr[o + 1] = byte(r.roughness);
                mr[o + 2] = byte(r.metallic);
                mr[o + 3] = 255;
            }
        });
        const tinygltf::TextureInfo& mapping = diffuse_tex ? *diffuse_tex : *sg_tex;
        pbr.baseColorTexture = mapping;
        pbr.baseColorTexture.index = add_texture(encode_png_rgba8(base, w, h), mapping.index);
        pbr.metallicRoughnessTexture = mapping;
        pbr.metallicRoughnessTexture.index = add_texture(encode_png_rgba8(mr, w, h), mapping.index);
        return true;
    }

    bool fail(const diag::Diagnostic& d) {
        reporter.add(d);
        return false;
    }
};

}  // namespace

MetalRoughValue to_metal_rough(const SpecGlossValue& in) {
    std::array<double, 3> diffuse{}, specular{};
    for (std::size_t c = 0; c < 3; ++c) {
        diffuse[c] = clamp01(in.diffuse[c]);
        specular[c] = clamp01(in.specular[c]);
    }
    const double one_minus_spec = 1.0 - std::max({specular[0], specular[1], specular[2]});
    const double d = brightness(diffuse[0], diffuse[1], diffuse[2]) * one_minus_spec;  // of c_diff
    const double s = brightness(specular[0], specular[1], specular[2]);                // of F0
    double m = 0;
    if (s > kDielectricF0) {
        // 0.04 m^2 + (D + S - 0.08) m + (0.04 - S) = 0: c = 0.04 - S <= 0, so the roots have
        // opposite signs; the non-negative one, in the form without cancellation for b >= 0.
        const double a = kDielectricF0, b = d + s - 2 * kDielectricF0, c = kDielectricF0 - s;
        const double sq = std::sqrt(std::max(b * b - 4 * a * c, 0.0));
        const double root = b >= 0 ? (b + sq > 0 ? -2 * c / (b + sq) : 0.0) : (-b + sq) / (2 * a);
        m = clamp01(root);
    }
    MetalRoughValue out;
    constexpr double kEps = 1e-6;
    const double weight = m * m;
    for (std::size_t c = 0; c < 3; ++c) {
        const double from_diffuse = diffuse[c] * one_minus_spec / std::max(1.0 - m, kEps);
        const double from_specular = (specular[c] - kDielectricF0 * (1.0 - m)) / std::max(m, kEps);
        out.base[c] = clamp01(from_diffuse * (1.0 - weight) + from_specular * weight);
    }
    out.base[3] = clamp01(in.diffuse[3]);
    out.metallic = m;
    out.roughness = 1.0 - clamp01(in.glossiness);
    return out;
}

bool has_spec_gloss(const Document& doc) {
    for (const auto& m : doc.model.materials) {
        if (spec_gloss_of(m) != nullptr) return true;
    }
    return false;
}

std::optional<Document> convert_spec_gloss(const Document& doc, diag::Reporter& reporter) {
    Document out = doc;
    Converter c{doc, out, reporter};
    for (std::size_t i = 0; i < doc.model.materials.size(); ++i) {
        if (spec_gloss_of(doc.model.materials[i]) == nullptr) continue;
        if (!c.convert(i)) return std::nullopt;
    }
    return out;
}

}  // namespace verve::gl_asset_gen
