// Depth only (the shadow atlas passes).

precision highp float;
in vec3 v_world;
out vec4 o_color;
void main() { o_color = vec4(1.0); }
