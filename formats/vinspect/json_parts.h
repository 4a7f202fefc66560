// Per-format JSON builders of vinspect (private).
#pragma once

#include <string>

#include "verve/formats/ltc.h"
#include "verve/formats/venv.h"
#include "verve/formats/vmesh.h"
#include "verve/inspect/inspect.h"

namespace verve::inspect {

// The two keys every format's JSON starts with: "format" (its name) and "version" ("1.2": the
// format's major version and the file's minor one).
inline Json format_head(const char* name, unsigned major, unsigned minor) {
    Json j;
    j["format"] = name;
    j["version"] = std::to_string(major) + "." + std::to_string(minor);
    return j;
}

Json vmesh_json(const vmesh::Mesh& mesh, const Options& options);
Json venv_json(const venv::Environment& env, const Options& options);
Json ltc_json(const ltc::Tables& tables, const Options& options);

std::string vmesh_summary(const vmesh::Mesh& mesh);
std::string venv_summary(const venv::Environment& env);
std::string ltc_summary(const ltc::Tables& tables);

}  // namespace verve::inspect
