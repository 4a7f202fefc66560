// Loading the I/O module with dlopen (see io_loader.h); the search is common/'s load_module.
#include "io_loader.h"

#include "verve/module_loader.h"

namespace verve::ibl {

const IoModule& io_module() {
    static const IoModule module = [] {
#ifdef VERVE_GEN_DEMO_HDR_IO_MODULE_PATH
        const char* build_path = VERVE_GEN_DEMO_HDR_IO_MODULE_PATH;
#else
        const char* build_path = nullptr;
#endif
        const LoadedModule loaded =
            load_module("VERVE_GEN_DEMO_HDR_IO_MODULE", kVerveIblModuleName, build_path,
                        {kVerveIblLoadSymbol, kVerveIblSaveSymbol, kVerveIblConvertSymbol}, "image I/O module");
        IoModule m;
        if (!loaded.error.empty()) {
            m.error = loaded.error;
            return m;
        }
        m.load = reinterpret_cast<VerveIblLoadFn>(loaded.symbols[0]);
        m.save = reinterpret_cast<VerveIblSaveFn>(loaded.symbols[1]);
        m.convert = reinterpret_cast<VerveIblConvertFn>(loaded.symbols[2]);
        return m;
    }();
    return module;
}

}  // namespace verve::ibl
