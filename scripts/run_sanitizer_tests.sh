#!/usr/bin/env bash
# CI's sanitizer step: builds fluidbed and its tests with AddressSanitizer and
# UndefinedBehaviorSanitizer into build-asan/ and runs the tests that feed it hostile input (fuzz,
# argument fuzz, input hardening), kill and resume it (checkpoint, reliability). Any report fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
# -O1: sanitizer reports keep their line numbers and the build stays a few minutes on 2 cores.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g" \
  -DFLUIDBED_SANITIZE=ON -DFLUIDBED_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan --parallel "$(nproc)" --target fluidbed fluidbed_tests
export ASAN_OPTIONS=abort_on_error=0:halt_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
ctest --test-dir build-asan --output-on-failure --timeout 900 -j "$(nproc)" \
  -R '^(Fuzz|CliFuzz|InputHardeningCli|Preflight|Checkpoint|ReliabilityCli)\.'
