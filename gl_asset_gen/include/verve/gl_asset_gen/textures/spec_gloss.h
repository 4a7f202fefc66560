// KHR_materials_pbrSpecularGlossiness as an input: each spec-gloss material is converted to
// metallic-roughness before compilation (vmesh and verve.gl shade metallic-roughness only).
//
// The conversion (per value; linear RGB): the spec-gloss model shades with
//   c_diff = diffuse * (1 - max(specular)),  F0 = specular,  perceptual roughness 1 - glossiness
// (the extension's specification), verve.gl's metallic-roughness shader with
//   c_diff = base * (1 - m),                 F0 = mix(0.04, base, m)
// (glTF 2.0 Appendix B, runtime/shaders/pbr.frag.glsl). Matching both on the perceived brightness
// b(c) = sqrt(0.299 r^2 + 0.587 g^2 + 0.114 b^2) of c_diff (D) and F0 (S) gives, for S > 0.04,
//   0.04 m^2 + (D + S - 0.08) m + (0.04 - S) = 0
// (Khronos' convert-between-workflows sample solves the same equation for its older
// c_diff = base * 0.96 * (1 - m)); m = 0 for S <= 0.04 (F0 is then 0.04). The base colour blends the colour
// that gives c_diff, c_diff / (1 - m), and the one that gives F0, (specular - 0.04 (1 - m)) / m, with weight
// m^2, clamped to [0, 1]; alpha is the diffuse alpha; roughness = 1 - glossiness. Exact for a dielectric with
// grey specular <= 0.04 and for a pure metal (black diffuse); a coloured specular over a coloured diffuse has
// no metallic-roughness equivalent (the error is measured in tests/gl_asset_gen/spec_gloss_test.cpp and
// docs/gl_asset_gen.md).
//
// Textures: a material with a diffuseTexture or specularGlossinessTexture gets a base-colour
// texture and a metallic-roughness texture computed texel by texel (the spec-gloss textures
// decoded, sampled bilinearly at the larger of their resolutions, the texel's values converted;
// sRGB base colour, linear metallic in B and roughness in G), sampled with the diffuse texture's
// (else the spec-gloss texture's) texCoord, KHR_texture_transform and sampler. Exception, where no
// texel needs converting: a diffuse texture whose specular factor is dielectric (grey, <= 0.04)
// and which has no spec-gloss texture keeps its image, with base factor diffuse * (1 - s).
// The other textures (normal, occlusion, emissive) are kept as they are.
#pragma once

#include <array>
#include <optional>

#include "verve/diag/diagnostics.h"
#include "verve/gl_asset_gen/document.h"

namespace verve::gl_asset_gen {

struct SpecGlossValue {
    std::array<double, 4> diffuse{1, 1, 1, 1};  // linear RGB, alpha
    std::array<double, 3> specular{1, 1, 1};    // linear RGB (F0)
    double glossiness = 1;
};
struct MetalRoughValue {
    std::array<double, 4> base{1, 1, 1, 1};  // linear RGB, alpha
    double metallic = 0;
    double roughness = 0;
};

// The conversion above for one value. Finite for any finite input in [0, 1].
MetalRoughValue to_metal_rough(const SpecGlossValue& v);

// Whether `doc` has a material with KHR_materials_pbrSpecularGlossiness.
bool has_spec_gloss(const Document& doc);

// A copy of `doc` whose spec-gloss materials are metallic-roughness ones (nullopt, with an error
// in `reporter`, when a texture to convert cannot be decoded: UnsupportedImage, ImageDecodeError).
// Converted textures are appended as new PNG images and textures. Warning: SpecGlossTexturesMisaligned
// (the two textures use different texCoord or transforms: the spec-gloss one is sampled with the
// diffuse one's). Call only when has_spec_gloss(doc).
std::optional<Document> convert_spec_gloss(const Document& doc, diag::Reporter& reporter);

}  // namespace verve::gl_asset_gen
