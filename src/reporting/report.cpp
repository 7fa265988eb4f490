#include "sea_target_geolocation/reporting/report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/reporting/results_writer.h"

namespace sea_target_geolocation {


void ProcessReport::add(const DetectionOutcome& o) {
  const std::int64_t id = o.record->parsed() ? o.record->detection.target_id : -1;
  // Detections come image by image with the same few targets: look each up once
  // per change (map nodes do not move).
  if (!last_target_ || last_id_ != id) {
    auto found = targets_.find(id);
    // Beyond kMaxTargets ids (a new id per detection), the rest are pooled: memory
    // must not grow with the detector's numbering.
    if (found == targets_.end()) found = targets_.emplace(targets_.size() < kMaxTargets ? id : kOtherTargets, Group()).first;
    last_target_ = &found->second;
    last_id_ = id;
  }
  for (Group* g : {&overall_, last_target_}) {
    ++g->counts[statusIndex(o.result.status)];
    if (o.error) g->inside_cep95 += o.error->error_m <= o.result.cep95_m;
  }
  if (o.error) {
    last_target_->errors_m.add(o.error->error_m);
    last_target_->rel_errors.add(o.error->rel_error);
    overall_errors_stale_ = true;
    const double range = o.error->rel_error > 0 ? o.error->error_m / o.error->rel_error : 0.0;
    for (auto& bin : bins_) {
      if (range >= bin.from_m && range < bin.to_m) {
        bin.errors_m.add(o.error->error_m);
        bin.rel_errors.add(o.error->rel_error);
      }
    }
  }
  if (o.result.ok() && o.result.range_sea_height_m) {
    const double h = *o.result.range_sea_height_m, sigma = o.result.range_sea_height_sigma_m;
    ++ranges_.ranged;
    ranges_.above += o.result.range_disagrees && h > 0.0;
    ranges_.below += o.result.range_disagrees && h < 0.0;
    ranges_.without_sea += o.result.range_alone && !o.result.range_disagrees;
    ranges_.sum_height_m += h;
    if (sigma > 0.0) ranges_.sum_normalised_squares += (h / sigma) * (h / sigma);
    ranges_.abs_height_m.add(std::abs(h));
  }
  if (!o.result.ok()) {
    // Unparsed records count by their category: the message itself holds the bad value.
    const char* why = o.record->parsed() ? o.result.detail : o.record->failure->category;
    std::string reason = std::string(statusName(o.result.status)) + ": " + why;
    if (reasons_.size() >= kMaxReasons && !reasons_.count(reason)) reason = "other reasons";
    ++reasons_[reason];
  }
}

const ProcessReport::Group& ProcessReport::overall() const {
  if (overall_errors_stale_) {
    overall_.errors_m = {};
    overall_.rel_errors = {};
    for (const auto& [id, target] : targets_) {
      overall_.errors_m.merge(target.errors_m);
      overall_.rel_errors.merge(target.rel_errors);
    }
    overall_errors_stale_ = false;
  }
  return overall_;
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

void ProcessReport::setStreams(const RecordedStreams& streams, const RunSummary& run) {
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
  image_times_ = run.image_times.describe(streams.detections_source);
  ins_jump_ = streams.ins_clock.jump();
  notes_ = streams.notes;
  pod_jump_ = streams.pod_clock.jump();
}

std::uint64_t ProcessReport::total() const {
  std::uint64_t t = 0;
  for (auto c : overall_.counts) t += c;
  return t;
}

namespace {

/// " | OK | NO_INTERSECTION | …": a table's status columns.
std::string statusColumns() {
  std::string out;
  for (Status s : kStatuses) out += std::string(" | ") + statusName(s);
  return out;
}

/// "---:|" for each of @p n right-aligned columns.
std::string alignedRight(std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += "---:|";
  return out;
}

std::string targetName(std::int64_t id) {
  if (id == ProcessReport::kOtherTargets) return "(ids beyond the first " + std::to_string(ProcessReport::kMaxTargets) + ")";
  return id < 0 ? std::string("(unparsed)") : std::to_string(id);
}

}  // namespace

std::string ProcessReport::markdown(const std::string& title, const std::string& inputs) {
  std::ostringstream md;
  const auto& g = overall();
  md << "# " << title << "\n\n" << inputs << "\n\n";
  if (!warnings_.empty()) {
    md << "## Warnings\n\n";
    for (const std::string& w : warnings_) md << "- **" << w << "**\n";
    md << "\n";
  }
  md << targetsMarkdown(tracks_, tracks_ != nullptr);
  appendCoverageMarkdown(md);
  md << "## Overall\n\n";
  md << "| detections | located" << statusColumns() << " |\n|---:|---:|" << alignedRight(kStatusCount) << "\n";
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
  appendPerTargetMarkdown(md);
  if (const std::string a = tracks_ ? trackAccuracyMarkdown(*tracks_) : ""; !a.empty()) md << "\n" << a;
  if (filtered_) appendFilterMarkdown(md);
  appendRangeMarkdown(md);
  appendStreamsMarkdown(md);
  if (!reasons_.empty()) {
    md << "\n## Why detections were not located\n\n| status: reason | count |\n|---|---:|\n";
    for (const auto& [reason, n] : reasons_) md << "| " << reason << " | " << n << " |\n";
  }
  return md.str();
}

void ProcessReport::appendCoverageMarkdown(std::ostream& md) const {
  if (!coverage_) return;
  const CoverageAccumulator& c = *coverage_;
  md << "## Area searched\n\n" << fixed(c.totalKm2(), 3) << " km² of sea seen within "
     << fixed(c.config().detect_range_m[0], 0) << "–" << fixed(c.config().detect_range_m[1], 0)
     << " m ground range of the platform (coverage.detect_range_m), from " << c.footprints() << " footprints, one every "
     << fixed(c.config().sample_s, 2) << " s";
  if (c.empty() > 0) md << " (" << c.empty() << " with no sea inside that band)";
  md << "; coverage.geojson and coverage.kml have it per " << fixed(c.config().interval_s, 0) << " s.\n\n";
  if (c.intervals().empty()) return;
  double most = 0.0;
  for (const CoverageInterval& i : c.intervals()) most = std::max(most, i.area_km2);
  md << "New sea per interval: " << c.intervals().size() << " intervals, largest " << fixed(most, 3) << " km², last "
     << fixed(c.intervals().back().area_km2, 3) << " km².\n\n";
}

void ProcessReport::appendCoverageJson(std::string& j) const {
  j += ",\n  \"coverage\": ";
  if (!coverage_) {
    j += "null";
    return;
  }
  const CoverageAccumulator& c = *coverage_;
  j += "{\"area_km2\": " + fixed(c.totalKm2(), 4) + ", \"detect_range_m\": [" + fixed(c.config().detect_range_m[0], 1) +
       ", " + fixed(c.config().detect_range_m[1], 1) + "], \"footprints\": " + std::to_string(c.footprints()) +
       ", \"footprints_without_sea\": " + std::to_string(c.empty()) + ", \"intervals\": [";
  for (std::size_t i = 0; i < c.intervals().size(); ++i) j += (i ? ", " : "") + fixed(c.intervals()[i].area_km2, 4);
  j += "]}";
}

void ProcessReport::appendRangeMarkdown(std::ostream& md) const {
  md << "\n## Atmosphere and laser range\n\nLine of sight refracted with k = " << fixed(refraction_k_, 3) << " ± "
     << fixed(sigma_k_, 3) << (refraction_k_ == 0.0 ? " (a straight ray)" : "") << ".";
  if (refraction_k_ >= 1.0) {
    md << " **k ≥ 1 is a duct: the ray curves as fast as the sea or faster, so rays that start level come down "
          "tens of kilometres out; positions there hang on k.**";
  }
  const LaserRanges& r = ranges_;
  if (r.ranged == 0) {
    md << " No detection had a laser range.\n";
    return;
  }
  md << "\n\n| detections with a range | sea height implied: mean m | median abs m | p95 abs m | mean (h/σ)² (1 expected) "
        "| beyond 3σ above the sea | beyond 3σ below | no sea on the line of sight |\n|---:|---:|---:|---:|---:|---:|---:|---:|\n| "
     << r.ranged << " | " << fixed(r.sum_height_m / r.ranged, 2) << " | " << fixed(r.abs_height_m.percentile(50), 2)
     << " | " << fixed(r.abs_height_m.percentile(95), 2) << " | " << fixed(r.sum_normalised_squares / r.ranged, 2)
     << " | " << r.above << " | " << r.below << " | " << r.without_sea << " |\n\n"
     << "A mean far from 0 says the surface (tide, geoid) or k is off; beyond 3σ above the sea is a target above it "
        "(located by its range alone).\n";
}

void ProcessReport::appendRangeJson(std::string& j) const {
  const LaserRanges& r = ranges_;
  j += "\n  \"atmosphere\": {\"refraction_k\": " + fixed(refraction_k_, 4) + ", \"sigma_k\": " + fixed(sigma_k_, 4) +
       ", \"duct\": " + (refraction_k_ >= 1.0 ? "true" : "false") + "},\n  \"laser_range\": {\"ranged\": " +
       std::to_string(r.ranged);
  if (r.ranged > 0) {
    j += ", \"mean_sea_height_m\": " + fixed(r.sum_height_m / r.ranged, 4) +
         ", \"median_abs_sea_height_m\": " + fixed(r.abs_height_m.percentile(50), 4) +
         ", \"p95_abs_sea_height_m\": " + fixed(r.abs_height_m.percentile(95), 4) +
         ", \"mean_normalised_square\": " + fixed(r.sum_normalised_squares / r.ranged, 4) +
         ", \"above_sea\": " + std::to_string(r.above) + ", \"below_sea\": " + std::to_string(r.below) +
         ", \"without_sea\": " + std::to_string(r.without_sea);
  }
  j += "},";
}

void ProcessReport::appendPerTargetMarkdown(std::ostream& md) {
  const auto& g = overall();
  md << "## Per target\n\n| target | detections" << statusColumns()
     << " | median error m | p95 error m | median rel. | p95 rel. |\n|---:|---:|" << alignedRight(kStatusCount + 4) << "\n";
  for (const auto& [id, t] : targets_) {
    std::uint64_t n = 0;
    for (auto c : t.counts) n += c;
    md << "| " << targetName(id) << " | " << n;
    for (Status s : kStatuses) md << " | " << t.counts[statusIndex(s)];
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
}

void ProcessReport::appendFilterMarkdown(std::ostream& md) {
  const auto& g = overall();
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

void ProcessReport::appendStreamsMarkdown(std::ostream& md) const {
  md << "\n## Streams\n\n";
  auto stream = [&md](const char* name, std::size_t used, const StreamRejections& refused, const StreamRepairs& r) {
    md << "- " << name << ": " << used << " samples used, " << refused.count + r.invalid << " refused, "
       << r.out_of_order << " out of order (sorted), " << r.duplicates << " duplicate stamps dropped\n";
    for (const auto& [why, n] : refused.reasons) md << "  - refused: " << why << ": " << n << "\n";
  };
  if (!selection_.empty()) md << "- " << selection_ << "\n";
  stream("INS", ins_samples_, rejected_ins_, ins_repairs_);
  stream("pod", pod_samples_, rejected_pod_, pod_repairs_);
  for (const auto& [name, jump] : {std::pair{"INS", &ins_jump_}, std::pair{"pod", &pod_jump_}}) {
    if (*jump) {
      md << "- **" << name << " clock jump**: the stamps went back " << fixed((*jump)->back_s, 3) << " s at "
         << (*jump)->where << "; no " << name << " sample after it is used (their offset to the image clock is unknown)\n";
    }
  }
  if (!image_times_.empty()) md << "- **detections**: " << image_times_ << "\n";
  for (const std::string& note : notes_) md << "- " << note << "\n";
  if (damage_.any()) {
    md << "- **damaged input**: " << damage_.skipped_bytes << " bytes skipped at " << damage_.resyncs << " places, "
       << damage_.lost_events << " events known lost (their detections are not in the results), "
       << damage_.truncated_bytes << " bytes of a cut-short end\n";
    for (const auto& note : damage_.notes) md << "  - " << note << "\n";
  }
}

namespace {

/// `{"key": n, …}` of a count table.
void appendJsonCounts(std::string& j, const std::map<std::string, std::uint64_t>& counts) {
  j += '{';
  bool first = true;
  for (const auto& [key, n] : counts) {
    j += first ? "" : ", ";
    first = false;
    appendJsonString(j, key);
    j += ": " + std::to_string(n);
  }
  j += '}';
}

void appendJsonGroup(std::string& out, const ProcessReport::Group& g) {
  out += "{\"counts\": {";
  for (std::size_t i = 0; i < kStatusCount; ++i) {
    out += i ? ", " : "";
    appendJsonString(out, statusName(kStatuses[i]));
    out += ": " + std::to_string(g.counts[i]);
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
}

void appendJsonStream(std::string& j, const char* name, std::size_t used, const StreamRejections& refused,
                      const StreamRepairs& r) {
  const std::string n = name;
  j += "\"" + n + "_samples\": " + std::to_string(used) + ", \"" + n + "_refused\": " +
       std::to_string(refused.count + r.invalid) + ", \"" + n + "_refused_reasons\": ";
  appendJsonCounts(j, refused.reasons);
  j += ", \"" + n + "_out_of_order\": " + std::to_string(r.out_of_order) + ", \"" + n +
       "_duplicates\": " + std::to_string(r.duplicates);
}

}  // namespace

void ProcessReport::appendJsonRangeBins(std::string& j) const {
  j += "[";
  bool first = true;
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
  j += "\n  ]";
}

void ProcessReport::appendJsonStreams(std::string& j) const {
  j += "{";
  appendJsonStream(j, "ins", ins_samples_, rejected_ins_, ins_repairs_);
  j += ", ";
  appendJsonStream(j, "pod", pod_samples_, rejected_pod_, pod_repairs_);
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
  j += "]}}";
}

std::string ProcessReport::json(const std::string& inputs) {
  std::string j = "{\n  \"inputs\": ";
  appendJsonString(j, inputs);
  if (!warnings_.empty()) {
    j += ",\n  \"warnings\": [";
    for (std::size_t i = 0; i < warnings_.size(); ++i) {
      j += i ? ", " : "";
      appendJsonString(j, warnings_[i]);
    }
    j += "]";
  }
  j += ",\n  \"tracks\": ";
  appendTracksJson(j, tracks_, tracks_ != nullptr);
  appendCoverageJson(j);
  j += ",\n  \"overall\": ";
  appendJsonGroup(j, overall());
  j += ",\n  \"targets\": {";
  bool first = true;
  for (const auto& [id, t] : targets_) {
    j += first ? "\n    " : ",\n    ";
    first = false;
    appendJsonString(j, id == kOtherTargets ? "other" : id < 0 ? "unparsed" : std::to_string(id));
    j += ": ";
    appendJsonGroup(j, t);
  }
  j += "\n  },\n  \"error_vs_range\": ";
  appendJsonRangeBins(j);
  j += ",";
  if (filtered_) {
    j += "\n  \"filter\": {\"model\": ";
    appendJsonString(j, filterModelName(filter_.model));
    j += ", \"window\": " + std::to_string(filter_.window) + ", \"nis_mean\": " + fixed(nis_.mean, 4) +
         ", \"nis_inside_95\": " + fixed(nis_.inside_95, 4);
    if (unfiltered_ && !unfiltered_->errors_m.empty()) {
      j += ", \"without_filter\": ";
      appendJsonGroup(j, *unfiltered_);
    }
    j += "},";
  }
  appendRangeJson(j);
  j += "\n  \"streams\": ";
  appendJsonStreams(j);
  j += ",\n  \"not_located\": ";
  appendJsonCounts(j, reasons_);
  j += "\n}\n";
  return j;
}

}  // namespace sea_target_geolocation
