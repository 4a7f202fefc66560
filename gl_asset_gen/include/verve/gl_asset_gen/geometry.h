// The in-memory geometry of one primitive as it moves through the stages.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace verve::gl_asset_gen {

// Tightly packed float streams (an empty stream is an absent attribute) and a triangle list.
// Counter-clockwise triangles are front faces. Units are the glTF's (metres), local space until
// bake_transforms, world space after.
struct Geometry {
    std::uint32_t vertex_count = 0;
    std::vector<float> position;         // 3 per vertex, required
    std::vector<float> normal;           // 3 per vertex, unit length
    std::vector<float> tangent;          // 4 per vertex: xyz unit length, w = +-1 (bitangent = cross(n, t) * w)
    std::vector<float> uv0;              // 2 per vertex
    std::vector<float> uv1;              // 2 per vertex
    std::vector<float> color;            // 4 per vertex (RGB inputs get alpha 1), linear
    std::vector<std::uint32_t> indices;  // 3 per triangle, each < vertex_count
    // Morph targets (morph.h): per target, 3 floats per vertex for each of position, normal and
    // tangent xyz; an empty stream is a zero delta. They travel with their vertices through every
    // remap (gather_vertices), so welding and reordering never detach a delta from its vertex.
    struct MorphTarget {
        std::vector<float> position;
        std::vector<float> normal;
        std::vector<float> tangent;
    };
    std::vector<MorphTarget> targets;
};

// Keeps only the vertices `remap` selects: new vertex j is old vertex remap[j], for every stream
// (morph deltas included).
// Indices are not touched. Contract: every remap[j] < g.vertex_count.
void gather_vertices(Geometry& g, const std::vector<std::uint32_t>& remap);

}  // namespace verve::gl_asset_gen
