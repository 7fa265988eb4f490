#include "sea_target_geolocation/reporting/track_log.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sea_target_geolocation/geometry/map_shapes.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/stream_csv.h"

namespace sea_target_geolocation {

namespace {

// The truth's drift is its track's displacement over this span around the row's time.
constexpr double kTruthVelocitySpan_s = 1.0;

/// East/north of @p p on the tangent plane at @p at.
Eigen::Vector2d eastNorth(const GeodeticPoint& at, const GeodeticPoint& p) {
  const TangentPlane plane(at.lat_deg, at.lon_deg, at.height_m);
  double e, n, u;
  plane.forward(p.lat_deg, p.lon_deg, p.height_m, e, n, u);
  return {e, n};
}

/// The truth's drift at @p stamp, from its track (central where it can, one-sided at
/// the ends); zero for a static target; nothing outside its track.
std::optional<Eigen::Vector2d> truthVelocity(const TruthTable& truth, std::int64_t id, double stamp) {
  if (truth.isStatic(id)) return Eigen::Vector2d::Zero();
  const double h = kTruthVelocitySpan_s / 2.0;
  auto before = truth.at(id, stamp - h);
  auto after = truth.at(id, stamp + h);
  double span = kTruthVelocitySpan_s;
  if (!before) before = truth.at(id, stamp), span = h;
  if (!after) after = truth.at(id, stamp), span = h;
  if (!before || !after || (!truth.at(id, stamp - h) && !truth.at(id, stamp + h))) return std::nullopt;
  return eastNorth(*before, *after) / span;
}

}  // namespace

double TrackAccuracy::velocityRms() const { return vel_rows ? std::sqrt(vel_sq_sum / vel_rows) : 0.0; }

TrackLog::TrackLog(const TrackingConfig& config, const TruthTable* truth, RowSink sink)
    : config_(config), truth_(truth), tracker_(config), window_(config.reorder_s), sink_(std::move(sink)) {
  tracker_.on_dropped = [this](const TrackState& s) {
    if (!detailed(s.target_id)) return;
    latest_[s.target_id] = s;
    lost_.insert(s.target_id);
  };
  // What a track that never became one held: gone with it (memory stays bounded however
  // many ids the detector makes up).
  tracker_.on_unconfirmed = [this](std::int64_t id) {
    resolve(id, std::nullopt);
    if (detailed_.count(id)) return;
    sums_.erase(id);
    target_truth_.erase(id);
    platform_.erase(id);
    objects_.erase(id);
  };
  tracker_.on_confirmed = [this](std::int64_t key, std::int64_t id) { onConfirmed(key, id); };
  tracker_.on_merged = [this](std::int64_t from, std::int64_t into) { onMerged(from, into); };
  if (truth_ && config.association == Association::Position && config.output_interval_s > 0.0) {
    score_.emplace(*truth_, config.output_interval_s);
  }
}

namespace {

/// Moves the entry of @p from to @p into (`position`: a tentative track's detail to its id).
template <typename Map>
void rename(Map& map, std::int64_t from, std::int64_t into) {
  auto node = map.extract(from);
  if (node.empty()) return;
  node.key() = into;
  map.insert(std::move(node));
}

/// A tentative `position` track's key (far below any id: target_tracker.h).
bool isKey(std::int64_t track) { return track < std::numeric_limits<std::int64_t>::min() / 4; }

}  // namespace

void TrackLog::onConfirmed(std::int64_t key, std::int64_t id) {
  resolve(key, id);
  rename(sums_, key, id);
  rename(target_truth_, key, id);
  rename(platform_, key, id);
  rename(objects_, key, id);
  if (detailed_.erase(key)) detailed_.insert(id);
}

void TrackLog::onMerged(std::int64_t from, std::int64_t into) {
  // The detections that fed the merged track fed the one it joined.
  if (isKey(into)) {
    auto found = waiting_ids_.find(from);
    if (found != waiting_ids_.end()) {
      auto& to = waiting_ids_[into];
      to.insert(to.end(), found->second.begin(), found->second.end());
      waiting_ids_.erase(from);
    }
  } else {
    resolve(from, into);
  }
  if (isKey(from)) tracker_.on_unconfirmed(from);  // (its detail goes; its seqs are told already)
}

void TrackLog::resolve(std::int64_t track, std::optional<std::int64_t> id) {
  const auto found = waiting_ids_.find(track);
  if (found == waiting_ids_.end()) return;
  if (id_sink_) {
    for (std::uint64_t seq : found->second) id_sink_(seq, id);
  }
  waiting_ids_.erase(found);
}

bool TrackLog::detailed(std::int64_t id) {
  if (detailed_.count(id)) return true;
  if (detailed_.size() >= kMaxTargets) return false;
  detailed_.insert(id);
  return true;
}

void TrackLog::add(const DetectionOutcome& outcome, std::uint64_t seq) {
  const Geolocation& g = outcome.result;
  if (!g.ok()) return;
  Located l;
  l.seq = seq;
  l.object = outcome.object;
  l.m.stamp = outcome.record->detection.stamp;
  l.m.target_id = outcome.record->detection.target_id;
  l.m.position = {g.lat_deg, g.lon_deg, g.height_m};
  l.m.covariance = g.covariance();
  l.m.correlated_covariance = g.correlated_covariance;
  l.m.image_area_m2 = g.image_area_m2;
  l.ecef = g.ecef;
  if (outcome.error) l.error_m = outcome.error->error_m;
  if (outcome.platform) l.platform = {outcome.platform->lat_deg, outcome.platform->lon_deg, outcome.platform->height_m};
  window_.add(l.m.stamp, std::move(l), [this](Located ready) { take(std::move(ready)); });
}

void TrackLog::emit(const TrackState& s) {
  const bool detail = detailed(s.target_id);
  Row row{s, truth_ && detail ? evaluate(s, *truth_) : std::nullopt, {}};
  const auto p = platform_.find(s.target_id);
  row.platform = p != platform_.end() ? p->second : last_platform_;
  if (row.truth) account(*row.truth);
  if (detail) points_[s.target_id].push_back({s.stamp, s.position.lat_deg, s.position.lon_deg});
  ++row_count_;
  if (!rows_now_.empty() && !(rows_now_.front().stamp == s.stamp)) {
    monitor_.addRows(rows_now_);
    rows_now_.clear();
  }
  rows_now_.push_back(s);
  if (score_) score_->row(s);
  if (sink_) sink_(row);
}

void TrackLog::take(Located l) {
  if (!image_.empty() && !(l.m.stamp == image_.front().m.stamp)) trackImage();
  image_.push_back(std::move(l));
}

void TrackLog::trackImage() {
  const double stamp = image_.front().m.stamp;
  tracker_.advanceTo(stamp, [this](const TrackState& s) { emit(s); });
  if (score_) score_->advance(stamp);
  last_stamp_ = std::max(last_stamp_.value_or(stamp), stamp);
  std::vector<TrackMeasurement> measurements;
  measurements.reserve(image_.size());
  for (const Located& l : image_) measurements.push_back(l.m);
  const std::vector<FedTrack> fed = tracker_.addImage(measurements);
  checkHealth(stamp, fed);
  for (std::size_t i = 0; i < image_.size(); ++i) {
    if (score_) score_->seen(image_[i].object, stamp);
    bookkeep(image_[i], fed[i]);
  }
  image_.clear();
}

void TrackLog::checkHealth(double stamp, const std::vector<FedTrack>& fed) {
  monitor_.add(stamp, fed);
  if (!health_.seconds.empty() && stamp < health_.seconds.back().first + 1.0) return;
  const CalibrationHealth h = monitor_.health();
  health_.seconds.emplace_back(stamp, h);
  if (!h.enough && !h.landmarks_enough) return;
  auto beyond = [](const CalibrationHealth& x) {
    return std::max(x.enough ? x.mean_nis : 0.0, x.landmarks_enough ? x.landmark_mean_nis : 0.0);
  };
  if ((!health_.worst.enough && !health_.worst.landmarks_enough) || beyond(h) > beyond(health_.worst)) health_.worst = h;
  if (!h.warn) return;
  ++health_.warnings;
  if (!health_.first_warning) health_.first_warning = stamp;
}

void TrackLog::bookkeep(const Located& l, const FedTrack& fed) {
  const bool by_position = config_.association == Association::Position;
  if (by_position && id_sink_) {
    // The track id results.csv gives the detection: now, later (tentative) or none.
    if (fed.update != TrackUpdate::Started && fed.update != TrackUpdate::Updated) {
      id_sink_(l.seq, std::nullopt);
    } else if (fed.confirmed) {
      id_sink_(l.seq, fed.track);
    } else {
      waiting_ids_[fed.track].push_back(l.seq);
    }
  }
  if (fed.update == TrackUpdate::Late || fed.update == TrackUpdate::Capped || fed.update == TrackUpdate::NoId ||
      fed.update == TrackUpdate::Vague) {
    return;
  }
  if (score_ && fed.confirmed && fed.update != TrackUpdate::Outlier) score_->tracked(l.object, l.m.stamp);
  const std::int64_t id = by_position && fed.update == TrackUpdate::Outlier ? 0 : fed.track;
  last_platform_ = l.platform;
  // A target gets its detail when its track is confirmed, while there is room.
  if (fed.confirmed && !fed.was_confirmed && !detailed(id)) {
    ++beyond_limit_;
    tracker_.on_unconfirmed(id);  // (its tentative detail goes)
  }
  if (fed.confirmed && !detailed_.count(id)) {
    if (fed.row) emit(*fed.row);
    return;
  }
  if (truth_ && id != 0) {
    // The plain average of the target's detections, for the comparison.
    auto& [sum, count] = sums_[id];
    if (fed.update == TrackUpdate::Started) sum.setZero(), count = 0;
    sum += l.ecef;
    ++count;
  }
  // (accuracy_.single_frame_m, their union, is formed in finish().)
  if (l.error_m && id != 0) target_truth_[id].single_frame_m.add(*l.error_m);
  if (fed.update == TrackUpdate::Outlier) return;
  platform_[id] = l.platform;
  if (l.object) objects_[id] = *l.object;
  if (fed.row) emit(*fed.row);
}

void TrackLog::finish() {
  window_.flush([this](Located ready) { take(std::move(ready)); });
  if (!image_.empty()) trackImage();
  // The tracks still tentative at the end were never confirmed: their detections fed none.
  while (!waiting_ids_.empty()) resolve(waiting_ids_.begin()->first, std::nullopt);
  if (!last_stamp_) return;
  tracker_.advanceTo(*last_stamp_, [this](const TrackState& s) { emit(s); });
  if (score_) score_->advance(*last_stamp_);
  // Each target's latest state: of its live track, else of the last one dropped.
  for (const TrackState& s : tracker_.latest()) {
    if (!detailed(s.target_id)) continue;
    latest_[s.target_id] = s;
    lost_.erase(s.target_id);
  }
  if (truth_) {
    for (const auto& [id, state] : latest_) target_truth_[id].latest = evaluate(state, *truth_);
  }
  accuracy_.single_frame_m = {};
  for (const auto& [id, target] : target_truth_) accuracy_.single_frame_m.merge(target.single_frame_m);
}

std::optional<TrackTruthError> TrackLog::evaluate(const TrackState& s, const TruthTable& truth) const {
  // The truth target of the track's latest detection.
  const auto object = objects_.find(s.target_id);
  if (object == objects_.end()) return std::nullopt;
  const auto at = truth.at(object->second, s.stamp);
  const auto velocity = truthVelocity(truth, object->second, s.stamp);
  if (!at || !velocity) return std::nullopt;
  TrackTruthError e;
  e.age_s = s.stamp - s.first_fix;
  e.error_m = geodesicDistance(s.position.lat_deg, s.position.lon_deg, at->lat_deg, at->lon_deg);
  e.vel_error_mps = (Eigen::Vector2d(s.vel_east_mps, s.vel_north_mps) - *velocity).norm();
  const Eigen::Vector2d d = eastNorth(s.position, *at);
  e.nees = d.dot(s.position_covariance.ldlt().solve(d));
  const auto& [sum, count] = sums_.at(s.target_id);  // (kept whenever there is truth)
  const GeodeticPoint mean = geodeticFromEcef(Eigen::Vector3d(sum / static_cast<double>(count)));
  e.average_error_m = geodesicDistance(mean.lat_deg, mean.lon_deg, at->lat_deg, at->lon_deg);
  return e;
}

void TrackLog::account(const TrackTruthError& e) {
  for (TrackAccuracy::ByAge& bin : accuracy_.by_age) {
    if (e.age_s < bin.from_s) continue;
    bin.track_m.add(e.error_m);
    bin.average_m.add(e.average_error_m);
  }
  if (e.age_s >= TrackAccuracy::kVelocityAge_s) {
    accuracy_.vel_sq_sum += e.vel_error_mps * e.vel_error_mps;
    ++accuracy_.vel_rows;
  }
  accuracy_.nees_sum += e.nees;
  ++accuracy_.rows;
  // Inside the 95 % ellipse (map_shapes.h) when the NEES is below its χ²₂ radius squared.
  if (e.nees <= kEllipse95Scale * kEllipse95Scale) ++accuracy_.inside95;
}

std::string TrackLog::csvHeader() const {
  std::string out =
      "stamp,target_id,lat_deg,lon_deg,vel_east_mps,vel_north_mps,speed_mps,course_deg,sigma_east_m,sigma_north_m,"
      "corr_east_north,cep95_m,detections,rejected";
  if (truth_) out += ",error_m,vel_error_mps,nees,average_error_m";
  // (the column added with association by position comes last: tools reading by
  // position keep working)
  out += config_.association == Association::Position ? ",detector_id\n" : "\n";
  return out;
}

void TrackLog::appendCsv(std::string& out, const Row& row) const {
  const TrackState& s = row.state;
  appendStamp(out, s.stamp);
  out += ',' + std::to_string(s.target_id) + ',';
  appendFixed(out, s.position.lat_deg, 9);
  out += ',';
  appendFixed(out, s.position.lon_deg, 9);
  for (const auto& [value, decimals] : {std::pair{s.vel_east_mps, 4}, {s.vel_north_mps, 4}, {s.speed(), 4},
                                        {s.courseDeg(), 2}, {s.sigmaEast(), 4}, {s.sigmaNorth(), 4},
                                        {s.correlationEastNorth(), 4}, {s.cep95_m, 4}}) {
    out += ',';
    appendFixed(out, value, decimals);
  }
  out += ',' + std::to_string(s.detections) + ',' + std::to_string(s.rejected);
  if (truth_) {
    if (row.truth) {
      for (const auto& [value, decimals] : {std::pair{row.truth->error_m, 4}, {row.truth->vel_error_mps, 4},
                                            {row.truth->nees, 4}, {row.truth->average_error_m, 4}}) {
        out += ',';
        appendFixed(out, value, decimals);
      }
    } else {
      out += ",,,,";
    }
  }
  if (config_.association == Association::Position) {
    out += ',';
    if (s.detector_id != kNoDetectorId) out += std::to_string(s.detector_id);
  }
  out += '\n';
}

}  // namespace sea_target_geolocation
