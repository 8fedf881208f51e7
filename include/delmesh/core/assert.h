#pragma once
/// \file
/// DELMESH_ASSERT: internal contracts. On unless NDEBUG is defined and
/// DELMESH_ENABLE_ASSERTS is not; the test build always enables them.

#include <cstdio>
#include <cstdlib>

#if !defined(NDEBUG) || defined(DELMESH_ENABLE_ASSERTS)
#define DELMESH_ASSERT(cond)                                                        \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "%s:%d: delmesh internal assertion failed: %s\n", __FILE__, \
                   __LINE__, #cond);                                                \
      std::abort();                                                                 \
    }                                                                               \
  } while (false)
#else
#define DELMESH_ASSERT(cond) ((void)0)
#endif
