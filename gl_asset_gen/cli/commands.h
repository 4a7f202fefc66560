// gl_asset_gen's subcommands besides compiling (main.cpp dispatches on argv[1]); each lives in its
// own file and takes the arguments after its name (argv[0] is the subcommand).
#pragma once

namespace verve::gl_asset_gen::cli {

// gl_asset_gen batch INPUT... | @LIST | DIR --out-dir DIR [--jobs N] [--report R.json] [--emit-ninja FILE |
// --emit-slurm DIR]
//                    | --shard LIST [--report R.json]
int batch_main(int argc, char** argv);

// gl_asset_gen batch-merge DIR --report R.json: the shard reports of a --emit-slurm job, merged
int batch_merge_main(int argc, char** argv);

}  // namespace verve::gl_asset_gen::cli
