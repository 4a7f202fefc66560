#include "verve/runtime/shader_variant.h"

#include "shaders.h"
#include "verve/formats/vmesh.h"

namespace verve::runtime {

namespace {

std::vector<std::string> geometry_defines(std::uint32_t bits, bool with_normal_map) {
    std::vector<std::string> d;
    if (with_normal_map && (bits & vmesh::kVariantNormalMap)) d.push_back("HAS_NORMAL_MAP");
    if (bits & vmesh::kVariantInstanced) d.push_back("HAS_INSTANCING");
    if (bits & vmesh::kVariantMorph) d.push_back("HAS_MORPH");
    return d;
}

std::string assemble(const std::vector<std::string>& defines, const char* body) {
    std::string s = "#version 300 es\n";
    for (const std::string& d : defines) s += "#define " + d + " 1\n";
    return s + body;
}

ShaderSource make(std::vector<std::string> defines, const char* vertex, const char* fragment) {
    ShaderSource src;
    src.vertex = assemble(defines, vertex);
    src.fragment = assemble(defines, fragment);
    src.defines = std::move(defines);
    return src;
}

}  // namespace

ShaderSource pbr_shader(std::uint32_t bits, const SceneFeatures& features) {
    std::vector<std::string> d = geometry_defines(bits, true);
    if (bits & vmesh::kVariantEmissive) d.push_back("HAS_EMISSIVE");
    if (features.shadow) d.push_back("HAS_SHADOW");
    if (features.area_light) d.push_back("HAS_AREA_LIGHT");
    if (features.point_shadow) d.push_back("HAS_POINT_SHADOW");
    if (features.fog) d.push_back("HAS_FOG");
    return make(std::move(d), detail::kVertexShader, detail::kPbrFragment);
}

ShaderSource shadow_shader(std::uint32_t bits) {
    return make(geometry_defines(bits, false), detail::kVertexShader, detail::kShadowFragment);
}

ShaderSource point_distance_shader(std::uint32_t bits) {
    return make(geometry_defines(bits, false), detail::kVertexShader, detail::kPointDistanceFragment);
}

ShaderSource prepass_shader(std::uint32_t bits) {
    return make(geometry_defines(bits, false), detail::kVertexShader, detail::kPrepassFragment);
}

ShaderSource pick_shader(std::uint32_t bits) {
    return make(geometry_defines(bits, false), detail::kVertexShader, detail::kPickFragment);
}

ShaderSource background_shader() {
    return make({}, detail::kBackgroundVertex, detail::kBackgroundFragment);
}

}  // namespace verve::runtime
