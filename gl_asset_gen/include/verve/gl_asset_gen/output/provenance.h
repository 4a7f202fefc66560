// What a .vmesh says about how it was made (its PROV record, docs/formats/vmesh.md): the generator,
// its version and a hash of the options, so that a build cache keyed on (input bytes, generator,
// generator_version, options_hash) never serves a file that today's gl_asset_gen would write
// differently.
//
// The policy (docs/contributing.md, "Output provenance"), enforced by tests:
// - kGeneratorVersion changes whenever the bytes gl_asset_gen writes for some input and options
//   change: a new default, an algorithm that moves a vertex or a texel, a chunk written differently.
//   tests/gl_asset_gen/output_revision_test.cpp compiles a fixed set of inputs and options and
//   compares the files' hashes with tests/gl_asset_gen/golden/output_revision.json, which records
//   them under the version: a byte change without a bump fails, and the regenerate mode refuses to
//   record new bytes under an old version.
// - options_hash mixes every option that can change an output byte, defaults included, and nothing
//   else: provenance.cpp counts Options' fields at compile time, so a new field fails to compile
//   until it is sorted into one kind or the other, and the test checks that the options left out
//   change no byte.
#pragma once

#include <cstdint>

#include "verve/gl_asset_gen/options.h"

namespace verve::gl_asset_gen {

inline constexpr const char* kGeneratorName = "gl_asset_gen";
// Bump on any output byte change (the minor for a new feature or default, the patch for a fix),
// then regenerate the record: VERVE_REGENERATE_GOLDENS=1 ctest -R output_revision.
inline constexpr const char* kGeneratorVersion = "0.2.1";

// A stable hash (FNV-1a over the values in a fixed order) of every option that changes the output
// bytes; the same on every platform and run.
std::uint64_t options_hash(const Options& options);

}  // namespace verve::gl_asset_gen
