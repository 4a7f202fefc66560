// A small reader for Radiance RGBE (.hdr) files, so that the common .hdr environment never pays
// for OpenImageIO's ~0.24 s of start-up (load.cpp tries it first and hands everything it declines
// to OpenImageIO).
//
// The format (Greg Ward, "The RADIANCE Picture File Format", radsite.lbl.gov, and Graphics Gems II
// ch. II.5, "Real Pixels", 1991): a text header starting "#?" with VARIABLE=value lines up to an
// empty line, a resolution line, then scanlines of 4-byte pixels (R, G, B mantissas, a shared
// exponent E: channel = m * 2^(E - 136), 0 when E = 0), each scanline either flat or "adaptive
// run-length" encoded (2, 2, width >> 8, width & 255, then the four channels one after the other
// in runs: a count byte c > 128 repeats the next byte c - 128 times, else c literal bytes follow).
//
// Declined (nullopt, so OpenImageIO decides; its answer is then the one of any other file): a
// file that is not RGBE, FORMAT other than 32-bit_rle_rgbe (XYZE needs a colour conversion),
// GAMMA or EXPOSURE other than 1, a resolution line other than "-Y H +X W" (the standard
// orientation), old-style run-length pixels (1, 1, 1, n), and anything malformed or truncated.
// What it accepts it decodes to the same floats as OpenImageIO (tests/gen_demo_hdr/rgbe_test.cpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>

#include "verve/gen_demo_hdr/image.h"

namespace verve::ibl {

// Decodes a whole RGBE file held in memory; nullopt when declined (see above). Never reads
// outside `file`; allocates the image it returns (width * height <= 2^28, only once the data can
// hold that many scanlines) and 16 bytes a scanline of where each starts. Scanlines decode in
// parallel (TBB tasks) once their starts are known; the floats do not depend on the split.
std::optional<Image> decode_rgbe(std::span<const std::uint8_t> file);

// Reads `path` when it starts with "#?" and decodes it; nullopt when it cannot be opened, does not
// start with "#?" or is declined.
std::optional<Image> read_rgbe(const std::filesystem::path& path);

}  // namespace verve::ibl
