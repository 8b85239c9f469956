#!/usr/bin/env bash
# Compiles bench.cpp against the `pin` wheel that setup.sh installed (headers and libraries
# under the venv's cmeel prefix) into target/pinocchio/bench.
#
#   scripts/pinocchio/build.sh
#
# Pinocchio is used header-only (its algorithms compiled into the binary with -O3
# -march=native, as denoc's release build is compiled for this machine); only the URDF parser
# comes from the wheel's libpinocchio_parsers.so. The wheel is built for the x86-64 baseline,
# where Eigen aligns to 16 bytes: the EIGEN_MAX_*ALIGN_BYTES=16 flags keep that layout, so a
# Model filled by the wheel's parser is freed by the same allocator it was made with. One
# compile takes a few minutes and up to ~4 GB of memory. (-Wno-maybe-uninitialized: GCC 12
# warns inside its own AVX-512 intrinsics headers as Eigen inlines them.)
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
. "$HERE/env.sh"
[ -x "$PIN_PY" ] || { echo "no venv at $PIN_VENV: run scripts/pinocchio/setup.sh first" >&2; exit 1; }
PREFIX="$(pin_prefix)"
OUT="$(dirname "$PIN_VENV")"
CXX="${CXX:-g++}"
FLAGS=(-std=c++17 -O3 -march=native -DNDEBUG
       -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MAX_STATIC_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1
       # the definitions the wheel's CMake targets export to their users
       -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
       -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
       -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3
       -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0)
INCLUDES=(-isystem "$PREFIX/include" -isystem "$PREFIX/include/eigen3"
          -isystem "$PREFIX/include/urdfdom_headers" -isystem "$PREFIX/include/urdfdom")
LIBS=(-L"$PREFIX/lib" -Wl,-rpath,"$PREFIX/lib" -lpinocchio_parsers -lpinocchio_default -lurdfdom_model
      -lboost_filesystem -lboost_serialization)
COMPILER="$("$CXX" --version | head -1) ${FLAGS[*]:0:4}"
mkdir -p "$OUT"
"$CXX" "${FLAGS[@]}" -Wall -Wno-maybe-uninitialized -DBENCH_COMPILER="\"$COMPILER\"" "${INCLUDES[@]}" "$HERE/bench.cpp" \
  -o "$OUT/bench" "${LIBS[@]}"
echo "built $OUT/bench"
