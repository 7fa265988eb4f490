#include "sea_target_geolocation/pipeline.h"

#include "sea_target_geolocation/numbers.h"
#include "sea_target_geolocation/pose_timeline.h"

#include <GeographicLib/Geodesic.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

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

double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return sortedPercentile(values, p);
}

namespace {

/// The order statistic below position p of n values (sortedPercentile's lower index).
std::size_t indexBelow(std::size_t n, double p) { return static_cast<std::size_t>(std::floor(p / 100.0 * (n - 1))); }

}  // namespace

double sortedPercentile(const std::vector<double>& values, double p) {
  if (values.empty()) return 0.0;
  const double position = p / 100.0 * (values.size() - 1);
  const std::size_t below = indexBelow(values.size(), p);
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - below) * (values[above] - values[below]);
}


void ProcessReport::add(const DetectionOutcome& o) {
  const std::int64_t id = o.record->parsed() ? o.record->detection.target_id : -1;
  // Detections come image by image with the same few targets: look each up once
  // per change (map nodes do not move).
  if (!last_target_ || last_id_ != id) {
    last_target_ = &targets_[id];
    last_id_ = id;
  }
  for (Group* g : {&overall_, last_target_}) {
    ++g->counts[static_cast<int>(o.result.status)];
    if (o.error) {
      g->errors_m.add(o.error->error_m);
      g->rel_errors.add(o.error->rel_error);
      g->inside_cep95 += o.error->error_m <= o.result.cep95_m;
    }
  }
  if (o.error) {
    const double range = o.error->rel_error > 0 ? o.error->error_m / o.error->rel_error : 0.0;
    for (auto& bin : bins_) {
      if (range >= bin.from_m && range < bin.to_m) {
        bin.errors_m.add(o.error->error_m);
        bin.rel_errors.add(o.error->rel_error);
      }
    }
  }
  if (!o.result.ok()) {
    // Unparsed records count by their category: the message itself holds the bad value.
    const char* why = o.record->parsed() ? o.result.detail : o.record->failure->category;
    std::string reason = std::string(statusName(o.result.status)) + ": " + why;
    if (reasons_.size() >= kMaxReasons && !reasons_.count(reason)) reason = "other reasons";
    ++reasons_[reason];
  }
}

void ProcessReport::addTargets(const std::vector<std::int64_t>& ids) {
  for (auto id : ids) targets_[id];
}

void ProcessReport::setFilter(const FilterConfig& config, const NisStatistics& nis, const Group* unfiltered) {
  filtered_ = true;
  filter_ = config;
  nis_ = nis;
  if (unfiltered) unfiltered_ = *unfiltered;
}

void ProcessReport::setStreams(const RecordedStreams& streams, const Pipeline::RunSummary& run) {
  ins_samples_ = run.ins_used;
  pod_samples_ = run.pod_used;
  rejected_ins_ = streams.rejected_ins;
  rejected_pod_ = streams.rejected_pod;
  rejected_ins_.refused.clear();  // (the report needs the counts, not the stamps)
  rejected_pod_.refused.clear();
  selection_ = streams.selection;
  damage_ = streams.damage;
  ins_repairs_ = run.ins;
  pod_repairs_ = run.pod;
}

std::uint64_t ProcessReport::total() const {
  std::uint64_t t = 0;
  for (auto c : overall_.counts) t += c;
  return t;
}

namespace {

const Status kStatuses[] = {Status::Ok, Status::NoIntersection, Status::NoPose, Status::InvalidInput};

std::string fixed(double v, int decimals) {
  std::string s;
  appendFixed(s, v, decimals);
  return s;
}

}  // namespace

