/**
 * @file frame_sequence.h
 * @brief The frame numbers of detection images as they arrive, and what their gaps
 * say: images that never arrived, a numbering that started again.
 */
#pragma once

#include <cstdint>
#include <optional>

namespace sea_target_geolocation {

/**
 * @brief Counts the gaps in a stream of frame numbers. A step of +1 is the next image;
 * a larger step up to kMaxSkip skips that many numbers (images lost on the way, or
 * images a detector sent nothing for); a step back, a repeat or a jump further than
 * kMaxSkip is a restart of the numbering (a detector restarted, images out of order),
 * counted apart and not as lost images.
 */
class FrameSequence {
 public:
  static constexpr std::int64_t kMaxSkip = 100000;  ///< 55 min at 30 Hz

  /// Continues from @p frame, the last number an earlier instance saw: the first
  /// add() then counts the numbers in between as skipped.
  void resumeAfter(std::int64_t frame) { last_ = frame; }
  void add(std::int64_t frame);

  std::uint64_t images() const { return images_; }
  std::uint64_t skipped() const { return skipped_; }
  std::uint64_t restarts() const { return restarts_; }
  std::optional<std::int64_t> last() const { return last_; }

 private:
  std::optional<std::int64_t> last_;
  std::uint64_t images_ = 0, skipped_ = 0, restarts_ = 0;
};

}  // namespace sea_target_geolocation
