#include "sea_target_geolocation/estimation/image_times.h"

#include <algorithm>
#include <iterator>
#include <sstream>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/core/text.h"

namespace sea_target_geolocation {

namespace {

constexpr const char* kSharedStamp =
    "the image stamp is shared by two frame numbers: it is no image time (stamps coarser than the frames)";
constexpr const char* kGlitch = "the image stamp is behind the detections' time (a clock glitch)";

}  // namespace

std::string ImageTimesSummary::describe(const std::string& source) const {
  std::ostringstream out;
  if (shared_images > 0) {
    out << source << ": " << shared_images << " images (" << shared_detections
        << " detections) share their stamp with another frame number";
    if (std::isfinite(quantum_s)) out << "; the stamps step by " << fixed(quantum_s, 3) << " s or more";
    if (std::isfinite(frame_period_s)) out << " while the frames come every " << fixed(frame_period_s, 3) << " s";
    out << ": such a stamp is no image time, those detections are INVALID_INPUT.";
  }
  for (const std::string& note : notes) out << (out.tellp() > 0 ? " " : "") << note << ".";
  if (jump) {
    out << (out.tellp() > 0 ? " " : "") << source << ": the detection stamps went back " << fixed(jump->back_s, 3)
        << " s at " << jump->where << ": the " << after_jump
        << " detections from there on are NO_POSE (their offset to the INS and pod clocks is unknown).";
  } else if (glitches > 0) {
    out << (out.tellp() > 0 ? " " : "") << source << ": " << glitches
        << " images stamped behind the detections' time (glitches): NO_POSE.";
  }
  return out.str();
}

CheckedDetections::CheckedDetections(DetectionSource& in, double reorder_s,
                                     std::function<std::string(const DetectionRecord&)> where)
    : in_(in), where_(std::move(where)), clock_(clock_tolerance::detections(reorder_s)) {}

void CheckedDetections::mark(DetectionRecord& r) const {
  if (!r.parsed()) return;
  if (shared_) {
    r.refused = kSharedStamp;
    r.refused_status = Status::InvalidInput;
  } else if (clock_refusal_) {
    r.refused = clock_refusal_;
    r.refused_status = Status::NoPose;
  }
}

void CheckedDetections::startImage(const DetectionRecord& first) {
  const double stamp = first.detection.stamp;
  ++summary_.images;
  if (std::isfinite(previous_stamp_) && stamp > previous_stamp_) {
    summary_.quantum_s = std::isfinite(summary_.quantum_s) ? std::min(summary_.quantum_s, stamp - previous_stamp_)
                                                           : stamp - previous_stamp_;
  }
  previous_stamp_ = stamp;
  if (!first_) first_.emplace(stamp, first.detection.frame);
  last_.emplace(stamp, first.detection.frame);
  const bool jumped = clock_.jump().has_value();
  switch (clock_.add(stamp, [&] { return where_(first); })) {
    case StreamClock::Verdict::InOrder:
      clock_refusal_ = nullptr;
      break;
    case StreamClock::Verdict::Behind:
      clock_refusal_ = kGlitch;
      break;
    case StreamClock::Verdict::AfterJump:
      if (!jumped) {
        const ClockJump& j = *clock_.jump();
        clock_refusal_ = internText("the detection stamps went back " + fixed(j.back_s, 3) + " s at " + j.where +
                                    ": their offset to the INS and pod clocks is unknown");
      }
      break;
  }
  have_image_ = true;
  stamp_ = stamp;
  frame_ = first.detection.frame;
  shared_ = false;
}

void CheckedDetections::decideWaiting() {
  for (std::size_t i = decided_; i < queue_.size(); ++i) mark(queue_[i]);
  decided_ = queue_.size();
}

const DetectionRecord* CheckedDetections::next() {
  if (returned_) {  // the record given out last time
    queue_.pop_front();
    --decided_;
    returned_ = false;
  }
  for (;;) {
    if (decided_ > 0) {
      const DetectionRecord& r = queue_.front();
      if (r.refused && r.refused_status == Status::NoPose) ++summary_.after_jump;
      returned_ = true;
      return &r;
    }
    const DetectionRecord* r = in_.next();
    if (!r) {
      if (queue_.empty()) break;
      decideWaiting();
      continue;
    }
    if (!r->parsed()) {
      queue_.push_back(*r);
      if (waiting() == 1) decided_ = queue_.size();  // nothing of an image waits before it
      continue;
    }
    summary_.pixels.add(r->detection.pixel);
    summary_.stamps.add(r->detection.stamp);
    if (!have_image_ || !(r->detection.stamp == stamp_)) {
      decideWaiting();  // the image before: decided, no other frame on its stamp
      startImage(*r);
      queue_.push_back(*r);
      continue;
    }
    if (r->detection.frame != frame_) {  // another frame on the same stamp
      if (!shared_) {
        shared_ = true;
        ++summary_.shared_images;  // (the first frame on the stamp)
        for (std::size_t i = decided_; i < queue_.size(); ++i) summary_.shared_detections += queue_[i].parsed();
      }
      ++summary_.shared_images;
      frame_ = r->detection.frame;
    }
    if (shared_) ++summary_.shared_detections;
    queue_.push_back(*r);
    if (shared_ || waiting() >= kMaxWaiting) decideWaiting();
  }
  summary_.notes = in_.notes();
  summary_.glitches = clock_.glitches();
  summary_.jump = clock_.jump();
  if (first_ && last_ && last_->second != first_->second) {
    summary_.frame_period_s = (last_->first - first_->first) / static_cast<double>(last_->second - first_->second);
  }
  return nullptr;
}

}  // namespace sea_target_geolocation
