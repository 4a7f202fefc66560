// write_runtime_scenes OUT_DIR: the runtime's test scenes as .vmesh files (benchmarks, hand
// inspection with vpreview), plus cosine_ltc.bin.
#include <filesystem>
#include <iostream>

#include "test_scenes.h"
#include "verve/formats/file_io.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: write_runtime_scenes OUT_DIR\n";
        return 2;
    }
    namespace t = verve::runtime::test;
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    const std::pair<const char*, verve::vmesh::Mesh> scenes[] = {{"mixed_materials", t::mixed_materials()},
                                                                 {"cube_on_floor", t::cube_on_floor()},
                                                                 {"instanced_grid", t::instanced_grid()},
                                                                 {"morph_cube", t::morph_cube()},
                                                                 {"furnace_spheres", t::furnace_spheres(6)},
                                                                 {"cube_floor_wall", t::cube_floor_wall()},
                                                                 {"long_scene", t::long_scene()},
                                                                 {"far_cubes", t::far_cubes()}};
    for (const auto& [name, mesh] : scenes) {
        auto bytes = verve::vmesh::write(mesh);
        if (!bytes || !verve::fmt::write_file_atomic(dir / (std::string(name) + ".vmesh"), *bytes)) {
            std::cerr << "cannot write " << name << "\n";
            return 3;
        }
    }
    auto ltc = verve::ltc::write(t::cosine_ltc());
    if (!ltc || !verve::fmt::write_file_atomic(dir / "cosine_ltc.bin", *ltc)) return 3;
    return 0;
}
