#pragma once
// How long work reports where it is and learns that the user wants it to stop.
#include <atomic>
#include <functional>
#include <string>

#include "core/util/error.h"

namespace markerlab {

struct ProgressStep {
  std::string stage;      // e.g. "actor A: k-means k=12"
  double fraction = 0.0;  // of the whole job, 0..1
};

class Progress {
 public:
  using Callback = std::function<void(const ProgressStep&)>;
  Progress() = default;
  explicit Progress(Callback callback) : callback_(std::move(callback)) {}

  void report(const std::string& stage, double fraction) const {
    if (callback_) callback_({stage, fraction});
  }
  // cancel() may be called from any thread (the GUI's Cancel button) while the work runs.
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  void resetCancel() { cancelled_.store(false, std::memory_order_relaxed); }
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }
  // Called by algorithms at points where stopping is cheap.
  void throwIfCancelled() const {
    if (cancelled()) throw Cancelled();
  }

 private:
  Callback callback_;
  std::atomic<bool> cancelled_{false};
};

}  // namespace markerlab
