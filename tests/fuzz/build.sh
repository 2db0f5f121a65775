#!/bin/sh
# Configures and builds the fuzz targets in a tree of their own (clang,
# -DHUG_FUZZ=ON).  usage: build.sh CLANG SOURCE_DIR BUILD_DIR
set -eu
clang=$1 src=$2 dir=$3
if ! command -v "$clang" >/dev/null 2>&1; then
  echo "fuzz_build: clang not found ('$clang'); on Debian: apt-get install clang libclang-rt-14-dev libxml2-dev (.ci/setup does)" >&2
  exit 1
fi
mkdir -p "$dir"
cmake -S "$src" -B "$dir" -DCMAKE_C_COMPILER="$clang" -DHUG_FUZZ=ON -DHUG_WERROR=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$dir/configure.log" 2>&1 ||
  { cat "$dir/configure.log" >&2; exit 1; }
cmake --build "$dir" -j2 --target fuzzers
