#!/usr/bin/env bash
# Second command of the README (and all of CI): build the debug preset
# (AddressSanitizer + UndefinedBehaviorSanitizer) and run the whole test suite
# on the Vulkan device, with the validation layer on and lavapipe poisoning
# fresh memory (set by each test's environment in tests/CMakeLists.txt).
set -euo pipefail
cd "$(dirname "$0")/.."
bash cmake/deps.sh
cmake --preset debug
cmake --build --preset debug
# One test program per core: each is a single process whose time is mostly
# the driver compiling pipelines on one thread (on 2 cores ctest took 1284 s
# one at a time; tests/CMakeLists.txt's COST starts the longest first).
ctest --preset debug --output-on-failure --timeout 900 --parallel "$(nproc)"
# The libFuzzer targets (scene parser, mesh loading), briefly and deterministically;
# cmake/fuzz.sh SECONDS explores for longer.
bash cmake/fuzz.sh --ci
