// Loading the I/O module with dlopen (see io_loader.h).
#include "io_loader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <vector>

namespace verve::ibl {

const IoModule& io_module() {
    static const IoModule module = [] {
        IoModule m;
        std::vector<std::string> candidates;
        if (const char* env = std::getenv("VERVE_GEN_DEMO_HDR_IO_MODULE")) candidates.emplace_back(env);
        char exe[4096] = {0};
        const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
        if (n > 0) {
            std::string dir(exe, std::size_t(n));
            dir = dir.substr(0, dir.rfind('/'));
            candidates.push_back(dir + "/" + kVerveIblModuleName);
            candidates.push_back(dir + "/../lib/verve-assets/" + kVerveIblModuleName);
        }
#ifdef VERVE_GEN_DEMO_HDR_IO_MODULE_PATH
        candidates.emplace_back(VERVE_GEN_DEMO_HDR_IO_MODULE_PATH);
#endif
        std::string errors;
        for (const std::string& path : candidates) {
            void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
            if (handle == nullptr) {
                errors += std::string(" ") + dlerror() + ";";
                continue;
            }
            m.load = reinterpret_cast<VerveIblLoadFn>(dlsym(handle, kVerveIblLoadSymbol));
            m.save = reinterpret_cast<VerveIblSaveFn>(dlsym(handle, kVerveIblSaveSymbol));
            m.convert = reinterpret_cast<VerveIblConvertFn>(dlsym(handle, kVerveIblConvertSymbol));
            if (m.load && m.save && m.convert) return m;
            m = IoModule{};
            errors += " " + path + " lacks the I/O symbols;";
        }
        m.error = "cannot load the image I/O module (" + std::string(kVerveIblModuleName) + "):" + errors;
        return m;
    }();
    return module;
}

}  // namespace verve::ibl
