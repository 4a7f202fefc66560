// dlopen of a tool's optional modules (gl_asset_gen's OpenImageIO and Draco decoders,
// gen_demo_hdr's image I/O): libraries whose load cost (relocations, resident pages) only the
// inputs that need them pay. One search for every tool, so that an installed tree and a build
// tree are found the same way.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

namespace verve {

// A module's symbols, looked up once it is open.
struct LoadedModule {
    std::vector<void*> symbols;  // in the order asked for; empty when `error` is set
    std::string error;           // "cannot load the <what> (<file>): <every path tried and why>"
};

// The module `file_name`, searched at $`env_var`, beside the executable, in ../lib/verve-assets/
// from it, then at `build_path` (the build tree's copy; may be null): the first that opens and
// has every one of `symbols` (a module that lacks one is passed over and named in `error`).
// The handle stays open for the life of the process. Thread-safe (dlopen is).
LoadedModule load_module(const char* env_var, const char* file_name, const char* build_path,
                         std::initializer_list<const char*> symbols, const char* what);

}  // namespace verve
