// The environment background: the cube map seen through each pixel, tone mapped as the PBR stage.

precision highp float;
precision highp int;
in vec2 v_ndc;
uniform mat4 u_inverse_view_proj;
uniform samplerCube u_env;
uniform float u_exposure;
uniform int u_tonemap;
out vec4 o_color;
#include "aces.glsl"

void main() {
    vec4 near = u_inverse_view_proj * vec4(v_ndc, -1.0, 1.0);
    vec4 far = u_inverse_view_proj * vec4(v_ndc, 1.0, 1.0);
    vec3 dir = normalize(far.xyz / far.w - near.xyz / near.w);
    vec3 c = textureLod(u_env, dir, 0.0).rgb * u_exposure;
    o_color = vec4(u_tonemap == 1 ? aces(c) : clamp(c, 0.0, 1.0), 1.0);
}
