// The PBR fragment stage. References beside each term:
//   GGX D: Walter et al. 2007, eq. 33. Height-correlated Smith visibility: Heitz 2014, eq. 99,
//   written as V = G2 / (4 N.L N.V) (Filament's V_SmithGGXCorrelated). Schlick 1994 Fresnel.
//   IBL: split sum (Karis 2013) with the multiple-scattering energy compensation of
//   Fdez-Aguera 2019 ("A Multiple-Scattering Microfacet Model for Real-Time Image-based
//   Lighting", section 3), so a white furnace stays white at every roughness.
//   Rect light: LTC (Heitz, Dupuy, Hill, Neubelt 2016), edge integral of Hill and Heitz's 2017
//   course notes, horizon clipping by the sphere form factor table (docs/ltc.md).
//   ACES: Stephen Hill's fit of the RRT + ODT.

precision highp float;
precision highp int;
precision highp sampler2DShadow;

in vec3 v_world;
in vec3 v_normal;
#ifdef HAS_NORMAL_MAP
in vec4 v_tangent;
#endif
in vec2 v_uv0;
in vec2 v_uv1;
in vec4 v_color;
flat in float v_mirrored;

out vec4 o_color;

const float PI = 3.14159265358979;

// Material.
uniform sampler2D u_base_map;
uniform sampler2D u_mr_map;
uniform sampler2D u_occlusion_map;
#ifdef HAS_NORMAL_MAP
uniform sampler2D u_normal_map;
uniform float u_normal_scale;
#endif
#ifdef HAS_EMISSIVE
uniform sampler2D u_emissive_map;
#endif
uniform vec3 u_emissive;        // factor * strength, linear
uniform vec4 u_base_factor;     // linear
uniform vec2 u_metal_rough;     // metallic, perceptual roughness
uniform float u_occlusion_strength;
uniform float u_alpha_cutoff;
uniform int u_alpha_mode;       // 0 opaque, 1 mask, 2 blend
uniform int u_has_normals;      // 0: flat normals from derivatives
uniform mat3x2 u_uv_matrix[5];  // per slot: base, mr, normal, emissive, occlusion
uniform int u_uv_set[5];

// Frame.
uniform vec3 u_camera_pos;
uniform float u_exposure;
uniform int u_tonemap;
uniform int u_has_sun;
uniform vec3 u_sun_dir;         // the direction the light travels
uniform vec3 u_sun_color;       // colour * intensity
uniform int u_light_count;
uniform vec4 u_light_pos[4];    // xyz, range (0: none)
uniform vec4 u_light_color[4];  // rgb * intensity, kind (0 point, 1 spot, 2 directional)
uniform vec3 u_light_dir[4];
uniform vec2 u_light_cone[4];   // cos(inner), cos(outer)

// IBL.
uniform samplerCube u_env;
uniform float u_env_max_lod;    // levels - 1: lod = roughness * (levels - 1) (venv's linear mapping)
uniform float u_env_scale;      // venv radiance_scale: radiance = cube texel * scale
uniform vec3 u_sh[9];           // lambert_radiance convention
uniform sampler2D u_dfg;        // (scale, bias), x = N.V, y = roughness, texel centres

#ifdef HAS_AREA_LIGHT
uniform sampler2D u_ltc1;
uniform sampler2D u_ltc2;
uniform float u_ltc_size;
uniform vec3 u_rect_pos;
uniform vec3 u_rect_ex;
uniform vec3 u_rect_ey;
uniform vec3 u_rect_color;      // emitted radiance: colour * intensity
#endif

#include "pack_unit.glsl"
#include "shadow_lookup.glsl"
#include "fog.glsl"

vec2 slot_uv(int slot) {
    vec2 uv = u_uv_set[slot] == 1 ? v_uv1 : v_uv0;
    return u_uv_matrix[slot] * vec3(uv, 1.0);
}

vec3 sh_radiance(vec3 n) {
    return max(vec3(0.0),
        u_sh[0] * 0.282095 +
        u_sh[1] * 0.488603 * n.y + u_sh[2] * 0.488603 * n.z + u_sh[3] * 0.488603 * n.x +
        u_sh[4] * 1.092548 * n.x * n.y + u_sh[5] * 1.092548 * n.y * n.z +
        u_sh[6] * 0.315392 * (3.0 * n.z * n.z - 1.0) +
        u_sh[7] * 1.092548 * n.x * n.z + u_sh[8] * 0.546274 * (n.x * n.x - n.y * n.y));
}

