// Module search and dlopen (see module_loader.h).
#include "module_loader.h"

#include <cstdlib>
#include <vector>

#include <dlfcn.h>
#include <unistd.h>

namespace verve::gl_asset_gen {

void* open_module(const char* env_var, const char* file_name, const char* build_path, std::string& errors) {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv(env_var)) candidates.emplace_back(env);
    char exe[4096] = {0};
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        std::string dir(exe, static_cast<std::size_t>(n));
        dir = dir.substr(0, dir.rfind('/'));
        candidates.push_back(dir + "/" + file_name);
        candidates.push_back(dir + "/../lib/verve-assets/" + file_name);
    }
    if (build_path != nullptr) candidates.emplace_back(build_path);
    for (const auto& path : candidates) {
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (handle != nullptr) return handle;
        errors += std::string(" ") + dlerror() + ";";
    }
    return nullptr;
}

LoadedModule load_module(const char* env_var, const char* file_name, const char* build_path,
                         std::initializer_list<const char*> symbols, const char* what) {
    LoadedModule m;
    std::string errors;
    if (void* handle = open_module(env_var, file_name, build_path, errors)) {
        for (const char* symbol : symbols) {
            void* found = dlsym(handle, symbol);
            if (found == nullptr) {
                errors += std::string(" the module lacks ") + symbol + ";";
                m.symbols.clear();
                break;
            }
            m.symbols.push_back(found);
        }
        if (!m.symbols.empty()) return m;
    }
    m.error = std::string("cannot load the ") + what + " (" + file_name + "):" + errors;
    return m;
}

}  // namespace verve::gl_asset_gen
