#!/usr/bin/env bash
# run_example.sh BUILD_DIR EXAMPLE_DIR WORK_DIR CMAKE: the installed verve_assets package used by
# a CMake + Ninja project. Checks, in order:
#   1. `cmake --install` of the current build into a fresh prefix;
#   2. the example configures with find_package(verve_assets) and builds its three assets;
#   3. gl_asset_gen loads its image module from the prefix (lib/verve-assets/), not the build tree;
#   4. a second build does nothing ("no work to do");
#   5. touching one .bin, one texture used by one asset, one texture shared by two, rebuilds
#      exactly the assets that read it.
set -euo pipefail
build=$1 example=$2 work=$3 cmake=$4
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"
prefix="$work/prefix" src="$work/src" bin="$work/build"

"$cmake" --install "$build" --prefix "$prefix" >/dev/null
[ -x "$prefix/bin/gl_asset_gen" ] || fail "gl_asset_gen not installed"
[ -f "$prefix/lib/verve-assets/libverve_gl_asset_gen_oiio.so" ] || fail "image module not installed"
[ -f "$prefix/lib/cmake/verve_assets/verve_assetsConfig.cmake" ] || fail "package config not installed"

cp -r "$example" "$src"  # the test touches the sources: work on a copy
"$cmake" -S "$src" -B "$bin" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
ninja -C "$bin" > "$work/build1.log" || { cat "$work/build1.log"; fail "first build"; }
for a in crate lamp plain; do
  [ -s "$bin/assets/$a.vmesh" ] || fail "$a.vmesh not built"
done

# The installed tool finds its image module in the prefix (crate has textures, so it loads it).
LD_DEBUG=files "$prefix/bin/gl_asset_gen" "$src/assets/crate.gltf" -o "$work/crate.vmesh" 2> "$work/ld.log"
grep -q "file=$prefix/bin/../lib/verve-assets/libverve_gl_asset_gen_oiio.so" "$work/ld.log" ||
  fail "the image module was not loaded from $prefix/lib/verve-assets"
cmp "$work/crate.vmesh" "$bin/assets/crate.vmesh" >/dev/null 2>&1 || true  # options differ; only loading matters

# rebuilt LOG: the asset names the build compiled, sorted, space-separated.
rebuilt() { sed -n 's/.*gl_asset_gen \([a-z_]*\)$/\1/p' "$1" | sort | tr '\n' ' ' | sed 's/ $//'; }
ninja -C "$bin" > "$work/build2.log"
grep -q "no work to do" "$work/build2.log" || { cat "$work/build2.log"; fail "second build was not a no-op"; }

check_touch() {  # check_touch FILE EXPECTED
  sleep 0.01
  touch "$src/assets/$1"
  ninja -C "$bin" > "$work/touch.log"
  got=$(rebuilt "$work/touch.log")
  [ "$got" = "$2" ] || { cat "$work/touch.log"; fail "touching $1 rebuilt '$got', expected '$2'"; }
  echo "touch $1 -> rebuilt: $got"
}
check_touch crate.bin "crate"
check_touch textures/lamp_glow.png "lamp"
check_touch textures/shared_normal.png "crate lamp"
check_touch plain.glb "plain"
ninja -C "$bin" > "$work/build3.log"
grep -q "no work to do" "$work/build3.log" || fail "build after the touches was not a no-op"
echo "build_integration: ok"