std::string ProcessReport::markdown(const std::string& title, const std::string& inputs) {
  std::ostringstream md;
  const auto& g = overall_;
  md << "# " << title << "\n\n" << inputs << "\n\n";
  md << "## Overall\n\n";
  md << "| detections | located | OK | NO_INTERSECTION | NO_POSE | INVALID_INPUT |\n|---:|---:|---:|---:|---:|---:|\n";
  md << "| " << total() << " | " << fixed(total() ? 100.0 * count(Status::Ok) / total() : 0.0, 1) << " %";
  for (Status s : kStatuses) md << " | " << count(s);
  md << " |\n\n";
  if (!g.errors_m.empty()) {
    md << "Against truth (" << g.errors_m.size() << " located detections with truth): error median "
       << fixed(g.errors_m.percentile(50), 2) << " m, p95 " << fixed(g.errors_m.percentile(95), 2)
       << " m; relative error median " << fixed(100 * g.rel_errors.percentile(50), 3) << " %, p95 "
       << fixed(100 * g.rel_errors.percentile(95), 3) << " %; " << fixed(100.0 * g.inside_cep95 / g.errors_m.size(), 1)
       << " % of errors inside their reported 95 % circle.\n\n";
  }
  md << "## Per target\n\n| target | detections | OK | NO_INTERSECTION | NO_POSE | INVALID_INPUT | median error m | p95 error m | median rel. | p95 rel. |\n"
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [id, t] : targets_) {
    std::uint64_t n = 0;
    for (auto c : t.counts) n += c;
    md << "| " << (id < 0 ? std::string("(unparsed)") : std::to_string(id)) << " | " << n;
    for (Status s : kStatuses) md << " | " << t.counts[static_cast<int>(s)];
    if (t.errors_m.empty()) {
      md << " | – | – | – | – |\n";
    } else {
      md << " | " << fixed(t.errors_m.percentile(50), 2) << " | " << fixed(t.errors_m.percentile(95), 2) << " | "
         << fixed(100 * t.rel_errors.percentile(50), 3) << " % | " << fixed(100 * t.rel_errors.percentile(95), 3)
         << " % |\n";
    }
  }
  if (!g.errors_m.empty()) {
    md << "\n## Error vs range\n\n| ground range | n | median error m | p95 error m | median rel. | p95 rel. |\n|---|---:|---:|---:|---:|---:|\n";
    for (const auto& bin : bins_) {
      if (bin.errors_m.empty()) continue;
      md << "| " << bin.label << " | " << bin.errors_m.size() << " | " << fixed(bin.errors_m.percentile(50), 2)
         << " | " << fixed(bin.errors_m.percentile(95), 2) << " | "
         << fixed(100 * bin.rel_errors.percentile(50), 3) << " % | "
         << fixed(100 * bin.rel_errors.percentile(95), 3) << " % |\n";
    }
  }
  if (filtered_) {
    md << "\n## Line-of-sight filter\n\nModel " << filterModelName(filter_.model) << (filter_.adaptive ? ", adaptive (Sage-Husa)" : "")
       << ", window " << filter_.window << ". Consistency: mean NIS " << fixed(nis_.mean, 2) << " (ideally 1), "
       << fixed(100 * nis_.inside_95, 1) << " % inside the 95 % bound, over " << nis_.count << " axis updates.\n";
    if (unfiltered_ && !unfiltered_->errors_m.empty() && !g.errors_m.empty()) {
      const auto& u = *unfiltered_;
      md << "\n| | median error m | p95 error m | median rel. | p95 rel. |\n|---|---:|---:|---:|---:|\n"
         << "| without filter | " << fixed(u.errors_m.percentile(50), 2) << " | "
         << fixed(u.errors_m.percentile(95), 2) << " | " << fixed(100 * u.rel_errors.percentile(50), 3)
         << " % | " << fixed(100 * u.rel_errors.percentile(95), 3) << " % |\n"
         << "| with filter | " << fixed(g.errors_m.percentile(50), 2) << " | "
         << fixed(g.errors_m.percentile(95), 2) << " | " << fixed(100 * g.rel_errors.percentile(50), 3)
         << " % | " << fixed(100 * g.rel_errors.percentile(95), 3) << " % |\n";
    }
  }
  md << "\n## Streams\n\n";
  auto stream = [&md](const char* name, std::size_t used, const StreamRejections& refused, const StreamRepairs& r) {
    md << "- " << name << ": " << used << " samples used, " << refused.count + r.invalid << " refused, "
       << r.out_of_order << " out of order (sorted), " << r.duplicates << " duplicate stamps dropped\n";
    for (const auto& [why, n] : refused.reasons) md << "  - refused: " << why << ": " << n << "\n";
  };
  if (!selection_.empty()) md << "- " << selection_ << "\n";
  stream("INS", ins_samples_, rejected_ins_, ins_repairs_);
  stream("pod", pod_samples_, rejected_pod_, pod_repairs_);
  if (damage_.any()) {
    md << "- **damaged input**: " << damage_.skipped_bytes << " bytes skipped at " << damage_.resyncs << " places, "
       << damage_.lost_events << " events known lost (their detections are not in the results), "
       << damage_.truncated_bytes << " bytes of a cut-short end\n";
    for (const auto& note : damage_.notes) md << "  - " << note << "\n";
  }
  if (!reasons_.empty()) {
    md << "\n## Why detections were not located\n\n| status: reason | count |\n|---|---:|\n";
    for (const auto& [reason, n] : reasons_) md << "| " << reason << " | " << n << " |\n";
  }
  return md.str();
}

