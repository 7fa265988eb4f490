#include "sea_target_geolocation/core/frame_sequence.h"

namespace sea_target_geolocation {

void FrameSequence::add(std::int64_t frame) {
  ++images_;
  if (last_) {
    // (In unsigned arithmetic: any two int64 numbers, no overflow.)
    const std::uint64_t step = static_cast<std::uint64_t>(frame) - static_cast<std::uint64_t>(*last_);
    const bool forward = frame > *last_;
    if (forward && step <= static_cast<std::uint64_t>(kMaxSkip)) {
      skipped_ += step - 1;
    } else {
      ++restarts_;
    }
  }
  last_ = frame;
}

}  // namespace sea_target_geolocation
