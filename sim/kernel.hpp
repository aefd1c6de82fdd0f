#pragma once
// GS_KERNEL: compile a hot loop for baseline x86-64, x86-64-v3 (AVX2) and x86-64-v4 (AVX-512)
// and let the loader pick the version for the CPU (GCC's function multi-versioning). Every
// translation unit using it is built with -ffp-contract=off and -fno-math-errno
// (sim/CMakeLists.txt), and IEEE +, -, *, / and sqrt round the same in every vector width,
// so the versions give the same bits (docs/DETERMINISM.md); only the speed differs. Clang and
// sanitizer builds get the baseline version.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(GS_NO_MULTIVERSIONING)
#define GS_KERNEL __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define GS_KERNEL
#endif
