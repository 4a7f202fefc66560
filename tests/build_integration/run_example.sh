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
[ -f "$prefix/lib/verve-assets/libverve_gl_asset_gen_draco.so" ] || fail "Draco module not installed"
[ -f "$prefix/lib/cmake/verve_assets/verve_assetsConfig.cmake" ] || fail "package config not installed"

cp -r "$example" "$src"  # the test touches the sources: work on a copy
"$cmake" -S "$src" -B "$bin" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
ninja -C "$bin" > "$work/build1.log" || { cat "$work/build1.log"; fail "first build"; }
for a in crate lamp plain; do
  [ -s "$bin/assets/$a.vmesh" ] || fail "$a.vmesh not built"
done

# The installed tool finds its image module in the prefix. 8-bit PNG/JPEG/WebP are decoded without
# it, so a copy of crate gets 16-bit PNG textures (what the module is still loaded for).
hi16="$work/crate16"
cp -r "$src/assets" "$hi16"
python3 - "$hi16/textures" <<'PY'
import pathlib, struct, sys, zlib
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
rows = b"".join(b"\0" + b"\x80\x00" * 3 * 4 for _ in range(4))  # 4 x 4 RGB, 16 bits, mid grey
png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 4, 4, 16, 2, 0, 0, 0))
       + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))
for f in pathlib.Path(sys.argv[1]).glob("*.png"):
    f.write_bytes(png)
PY
LD_DEBUG=files "$prefix/bin/gl_asset_gen" "$hi16/crate.gltf" -o "$work/crate.vmesh" 2> "$work/ld.log" ||
  { tail -5 "$work/ld.log"; fail "the installed gl_asset_gen failed on the 16-bit crate"; }
grep -q "file=$prefix/bin/../lib/verve-assets/libverve_gl_asset_gen_oiio.so" "$work/ld.log" ||
  fail "the image module was not loaded from $prefix/lib/verve-assets"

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
