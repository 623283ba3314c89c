// Runs jobs 0 … n−1 on a pool of threads (issue 14: tiles built in parallel). The caller's
// thread only waits and reports: progress (and whatever it calls, a JavaScript callback in
// WebAssembly) never runs on a worker. Results go to slots indexed by job, so what the jobs
// make does not depend on how many threads ran them or in which order they finished.
#pragma once
#include <cstddef>
#include <functional>

namespace dp {

// The number of threads a build asking for `asked` uses: asked, or for 0 the hardware's (at
// least 1); 1 in a WebAssembly build without threads, at most its pool in one with threads.
int resolve_workers(int asked);

// job(i) for every i < n, on min(workers, n) threads (workers <= 1: on this thread, in
// order); after each job, progress(done, n) on this thread. The first exception a job throws
// is rethrown here once every started job has finished.
void run_jobs(size_t n, int workers, const std::function<void(size_t)>& job,
              const std::function<void(size_t done, size_t total)>& progress = {});

}  // namespace dp