std::string ProcessReport::json(const std::string& inputs) {
  std::string j = "{\n  \"inputs\": ";
  appendJsonString(j, inputs);
  auto group = [](std::string& out, const Group& g) {
    out += "{\"counts\": {";
    for (std::size_t i = 0; i < 4; ++i) {
      out += i ? ", " : "";
      appendJsonString(out, statusName(kStatuses[i]));
      out += ": " + std::to_string(g.counts[static_cast<int>(kStatuses[i])]);
    }
    out += "}, \"with_truth\": " + std::to_string(g.errors_m.size());
    if (!g.errors_m.empty()) {
      out += ", \"error_m\": {\"median\": " + fixed(g.errors_m.percentile(50), 4) +
             ", \"p95\": " + fixed(g.errors_m.percentile(95), 4) + ", \"max\": " + fixed(g.errors_m.percentile(100), 4) +
             "}, \"rel_error\": {\"median\": " + fixed(g.rel_errors.percentile(50), 8) +
             ", \"p95\": " + fixed(g.rel_errors.percentile(95), 8) + "}, \"inside_cep95\": " +
             fixed(static_cast<double>(g.inside_cep95) / g.errors_m.size(), 4);
    }
    out += "}";
  };
  j += ",\n  \"overall\": ";
  group(j, overall_);
  j += ",\n  \"targets\": {";
  bool first = true;
  for (const auto& [id, t] : targets_) {
    j += first ? "\n    " : ",\n    ";
    first = false;
    appendJsonString(j, id < 0 ? "unparsed" : std::to_string(id));
    j += ": ";
    group(j, t);
  }
  j += "\n  },\n  \"error_vs_range\": [";
  first = true;
  for (const auto& bin : bins_) {
    if (bin.errors_m.empty()) continue;
    const auto& e = bin.errors_m;
    const auto& r = bin.rel_errors;
    j += first ? "\n    " : ",\n    ";
    first = false;
    j += "{\"from_m\": " + fixed(bin.from_m, 0) + ", \"to_m\": " + (bin.to_m > 1e11 ? std::string("null") : fixed(bin.to_m, 0)) +
         ", \"n\": " + std::to_string(e.size()) + ", \"median_error_m\": " + fixed(e.percentile(50), 4) +
         ", \"p95_error_m\": " + fixed(e.percentile(95), 4) + ", \"median_rel_error\": " + fixed(r.percentile(50), 8) +
         ", \"p95_rel_error\": " + fixed(r.percentile(95), 8) + "}";
  }
  j += "\n  ],";
  if (filtered_) {
    j += "\n  \"filter\": {\"model\": ";
    appendJsonString(j, filterModelName(filter_.model));
    j += ", \"window\": " + std::to_string(filter_.window) + ", \"nis_mean\": " + fixed(nis_.mean, 4) +
         ", \"nis_inside_95\": " + fixed(nis_.inside_95, 4);
    if (unfiltered_ && !unfiltered_->errors_m.empty()) {
      j += ", \"without_filter\": ";
      group(j, *unfiltered_);
    }
    j += "},";
  }
  auto stream = [&j](const char* name, std::size_t used, const StreamRejections& refused, const StreamRepairs& r) {
    const std::string n = name;
    j += "\"" + n + "_samples\": " + std::to_string(used) + ", \"" + n + "_refused\": " +
         std::to_string(refused.count + r.invalid) + ", \"" + n + "_refused_reasons\": {";
    bool first_reason = true;
    for (const auto& [why, count] : refused.reasons) {
      j += first_reason ? "" : ", ";
      first_reason = false;
      appendJsonString(j, why);
      j += ": " + std::to_string(count);
    }
    j += "}, \"" + n + "_out_of_order\": " + std::to_string(r.out_of_order) + ", \"" + n +
         "_duplicates\": " + std::to_string(r.duplicates);
  };
  j += "\n  \"streams\": {";
  stream("ins", ins_samples_, rejected_ins_, ins_repairs_);
  j += ", ";
  stream("pod", pod_samples_, rejected_pod_, pod_repairs_);
  j += ", \"selection\": ";
  appendJsonString(j, selection_);
  j += ", \"damage\": {\"skipped_bytes\": " + std::to_string(damage_.skipped_bytes) +
       ", \"resyncs\": " + std::to_string(damage_.resyncs) + ", \"lost_events\": " +
       std::to_string(damage_.lost_events) + ", \"truncated_bytes\": " + std::to_string(damage_.truncated_bytes) +
       ", \"notes\": [";
  for (std::size_t i = 0; i < damage_.notes.size(); ++i) {
    j += i ? ", " : "";
    appendJsonString(j, damage_.notes[i]);
  }
  j += "]}},\n  \"not_located\": {";
  first = true;
  for (const auto& [reason, n] : reasons_) {
    j += first ? "" : ", ";
    first = false;
    appendJsonString(j, reason);
    j += ": " + std::to_string(n);
  }
  j += "}\n}\n";
  return j;
}