float d_ggx(float n_dot_h, float a2) {
    float d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

float v_smith_correlated(float n_dot_v, float n_dot_l, float a2) {
    float gv = n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
    float gl = n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
    return 0.5 / max(gv + gl, 1e-7);
}

vec3 f_schlick(vec3 f0, float v_dot_h) {
    float f = pow(1.0 - v_dot_h, 5.0);
    return f0 + (vec3(1.0) - f0) * f;
}

// Radiance reflected from one light of incoming radiance-scale `light` from direction l.
vec3 direct(vec3 n, vec3 v, vec3 l, vec3 light, vec3 diffuse_color, vec3 f0, float a2) {
    float n_dot_l = dot(n, l);
    if (n_dot_l <= 0.0) return vec3(0.0);
    vec3 h = normalize(v + l);
    float n_dot_v = max(dot(n, v), 1e-4);
    float n_dot_h = max(dot(n, h), 0.0);
    float v_dot_h = max(dot(v, h), 0.0);
    vec3 f = f_schlick(f0, v_dot_h);
    vec3 spec = d_ggx(n_dot_h, a2) * v_smith_correlated(n_dot_v, n_dot_l, a2) * f;
    vec3 diff = (vec3(1.0) - f) * diffuse_color / PI;
    return (diff + spec) * light * n_dot_l;
}

#ifdef HAS_AREA_LIGHT
// Edge integral of the clamped cosine as a vector (Hill and Heitz 2017, fitted acos term).
vec3 integrate_edge(vec3 v1, vec3 v2) {
    float x = dot(v1, v2);
    float y = abs(x);
    float a = 0.8543985 + (0.4965155 + 0.0145206 * y) * y;
    float b = 3.4175940 + (4.1616724 + y) * y;
    float v = a / b;
    float theta_sintheta = (x > 0.0) ? v : 0.5 * inversesqrt(max(1.0 - x * x, 1e-7)) - v;
    return cross(v1, v2) * theta_sintheta;
}

// The normalised integral (in [0, 1]) of the LTC lobe Minv over the rect, horizon-clipped by the
// sphere with the same vector form factor (ltc2.z on its own axes, docs/ltc.md).
float ltc_integral(vec3 n, vec3 v, vec3 p, mat3 minv, vec3 corners[4]) {
    vec3 t1 = normalize(v - n * dot(v, n));
    vec3 t2 = cross(n, t1);
    mat3 m = minv * transpose(mat3(t1, t2, n));
    vec3 l0 = normalize(m * (corners[0] - p));
    vec3 l1 = normalize(m * (corners[1] - p));
    vec3 l2 = normalize(m * (corners[2] - p));
    vec3 l3 = normalize(m * (corners[3] - p));
    vec3 f = integrate_edge(l0, l1) + integrate_edge(l1, l2) + integrate_edge(l2, l3) + integrate_edge(l3, l0);
    float len = length(f);
    if (len <= 1e-7) return 0.0;
    float scale = (u_ltc_size - 1.0) / u_ltc_size, bias = 0.5 / u_ltc_size;
    vec2 uv = vec2(f.z / len * 0.5 + 0.5, clamp(len, 0.0, 1.0)) * scale + bias;
    return len * texture(u_ltc2, uv).z;
}

vec3 rect_light(vec3 n, vec3 v, float roughness, vec3 diffuse_color, vec3 f0) {
    vec3 normal = normalize(cross(u_rect_ex, u_rect_ey));
    if (dot(v_world - u_rect_pos, normal) <= 0.0) return vec3(0.0);  // single-sided
    // Corners wound so that the form factor points at the light seen from its lit side.
    vec3 corners[4];
    corners[0] = u_rect_pos - u_rect_ex - u_rect_ey;
    corners[1] = u_rect_pos - u_rect_ex + u_rect_ey;
    corners[2] = u_rect_pos + u_rect_ex + u_rect_ey;
    corners[3] = u_rect_pos + u_rect_ex - u_rect_ey;
    float n_dot_v = clamp(dot(n, v), 1e-4, 1.0);
    float scale = (u_ltc_size - 1.0) / u_ltc_size, bias = 0.5 / u_ltc_size;
    vec2 uv = vec2(roughness, sqrt(1.0 - n_dot_v)) * scale + bias;
    vec4 t1 = texture(u_ltc1, uv);
    vec4 t2 = texture(u_ltc2, uv);
    mat3 minv = mat3(vec3(t1.x, 0.0, t1.y), vec3(0.0, 1.0, 0.0), vec3(t1.z, 0.0, t1.w));
    float spec = ltc_integral(n, v, v_world, minv, corners);
    vec3 spec_albedo = f0 * t2.x + (vec3(1.0) - f0) * t2.y;
    float diff = ltc_integral(n, v, v_world, mat3(1.0), corners);
    return u_rect_color * (spec * spec_albedo + diff * diffuse_color);
}
#endif
#include "aces.glsl"

void main() {
    vec4 base = u_base_factor * v_color * texture(u_base_map, slot_uv(0));  // sRGB format: linear here
    if (u_alpha_mode == 1 && base.a < u_alpha_cutoff) discard;
    vec4 mr = texture(u_mr_map, slot_uv(1));
    float metallic = clamp(u_metal_rough.x * mr.b, 0.0, 1.0);
    float roughness = clamp(u_metal_rough.y * mr.g, 0.0, 1.0);
    float ao = 1.0 + u_occlusion_strength * (texture(u_occlusion_map, slot_uv(4)).r - 1.0);

    bool front = gl_FrontFacing != (v_mirrored > 0.5);
    vec3 n = u_has_normals == 1 ? normalize(v_normal) : normalize(cross(dFdx(v_world), dFdy(v_world)));
    if (!front && u_has_normals == 1) n = -n;
#ifdef HAS_NORMAL_MAP
    vec3 t = normalize(v_tangent.xyz - n * dot(n, v_tangent.xyz));
    vec3 b = (front ? 1.0 : -1.0) * v_tangent.w * cross(n, t);
    vec3 tn = texture(u_normal_map, slot_uv(2)).xyz * 2.0 - 1.0;
    tn.xy *= u_normal_scale;
    n = normalize(mat3(t, b, n) * tn);
#endif
    vec3 v = normalize(u_camera_pos - v_world);
    float n_dot_v = clamp(dot(n, v), 1e-4, 1.0);
    vec3 f0 = mix(vec3(0.04), base.rgb, metallic);
    vec3 diffuse_color = base.rgb * (1.0 - metallic);
    float alpha = max(roughness * roughness, 1e-3);
    float a2 = alpha * alpha;

    // Image-based lighting with multiple-scattering compensation (Fdez-Aguera 2019, eq. 15-20).
    vec2 dfg = texture(u_dfg, vec2(n_dot_v, roughness)).rg;
    vec3 fss_ess = f0 * dfg.x + dfg.y;
    float ess = dfg.x + dfg.y;
    float ems = 1.0 - ess;
    vec3 f_avg = f0 + (vec3(1.0) - f0) / 21.0;
    vec3 fms = fss_ess * f_avg / (vec3(1.0) - ems * f_avg);
    vec3 irradiance = sh_radiance(n);  // already divided by pi: radiance of a white Lambertian
    vec3 r = reflect(-v, n);
    vec3 prefiltered = textureLod(u_env, r, roughness * u_env_max_lod).rgb * u_env_scale;
    vec3 kd = diffuse_color * (vec3(1.0) - fss_ess - fms * ems);
    vec3 color = (fss_ess * prefiltered + (fms * ems + kd) * irradiance) * ao;

    if (u_has_sun == 1) {
        color += sun_shadow(n) * direct(n, v, -u_sun_dir, u_sun_color, diffuse_color, f0, a2);
    }
    for (int i = 0; i < 4; ++i) {
        if (i >= u_light_count) break;
        int kind = int(u_light_color[i].w + 0.5);
        vec3 l;
        vec3 light = u_light_color[i].rgb;
        if (kind == 2) {
            l = -u_light_dir[i];
        } else {
            vec3 d = u_light_pos[i].xyz - v_world;
            float dist2 = max(dot(d, d), 1e-8);
            l = d * inversesqrt(dist2);
            light /= dist2;
            float range = u_light_pos[i].w;
            if (range > 0.0) {  // smooth window (Karis 2013)
                float x = dist2 / (range * range);
                float w = clamp(1.0 - x * x, 0.0, 1.0);
                light *= w * w;
            }
            if (kind == 1) {
                float cd = dot(-l, u_light_dir[i]);
                light *= smoothstep(u_light_cone[i].y, u_light_cone[i].x, cd);
            }
        }
        color += slot_shadow(i, n) * direct(n, v, l, light, diffuse_color, f0, a2);
    }
#ifdef HAS_AREA_LIGHT
    color += rect_shadow(n) * rect_light(n, v, roughness, diffuse_color, f0);
#endif
#ifdef HAS_EMISSIVE
    color += u_emissive * texture(u_emissive_map, slot_uv(3)).rgb;
#else
    color += u_emissive;
#endif
    color = apply_fog(color);
    color *= u_exposure;
    color = u_tonemap == 1 ? aces(color) : clamp(color, 0.0, 1.0);
    // The framebuffer is SRGB8_ALPHA8: the GL encodes on write.
    o_color = vec4(color, u_alpha_mode == 2 ? base.a : 1.0);
}
