/**
 * @file image_times.h
 * @brief Whether a detection's stamp can be an image time (docs/reliability.md,
 * "Clocks"), checked in input order, one rule offline and live: a stamp shared by two
 * frame numbers is no image time (a detector stamping whole seconds, or one frozen
 * stamp for every frame), and an image stamp that goes back beyond the detector's
 * reorder window is a clock jump (stream_clock.h): after one, the detections are on a
 * clock whose offset to the INS and pod is unknown.
 */
#pragma once

#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/stream_clock.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/estimation/unit_checks.h"

namespace sea_target_geolocation {

/// What the checks found over a stream of images, for the report.
struct ImageTimesSummary {
  std::uint64_t images = 0;
  std::uint64_t shared_images = 0;     ///< images whose stamp another frame number carries too
  std::uint64_t shared_detections = 0;
  double quantum_s = NAN;              ///< smallest step between distinct image stamps
  double frame_period_s = NAN;         ///< from the frame numbers: time / frames
  std::optional<ClockJump> jump;
  std::uint64_t glitches = 0;          ///< images alone behind the stream's time
  std::uint64_t after_jump = 0;        ///< detections refused after a jump (or in a glitch)
  PixelExtent pixels;                  ///< of every detection that parsed (unit_checks.h)
  StampExtent stamps;                  ///< of the same
  std::vector<std::string> notes;      ///< the detection source's (DetectionSource::notes)
  bool any() const { return shared_images > 0 || jump || glitches > 0 || !notes.empty(); }
  /// A sentence for the report (empty when nothing was found).
  std::string describe(const std::string& source) const;
};

/**
 * @brief The detections of a recording with the image-time checks applied: the same
 * records in the same order, those whose stamp cannot be an image time marked
 * (DetectionRecord::refused: INVALID_INPUT for a shared stamp, NO_POSE around a clock
 * jump). The first frame on a stamp waits until the next stamp shows whether another
 * frame shares it; at most kMaxWaiting records wait.
 */
class CheckedDetections : public DetectionSource {
 public:
  /// @p where names a record for messages; @p reorder_s is tracking.reorder_s.
  CheckedDetections(DetectionSource& in, double reorder_s, std::function<std::string(const DetectionRecord&)> where);
  const DetectionRecord* next() override;
  double progress() const override { return in_.progress(); }
  const ImageTimesSummary& summary() const { return summary_; }
  static constexpr std::size_t kMaxWaiting = 1 << 16;

 private:
  void startImage(const DetectionRecord& first);
  void mark(DetectionRecord& r) const;
  /// The records of the current image are decided: marked, and ready to give out.
  void decideWaiting();
  std::size_t waiting() const { return queue_.size() - decided_; }
  DetectionSource& in_;
  std::function<std::string(const DetectionRecord&)> where_;
  StreamClock clock_;
  ImageTimesSummary summary_;
  /// In input order: the first decided_ records are decided (marked, to give out); the
  /// rest are the current image's, until it is known whether another frame shares its stamp.
  std::deque<DetectionRecord> queue_;
  std::size_t decided_ = 0;
  bool returned_ = false;  ///< the front was given out by the last next()
  bool have_image_ = false;
  double stamp_ = NAN;                     ///< of the current image
  std::int64_t frame_ = 0;
  bool shared_ = false;                    ///< the current stamp carries two frame numbers
  const char* clock_refusal_ = nullptr;    ///< NO_POSE reason of the current image, if any
  std::optional<std::pair<double, std::int64_t>> first_, last_;  ///< (stamp, frame)
  double previous_stamp_ = NAN;
};

}  // namespace sea_target_geolocation
