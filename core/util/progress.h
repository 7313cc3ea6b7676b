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
  // A part of `parent`'s job: the part's fractions 0..1 land on [start, start + span] of the
  // parent's, its stages are prefixed with `stagePrefix`, and the parent's cancel stops it.
  // `parent` must outlive the part.
  Progress(const Progress* parent, double start, double span, std::string stagePrefix = "")
      : parent_(parent), start_(start), span_(span), prefix_(std::move(stagePrefix)) {}

  void report(const std::string& stage, double fraction) const {
    if (parent_) parent_->report(prefix_ + stage, start_ + span_ * fraction);
    if (callback_) callback_({stage, fraction});
  }
  // cancel() may be called from any thread (the GUI's Cancel button) while the work runs.
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  void resetCancel() { cancelled_.store(false, std::memory_order_relaxed); }
  bool cancelled() const {
    return cancelled_.load(std::memory_order_relaxed) || (parent_ && parent_->cancelled());
  }
  // Called by algorithms at points where stopping is cheap.
  void throwIfCancelled() const {
    if (cancelled()) throw Cancelled();
  }

 private:
  Callback callback_;
  const Progress* parent_ = nullptr;
  double start_ = 0.0, span_ = 1.0;
  std::string prefix_;
  std::atomic<bool> cancelled_{false};
};

}  // namespace markerlab
