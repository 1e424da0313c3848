// Where the vector paths may be compiled twice (AVX2 and the baseline) for the loader to choose
// from, and whether they exist at all. BARYON_SIMD is 1 unless the build turns it off
// (-DBARYON_SIMD=OFF defines it as 0): then only the scalar references are compiled, which is
// how the byte-equality of the two is checked from the other side.
#pragma once

#ifndef BARYON_SIMD
#define BARYON_SIMD 1
#endif

// target_clones needs GCC on x86-64 with ifunc support (glibc); elsewhere a vector path is
// compiled once, for the target's baseline. Not clang: clang 14 leaves out the clones of a member
// function that its own translation unit does not call (an undefined reference at link time).
#if BARYON_SIMD && defined(__x86_64__) && defined(__GLIBC__) && defined(__GNUC__) && \
    !defined(__clang__)
#define BARYON_TARGET_CLONES __attribute__((target_clones("avx2", "default")))
// Functions of their own compiled for AVX2 (target("avx2")), holding intrinsics that the
// baseline clone cannot: each caller checks __builtin_cpu_supports("avx2") before it calls one.
#define BARYON_AVX2_FUNCTIONS 1
#else
#define BARYON_TARGET_CLONES
#define BARYON_AVX2_FUNCTIONS 0
#endif
