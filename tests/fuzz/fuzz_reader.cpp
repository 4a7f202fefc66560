// libFuzzer target of one format reader, compiled once per format with VERVE_FUZZ_FORMAT set to
// vmesh, venv or ltc (see CMakeLists.txt). Properties checked on every input:
//  - the reader never crashes, hangs or reads out of bounds (ASan/UBSan);
//  - what the reader accepts is canonical: writing the decoded model gives back the same bytes
//    (unless the file has a newer minor version, whose unknown chunks the reader skips, or holds
//    meshopt-coded streams or morph atlas, whose rewrite must then be a fixed point);
//  - vinspect can describe whatever the reader accepts.
// Each input is tried as is and with its checksums repaired, so that mutations reach the
// structural and semantic checks behind the checksums.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "repair_checksums.h"
#include "verve/formats/ltc.h"
#include "verve/formats/venv.h"
#include "verve/formats/vmesh.h"
#include "verve/inspect/inspect.h"

namespace format = verve::VERVE_FUZZ_FORMAT;

namespace {

// Whether the file declares a chunk named VENC (vmesh 1.1 compact geometry) or MRPH (whose
// int16-meshopt atlas is coded too): meshopt-coded bytes are the only ones with more than one
// valid form.
bool has_coded_streams(std::span<const std::uint8_t> bytes) {
    static constexpr std::uint8_t kVenc[4] = {'V', 'E', 'N', 'C'}, kMrph[4] = {'M', 'R', 'P', 'H'};
    return std::search(bytes.begin(), bytes.end(), std::begin(kVenc), std::end(kVenc)) != bytes.end() ||
           std::search(bytes.begin(), bytes.end(), std::begin(kMrph), std::end(kMrph)) != bytes.end();
}

void check(std::span<const std::uint8_t> bytes) {
    auto model = format::read(bytes);
    if (!model.ok()) return;
    auto again = format::write(*model);
    const bool own_minor = (bytes[6] | (bytes[7] << 8)) == format::kVersion.minor;
    if (!again.ok()) std::abort();
    if (own_minor && !std::equal(again->begin(), again->end(), bytes.begin(), bytes.end())) {
        // vmesh 1.1's meshopt-coded streams have many codings of the same data: a mutated coding
        // that still decodes is rewritten in the encoder's own, which must then be a fixed point.
        auto reread = format::read(*again);
        if (!reread.ok()) std::abort();
        auto rewritten = format::write(*reread);
        if (!rewritten.ok() || *rewritten != *again || !has_coded_streams(bytes)) std::abort();
    }
    if (!verve::inspect::to_json(bytes, {true}).ok()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    check({data, size});
    std::vector<std::uint8_t> repaired(data, data + size);
    verve::samples::repair_checksums(repaired);
    check(repaired);
    return 0;
}
