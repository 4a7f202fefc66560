// Finds and loads the I/O module (io_module.h) once, thread-safely.
#pragma once

#include <string>

#include "io_module.h"

namespace verve::ibl {

struct IoModule {
    VerveIblLoadFn load = nullptr;
    VerveIblSaveFn save = nullptr;
    VerveIblConvertFn convert = nullptr;
    std::string error;  // why it could not be loaded (load == nullptr)
};

// Searched at $VERVE_GEN_DEMO_HDR_IO_MODULE, beside the executable, in ../lib/verve-assets/ from
// it, then at its build-tree path.
const IoModule& io_module();

}  // namespace verve::ibl
