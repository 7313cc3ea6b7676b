#pragma once
// One thread that runs the latest job asked for: a job submitted while another runs replaces
// any that has not started, so a burst of requests (a k sweep, clicks on markers) runs the job
// in work and then the last one, never a queue, never two at once. Its owner joins it on
// destruction; a job sees `stopping` set once the owner is going and delivers nothing then.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

namespace markerlab::gui {

class LatestJobThread {
 public:
  using Job = std::function<void(const std::atomic<bool>& stopping)>;

  LatestJobThread();
  ~LatestJobThread();  // stops and joins; a job in progress finishes first
  LatestJobThread(const LatestJobThread&) = delete;
  LatestJobThread& operator=(const LatestJobThread&) = delete;

  void submit(Job job);  // replaces any job that has not started
  // Whether a job waits: a job doing optional work (warming a cache) stops for it.
  bool hasPending();

  // For tests: jobs begun so far, and the most that ever ran at once.
  int started() const { return started_.load(); }
  int mostAtOnce() const { return mostAtOnce_.load(); }

 private:
  void run();
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Job> pending_;  // guarded by mutex_
  std::atomic<bool> stopping_{false};
  std::atomic<int> started_{0}, running_{0}, mostAtOnce_{0};
  std::thread thread_;  // last: starts once everything above exists
};

}  // namespace markerlab::gui
