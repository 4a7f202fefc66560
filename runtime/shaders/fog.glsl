// Distance fog (runtime/src/fog.h), on linear radiance before exposure and the tonemap. Included
// by pbr.frag.glsl.

#ifdef HAS_FOG
uniform int u_fog_mode;     // 1 linear, 2 exp, 3 exp2
uniform vec3 u_fog_color;   // linear radiance
uniform vec3 u_fog_params;  // near, far, density
vec3 apply_fog(vec3 color) {
    float d = length(v_world - u_camera_pos);  // radial eye-space distance
    float f = 0.0;
    if (u_fog_mode == 1) {
        f = clamp((d - u_fog_params.x) / (u_fog_params.y - u_fog_params.x), 0.0, 1.0);
    } else if (u_fog_mode == 2) {
        f = 1.0 - exp(-u_fog_params.z * d);
    } else if (u_fog_mode == 3) {
        float x = u_fog_params.z * d;
        f = 1.0 - exp(-x * x);
    }
    return mix(color, u_fog_color, f);
}
#else
vec3 apply_fog(vec3 color) { return color; }
#endif
