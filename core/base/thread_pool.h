// ThreadPool: the one small job facility through which Kinevo uses threads
// (STYLE: "threads only through one small job/thread-pool facility"). A fixed
// set of worker threads runs index-parallel loops; the calling thread takes
// part, so a pool of one thread is simply a serial loop.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace kinevo::core {

class ThreadPool {
 public:
  // `thread_count` is the total number of threads that run a loop, the caller
  // included; 0 means std::thread::hardware_concurrency() (at least 1).
  explicit ThreadPool(int thread_count = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // Threads that run a loop, the caller included; >= 1.
  int ThreadCount() const { return static_cast<int>(threads_.size()) + 1; }

  // Calls fn(index, worker) once for every index in [0, count) and returns
  // when all calls have finished. `worker` in [0, ThreadCount()) names the
  // thread making the call (the caller is worker 0), so callers can give each
  // worker its own scratch buffers. Indices are handed out dynamically, so
  // which worker runs which index is not deterministic: results must depend
  // on the index only. fn must not throw and must not call ParallelFor on the
  // same pool. Concurrent calls from several threads are serialised.
  void ParallelFor(int count, const std::function<void(int index, int worker)>& fn);

 private:
  void WorkerLoop(int worker);
  void RunIndices(int worker);

  std::vector<std::thread> threads_;
  std::mutex call_mutex_;  // serialises ParallelFor callers
  std::mutex mutex_;       // guards the fields below
  std::condition_variable wake_;
  std::condition_variable done_;
  bool stop_ = false;
  unsigned long long generation_ = 0;  // bumped once per loop; workers wake on a change
  int active_ = 0;                     // workers still inside the current loop
  const std::function<void(int, int)>* fn_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};  // next index to hand out
};

}  // namespace kinevo::core
