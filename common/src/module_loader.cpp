// Module search and dlopen (see module_loader.h).
#include "verve/module_loader.h"

#include <cstdlib>
#include <vector>

#include <dlfcn.h>
#include <unistd.h>

namespace verve {

namespace {

// $`env_var`, beside the executable, ../lib/verve-assets/ from it, then `build_path`.
std::vector<std::string> candidates(const char* env_var, const char* file_name, const char* build_path) {
    std::vector<std::string> out;
    if (const char* env = std::getenv(env_var)) out.emplace_back(env);
    char exe[4096] = {0};
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        std::string dir(exe, static_cast<std::size_t>(n));
        dir = dir.substr(0, dir.rfind('/'));
        out.push_back(dir + "/" + file_name);
        out.push_back(dir + "/../lib/verve-assets/" + file_name);
    }
    if (build_path != nullptr) out.emplace_back(build_path);
    return out;
}

}  // namespace

LoadedModule load_module(const char* env_var, const char* file_name, const char* build_path,
                         std::initializer_list<const char*> symbols, const char* what) {
    LoadedModule m;
    std::string errors;
    // The first candidate that opens AND has every symbol: a stale module (an older build beside
    // the executable, an installed one of another version) is passed over, not the end of the search.
    for (const auto& path : candidates(env_var, file_name, build_path)) {
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (handle == nullptr) {
            errors += std::string(" ") + dlerror() + ";";
            continue;
        }
        m.symbols.clear();
        for (const char* symbol : symbols) {
            void* found = dlsym(handle, symbol);
            if (found == nullptr) {
                errors += " " + path + " lacks " + symbol + ";";
                m.symbols.clear();
                break;
            }
            m.symbols.push_back(found);
        }
        if (!m.symbols.empty()) return m;
        dlclose(handle);
    }
    m.error = std::string("cannot load the ") + what + " (" + file_name + "):" + errors;
    return m;
}

}  // namespace verve
