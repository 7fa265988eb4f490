#include "sea_target_geolocation/app/pipeline.h"

#include <array>
#include <future>

#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/io/truth.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation {

Pipeline::Pipeline(const Config& config, Model model) : config_(config), model_(model), locator_(config, loadGeoidGrids(config)) {}

Pipeline::RunSummary Pipeline::run(const RecordedStreams& streams, const TruthTable* truth,
                                   const std::function<void(const DetectionOutcome&)>& sink,
                                   const std::function<void(double)>& progress) const {
  DetectionList detections(streams.detections);
  return run(streams, detections, truth, sink, progress);
}

Pipeline::RunSummary Pipeline::run(const RecordedStreams& streams, DetectionSource& recorded, const TruthTable* truth,
                                   const std::function<void(const DetectionOutcome&)>& sink,
                                   const std::function<void(double)>& progress) const {
  RunSummary summary;
  // Whether each stamp can be an image time, in input order (image_times.h).
  CheckedDetections detections(recorded, config_.tracking.reorder_s,
                               [&streams](const DetectionRecord& r) { return streams.where(r); });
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

  if (jobs_ <= 1) {
    PoseCache cache;
    std::size_t i = 0;
    for (const DetectionRecord* next; (next = detections.next()) != nullptr; ++i) {
      if (progress && (i & 0xFFFF) == 0) progress(detections.progress());
      sink(outcomeOf(*next, timeline, truth, cache));
    }
  } else {
    runInParallel(timeline, detections, truth, sink, progress);
  }
  if (progress) progress(1.0);
  summary.image_times = detections.summary();
  return summary;
}

DetectionOutcome Pipeline::outcomeOf(const DetectionRecord& record, const PoseTimeline& timeline,
                                     const TruthTable* truth, PoseCache& cache) const {
  DetectionOutcome outcome;
  outcome.record = &record;
  if (!record.parsed()) {
    outcome.result.status = Status::InvalidInput;
    outcome.result.detail = record.parseError().c_str();
    return outcome;
  }
  if (record.refused) {
    outcome.result.status = record.refused_status;
    outcome.result.detail = record.refused;
    return outcome;
  }
  const Detection& d = record.detection;
  // Detections of one image share a stamp: its pose is prepared once.
  if (!(d.stamp == cache.stamp)) {
    cache.stamp = d.stamp;
    cache.image = timeline.at(d.stamp);
    cache.pose = poseGeometry(locator_, cache.image);
    cache.surface_height_m = surface_at_ ? surface_at_(d.stamp) : std::nullopt;
  }
  outcome.platform = cache.image.platform;
  outcome.result = locator_.locate(cache.pose, d.pixel, cache.surface_height_m, model_, d.range_m);
  if (truth) {
    // The detection's truth target (truth_detections.csv names it; else its id's).
    outcome.object = truth->objectOf(d.frame, d.target_id);
    const auto truth_point = outcome.object ? truth->ecefAt(*outcome.object, d.stamp) : std::nullopt;
    if (truth_point) outcome.truth = GeodeticPoint{truth_point->lat_deg, truth_point->lon_deg, truth_point->height_m};
    if (truth_point && outcome.result.ok()) {
      // The platform as the locator placed it (ellipsoidal height, ECEF, normal).
      const PoseGeometry& p = cache.pose;
      outcome.error = compareWithTruth(outcome.result, {p.lat_deg, p.lon_deg, p.height_m, p.ecef, p.ecef_from_enu.col(2)},
                                       *truth_point);
    }
  }
  return outcome;
}

void Pipeline::runInParallel(const PoseTimeline& timeline, DetectionSource& detections, const TruthTable* truth,
                             const std::function<void(const DetectionOutcome&)>& sink,
                             const std::function<void(double)>& progress) const {
  // Batches of records, copied out of the source (its record lives until the next
  // call). While this thread hands batch k to the sink in input order, jobs − 1
  // workers locate batch k + 1, each a contiguous share of it. Every outcome is the
  // one the single-threaded loop computes (a share's pose cache starts empty, and a
  // pose prepared twice is the same pose), so the outputs are byte-identical.
  constexpr std::size_t kBatch = 4096;
  const std::size_t workers = static_cast<std::size_t>(jobs_ - 1);
  struct Batch {
    std::vector<DetectionRecord> records;
    std::vector<DetectionOutcome> outcomes;
  };
  std::array<Batch, 2> batches;
  auto read = [&](Batch& batch) {
    batch.records.clear();
    while (batch.records.size() < kBatch) {
      const DetectionRecord* next = detections.next();
      if (!next) break;
      batch.records.push_back(*next);
    }
    batch.outcomes.resize(batch.records.size());
    return !batch.records.empty();
  };
  auto locate = [&](Batch& batch) {
    std::vector<std::future<void>> shares;
    const std::size_t n = batch.records.size(), per = (n + workers - 1) / workers;
    for (std::size_t from = 0; from < n; from += per) {
      const std::size_t to = std::min(n, from + per);
      shares.push_back(std::async(std::launch::async, [this, &batch, &timeline, truth, from, to] {
        PoseCache cache;
        for (std::size_t k = from; k < to; ++k) batch.outcomes[k] = outcomeOf(batch.records[k], timeline, truth, cache);
      }));
    }
    return shares;
  };
  std::size_t current = 0;
  bool more = read(batches[current]);
  std::vector<std::future<void>> pending = locate(batches[current]);
  while (more) {
    for (auto& share : pending) share.get();  // rethrows a worker's exception here
    Batch& ready = batches[current];
    Batch& next = batches[1 - current];
    const bool next_more = read(next);
    pending = next_more ? locate(next) : std::vector<std::future<void>>{};
    if (progress) progress(detections.progress());
    for (const DetectionOutcome& outcome : ready.outcomes) sink(outcome);
    current = 1 - current;
    more = next_more;
  }
}

}  // namespace sea_target_geolocation
