// Stage 7, textures (see textures.h).
#include "verve/gl_asset_gen/textures.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <dlfcn.h>
#include <unistd.h>

#include <tbb/parallel_for.h>

#include "image_module.h"

namespace verve::gl_asset_gen {
namespace {

std::uint64_t fnv1a(const std::vector<std::uint8_t>& bytes) {
    std::uint64_t h = 1469598103934665603ull;
    for (auto b : bytes) h = (h ^ b) * 1099511628211ull;
    return h;
}

// IEC 61966-2-1 sRGB transfer functions.
float srgb_to_linear(float c) {
    return c <= 0.04045f ? c / 12.92f
                         : static_cast<float>(std::pow((static_cast<double>(c) + 0.055) / 1.055, 2.4));
}
float linear_to_srgb(float c) {
    return c <= 0.0031308f ? c * 12.92f
                           : static_cast<float>(1.055 * std::pow(static_cast<double>(c), 1.0 / 2.4) - 0.055);
}

std::uint8_t quantize(float v) {
    const float c = std::clamp(v, 0.0f, 1.0f);
    return static_cast<std::uint8_t>(std::lround(c * 255.0f));
}

// Exact-coverage box filter weights along one axis: destination texel i covers source
// [i * s / d, (i + 1) * s / d); each source texel weighs the length of its overlap.
struct Tap {
    std::uint32_t src;
    float weight;
};
std::vector<std::vector<Tap>> box_taps(std::uint32_t s, std::uint32_t d) {
    std::vector<std::vector<Tap>> taps(d);
    const double ratio = static_cast<double>(s) / d;
    for (std::uint32_t i = 0; i < d; ++i) {
        const double lo = i * ratio, hi = (i + 1) * ratio;
        for (auto k = static_cast<std::uint32_t>(std::floor(lo)); k < s && k < hi; ++k) {
            const double w = std::min<double>(hi, k + 1) - std::max<double>(lo, k);
            if (w > 1e-9) taps[i].push_back({k, static_cast<float>(w / ratio)});
        }
    }
    return taps;
}

// Working texels (4 floats) resampled from sw x sh to dw x dh, separably (rows, then columns).
std::vector<float> resample(const std::vector<float>& src, std::uint32_t sw, std::uint32_t sh,
                            std::uint32_t dw, std::uint32_t dh) {
    const auto tx = box_taps(sw, dw), ty = box_taps(sh, dh);
    std::vector<float> rows(std::size_t{dw} * sh * 4, 0.0f);
    for (std::uint32_t y = 0; y < sh; ++y) {
        for (std::uint32_t x = 0; x < dw; ++x) {
            float* o = &rows[(std::size_t{y} * dw + x) * 4];
            for (const Tap& t : tx[x]) {
                const float* i = &src[(std::size_t{y} * sw + t.src) * 4];
                for (int c = 0; c < 4; ++c) o[c] += t.weight * i[c];
            }
        }
    }
    std::vector<float> out(std::size_t{dw} * dh * 4, 0.0f);
    for (std::uint32_t y = 0; y < dh; ++y) {
        for (const Tap& t : ty[y]) {
            const float* i = &rows[std::size_t{t.src} * dw * 4];
            float* o = &out[std::size_t{y} * dw * 4];
            for (std::size_t k = 0; k < std::size_t{dw} * 4; ++k) o[k] += t.weight * i[k];
        }
    }
    return out;
}

// Texels in the space they are filtered in: linear light for sRGB, vectors for normals.
std::vector<float> to_working(const std::vector<float>& rgba, ColorRole role) {
    std::vector<float> w = rgba;
    for (std::size_t i = 0; i < w.size(); i += 4) {
        for (int c = 0; c < 3; ++c) {
            if (role == ColorRole::Srgb) w[i + c] = srgb_to_linear(w[i + c]);
            if (role == ColorRole::Normal) w[i + c] = w[i + c] * 2.0f - 1.0f;
        }
    }
    return w;
}

std::vector<std::uint8_t> encode(const std::vector<float>& working, ColorRole role) {
    std::vector<std::uint8_t> out(working.size());
    for (std::size_t i = 0; i < working.size(); i += 4) {
        float v[3] = {working[i], working[i + 1], working[i + 2]};
        if (role == ColorRole::Normal) {
            const double len = std::sqrt(double{v[0]} * v[0] + double{v[1]} * v[1] + double{v[2]} * v[2]);
            if (len > 1e-12) {
                for (float& c : v) c = static_cast<float>(c / len);
            } else {
                v[0] = 0;
                v[1] = 0;
                v[2] = 1;
            }
            for (float& c : v) c = c * 0.5f + 0.5f;
        } else if (role == ColorRole::Srgb) {
            for (float& c : v) c = linear_to_srgb(std::clamp(c, 0.0f, 1.0f));
        }
        for (int c = 0; c < 3; ++c) out[i + c] = quantize(v[c]);
        out[i + 3] = quantize(working[i + 3]);
    }
    return out;
}

struct ImageModule {
    VerveDecodeImageFn decode = nullptr;
    VerveFreeImageFn release = nullptr;
    std::string error;
};

// The OpenImageIO module, loaded once (thread-safe static initialisation). Searched at
// $VERVE_GL_ASSET_GEN_IMAGE_MODULE, beside the executable, in ../lib/verve-assets/ from it, then at
// its build-tree path.
const ImageModule& image_module() {
    static const ImageModule module = [] {
        ImageModule m;
        std::vector<std::string> candidates;
        if (const char* env = std::getenv("VERVE_GL_ASSET_GEN_IMAGE_MODULE")) candidates.emplace_back(env);
        char exe[4096] = {0};
        const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
        if (n > 0) {
            std::string dir(exe, static_cast<std::size_t>(n));
            dir = dir.substr(0, dir.rfind('/'));
            candidates.push_back(dir + "/" + kVerveImageModuleName);
            candidates.push_back(dir + "/../lib/verve-assets/" + kVerveImageModuleName);
        }
#ifdef VERVE_GL_ASSET_GEN_IMAGE_MODULE_PATH
        candidates.emplace_back(VERVE_GL_ASSET_GEN_IMAGE_MODULE_PATH);
#endif
        std::string errors;
        for (const auto& path : candidates) {
            void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
            if (handle == nullptr) {
                errors += std::string(" ") + dlerror() + ";";
                continue;
            }
            m.decode = reinterpret_cast<VerveDecodeImageFn>(dlsym(handle, kVerveDecodeImageSymbol));
            m.release = reinterpret_cast<VerveFreeImageFn>(dlsym(handle, kVerveFreeImageSymbol));
            if (m.decode != nullptr && m.release != nullptr) return m;
            m.decode = nullptr;
            errors += " " + path + " lacks the decoder symbols;";
        }
        m.error =
            "cannot load the OpenImageIO image module (" + std::string(kVerveImageModuleName) + "):" + errors;
        return m;
    }();
    return module;
}

std::uint32_t filter_or(int gl, std::uint32_t fallback) {
    return gl > 0 ? static_cast<std::uint32_t>(gl) : fallback;
}

}  // namespace

ColorRole role_of(vmesh::TextureSlot slot) {
    switch (slot) {
        case vmesh::TextureSlot::Base:
        case vmesh::TextureSlot::Emissive:
            return ColorRole::Srgb;
        case vmesh::TextureSlot::Normal:
            return ColorRole::Normal;
        default:
            return ColorRole::Linear;
    }
}

Expected<Image> decode_image(const std::vector<std::uint8_t>& bytes, const std::string& file,
                             const std::string& pointer) {
    const bool png = bytes.size() >= 8 && std::memcmp(bytes.data(), "\x89PNG\r\n\x1a\n", 8) == 0;
    const bool jpeg = bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff;
    if (!png && !jpeg) {
        return make_error(
            "UnsupportedImage", file, pointer,
            bytes.empty()
                ? std::string("the image could not be loaded (missing file or empty data)")
                : std::string("the image is neither PNG nor JPEG; gl_asset_gen decodes only those"));
    }
    const ImageModule& module = image_module();
    if (module.decode == nullptr) return make_error("ImageDecodeError", file, pointer, module.error);
    VerveDecodedImage out{0, 0, nullptr};
    char error[512] = {0};
    if (module.decode(bytes.data(), bytes.size(), png ? 1 : 0, &out, error, sizeof error) != 0) {
        return make_error("ImageDecodeError", file, pointer, error);
    }
    Image img;
    img.width = out.width;
    img.height = out.height;
    img.rgba.assign(out.rgba, out.rgba + std::size_t{out.width} * out.height * 4);
    module.release(&out);
    return img;
}

vmesh::Texture build_texture(const Image& image, ColorRole role, std::uint32_t max_size) {
    vmesh::Texture t;
    t.srgb = role == ColorRole::Srgb;
    std::uint32_t w = image.width, h = image.height;
    std::vector<float> working = to_working(image.rgba, role);
    if (max_size > 0 && std::max(w, h) > max_size) {
        const double s = static_cast<double>(max_size) / std::max(w, h);
        const auto nw = std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::lround(w * s)));
        const auto nh = std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::lround(h * s)));
        working = resample(working, w, h, nw, nh);
        w = nw;
        h = nh;
        t.mips.push_back(encode(working, role));
    } else {
        // Level 0 keeps the source texels exactly.
        std::vector<std::uint8_t> level(image.rgba.size());
        for (std::size_t i = 0; i < level.size(); ++i) level[i] = quantize(image.rgba[i]);
        t.mips.push_back(std::move(level));
    }
    t.width = w;
    t.height = h;
    while (w > 1 || h > 1) {
        const std::uint32_t nw = std::max<std::uint32_t>(1, w >> 1), nh = std::max<std::uint32_t>(1, h >> 1);
        working = resample(working, w, h, nw, nh);
        if (role == ColorRole::Normal) {  // renormalise the filtered vectors before the next level
            for (std::size_t i = 0; i < working.size(); i += 4) {
                const double len =
                    std::sqrt(double{working[i]} * working[i] + double{working[i + 1]} * working[i + 1] +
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
    job.image = tex.source;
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
    const auto key = std::make_tuple(hash, size, static_cast<int>(role), job.sampler.mag_filter,
                                     job.sampler.min_filter, job.sampler.wrap_s, job.sampler.wrap_t);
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
    tbb::parallel_for(std::size_t{0}, jobs_.size(), [&](std::size_t i) {
        const Job& job = jobs_[i];
        if (job.image < 0) {
            errors[i] = make_error("UnsupportedImage", doc_.file, job.pointer,
                                   "the texture has no source image gl_asset_gen can decode");
            return;
        }
        auto img = decode_image(doc_.image_bytes[static_cast<std::size_t>(job.image)], doc_.file,
                                "/images/" + std::to_string(job.image));
        if (!img) {
            errors[i] = img.error();
            return;
        }
        textures_[i] = build_texture(*img, job.role, options_.max_texture_size);
        textures_[i].sampler = job.sampler;
    });
    bool ok = true;
    std::vector<bool> image_used(doc_.model.images.size(), false);
    std::map<std::pair<std::uint64_t, std::size_t>, bool> counted;  // distinct image contents
    for (std::size_t i = 0; i < jobs_.size(); ++i) {
        if (errors[i]) {
            reporter.add(*errors[i]);
            ok = false;
            continue;
        }
        for (const auto& m : textures_[i].mips) stats_.stored_bytes += m.size();
        const auto image = static_cast<std::size_t>(jobs_[i].image);
        const auto& bytes = doc_.image_bytes[image];
        if (counted.emplace(std::make_pair(fnv1a(bytes), bytes.size()), true).second)
            stats_.source_bytes += bytes.size();
        image_used[image] = true;
    }
    stats_.textures = static_cast<std::uint32_t>(jobs_.size());
    stats_.images_unused =
        static_cast<std::uint32_t>(std::count(image_used.begin(), image_used.end(), false));
    return ok;
}

}  // namespace verve::gl_asset_gen
