// The options of one gl_asset_gen compilation: an immutable value passed down every stage.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace verve::gl_asset_gen {

enum class MorphPrecision { F16, F32 };

struct Options {
    // Largest stored texture edge in texels; a larger image is downscaled (aspect ratio kept, each
    // edge at least 1). 0 means no limit. The command line accepts 1..16384.
    std::uint32_t max_texture_size = 0;
    // Run meshoptimizer's vertex-cache, overdraw and vertex-fetch passes on every submesh.
    bool optimize = true;
    // Bake every use of a mesh into its own copy instead of GPU instances: a mesh used by several
    // nodes, and each instance of EXT_mesh_gpu_instancing (instancing.h has the rules).
    bool flatten_instances = false;
    // Skinned meshes and animations, which vmesh cannot store, are errors (SkinBaked,
    // AnimationIgnored) instead of warnings (skin.h), and so are the validator Errors compilation
    // otherwise tolerates (validate.h, tolerance_reason). Changes no output byte: not in options_hash.
    bool strict = false;
    // Morph atlas texels: RGBA16F (half the memory; errors reported per target) or RGBA32F.
    MorphPrecision morph_precision = MorphPrecision::F16;
    // Morph atlas row length in texels, 1..16384 (2048: WebGL2's minimum MAX_TEXTURE_SIZE).
    std::uint32_t morph_atlas_width = 2048;
    // Flush each written file to disk before renaming it into place (--fsync; file_io.h says when
    // that matters). Changes no output byte: not in options_hash.
    bool fsync = false;

    // Untrusted input (sandbox.h, memory_estimate.h). These bound what a compilation may read and
    // allocate; they never change the output bytes, so options_hash leaves them out.
    // Directories besides the asset's own that its URIs may resolve into (--allow-root).
    std::vector<std::filesystem::path> allowed_roots;
    // Largest estimated peak memory in bytes (--max-memory); 0: no limit.
    std::uint64_t max_memory = std::uint64_t{8} << 30;
    // Longest data: URI accepted, in characters (--max-data-uri).
    std::uint64_t max_data_uri = std::uint64_t{256} << 20;
};

// A stable hash of the options that change the output bytes (stored as provenance).
std::uint64_t options_hash(const Options& options);

}  // namespace verve::gl_asset_gen
