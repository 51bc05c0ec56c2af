#include "core/base/background_job.h"

#include <utility>

namespace kinevo::core {

BackgroundJob::~BackgroundJob() {
  Cancel();
  Wait();
}

bool BackgroundJob::Start(Body body) {
  if (Running()) return false;
  Wait();
  stop_.store(false, std::memory_order_relaxed);
  running_.store(true, std::memory_order_release);
  started_ = true;
  worker_ = std::thread([this, body = std::move(body)]() {
    body(stop_);
    // Release: what the body wrote happens-before a Running() that reads false.
    running_.store(false, std::memory_order_release);
  });
  return true;
}

void BackgroundJob::Wait() {
  if (worker_.joinable()) worker_.join();
}

}  // namespace kinevo::core
