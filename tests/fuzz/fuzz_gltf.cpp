// libFuzzer target of gl_asset_gen's whole front end: a .gltf or .glb from memory through load
// (the URI sandbox, the memory estimate, tinygltf), validation and compilation to .vmesh bytes,
// writing no file. Properties: no crash, no out-of-bounds access or undefined behaviour
// (ASan/UBSan), no unbounded allocation (--max-memory's estimate at 256 MiB, libFuzzer's
// -rss_limit_mb), every failure an error diagnostic, and whatever compiles serialises.
//
// Seeds (scripts/fuzz): our sample inputs, the corpus models and the validator fixtures under a
// size limit. Relative URIs resolve against $VERVE_FUZZ_GLTF_DIR (scripts/fuzz points it at a copy
// of sample-inputs/, so the external .bin and textures of the samples load); nothing outside it is
// ever read.
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "verve/formats/vmesh.h"
#include "verve/gl_asset_gen/load/load.h"
#include "verve/gl_asset_gen/output/compile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const char* base = std::getenv("VERVE_FUZZ_GLTF_DIR");
    const std::vector<std::uint8_t> bytes(data, data + size);
    verve::gl_asset_gen::Options options;
    options.max_memory = std::uint64_t{256} << 20;
    options.max_texture_size = 64;  // keeps each run short; decoding is still exercised in full
    verve::diag::Reporter reporter;
    auto doc = verve::gl_asset_gen::load_from_memory(bytes, "fuzz.gltf", base != nullptr ? base : "/nonexistent",
                                                     options, reporter);
    if (!doc) {
        if (!reporter.has_errors()) std::abort();  // a refusal must say why
        return 0;
    }
    auto compiled = verve::gl_asset_gen::compile(*doc, options, reporter);
    if (!compiled) {
        if (!reporter.has_errors()) std::abort();
        return 0;
    }
    // compile() checked every vmesh invariant, so the writer must accept the model.
    if (!verve::vmesh::write(compiled->mesh)) std::abort();
    return 0;
}
