// Compiler hints shared by the hot paths.
#pragma once

// Forces inlining where the optimiser's heuristics give up on a hot, small function (the
// normal draw, the inline sin/cos, per-joint rotations); keeps rare slow paths out of line.
#if defined(__GNUC__)
#define MOTIF_ALWAYS_INLINE inline __attribute__((always_inline))
#define MOTIF_NOINLINE __attribute__((noinline))
#else
#define MOTIF_ALWAYS_INLINE inline
#define MOTIF_NOINLINE
#endif
