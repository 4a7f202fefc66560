// The point lights' distance passes: the packed distance to the light over its far plane.

precision highp float;
in vec3 v_world;
uniform vec4 u_point_light;  // position, far
out vec4 o_color;
#include "pack_unit.glsl"

void main() { o_color = pack_unit(length(v_world - u_point_light.xyz) / u_point_light.w); }
