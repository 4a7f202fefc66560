// The compact-geometry options of a compilation (--geometry, --position-bits, ...), part of
// Options; kept apart so that options.h stays light.
#pragma once

#include "verve/formats/vmesh_geometry.h"

namespace verve::gl_asset_gen {

// raw: float32 streams (the 1.0 layout); quantized: normalized integer attributes;
// compressed (the default): quantized and coded with meshoptimizer's vertex and index codecs.
enum class GeometryLevel { Raw, Quantized, Compressed };

struct GeometryOptions {
    GeometryLevel level = GeometryLevel::Compressed;
    // Bits and error budgets (vmesh::QuantizeOptions; the defaults are the measured ones of
    // docs/gl_asset_gen.md, "Compact geometry").
    vmesh::QuantizeOptions quantize;
};

}  // namespace verve::gl_asset_gen