void MapWriter::add(const DetectionOutcome& o) {
  if (!o.result.ok()) return;
  const Geolocation& r = o.result;
  const std::int64_t id = o.record->detection.target_id;
  if (!last_target_ || last_id_ != id) {  // (as in ProcessReport::add)
    last_target_ = &targets_[id];
    last_id_ = id;
  }
  Target& t = *last_target_;
  if (t.count == 0) t.first_lon = r.lon_deg;
  t.lat_sum += r.lat_deg;
  t.lon_offset_sum += wrapDeg180(r.lon_deg - t.first_lon);
  t.cep95_sum += r.cep95_m;
  if (t.count % t.every == 0) {
    t.thinned.push_back({r.lat_deg, r.lon_deg});
    if (t.thinned.size() > max_thinned_) {  // keep every other one, twice the stride
      std::size_t kept = 0;
      for (std::size_t i = 0; i < t.thinned.size(); i += 2) t.thinned[kept++] = t.thinned[i];
      t.thinned.resize(kept);
      t.every *= 2;
    }
  }
  ++t.count;
  if (++located_ <= max_individual_) {
    t.individual.push_back({o.record->detection.stamp, r.lat_deg, r.lon_deg, r.cep95_m,
                            o.error ? std::optional<double>(o.error->error_m) : std::nullopt});
  } else if (located_ == max_individual_ + 1) {
    for (auto& [id, target] : targets_) std::vector<Estimate>().swap(target.individual);
  }
}

void MapWriter::addPlatformTrack(const std::vector<InsSample>& ins) {
  double last = -INFINITY;
  for (const auto& s : ins) {
    if (s.stamp - last < 1.0) continue;
    last = s.stamp;
    track_.push_back({s.pose.lat_deg, s.pose.lon_deg, s.pose.height_m});
  }
}

void MapWriter::addTruth(const TruthTable& truth) {
  for (auto id : truth.targets()) {
    double last = -INFINITY;
    for (const auto& e : truth.track(id)) {
      if (e.stamp - last < 1.0 && !truth.isStatic(id)) continue;
      last = e.stamp;
      truth_[id].push_back(e.point);
    }
  }
}

