#pragma once
/// @file
/// When a plan stops early: at a wall-clock end (GraspPlanRequest::time_limit or ::deadline),
/// when its caller asks it to (GraspPlanRequest::cancel: Ctrl-C in Python), both, or never.
/// The stages check it between blocks of work (contact sites, proposals, ranking), not
/// inside the FCL BVH build or a single grasp's analysis.

#include <atomic>
#include <chrono>
#include <optional>

namespace grasp::planner {

/// A value: copies check the same end and the same flag.
class Deadline {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never passes.
  Deadline() = default;
  /// Passes at `end` (none: never by time) or once `*cancel` is true (null: never by
  /// cancel). `cancel` must outlive every check.
  Deadline(std::optional<Clock::time_point> end, const std::atomic<bool>* cancel) : end_(end), cancel_(cancel) {}

  /// Whether to stop now: cancelled, or the end has passed. One relaxed atomic load and at
  /// most one clock read; safe from any thread.
  bool Passed() const { return Cancelled() || (end_ && Clock::now() > *end_); }
  /// Whether the caller asked the plan to stop.
  bool Cancelled() const { return cancel_ != nullptr && cancel_->load(std::memory_order_relaxed); }

 private:
  std::optional<Clock::time_point> end_;
  const std::atomic<bool>* cancel_{nullptr};
};

}  // namespace grasp::planner
