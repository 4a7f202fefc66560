// vpreview --backend webgl2: the same frame rendered by the web library (web/) in headless
// Chromium, driven by web/tools/vpreview_webgl2.mjs under node. vpreview resolves nothing itself:
// it hands the options over as JSON and the JavaScript loads, culls, builds the stream and renders
// as the C++ runtime does, so the two backends can be compared.
#pragma once

#include "verve/runtime/error.h"
#include "verve/runtime/preview.h"

namespace verve::vpreview {

// Runs the browser backend and returns its exit code (0 ok, the table of every tool otherwise);
// the driver prints the stream, the pick line and its diagnostics itself. Errors before the
// driver runs (node missing, no temporary file): BackendUnavailable (exit 4) or IoError (exit 3).
runtime::Result<int> run_webgl2_preview(const runtime::PreviewOptions& options);

}  // namespace verve::vpreview
