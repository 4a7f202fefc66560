// The depth + normal prepass (vpreview --debug depth|normals).

precision highp float;
in vec3 v_world;
in vec3 v_normal;
flat in float v_mirrored;
uniform int u_has_normals;   // 0: flat normals from derivatives
uniform vec3 u_camera_pos;
uniform vec3 u_view_forward;
uniform float u_far;         // the camera's far plane
layout(location = 0) out vec4 o_normal;  // world normal * 0.5 + 0.5, facing the viewer
layout(location = 1) out vec4 o_depth;   // view depth / far, packed
#include "pack_unit.glsl"

void main() {
    bool front = gl_FrontFacing != (v_mirrored > 0.5);
    vec3 n = u_has_normals == 1 ? normalize(v_normal) : normalize(cross(dFdx(v_world), dFdy(v_world)));
    if (!front && u_has_normals == 1) n = -n;
    o_normal = vec4(n * 0.5 + 0.5, 1.0);
    o_depth = pack_unit(dot(v_world - u_camera_pos, u_view_forward) / u_far);
}
