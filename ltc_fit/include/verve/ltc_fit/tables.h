// From a fitted table to the ltc.bin content (verve/formats/ltc.h).
#pragma once

#include <span>
#include <vector>

#include "verve/formats/ltc.h"
#include "verve/ltc_fit/cell_stats.h"
#include "verve/ltc_fit/fit_table.h"

namespace verve::ltc_fit {

// The tables of ltc.bin: ltc1 = (m00, m20, m02, m22) of the normalised inverse matrix, ltc2 =
// (magnitude, fresnel, horizon-clipped sphere form factor ratio (sphere_form_factor.h), 0).
// With `half` the values are rounded to float16 here already (as the writer would), so that
// what the report evaluates is what the file holds; every value stays finite (entries are far
// inside the float16 range with the clamps of fit_table.h). `quality`, when not empty (N * N),
// fills Tables::stats.
ltc::Tables make_tables(const TableFit& fit, const TableSettings& settings, bool half,
                        std::span<const CellQuality> quality = {});

// The entries and magnitudes of stored tables, as evaluate_cells() takes them.
std::vector<LtcParams> stored_params(const ltc::Tables& tables);
std::vector<double> stored_magnitudes(const ltc::Tables& tables);

}  // namespace verve::ltc_fit