namespace {

void appendCoordinate(std::string& out, double lon, double lat) {
  out += '[';
  appendFixed(out, lon, 9);
  out += ',';
  appendFixed(out, lat, 9);
  out += ']';
}


/// A circle of radius r metres around (lat, lon) as a ring of geodesic points.
std::vector<std::pair<double, double>> circle(double lat, double lon, double radius_m) {
  std::vector<std::pair<double, double>> ring;
  for (int k = 0; k <= 36; ++k) {
    double lat2, lon2;
    GeographicLib::Geodesic::WGS84().Direct(lat, lon, k * 10.0, radius_m, lat2, lon2);
    ring.emplace_back(lat2, lon2);
  }
  return ring;
}

struct Mean {
  double lat, lon, cep95;
};
Mean meanOf(const MapWriter::Target& t) {
  const auto n = static_cast<double>(t.count);
  return {t.lat_sum / n, wrapDeg180(t.first_lon + t.lon_offset_sum / n), t.cep95_sum / n};
}

}  // namespace

std::string MapWriter::geojson() const {
  // Written in place, reserved up front: the estimates are most of its megabytes.
  std::size_t points = track_.size();
  for (const auto& [id, list] : truth_) points += list.size();
  for (const auto& [id, target] : targets_) points += target.thinned.size() + 4 * target.individual.size();
  std::string j;
  j.reserve(32 * points + 4096 * (targets_.size() + truth_.size() + 1));
  j += "{\"type\":\"FeatureCollection\",\"features\":[\n";
  bool first = true;
  auto begin_feature = [&](const char* geometry_type) {
    j += first ? "" : ",\n";
    first = false;
    j += "{\"type\":\"Feature\",\"geometry\":{\"type\":\"";
    j += geometry_type;
    j += "\",\"coordinates\":";
  };
  auto end_feature = [&](const std::string& properties) {
    j += "},\"properties\":{";
    j += properties;
    j += "}}";
  };
  // A list of [lon,lat] from elements that get(element) turns into (lat, lon).
  auto coordinates = [&](const auto& list, auto get) {
    j += '[';
    bool first_point = true;
    for (const auto& element : list) {
      if (!first_point) j += ',';
      first_point = false;
      const auto [lat, lon] = get(element);
      appendCoordinate(j, lon, lat);
    }
    j += ']';
  };
  if (!track_.empty()) {
    begin_feature("LineString");
    coordinates(track_, [](const std::array<double, 3>& p) { return std::pair(p[0], p[1]); });
    end_feature("\"kind\":\"platform_track\"");
  }
  const auto geodetic = [](const GeodeticPoint& p) { return std::pair(p.lat_deg, p.lon_deg); };
  for (const auto& [id, points] : truth_) {
    if (points.size() == 1) {
      begin_feature("Point");
      appendCoordinate(j, points[0].lon_deg, points[0].lat_deg);
      end_feature("\"kind\":\"truth\",\"target_id\":" + std::to_string(id));
    } else {
      begin_feature("LineString");
      coordinates(points, geodetic);
      end_feature("\"kind\":\"truth_track\",\"target_id\":" + std::to_string(id));
    }
  }
  for (const auto& [id, target] : targets_) {
    begin_feature("MultiPoint");
    coordinates(target.thinned, [](const std::array<double, 2>& p) { return std::pair(p[0], p[1]); });
    end_feature("\"kind\":\"estimates\",\"target_id\":" + std::to_string(id) + ",\"count\":" + std::to_string(target.count) +
                ",\"every\":" + std::to_string(target.every));
    const Mean m = meanOf(target);
    begin_feature("Polygon");
    j += '[';
    coordinates(circle(m.lat, m.lon, m.cep95), [](const std::pair<double, double>& p) { return p; });
    j += ']';
    end_feature("\"kind\":\"mean_estimate_cep95\",\"target_id\":" + std::to_string(id) + ",\"cep95_m\":" + fixed(m.cep95, 2));
    if (!individual()) continue;
    for (const auto& e : target.individual) {
      std::string props = "\"kind\":\"estimate\",\"target_id\":" + std::to_string(id) + ",\"stamp\":";
      appendStamp(props, e.stamp);
      props += ",\"cep95_m\":" + fixed(e.cep95, 3);
      if (e.error) props += ",\"error_m\":" + fixed(*e.error, 3);
      begin_feature("Point");
      appendCoordinate(j, e.lon, e.lat);
      end_feature(props);
    }
  }
  j += "\n]}\n";
  return j;
}

