#include "sea_target_geolocation/estimation/pose_timeline.h"

#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/core/text.h"
#include "sea_target_geolocation/core/timeline.h"

namespace sea_target_geolocation {

namespace {

/// The filtered line of sight is always interpolated (held within max_gap_s past its
/// ends), whatever time_matching.mode says of the INS and pod.
TimeMatchingConfig interpolating(TimeMatchingConfig c) {
  c.mode = MatchMode::Interpolate;
  return c;
}

/// The NO_POSE reason of the images after a stream's clock jump (interned).
const char* endOfStream(const char* stream, const ClockJump& jump) {
  return internText(std::string("the ") + stream + " clock went back " + fixed(jump.back_s, 3) + " s at " + jump.where +
                    ": no later " + stream + " sample is used (their offset to the image clock is unknown)");
}

}  // namespace

PoseGeometry poseGeometry(const Geolocator& locator, const ImagePose& pose) {
  if (!pose.ok()) {
    PoseGeometry g;
    g.status = pose.status;
    g.detail = pose.why;
    return g;
  }
  if (pose.line_of_sight) return locator.prepare(*pose.platform, pose.pod, rotationFromLosAttitude(*pose.line_of_sight));
  return locator.prepare(*pose.platform, pose.pod);
}

PoseTimeline::PoseTimeline(const Config& config, LineOfSight line_of_sight)
    : config_(config),
      line_of_sight_(line_of_sight),
      ins_(config.time_matching.ins_offset_s, config.time_matching),
      pod_(config.time_matching.pod_offset_s, config.time_matching),
      los_(0.0, interpolating(config.time_matching), EndPolicy::Hold),
      filter_(config.filter) {}

PoseTimeline PoseTimeline::recorded(const Config& config, const RecordedStreams& streams, bool with_filter,
                                    const FilteredCallback& on_filtered) {
  const TimeMatchingConfig& tm = config.time_matching;
  PoseTimeline timeline(config, with_filter && config.filter.enabled ? LineOfSight::Filter : LineOfSight::None);
  timeline.ins_ = InsMatcher(streams.ins, tm.ins_offset_s, tm, streams.rejected_ins.refused);
  timeline.pod_ = PodMatcher(streams.pod, tm.pod_offset_s, tm, streams.rejected_pod.refused);
  if (const auto& jump = streams.ins_clock.jump()) timeline.ins_.endWith(endOfStream("INS", *jump));
  if (const auto& jump = streams.pod_clock.jump()) timeline.pod_.endWith(endOfStream("pod", *jump));
  timeline.ended_ = true;
  timeline.on_filtered = on_filtered;
  timeline.runFilter();
  return timeline;
}

void PoseTimeline::addIns(const InsSample& sample) {
  ins_.add(sample);
  runFilter();
}

void PoseTimeline::addPod(const PodSample& sample) {
  // (A sample behind the filter's last measurement is never measured: live only.)
  if (line_of_sight_ == LineOfSight::Filter && sample.stamp + config_.time_matching.pod_offset_s <= last_filtered_) {
    ++late_for_filter_;
  }
  pod_.add(sample);
  runFilter();
}

void PoseTimeline::addLineOfSight(const LosSample& sample) { los_.add(sample); }

void PoseTimeline::runFilter(double assume_ended_until) {
  if (line_of_sight_ != LineOfSight::Filter) return;
  const auto& pods = pod_.samples();
  for (auto next = pods.begin() + static_cast<std::ptrdiff_t>(timeline::firstAfter(pods, last_filtered_));
       next != pods.end(); ++next) {
    const double t = next->stamp;
    const auto ins = ins_.at(t, {ended_ || t <= assume_ended_until, pod_.newest()});
    if (!ins.final) break;
    last_filtered_ = t;
    if (!ins.ok) continue;  // no INS at this pod time: no measurement
    const LosAttitude measured = losAttitudeFromRotation(enuFromCamera(config_, ins.value, next->pod));
    const LosAttitude filtered = filter_.update(t, measured);
    los_.add({t, filtered});
    if (on_filtered) on_filtered(t, measured, filtered);
  }
}

void PoseTimeline::forgetOld() {
  const double newest = std::max(ins_.newest(), pod_.newest());
  if (std::isfinite(newest)) forgetBefore(newest - kLiveHistory_s);
}

void PoseTimeline::forgetBefore(double t) {
  ins_.forgetBefore(t);
  pod_.forgetBefore(t);
  los_.forgetBefore(t);
}

ImagePose PoseTimeline::at(double t, bool assume_ended) const {
  ImagePose pose;
  const bool ended = ended_ || assume_ended;
  auto waiting = [&pose](double ready_at) {
    pose.final = false;
    pose.ready_at = ready_at;
    return pose;
  };
  // In this order, as the reasons are given: the INS, the pod, the line of sight. Each
  // is final before the next is asked (a later failure must not hide an earlier one).
  const auto ins = ins_.at(t, {ended, pod_.newest()});
  if (!ins.final) return waiting(ins.ready_at);
  if (!ins.ok) {
    pose.why = ins.why;
    return pose;
  }
  pose.platform = ins.value;
  const auto pod = pod_.at(t, {ended, ins_.newest()});
  if (!pod.final) return waiting(pod.ready_at);
  if (!pod.ok) {
    pose.why = pod.why;
    return pose;
  }
  pose.pod = pod.value;
  if (line_of_sight_ != LineOfSight::None) {
    const auto los = los_.at(t, {ended, -INFINITY});
    if (!los.final) return waiting(los.ready_at);
    if (!los.ok) {
      pose.why = "no filtered line of sight at this time";
      return pose;
    }
    pose.line_of_sight = los.value;
  }
  pose.status = Status::Ok;
  return pose;
}

}  // namespace sea_target_geolocation
