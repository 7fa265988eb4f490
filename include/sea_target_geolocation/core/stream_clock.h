/**
 * @file stream_clock.h
 * @brief The one rule for a clock that goes back (docs/reliability.md, "Clocks"): a
 * stamp older than the newest one seen by more than a tolerance is not a sample a
 * little out of order but a discontinuity. Offline it splits a recorded stream where
 * it happens in file order (the samples after it are on a clock whose offset to the
 * images is unknown, so none is matched); live it resets the jobs' histories
 * (`rosbag play --loop`, a simulator restart, a clock step).
 */
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sea_target_geolocation {

/// Tolerances of the rule: how far back a stamp may be and still be a reordering.
namespace clock_tolerance {
/// A pose stream (INS, pod) in file order: 0.1 s, five samples at 50 Hz (a sensor's
/// log is in order; reordering of a bracket's width, the default max_gap_s, at most).
constexpr double kPoseStream_s = 0.1;
/// Detections and live messages: the detector's log may be out of order by the
/// tracker's reorder window; at least 1 s.
inline double detections(double reorder_s) { return std::max(1.0, reorder_s); }
}  // namespace clock_tolerance

/// Whether @p stamp is older than @p newest by more than @p tolerance_s.
inline bool clockWentBack(double stamp, double newest, double tolerance_s) { return stamp < newest - tolerance_s; }

/// A clock that went back, where it did (file:line, event) and by how much.
struct ClockJump {
  std::string where;
  double back_s = 0.0;      ///< how far the stamps went back
  double last_stamp = 0.0;  ///< the newest stamp before it (the stream's own clock)
};

/**
 * @brief A recorded stream's stamps in file order. A stamp that goes back beyond the
 * tolerance is `Behind`; if the next stamp returns to the stream's time it was a
 * glitch (that sample alone is refused), if the next one continues from the new time
 * the clock stepped: `AfterJump` for it and every later sample, and jump() says where.
 * A stamp back at the time before the newest one, when that newest one was far ahead,
 * is in order: the one far ahead was the glitch (counted; its own time is left to the
 * matching, which finds no pose there).
 */
class StreamClock {
 public:
  enum class Verdict { InOrder, Behind, AfterJump };
  explicit StreamClock(double tolerance_s) : tolerance_s_(tolerance_s) {}

  /// @p where (called only when the sample is not in order) names the sample.
  template <typename Where>
  Verdict add(double stamp, const Where& where) {
    if (!std::isfinite(stamp)) return Verdict::InOrder;  // (refused for that by the caller)
    if (jump_) return Verdict::AfterJump;
    bool back = clockWentBack(stamp, newest_, tolerance_s_);
    if (back && !behind_ && !clockWentBack(stamp, before_newest_, tolerance_s_)) {
      // Back from a single stamp far ahead, to the time before it: that one was the glitch.
      ++glitches_;
      newest_ = before_newest_;
      back = false;
    }
    if (behind_) {
      behind_ = false;
      if (back) {  // a second sample on the new time: the clock stepped back
        jump_ = ClockJump{behind_where_, newest_ - behind_stamp_, newest_};
        return Verdict::AfterJump;
      }
      ++glitches_;
    }
    if (back) {
      behind_ = true;
      behind_stamp_ = stamp;
      behind_where_ = where();
      return Verdict::Behind;
    }
    if (stamp > newest_) {
      before_newest_ = newest_;
      newest_ = stamp;
    }
    return Verdict::InOrder;
  }
  const std::optional<ClockJump>& jump() const { return jump_; }
  /// Single samples that were behind and followed by samples on the stream's time.
  std::uint64_t glitches() const { return glitches_ + (behind_ ? 1 : 0); }
  double tolerance() const { return tolerance_s_; }

 private:
  double tolerance_s_;
  double newest_ = -INFINITY;
  double before_newest_ = -INFINITY;  ///< the newest stamp before newest_ was set
  bool behind_ = false;
  double behind_stamp_ = 0.0;
  std::string behind_where_;
  std::optional<ClockJump> jump_;
  std::uint64_t glitches_ = 0;
};

/**
 * @brief The same rule live, per input: the newest stamp a job has seen on each of its
 * inputs (INS, pod, detections, …), and whether a new one went back on its own input
 * beyond the tolerance (`rosbag play --loop`, a simulator restarted, a clock step). The
 * job then resets every history it keeps and goes on from the new time; the jumps are
 * counted for its diagnostics. The other inputs come back by about as much soon after:
 * each joins the new time without another reset. An input that is only behind or ahead
 * of the others (on another clock: local time, GPS time, milliseconds) never goes back
 * on itself, so it is no jump; stampUnitWarnings() names it.
 */
class LiveClock {
 public:
  /// @p tolerance_s: clock_tolerance::detections(tracking.reorder_s), in every job.
  explicit LiveClock(double tolerance_s) : tolerance_s_(tolerance_s) {}
  /// True when @p stamp of input @p input went back: the clock starts again from it.
  bool jumpedBack(double stamp, std::size_t input = 0) {
    if (!std::isfinite(stamp)) return false;
    if (input >= inputs_.size()) inputs_.resize(input + 1);
    Input& in = inputs_[input];
    if (!clockWentBack(stamp, in.newest, tolerance_s_)) {
      in.newest = std::max(in.newest, stamp);
      return false;
    }
    const double back = in.newest - stamp;
    in.newest = stamp;
    // (how far two inputs go back at one restart differs by their last and first
    // stamps' spacing: well within the tolerance)
    if (!in.joined && std::abs(back - last_jump_s_) <= tolerance_s_) {
      in.joined = true;
      return false;
    }
    ++jumps_;
    last_jump_s_ = back;
    for (Input& other : inputs_) other.joined = false;
    in.joined = true;
    return true;
  }
  std::uint64_t jumps() const { return jumps_; }
  double lastJumpSeconds() const { return last_jump_s_; }
  double tolerance() const { return tolerance_s_; }

 private:
  struct Input {
    double newest = -INFINITY;
    bool joined = true;  ///< on the time of the last restart (or none yet)
  };
  double tolerance_s_;
  std::vector<Input> inputs_;
  std::uint64_t jumps_ = 0;
  double last_jump_s_ = 0.0;
};

}  // namespace sea_target_geolocation