std::string MapWriter::kml() const {
  std::string k =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\"><Document>\n"
      "<name>sea_target_geolocation results</name>\n"
      "<Style id=\"track\"><LineStyle><color>ff00ffff</color><width>2</width></LineStyle></Style>\n"
      "<Style id=\"truth\"><IconStyle><color>ff00ff00</color></IconStyle></Style>\n"
      "<Style id=\"estimate\"><IconStyle><color>ff0000ff</color><scale>0.5</scale></IconStyle></Style>\n"
      "<Style id=\"cep\"><LineStyle><color>ff0000ff</color></LineStyle><PolyStyle><color>400000ff</color></PolyStyle></Style>\n";
  auto kmlCoordinate = [](double lon, double lat, double h) { return fixed(lon, 9) + "," + fixed(lat, 9) + "," + fixed(h, 2); };
  if (!track_.empty()) {
    k += "<Placemark><name>platform track</name><styleUrl>#track</styleUrl><LineString><altitudeMode>absolute</altitudeMode><coordinates>";
    for (const auto& p : track_) k += kmlCoordinate(p[1], p[0], p[2]) + " ";
    k += "</coordinates></LineString></Placemark>\n";
  }
  for (const auto& [id, target] : targets_) {
    k += "<Folder><name>target " + std::to_string(id) + "</name>\n";
    const auto truth = truth_.find(id);
    if (truth != truth_.end()) {
      if (truth->second.size() == 1) {
        k += "<Placemark><name>truth " + std::to_string(id) + "</name><styleUrl>#truth</styleUrl><Point><coordinates>" +
             kmlCoordinate(truth->second[0].lon_deg, truth->second[0].lat_deg, 0) + "</coordinates></Point></Placemark>\n";
      } else {
        k += "<Placemark><name>truth track " + std::to_string(id) + "</name><LineString><coordinates>";
        for (const auto& p : truth->second) k += kmlCoordinate(p.lon_deg, p.lat_deg, 0) + " ";
        k += "</coordinates></LineString></Placemark>\n";
      }
    }
    const Mean m = meanOf(target);
    k += "<Placemark><name>mean estimate, 95 % circle " + fixed(m.cep95, 1) +
         " m</name><styleUrl>#cep</styleUrl><Polygon><outerBoundaryIs><LinearRing><coordinates>";
    for (const auto& [lat, lon] : circle(m.lat, m.lon, m.cep95)) k += kmlCoordinate(lon, lat, 0) + " ";
    k += "</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>\n";
    if (individual()) {
      for (const auto& e : target.individual) {
        k += "<Placemark><styleUrl>#estimate</styleUrl><description>stamp ";
        appendStamp(k, e.stamp);
        k += ", CEP95 " + fixed(e.cep95, 1) + " m" + (e.error ? ", error " + fixed(*e.error, 2) + " m" : "") +
             "</description><Point><coordinates>" + kmlCoordinate(e.lon, e.lat, 0) + "</coordinates></Point></Placemark>\n";
      }
    } else {
      // A tenth of the GeoJSON's points: Google Earth is slow with many placemarks.
      k += "<Placemark><name>estimates (" + std::to_string(target.count) + ")</name><styleUrl>#estimate</styleUrl><MultiGeometry>";
      const std::size_t step = std::max<std::size_t>(1, (target.thinned.size() * 10 + max_thinned_ - 1) / max_thinned_);
      for (std::size_t i = 0; i < target.thinned.size(); i += step) {
        const auto& [lat, lon] = target.thinned[i];
        k += "<Point><coordinates>" + kmlCoordinate(lon, lat, 0) + "</coordinates></Point>";
      }
      k += "</MultiGeometry></Placemark>\n";
    }
    k += "</Folder>\n";
  }
  k += "</Document></kml>\n";
  return k;
}

}  // namespace sea_target_geolocation
