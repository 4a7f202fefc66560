// OpenEXR environments read through OpenEXR itself, so that an .exr input no longer pays for
// OpenImageIO's start-up: its module's ~260 shared libraries cost ~0.25 s of CPU per process, more
// than a whole fast build (docs/ibl.md); OpenEXR adds 3 libraries linked with the tool. load.cpp
// tries it after rgbe.h and hands everything it declines to OpenImageIO, which decodes through the
// same OpenEXR library, so what is accepted decodes to the same floats
// (tests/gen_demo_hdr/exr_test.cpp compares them bit for bit, with the metadata).
//
// Accepted: the first part of a scanline or tiled file (level 0 of a mipmapped one), any
// compression this OpenEXR decodes, whose channels R, G, B are HALF or FLOAT, or that has a single
// HALF or FLOAT channel of any name (grey: replicated, as load.h reads one-channel images); every
// channel sampled 1 x 1; at most 2^28 texels. Declined (nullopt: OpenImageIO decides, and its answer
// is that of any other file): anything else (UINT channels, layer-named or luminance-chroma
// channels, deep data), and every file OpenEXR fails to open or decode (malformed or truncated).
// Decoding uses OpenEXR's thread pool (as many threads as TBB may use), as OpenImageIO did.
#pragma once

#include <filesystem>
#include <optional>

#include "verve/gen_demo_hdr/load.h"

namespace verve::ibl {

// Reads `path` when it starts with OpenEXR's magic number; nullopt otherwise or when declined.
// format "openexr", the compression as OpenImageIO names it, the `chromaticities` attribute or an
// `oiio:ColorSpace` string attribute as the metadata space, else linear Rec.709 (as OpenImageIO).
std::optional<LoadedImage> read_exr(const std::filesystem::path& path);

}  // namespace verve::ibl
