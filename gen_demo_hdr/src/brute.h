// The Brute prefilter method (brute.cpp), called through prefilter_level. Private to
// gen_demo_hdr/src.
#pragma once

#include "verve/gen_demo_hdr/prefilter.h"

namespace verve::ibl {

// The level planned as Method::Brute, at texel centres (see prefilter.h).
CubeMap brute_level(const PrefilterSource& source, const LevelPlan& plan, const Quality& quality);

}  // namespace verve::ibl
