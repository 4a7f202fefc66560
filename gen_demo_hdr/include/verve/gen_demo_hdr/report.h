// The --report JSON: source, sanitising, per-level method, samples, time, energy error and (with
// the reference) relative RMSE and 99.9th-percentile error in stops, and the time of every stage.
// Keys are stable (docs/ibl.md lists them); times are the only non-deterministic values.
#pragma once

#include <string>

#include "verve/gen_demo_hdr/pipeline.h"

namespace verve::ibl {

// The report as indented JSON text (ends with a newline).
std::string report_json(const Report& report);

}  // namespace verve::ibl
