#include "gui/latest_job_thread.h"

#include <utility>

namespace markerlab::gui {

LatestJobThread::LatestJobThread() : thread_([this] { run(); }) {}

LatestJobThread::~LatestJobThread() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    pending_.reset();
  }
  wake_.notify_one();
  thread_.join();
}

void LatestJobThread::submit(Job job) {
  {
    std::lock_guard lock(mutex_);
    pending_ = std::move(job);
  }
  wake_.notify_one();
}

bool LatestJobThread::hasPending() {
  std::lock_guard lock(mutex_);
  return pending_.has_value();
}

void LatestJobThread::run() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || pending_; });
      if (stopping_) return;
      job = std::move(*pending_);
      pending_.reset();
    }
    ++started_;
    const int now = ++running_;
    int most = mostAtOnce_.load();
    while (most < now && !mostAtOnce_.compare_exchange_weak(most, now)) {
    }
    job(stopping_);
    --running_;
  }
}

}  // namespace markerlab::gui
