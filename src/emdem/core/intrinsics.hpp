// Code built on the AVX-512 intrinsics goes between EMDEM_INTRINSICS_BEGIN and _END. GCC 12
// warns that its own intrinsics headers use unset upper lanes (`_mm512_undefined_pd` inside
// `_mm512_max_pd`, `_mm512_reduce_max_pd`, the permutes...) wherever they are inlined into
// user code: a false positive, silenced here and nowhere else.
#pragma once

#define EMDEM_INTRINSICS_BEGIN                                    \
  _Pragma("GCC diagnostic push")                                  \
  _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"")     \
  _Pragma("GCC diagnostic ignored \"-Wuninitialized\"")
#define EMDEM_INTRINSICS_END _Pragma("GCC diagnostic pop")
