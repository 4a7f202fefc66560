// Stage 7, textures: the images kept submeshes sample, decoded with OpenImageIO and stored
// GPU-ready (RGBA8, rows top first) with a full mip chain.
//
// - Decoding: PNG (8 or 16 bits per channel, grey, grey-alpha, RGB, RGBA) and JPEG; anything else
//   is an UnsupportedImage error. 16-bit values are rounded to 8 bits; grey is replicated to RGB,
//   a missing alpha is 1.
// - Size: an image whose larger edge exceeds Options::max_texture_size is downscaled to it
//   (aspect ratio kept, edges rounded, at least 1).
// - Mips: level i is max(1, w >> i) x max(1, h >> i), each computed from the level above with an
//   exact-coverage box filter (every destination texel averages the source area it covers), so odd
//   sizes are handled without dropping texels.
// - Colour: base colour and emissive are sRGB (flagged so the runtime samples them through an
//   sRGB format, no pow(2.2) in the shader); their RGB is filtered in linear light (IEC 61966-2-1
//   transfer functions, alpha linear). Normal maps are filtered as vectors (2c - 1) and
//   renormalised. Level 0 of an image that is not resized keeps the source texels exactly.
// - Dedup: one stored texture per (identical encoded image bytes, colour role, sampler); a glTF
//   image no kept submesh samples is never decoded nor stored.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "verve/formats/vmesh.h"
#include "verve/gl_asset_gen/expected.h"
#include "verve/gl_asset_gen/load.h"
#include "verve/gl_asset_gen/options.h"

namespace verve::gl_asset_gen {

enum class ColorRole : std::uint8_t { Srgb, Linear, Normal };

// The colour role of a vmesh texture slot: base and emissive sRGB, normal Normal, else Linear.
ColorRole role_of(vmesh::TextureSlot slot);

// A decoded image: width * height RGBA texels in [0, 1], rows top first, values as encoded
// (no transfer function applied).
struct Image {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::vector<float> rgba;
};

// Decodes PNG or JPEG bytes. Codes: UnsupportedImage, ImageDecodeError (at `pointer`).
Expected<Image> decode_image(const std::vector<std::uint8_t>& bytes, const std::string& file,
                             const std::string& pointer);

// The stored texture (mip chain) of a decoded image in `role`, downscaled to `max_size` (0: no limit).
vmesh::Texture build_texture(const Image& image, ColorRole role, std::uint32_t max_size);

struct TextureStats {
    std::uint64_t source_bytes = 0;   // encoded bytes of the distinct images that are stored
    std::uint64_t stored_bytes = 0;   // every mip level of every stored texture
    std::uint32_t textures = 0;       // stored textures
    std::uint32_t deduplicated = 0;   // uses served by a texture stored for an earlier use
    std::uint32_t images_unused = 0;  // glTF images left out (no kept submesh samples them)
};

// Collects texture uses while submeshes are built, then decodes and builds them all at once
// (in parallel, results in use order, so the output does not depend on the thread count).
class TextureBaker {
  public:
    TextureBaker(const Document& doc, const Options& options) : doc_(doc), options_(options) {}

    // The vmesh texture index for glTF texture `texture` sampled in `role`. Contract: validate()
    // has accepted the document. `pointer` locates the textureInfo for diagnostics.
    std::int32_t use(int texture, ColorRole role, const std::string& pointer);

    // Decodes and builds every used texture; false (with errors in `reporter`) if one failed.
    bool bake(diag::Reporter& reporter);

    std::vector<vmesh::Texture>& textures() { return textures_; }
    const TextureStats& stats() const { return stats_; }

  private:
    struct Job {
        int image = -1;
        ColorRole role = ColorRole::Linear;
        vmesh::Sampler sampler;
        std::string pointer;
    };
    const Document& doc_;
    const Options& options_;
    std::map<std::tuple<std::uint64_t, std::size_t, int, std::uint32_t, std::uint32_t, std::uint32_t,
                        std::uint32_t>,
             std::int32_t>
        index_;
    std::vector<Job> jobs_;
    std::vector<vmesh::Texture> textures_;
    TextureStats stats_;
};

}  // namespace verve::gl_asset_gen
