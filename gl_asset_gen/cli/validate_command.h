// gl_asset_gen validate INPUT [--json] [--ignore CODE ...] [--max-issues N]: main.cpp dispatches
// here when argv[1] is "validate"; argv[0] is the subcommand's name.
#pragma once

namespace verve::gl_asset_gen::cli {

int validate_main(int argc, char** argv);

}  // namespace verve::gl_asset_gen::cli
