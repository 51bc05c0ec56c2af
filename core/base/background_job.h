// BackgroundJob: one long job (an autosave, a generation, a training run) on
// a worker thread of its own, so the UI thread never waits for it. The owner
// polls Finished() each frame and reads the results the job wrote once it
// has; Cancel() asks a job that checks its stop flag to end early. With
// ThreadPool (index-parallel loops that block their caller) this is the whole
// of Kinevo's threading (STYLE: one small job facility).
#pragma once

#include <atomic>
#include <functional>
#include <thread>

namespace kinevo::core {

class BackgroundJob {
 public:
  // The job's body; `stop` turns true when the owner cancels.
  using Body = std::function<void(const std::atomic<bool>& stop)>;

  BackgroundJob() = default;
  BackgroundJob(const BackgroundJob&) = delete;
  BackgroundJob& operator=(const BackgroundJob&) = delete;
  // Cancels a running job and waits for it.
  ~BackgroundJob();

  // Runs `body` on a new worker thread. Returns false, starting nothing,
  // while the previous job is still running; a finished one is joined first.
  bool Start(Body body);
  // True from Start until the body returns.
  bool Running() const { return running_.load(std::memory_order_acquire); }
  // True once a started job's body has returned: everything it wrote is
  // visible to the caller. Stays true until the next Start.
  bool Finished() const { return started_ && !Running(); }
  // Asks the body to stop (it sees `stop` turn true); does not wait.
  void Cancel() { stop_.store(true, std::memory_order_relaxed); }
  // Waits for the body to return (no-op when nothing runs).
  void Wait();

 private:
  std::thread worker_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_{false};
  bool started_ = false;
};

}  // namespace kinevo::core
