// write_format_samples OUT_DIR: writes sample.vmesh, sample.venv, sample.ltc.bin (fuzz seeds).
#include <filesystem>
#include <iostream>

#include "samples.h"
#include "verve/formats/file_io.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: write_format_samples OUT_DIR\n";
        return 2;
    }
    namespace fs = std::filesystem;
    const fs::path dir = argv[1];
    fs::create_directories(dir);
    using namespace verve;
    const std::pair<const char*, fmt::Result<std::vector<std::uint8_t>>> files[] = {
        {"sample.vmesh", vmesh::write(samples::sample_mesh())},
        {"sample-textures.vmesh", vmesh::write(samples::encoded_texture_sample_mesh())},
        {"sample-shared-textures.vmesh", vmesh::write(samples::shared_texture_sample_mesh())},
        {"sample-shared-geometry.vmesh", vmesh::write(samples::shared_geometry_sample_mesh())},
        {"sample-quantized.vmesh", vmesh::write(samples::compact_sample_mesh(false))},
        {"sample-meshopt.vmesh", vmesh::write(samples::compact_sample_mesh(true))},
        {"sample-morph.vmesh", vmesh::write(samples::coded_morph_sample_mesh())},
        {"sample.venv", venv::write(samples::sample_environment())},
        {"sample.ltc.bin", ltc::write(samples::sample_ltc())},
        {"sample-half.ltc.bin", ltc::write(samples::sample_ltc(ltc::Encoding::Float16))},
    };
    for (const auto& [name, bytes] : files) {
        if (!bytes.ok() || !fmt::write_file_atomic(dir / name, *bytes).ok()) {
            std::cerr << "cannot write " << name << "\n";
            return 3;
        }
    }
    return 0;
}
