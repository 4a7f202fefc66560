// Loading what a preview needs: the mesh, the environment and, only with an area light, the LTC
// tables, each read and validated through formats/.
#pragma once

#include <filesystem>
#include <optional>

#include "verve/formats/ltc.h"
#include "verve/formats/venv.h"
#include "verve/formats/vmesh.h"
#include "verve/runtime/error.h"

namespace verve::runtime {

struct Scene {
    vmesh::Mesh mesh;
    venv::Environment environment;  // the file's, or constant_environment() without one
    bool environment_from_file = false;
    std::optional<ltc::Tables> ltc;  // present only when loaded for an area light
};

// Reads and validates a file. Errors: the format reader's own, with the path as given as their
// file: IoError (exit 3) when unreadable, else the format's code (BadMagic, Truncated, ...) and
// byte offset (exit 1).
Result<vmesh::Mesh> load_mesh(const std::filesystem::path& path);
Result<venv::Environment> load_environment(const std::filesystem::path& path);
Result<ltc::Tables> load_ltc(const std::filesystem::path& path);

// A uniform environment of linear radiance `radiance` in every direction: every level of the
// cube holds it, the SH hold radiance / Y0 in the DC term only, no DFG table (the runtime makes
// one). The white furnace uses it; previews without --env use radiance 0.5.
venv::Environment constant_environment(float radiance, std::uint32_t face_size = 4);

}  // namespace verve::runtime
