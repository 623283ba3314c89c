// The most memory this process has held: resident set natively, linear memory in WebAssembly.
#pragma once
#include <cstddef>

namespace dp {

// Native: the peak resident set size (getrusage). WebAssembly: the size of the linear memory,
// which only grows, so it is the peak of the heap (what counts against the 4 GB limit).
size_t peak_memory_bytes();

// The most memory a build may hold: WebAssembly's maximum linear memory (the build's
// MAXIMUM_MEMORY); natively no limit (SIZE_MAX).
size_t memory_limit_bytes();

}  // namespace dp
