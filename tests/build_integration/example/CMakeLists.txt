# A consumer of an installed verve-assets: compiles its glTF assets at build time through
# find_package(verve_assets) and verve_add_assets (tests/build_integration/run_example.sh drives it).
cmake_minimum_required(VERSION 3.25)
project(verve_assets_example NONE)

find_package(verve_assets 0.1 REQUIRED)

verve_add_assets(TARGET game_assets
  SOURCES assets/crate.gltf assets/lamp.gltf assets/plain.glb
  OUTPUT_DIR assets
  OPTIONS --max-texture-size 1024)
