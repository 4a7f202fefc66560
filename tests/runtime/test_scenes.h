// Scenes built in code for the runtime tests (no dependency on gl_asset_gen's outputs).
#pragma once

#include "verve/formats/ltc.h"
#include "verve/formats/vmesh.h"

namespace verve::runtime::test {

// A full-PBR cube (base, metallic-roughness, normal, emissive maps) at x = -1 beside a
// base-colour-only cube at x = +1: the seed's mixed-materials example.
vmesh::Mesh mixed_materials();
// A unit cube resting on a 6 x 6 floor (y = 0): the shadow example.
vmesh::Mesh cube_on_floor();
// 16 x 16 = 256 instances of one small cube on a grid, one node.
vmesh::Mesh instanced_grid();
// A cube with one morph target lifting its top face by 0.5.
vmesh::Mesh morph_cube();
// Spheres of radius 0.4 in two rows (metal on top, dielectric below), roughness 0 .. 1 in
// `columns` steps, white base colour; node i is sphere i.
vmesh::Mesh furnace_spheres(int columns);
// Two cubes, node 0 "Near" at the origin, node 1 "Far" at x = 1000.
vmesh::Mesh near_and_far();
// A unit cube "Small" at the origin and six cubes "Far+x" .. "Far-z" of side 1 at +-1000 on
// each axis: bounds of radius ~1700 around a small object (the close-camera clip-plane case).
vmesh::Mesh far_cubes();
// A unit cube floating over a 6 x 6 floor (y = 0) at y 0.6 .. 1.6, z -1.5 .. -0.5, in front of a
// wall (z = -3, 3 high): node 0 "Cube", 1 "Floor", 2 "Wall".
vmesh::Mesh cube_floor_wall();
// cube_on_floor plus node 2 "Aside", a 0.6 cube at x -2.8 .. -2.2, z -0.3 .. 0.3 on the floor.
vmesh::Mesh cube_floor_aside();
// A 4 x 120 floor (x -2 .. 2, z 2 .. -118) with 0.2 x 1.5 x 0.2 posts every 4 units down both
// sides (one node "Posts"): a long scene for cascaded shadows.
vmesh::Mesh long_scene();
// Plausible LTC tables for tests: the clamped cosine (identity matrix, magnitude 1) with the
// unclipped sphere form factor ratio, N = 8.
ltc::Tables cosine_ltc();

}  // namespace verve::runtime::test
