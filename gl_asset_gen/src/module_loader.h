// dlopen of gl_asset_gen's optional modules (the OpenImageIO image decoder, the Draco decoder):
// libraries whose load cost (relocations, resident pages) only the inputs that need them pay.
#pragma once

#include <string>

namespace verve::gl_asset_gen {

// The module `file_name`, searched at $`env_var`, beside the executable, in ../lib/verve-assets/
// from it, then at `build_path` (the build tree's copy; may be null). Returns the dlopen handle,
// or null with every failed candidate appended to `errors`.
void* open_module(const char* env_var, const char* file_name, const char* build_path, std::string& errors);

}  // namespace verve::gl_asset_gen
