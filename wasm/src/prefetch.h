// Starting a cache miss early, for the simplification's scattered reads.
#pragma once

namespace dp {

// Natively a prefetch hint. WebAssembly has no prefetch instruction, so there it is a load
// whose value is never used: the engine emits it as an ordinary load, and the CPU goes on
// past the miss while it is served, which is what the hint buys. (Addresses in linear
// memory never trap below the heap's end, and callers pass only addresses they own, or
// the null of an empty vector, address 0.)
inline void prefetch(const void* p) noexcept {
#if defined(__wasm__)
  (void)*static_cast<const volatile char*>(p);
#else
  __builtin_prefetch(p);
#endif
}

}  // namespace dp
