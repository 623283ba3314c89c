#include "tile_pool.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace dp {

// A WebAssembly build without threads (the browser's core where the page is not cross-origin
// isolated) runs every job on the calling thread. One with threads (the node CLI's, the
// isolated page's) has a pool of max(2, CPUs) workers made when it loads
// (wasm/CMakeLists.txt, PTHREAD_POOL_SIZE): a thread
// beyond the pool would wait for the blocked main thread to start it, so no more are used.
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
constexpr bool kThreads = false;
#else
constexpr bool kThreads = true;
#endif
#ifdef __EMSCRIPTEN_PTHREADS__
constexpr bool kFixedPool = true;
#else
constexpr bool kFixedPool = false;
#endif

int resolve_workers(int asked) {
  if (!kThreads) return 1;
  const int hardware = std::max(1, int(std::thread::hardware_concurrency()));
  if (kFixedPool) return std::min(asked > 0 ? asked : hardware, std::max(2, hardware));
  return asked > 0 ? asked : hardware;
}

void run_jobs(size_t n, int workers, const std::function<void(size_t)>& job,
              const std::function<void(size_t done, size_t total)>& progress) {
  const size_t threads = std::min(n, size_t(resolve_workers(std::max(workers, 1))));
  if (threads <= 1) {
    for (size_t i = 0; i < n; ++i) {
      job(i);
      if (progress) progress(i + 1, n);
    }
    return;
  }
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::condition_variable changed;
  size_t done = 0, running = threads;
  std::exception_ptr error;
  const auto work = [&] {
    for (size_t i; !failed && (i = next++) < n;) {
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      changed.notify_one();
    }
    std::lock_guard<std::mutex> lock(mutex);
    --running;
    changed.notify_one();
  };
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (size_t t = 0; t < threads; ++t) pool.emplace_back(work);
  size_t reported = 0;
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait(lock, [&] { return done > reported || running == 0; });
    const size_t now = done;
    const bool finished = running == 0;
    lock.unlock();
    // A throwing progress (a cancelled build) stops the jobs not yet started.
    if (progress && !failed) try {
        for (; reported < now; ++reported) progress(reported + 1, n);
      } catch (...) {
        std::lock_guard<std::mutex> guard(mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    reported = now;
    if (finished) break;
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace dp
