#include "sea_target_geolocation/reporting/plot_data.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <utility>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/geometry/rotations.h"
#include "sea_target_geolocation/core/thinning.h"

namespace sea_target_geolocation {

void ErrorSamples::add(const DetectionOutcome& o) {
  if (!o.result.ok() || !o.error) return;
  // The report's ground range to the truth, error / relative error (ProcessReport::add).
  const double range = o.error->rel_error > 0 ? o.error->error_m / o.error->rel_error : 0.0;
  keepThinned(kept_, every_, seen_++, {range, o.error->error_m}, max_);
}

namespace {

/// Appends a JSON number; a non-finite value (which plots cannot use) becomes 0.
void number(std::string& j, double v, int decimals) { appendFixed(j, std::isfinite(v) ? v : 0.0, decimals); }

/// Appends [a,b,…] of the elements get(element, out) writes, separated by commas.
template <class List, class Get>
void list(std::string& j, const List& elements, Get get, std::size_t step = 1) {
  j += '[';
  bool first = true;
  for (std::size_t i = 0; i < elements.size(); i += step) {
    if (!first) j += ',';
    first = false;
    get(elements[i]);
  }
  j += ']';
}

/// Appends [v₁,v₂,…], each (value, decimals).
void tuple(std::string& j, std::initializer_list<std::pair<double, int>> values) {
  j += '[';
  for (const auto& [value, decimals] : values) {
    if (j.back() != '[') j += ',';
    number(j, value, decimals);
  }
  j += ']';
}

/// Appends [lat,lon] to 8 decimals (1 mm).
void latLon(std::string& j, double lat, double lon) { tuple(j, {{lat, 8}, {lon, 8}}); }

/// Appends ,"name":[{"id":…,"points":[[lat,lon],…]},…] of @p per_id, a map id → value
/// whose points_of(value) lists the points and lat_lon_of(point) gives (lat, lon).
template <class Map, class PointsOf, class LatLonOf>
void perTarget(std::string& j, const char* name, const Map& per_id, PointsOf points_of, LatLonOf lat_lon_of) {
  j += ",\n\"";
  j += name;
  j += "\":[";
  bool first = true;
  for (const auto& [id, value] : per_id) {
    j += first ? "" : ",";
    first = false;
    j += "{\"id\":" + std::to_string(id) + ",\"points\":";
    list(j, points_of(value), [&](const auto& p) {
      const auto [lat, lon] = lat_lon_of(p);
      latLon(j, lat, lon);
    });
    j += '}';
  }
  j += ']';
}

std::size_t stepFor(std::size_t size, std::size_t max) { return std::max<std::size_t>(1, (size + max - 1) / max); }

void appendErrors(std::string& j, const ProcessReport& report) {
  const Distribution& errors = report.overall().errors_m;
  j += "\"errors\":{\"count\":" + std::to_string(errors.size());
  if (!errors.empty()) {
    const double top = std::max(errors.percentile(99.5), 1e-3);
    const auto counts = errors.histogram(0.0, top, kHistogramBins);
    j += ",\"p50\":";
    number(j, errors.percentile(50), 4);
    j += ",\"p95\":";
    number(j, errors.percentile(95), 4);
    j += ",\"edges\":[";
    for (int k = 0; k <= kHistogramBins; ++k) {
      if (k) j += ',';
      number(j, top * k / kHistogramBins, 5);
    }
    j += "],\"counts\":[";
    for (int k = 0; k < kHistogramBins; ++k) j += (k ? "," : "") + std::to_string(counts[static_cast<std::size_t>(k)]);
    j += "],\"above\":" + std::to_string(counts.back());
  }
  j += "},\n\"range_bins\":";
  list(j, report.rangeBins(), [&](const ProcessReport::RangeBin& bin) {
    j += "{\"from_m\":";
    number(j, bin.from_m, 0);
    j += ",\"to_m\":";
    number(j, std::min(bin.to_m, 1e9), 0);
    j += ",\"count\":" + std::to_string(bin.errors_m.size()) + ",\"p50\":";
    number(j, bin.errors_m.percentile(50), 4);
    j += ",\"p95\":";
    number(j, bin.errors_m.percentile(95), 4);
    j += '}';
  });
}

/// Each target's thinned detections, times from @p t0 (at most kPlotTargets targets).
void appendTargets(std::string& j, const MapWriter& map, double t0) {
  j += ",\n\"targets\":[";
  bool first = true;
  std::size_t drawn = 0;
  for (const auto& [id, target] : map.targets()) {
    // A map of a hundred targets is already hard to read; more (a detector numbering every
    // detection anew) are in results.csv and the report.
    if (id == ProcessReport::kOtherTargets || ++drawn > kPlotTargets) continue;
    j += first ? "" : ",\n";
    first = false;
    const MapWriter::Mean m = MapWriter::meanOf(target);
    const std::size_t step = stepFor(target.thinned.size(), kPlotPointsPerTarget);
    j += "{\"id\":" + std::to_string(id) + ",\"count\":" + std::to_string(target.count) +
         ",\"every\":" + std::to_string(target.every * step) + ",\"mean\":";
    latLon(j, m.lat, m.lon);
    j += ",\"cep95_m\":";
    number(j, m.cep95, 2);
    j += ",\"points\":";
    list(j, target.thinned, [&](const std::array<double, 3>& p) { tuple(j, {{p[2] - t0, 2}, {p[0], 8}, {p[1], 8}}); },
         step);
    j += '}';
  }
  j += "]";
}

/// The line-of-sight filter's measured and filtered attitudes.
void appendFilter(std::string& j, const FilteredAttitudes& filter) {
  const std::size_t step = stepFor(filter.stamps.size(), 5000);
  j += ",\n\"filter\":{\"t\":";
  const double f0 = filter.stamps.front();
  list(j, filter.stamps, [&](double t) { number(j, t - f0, 3); }, step);
  for (const auto& [name, series] : {std::pair{"measured", &filter.measured}, std::pair{"filtered", &filter.attitudes}}) {
    j += ",\"" + std::string(name) + "\":";
    list(j, *series, [&](const LosAttitude& a) {
      tuple(j, {{a.heading_deg, 5}, {a.pitch_deg, 5}, {a.roll_deg, 5}});
    }, step);
  }
  j += '}';
}

/// The producer's frame centre against ours, per packet (t, distance, slant difference).
void appendKlv(std::string& j, const std::vector<KlvConsistency>& klv) {
  std::vector<const KlvConsistency*> rows;
  for (const auto& r : klv) {
    if (r.distance_m || r.slant_difference_m) rows.push_back(&r);
  }
  const double k0 = klv.front().stamp;
  j += ",\n\"klv\":";
  auto optional = [&j](const std::optional<double>& v) {
    j += ',';
    if (v && std::isfinite(*v)) {
      appendFixed(j, *v, 3);
    } else {
      j += "null";  // not given by this packet
    }
  };
  list(j, rows, [&](const KlvConsistency* r) {
    j += '[';
    number(j, r->stamp - k0, 3);
    optional(r->distance_m);
    optional(r->slant_difference_m);
    j += ']';
  }, stepFor(rows.size(), 5000));
}

}  // namespace

std::string plotDataJson(const ProcessReport& report, const MapWriter& map, const ErrorSamples& samples,
                         const FilteredAttitudes* filter, const std::vector<KlvConsistency>* klv) {
  std::string j = "{";
  appendErrors(j, report);
  j += ",\n\"error_vs_range\":{\"every\":" + std::to_string(samples.every()) + ",\"points\":";
  list(j, samples.points(), [&](const std::array<double, 2>& p) { tuple(j, {{p[0], 1}, {p[1], 3}}); });
  j += "},\n\"platform\":";
  list(j, map.platformTrack(), [&](const std::array<double, 5>& p) { latLon(j, p[1], p[2]); });
  // The area searched: each polygon's rings (the outer first), as lat/lon.
  j += ",\n\"coverage\":";
  list(j, map.coverage(), [&](const CoveragePolygon& polygon) {
    list(j, polygon.rings, [&](const CoverageRing& ring) {
      list(j, ring, [&](const GeodeticPoint& p) { latLon(j, p.lat_deg, p.lon_deg); });
    });
  });
  double t0 = INFINITY;
  for (const auto& [id, target] : map.targets()) {
    if (!target.thinned.empty()) t0 = std::min(t0, target.thinned.front()[2]);
  }
  j += ",\n\"start_time\":\"" + (std::isfinite(t0) ? isoTime(t0, 1) : std::string()) + "\"";
  appendTargets(j, map, t0);
  perTarget(
      j, "truth", map.truth(), [](const std::vector<GeodeticPoint>& points) -> const auto& { return points; },
      [](const GeodeticPoint& p) { return std::pair(p.lat_deg, p.lon_deg); });
  perTarget(
      j, "tracks", map.trackLines(), [](const MapWriter::TrackLine& track) -> const auto& { return track.points; },
      [](const std::array<double, 3>& p) { return std::pair(p[1], p[2]); });
  if (filter && !filter->stamps.empty()) appendFilter(j, *filter);
  if (klv && !klv->empty()) appendKlv(j, *klv);
  j += "}\n";
  return j;
}

}  // namespace sea_target_geolocation
