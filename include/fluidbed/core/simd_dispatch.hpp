#pragma once
// FLUIDBED_DISPATCHED on a hot loop's function compiles it for AVX-512 (x86-64-v4) and AVX2
// (x86-64-v3) besides the baseline x86-64 and picks the best version the machine runs at load
// time, so the default build runs anywhere and still uses wide registers where they exist. ISO
// C++ mode (no GNU extensions) contracts no multiply-add, so every version computes the same bits.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(FLUIDBED_NO_DISPATCH)
#define FLUIDBED_DISPATCHED __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define FLUIDBED_DISPATCHED
#endif
