#include "sea_target_geolocation/pipeline.h"

#include "sea_target_geolocation/pose_timeline.h"
#include "sea_target_geolocation/truth.h"

namespace sea_target_geolocation {

Pipeline::Pipeline(const Config& config, Model model) : config_(config), model_(model), locator_(config) {}

Pipeline::RunSummary Pipeline::run(const RecordedStreams& streams, const TruthTable* truth,
                                   const std::function<void(const DetectionOutcome&)>& sink,
                                   const std::function<void(double)>& progress) const {
  DetectionList detections(streams.detections);
  return run(streams, detections, truth, sink, progress);
}

Pipeline::RunSummary Pipeline::run(const RecordedStreams& streams, DetectionSource& detections, const TruthTable* truth,
                                   const std::function<void(const DetectionOutcome&)>& sink,
                                   const std::function<void(double)>& progress) const {
  RunSummary summary;
  FilteredAttitudes& filtered = summary.filter_output;
  const PoseTimeline timeline = PoseTimeline::recorded(
      config_, streams, true, [&filtered](double t, const LosAttitude& measured, const LosAttitude& out) {
        filtered.stamps.push_back(t);
        filtered.attitudes.push_back(out);
        filtered.measured.push_back(measured);
      });
  summary.ins = timeline.ins().repairs();
  summary.pod = timeline.pod().repairs();
  summary.ins_used = timeline.ins().size();
  summary.pod_used = timeline.pod().size();
  summary.filtered = timeline.filtered();
  summary.nis = timeline.filter().nis();

  // Detections of one image share a stamp: its pose is prepared once.
  double cached_stamp = NAN;
  ImagePose image;
  PoseGeometry pose;
  std::size_t i = 0;
  for (const DetectionRecord* next; (next = detections.next()) != nullptr; ++i) {
    const DetectionRecord& record = *next;
    if (progress && (i & 0xFFFF) == 0) progress(detections.progress());
    DetectionOutcome outcome;
    outcome.record = &record;
    if (!record.parsed()) {
      outcome.result.status = Status::InvalidInput;
      outcome.result.detail = record.parseError().c_str();
      sink(outcome);
      continue;
    }
    const Detection& d = record.detection;
    if (!(d.stamp == cached_stamp)) {
      cached_stamp = d.stamp;
      image = timeline.at(d.stamp);
      pose = poseGeometry(locator_, image);
    }
    outcome.platform = image.platform;
    outcome.result = locator_.locate(pose, d.pixel, std::nullopt, model_);
    if (truth) {
      outcome.truth = truth->at(d.target_id, d.stamp);
      if (outcome.truth && outcome.result.ok()) {
        outcome.error = compareWithTruth(outcome.result, *outcome.platform, *outcome.truth);
      }
    }
    sink(outcome);
  }
  if (progress) progress(1.0);
  return summary;
}

}  // namespace sea_target_geolocation
