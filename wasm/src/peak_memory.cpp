#include "peak_memory.h"

#include <cstdint>

#ifdef __EMSCRIPTEN__
#include <emscripten/heap.h>
#else
#include <sys/resource.h>
#endif

namespace dp {

size_t peak_memory_bytes() {
#ifdef __EMSCRIPTEN__
  return emscripten_get_heap_size();
#else
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return size_t(usage.ru_maxrss) * 1024;  // kilobytes on Linux
#endif
}

size_t memory_limit_bytes() {
#ifdef __EMSCRIPTEN__
  return emscripten_get_heap_max();
#else
  return SIZE_MAX;
#endif
}

}  // namespace dp
