// The vertex stage shared by every mesh program (PBR, shadow, point distance, prepass, pick):
// the compact streams decoded (u_position_decode, u_uv_decode, u_oct_*; docs/formats/vmesh.md),
// instancing, morph targets.

precision highp float;
precision highp int;

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
#ifdef HAS_NORMAL_MAP
layout(location = 2) in vec4 a_tangent;
#endif
layout(location = 3) in vec2 a_uv0;
layout(location = 4) in vec2 a_uv1;
layout(location = 5) in vec4 a_color;
#ifdef HAS_INSTANCING
// The 80-byte instance record: four vec4 columns of the world matrix (divisor 1), then 16 bytes.
layout(location = 6) in vec4 a_instance0;
layout(location = 7) in vec4 a_instance1;
layout(location = 8) in vec4 a_instance2;
layout(location = 9) in vec4 a_instance3;
#endif

uniform mat4 u_view_proj;

// Compact geometry (docs/formats/vmesh.md, "Compact geometry"): quantized streams arrive as
// normalized integers and are decoded here. Float32 streams get the identity decode.
uniform vec4 u_position_decode;  // position = xyz + w * a_position (unorm16); (0, 0, 0, 1) for float32
uniform vec4 u_uv_decode[2];     // uv = xy + zw * a_uv (unorm16); (0, 0, 1, 1) for float32
uniform int u_oct_normal;        // 1: a_normal.xy is an octahedral direction (snorm)
uniform int u_oct_tangent;       // 1: a_tangent.xy is octahedral and a_tangent.z the handedness sign

// The octahedral map's inverse (Cigolle et al. 2014), with the lower hemisphere folded back.
vec3 oct_decode(vec2 e) {
    vec3 v = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-v.z, 0.0);
    v.x += v.x >= 0.0 ? -t : t;
    v.y += v.y >= 0.0 ? -t : t;
    return normalize(v);
}
vec3 decode_position() { return u_position_decode.xyz + u_position_decode.w * a_position; }
vec3 decode_normal() { return u_oct_normal == 1 ? oct_decode(a_normal.xy) : a_normal; }
#ifdef HAS_NORMAL_MAP
vec4 decode_tangent() {
    if (u_oct_tangent == 1) return vec4(oct_decode(a_tangent.xy), a_tangent.z < 0.0 ? -1.0 : 1.0);
    return a_tangent;
}
#endif

#ifdef HAS_MORPH
// Atlas addressing of docs/formats/vmesh.md: delta k of vertex v in target t is texel
// base + (t * vertex_count + v) * texels_per_vertex + k, at (i % width, i / width).
// The atlas is an integer texture for every encoding (one sampler type, so no program per
// encoding): u_morph_encoding 3 (int16-meshopt) holds the 16-bit codes (RGBA16I), each delta
// component a code times its target's step ("Coded morph atlas"); 1 (rgba16f) the half bits
// (RGBA16I) and 2 (rgba32f) the float bits (RGBA32I) of the stored texels, decoded exactly.
uniform highp isampler2D u_morph_atlas;
uniform int u_morph_encoding;
uniform int u_morph_count;      // active influences, <= 8
uniform int u_morph_target[8];  // target index within the submesh
uniform float u_morph_weight[8];
uniform vec3 u_morph_step[8];   // per influence: its position, normal, tangent steps (1 for raw texels)
uniform int u_morph_base;
uniform int u_morph_tpv;
uniform int u_vertex_count;

// The delta of texel i, a coded one scaled by `step`: float(code) * step as the readers decode it.
vec3 morph_delta(int i, float step) {
    int w = textureSize(u_morph_atlas, 0).x;
    ivec3 t = texelFetch(u_morph_atlas, ivec2(i % w, i / w), 0).xyz;
    if (u_morph_encoding == 2) return intBitsToFloat(t);
    if (u_morph_encoding == 1) {
        ivec3 h = t & 0xFFFF;  // the stored half bits (RGBA16I sign-extends them)
        return vec3(unpackHalf2x16(uint(h.x)).x, unpackHalf2x16(uint(h.y)).x, unpackHalf2x16(uint(h.z)).x);
    }
    return vec3(t) * step;
}
#endif

out vec3 v_world;
out vec3 v_normal;
#ifdef HAS_NORMAL_MAP
out vec4 v_tangent;
#endif
out vec2 v_uv0;
out vec2 v_uv1;
out vec4 v_color;
flat out float v_mirrored;

void main() {
    vec3 position = decode_position();
    vec3 normal = decode_normal();
#ifdef HAS_NORMAL_MAP
    vec4 tangent_in = decode_tangent();
    vec3 tangent = tangent_in.xyz;
#endif
#ifdef HAS_MORPH
    for (int k = 0; k < 8; ++k) {
        if (k >= u_morph_count) break;
        int i = u_morph_base + (u_morph_target[k] * u_vertex_count + gl_VertexID) * u_morph_tpv;
        vec3 step = u_morph_step[k];
        position += u_morph_weight[k] * morph_delta(i, step.x);
        normal += u_morph_weight[k] * morph_delta(i + 1, step.y);
#ifdef HAS_NORMAL_MAP
        if (u_morph_tpv == 3) tangent += u_morph_weight[k] * morph_delta(i + 2, step.z);
#endif
    }
#endif
    mat4 model = mat4(1.0);
#ifdef HAS_INSTANCING
    model = mat4(a_instance0, a_instance1, a_instance2, a_instance3);
#endif
    mat3 linear_part = mat3(model);
    // Normals by the inverse transpose (the instance matrix may scale non-uniformly).
    mat3 normal_matrix = transpose(inverse(linear_part));
    vec4 world = model * vec4(position, 1.0);
    v_world = world.xyz;
    v_normal = normal_matrix * normal;
#ifdef HAS_NORMAL_MAP
    // A mirroring instance matrix flips the tangent frame's handedness (baked meshes had w flipped
    // by gl_asset_gen already; their model matrix is the identity).
    float handedness = determinant(linear_part) < 0.0 ? -tangent_in.w : tangent_in.w;
    v_tangent = vec4(linear_part * tangent, handedness);
#endif
    v_uv0 = u_uv_decode[0].xy + u_uv_decode[0].zw * a_uv0;
    v_uv1 = u_uv_decode[1].xy + u_uv_decode[1].zw * a_uv1;
    v_color = a_color;
    v_mirrored = determinant(linear_part) < 0.0 ? 1.0 : 0.0;
    gl_Position = u_view_proj * world;
}
