#pragma once
// Shared by the fuzz targets: a property that fails is a finding, reported like a crash (abort),
// so libFuzzer saves the input and tools/fuzz.sh fails.
#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond, msg)                                           \
  do {                                                                  \
    if (!(cond)) {                                                      \
      std::fprintf(stderr, "fuzz check failed: %s (%s)\n", msg, #cond); \
      std::abort();                                                     \
    }                                                                   \
  } while (0)
