// OpenEXR environments read through OpenEXR itself, so that an .exr input no longer pays for
// OpenImageIO's start-up: its module's ~260 shared libraries cost ~0.25 s of CPU per process, more
// than a whole fast build (docs/ibl.md); OpenEXR adds 3 libraries linked with the tool. load.cpp
// tries it after rgbe.h and hands everything it declines to OpenImageIO, which decodes through the
// same OpenEXR library, so what is accepted decodes to the same floats
// (tests/gen_demo_hdr/exr_test.cpp compares them bit for bit, with the metadata).
//
// Every file with OpenEXR's magic number is first checked against its own size (src/exr_layout.h:
// headers, offset tables, part 0's chunk headers), before OpenEXR or this reader allocates for it:
// a header alone can claim 2^28 texels, tiles of gigabytes or millions of chunks, and OpenEXR sizes
// its buffers from the header. What fails is refused (InvalidInput, a stable code, the byte offset
// of the field at fault), not handed to OpenImageIO, which would allocate from the header too. So
// what either allocates for a file is bounded by the file's size times its compression's largest
// ratio (exr_layout.h), and by 2^28 texels (3 GiB of float RGB) in any case.
//
// Accepted: the first part of a scanline or tiled file (level 0 of a mipmapped one), any
// compression this OpenEXR decodes, whose channels R, G, B are HALF or FLOAT, or that has a single
// HALF or FLOAT channel of any name (grey: replicated, as load.h reads one-channel images); every
// channel sampled 1 x 1. Declined (nullopt: OpenImageIO decides, and its answer is that of any
// other file): anything else (UINT channels, layer-named or luminance-chroma channels, deep data)
// and the files OpenEXR will not open though their layout is sound. Refused besides the layout
// checks: a chunk OpenEXR cannot decode (BadExrData, at the first such chunk in file order).
//
// Threads: the rows are decoded by tbb::parallel_for on the caller's task arena, each thread with
// an OpenEXR reader of its own on the calling thread, so a tbb::task_arena limit (the tool's
// thread setting) holds for every call. OpenEXR's global thread pool is left alone: its size is
// process-wide state (setGlobalThreadCount), shared with OpenImageIO's reader in the same process,
// which sets it to its own count; while it has no threads (its default, and so in the tool, which
// loads OpenImageIO only for files declined here) OpenEXR runs every chunk inline on the thread
// that asks. The floats do not depend on the thread count. A regular file is mapped read-only
// for the layout check only (a few pages touched), then decoded with pread, each chunk copied
// into OpenEXR's buffers as when it opens a file itself; anything else is read whole first.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "verve/gen_demo_hdr/load.h"
#include "verve/gen_demo_hdr/result.h"

namespace verve::ibl {

// Reads `path` when it starts with OpenEXR's magic number. The image; nullopt when the file does
// not start so, cannot be read (OpenImageIO reports that) or is declined; the Error when refused
// (see above). format "openexr", the compression as OpenImageIO names it, the `chromaticities`
// attribute or an `oiio:ColorSpace` string attribute as the metadata space, else linear Rec.709
// (as OpenImageIO). Error messages name the file only by its file name.
Result<std::optional<LoadedImage>> read_exr(const std::filesystem::path& path);

// read_exr on a whole file held in memory (`name` for OpenEXR's messages). Never reads outside
// `file`.
Result<std::optional<LoadedImage>> decode_exr(std::span<const std::uint8_t> file, const std::string& name);

}  // namespace verve::ibl
