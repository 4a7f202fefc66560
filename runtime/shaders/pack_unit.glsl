// A value in [0, 1) in four 8-bit channels and back (each channel carries 8 more bits; the
// subtraction makes every channel an exact k / 255, so an RGBA8 target stores it unrounded).
// Included by the point-distance, prepass and PBR fragment stages.

vec4 pack_unit(float v) {
    vec4 e = fract(clamp(v, 0.0, 0.99999) * vec4(1.0, 255.0, 65025.0, 16581375.0));
    return e - e.yzww * vec4(1.0 / 255.0, 1.0 / 255.0, 1.0 / 255.0, 0.0);
}
float unpack_unit(vec4 c) {
    return dot(c, vec4(1.0, 1.0 / 255.0, 1.0 / 65025.0, 1.0 / 16581375.0));
}
