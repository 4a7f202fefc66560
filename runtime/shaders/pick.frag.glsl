// The node id of the pick pass.

precision highp float;
precision highp int;
uniform int u_pick_id;  // node index + 1
out vec4 o_color;
void main() {
    o_color = vec4(float(u_pick_id & 255), float((u_pick_id >> 8) & 255), float((u_pick_id >> 16) & 255), 255.0) / 255.0;
}
