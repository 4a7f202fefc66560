// Shadow visibility of the lights (1 lit, 0 shadowed), per light kind; v_world is the receiver.
// Layouts: runtime/src/shadow_plan.h; the uniforms: runtime/src/shadow_atlases.cpp. Included by pbr.frag.glsl.

#ifdef HAS_SHADOW
// The depth atlas: the sun's cascades are tiles 0 .. u_sun_cascades - 1.
uniform sampler2DShadow u_shadow_atlas;
uniform mat4 u_tile_matrix[9];  // world -> atlas [0, 1]^3 after the divide, placed in its tile
uniform vec4 u_tile_rect[9];    // the tile in atlas uv: min.xy, max.xy
uniform vec2 u_tile_bias[9];    // normal offset (world units), depth bias (the tile's depth units)
uniform float u_atlas_texel;    // 1 / atlas side
uniform int u_sun_cascades;     // 0: the sun casts nothing
uniform float u_cascade_far[4]; // camera view depth where each cascade ends
uniform vec3 u_view_forward;
uniform int u_slot_tile[4];     // per punctual light: its tile, -1 none
uniform int u_rect_tile;

// 3x3 PCF of hardware-compared, bilinear taps one texel apart, clamped a texel inside the tile;
// outside the tile (outside the light's frustum) or behind the light: lit.
float tile_visibility(int tile, vec3 n) {
    vec2 bias = u_tile_bias[tile];
    vec4 p = u_tile_matrix[tile] * vec4(v_world + n * bias.x, 1.0);
    if (p.w <= 0.0) return 1.0;
    vec3 q = p.xyz / p.w;
    vec4 r = u_tile_rect[tile];
    if (q.x < r.x || q.x > r.z || q.y < r.y || q.y > r.w || q.z > 1.0) return 1.0;
    vec2 lo = r.xy + vec2(u_atlas_texel), hi = r.zw - vec2(u_atlas_texel);
    float sum = 0.0;
    for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) {
            vec2 uv = clamp(q.xy + vec2(float(i), float(j)) * u_atlas_texel, lo, hi);
            sum += texture(u_shadow_atlas, vec3(uv, q.z - bias.y));
        }
    return sum / 9.0;
}

// The cascade is the first whose far depth lies beyond the receiver's view depth.
float sun_shadow(vec3 n) {
    if (u_sun_cascades == 0) return 1.0;
    float depth = dot(v_world - u_camera_pos, u_view_forward);
    int c = 0;
    for (int i = 0; i < 3; ++i)
        if (i + 1 < u_sun_cascades && depth > u_cascade_far[i]) c = i + 1;
    return tile_visibility(c, n);
}

float rect_shadow(vec3 n) {
    return u_rect_tile >= 0 ? tile_visibility(u_rect_tile, n) : 1.0;
}
#else
float sun_shadow(vec3 n) { return 1.0; }
float rect_shadow(vec3 n) { return 1.0; }
#endif

#ifdef HAS_POINT_SHADOW
// The point atlas: 3 columns of 512^2 tiles, caster c's face f in tile 6 c + f (row-major from
// the bottom), each texel the packed distance / far; nearest filtering, PCF done here.
uniform sampler2D u_point_atlas;
uniform vec4 u_point_light[4];  // per caster: position, far
uniform vec3 u_face_right[6];   // per face: look_at's side and up vectors
uniform vec3 u_face_up[6];
uniform int u_slot_point[4];    // per punctual light: its caster, -1 none

float point_visibility(int caster, vec3 n) {
    vec4 light = u_point_light[caster];
    float texel = 2.0 * length(v_world - light.xyz) / 512.0;  // a texel's world size at the receiver
    vec3 d = v_world + n * (1.5 * texel) - light.xyz;
    float dist = length(d);
    vec3 a = abs(d);
    int face;
    float major;
    if (a.x >= a.y && a.x >= a.z) {
        face = d.x > 0.0 ? 0 : 1;
        major = a.x;
    } else if (a.y >= a.z) {
        face = d.y > 0.0 ? 2 : 3;
        major = a.y;
    } else {
        face = d.z > 0.0 ? 4 : 5;
        major = a.z;
    }
    vec2 ndc = vec2(dot(d, u_face_right[face]), dot(d, u_face_up[face])) / max(major, 1e-6);
    int tile = caster * 6 + face;
    vec2 origin = vec2(float(tile - 3 * (tile / 3)), float(tile / 3)) * 512.0;
    vec2 at = origin + (ndc * 0.5 + 0.5) * 512.0;
    float ref = (dist - 1.5 * texel) / light.w;
    float sum = 0.0;
    for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) {
            vec2 t = clamp(at + vec2(float(i), float(j)), origin + 0.5, origin + 511.5);
            sum += ref <= unpack_unit(texelFetch(u_point_atlas, ivec2(t), 0)) ? 1.0 : 0.0;
        }
    return sum / 9.0;
}
#endif

// The shadow of punctual light i (its slot): a depth tile, a point caster, or none.
float slot_shadow(int i, vec3 n) {
#ifdef HAS_SHADOW
    if (u_slot_tile[i] >= 0) return tile_visibility(u_slot_tile[i], n);
#endif
#ifdef HAS_POINT_SHADOW
    if (u_slot_point[i] >= 0) return point_visibility(u_slot_point[i], n);
#endif
    return 1.0;
}
