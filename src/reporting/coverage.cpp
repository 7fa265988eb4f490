#include "sea_target_geolocation/reporting/coverage.h"

#include <geos_c.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>

#include "sea_target_geolocation/core/numbers.h"

namespace sea_target_geolocation {

namespace {

// Segments of the band's circles (a 3 km circle of 72 chords is short of the circle by 3 m²
// per km² of the band: 0.1 %).
constexpr int kCircleSegments = 72;

void geosMessage(const char* format, ...) {
  // GEOS's notices and errors come back as null results, which the callers handle.
  (void)format;
}

std::string coordinate(const GeodeticPoint& p) { return fixed(p.lon_deg, 7) + "," + fixed(p.lat_deg, 7); }

}  // namespace

struct CoverageAccumulator::Geos {
  GEOSContextHandle_t h = initGEOS_r(geosMessage, geosMessage);
  std::optional<EquidistantPlane> plane;
  std::vector<GEOSGeometry*> pending;  ///< the clipped footprints of the open interval
  GEOSGeometry* total = nullptr;       ///< the union of the closed intervals

  ~Geos() {
    for (GEOSGeometry* g : pending) GEOSGeom_destroy_r(h, g);
    if (total) GEOSGeom_destroy_r(h, total);
    finishGEOS_r(h);
  }
  GeodeticPoint geodetic(double x, double y) const { return plane->reverse(x, y); }
  /// A closed ring as a GEOS polygon (made valid: a degenerate footprint folds), or null.
  GEOSGeometry* polygon(const std::vector<GeodeticPoint>& ring) const {
    if (ring.size() < 4) return nullptr;
    GEOSCoordSequence* seq = GEOSCoordSeq_create_r(h, static_cast<unsigned>(ring.size()), 2);
    for (unsigned i = 0; i < ring.size(); ++i) {
      const Eigen::Vector2d xy = plane->forward(i + 1 == ring.size() ? ring.front() : ring[i]);  // closed exactly
      GEOSCoordSeq_setXY_r(h, seq, i, xy.x(), xy.y());
    }
    GEOSGeometry* shell = GEOSGeom_createLinearRing_r(h, seq);
    if (!shell) return nullptr;
    GEOSGeometry* p = GEOSGeom_createPolygon_r(h, shell, nullptr, 0);
    if (p && GEOSisValid_r(h, p) != 1) {
      GEOSGeometry* valid = GEOSMakeValid_r(h, p);
      GEOSGeom_destroy_r(h, p);
      p = valid;
    }
    return p;
  }
};

CoverageAccumulator::CoverageAccumulator(const CoverageConfig& config)
    : config_(config), geos_(std::make_unique<Geos>()) {
  if (!geos_->h) throw std::runtime_error("coverage: GEOS did not start");
}

CoverageAccumulator::~CoverageAccumulator() = default;

bool CoverageAccumulator::due(double stamp) const {
  return !last_sample_ || stamp - *last_sample_ >= config_.sample_s - 1e-9;
}

void CoverageAccumulator::add(double stamp, const Footprint& footprint, const GeodeticPoint& platform) {
  // Intervals on the grid of whole interval_s of image time: offline and live alike.
  if (!interval_start_) interval_start_ = std::floor(stamp / config_.interval_s) * config_.interval_s;
  while (stamp >= *interval_start_ + config_.interval_s) closeInterval();
  last_sample_ = stamp;
  last_stamp_ = std::max(last_stamp_, stamp);
  ++footprints_;
  if (!geos_->plane) geos_->plane.emplace(GeodeticPoint{platform.lat_deg, platform.lon_deg, 0.0});
  GEOSContextHandle_t h = geos_->h;
  GEOSGeometry* seen = geos_->polygon(footprint.ring);
  GEOSGeometry* outer = geos_->polygon(circleAround(platform, config_.detect_range_m[1]));
  if (!seen || !outer) {
    if (seen) GEOSGeom_destroy_r(h, seen);
    if (outer) GEOSGeom_destroy_r(h, outer);
    ++empty_;
    return;
  }
  GEOSGeometry* band = outer;
  if (config_.detect_range_m[0] > 0.0) {
    GEOSGeometry* inner = geos_->polygon(circleAround(platform, config_.detect_range_m[0]));
    band = inner ? GEOSDifference_r(h, outer, inner) : outer;
    if (inner) {
      GEOSGeom_destroy_r(h, inner);
      GEOSGeom_destroy_r(h, outer);
    }
  }
  GEOSGeometry* clipped = band ? GEOSIntersection_r(h, seen, band) : nullptr;
  GEOSGeom_destroy_r(h, seen);
  if (band) GEOSGeom_destroy_r(h, band);
  double area = 0.0;
  if (clipped && GEOSArea_r(h, clipped, &area) == 1 && area > 0.0) {
    geos_->pending.push_back(clipped);
    return;
  }
  if (clipped) GEOSGeom_destroy_r(h, clipped);
  ++empty_;
}

void CoverageAccumulator::closeInterval() {
  const double start = *interval_start_;
  interval_start_ = start + config_.interval_s;
  if (geos_->pending.empty()) return;
  GEOSContextHandle_t h = geos_->h;
  GEOSGeometry* all = GEOSGeom_createCollection_r(h, GEOS_GEOMETRYCOLLECTION, geos_->pending.data(),
                                                 static_cast<unsigned>(geos_->pending.size()));
  geos_->pending.clear();  // owned by the collection now
  GEOSGeometry* seen = GEOSUnaryUnion_r(h, all);
  GEOSGeom_destroy_r(h, all);
  if (!seen) return;
  GEOSGeometry* fresh = geos_->total ? GEOSDifference_r(h, seen, geos_->total) : GEOSGeom_clone_r(h, seen);
  GEOSGeometry* total = geos_->total ? GEOSUnion_r(h, geos_->total, seen) : GEOSGeom_clone_r(h, seen);
  GEOSGeom_destroy_r(h, seen);
  if (total) {
    if (geos_->total) GEOSGeom_destroy_r(h, geos_->total);
    geos_->total = total;
  }
  CoverageInterval interval;
  interval.start = start;
  interval.end = std::min(start + config_.interval_s, last_stamp_);
  if (fresh) {
    interval.area = toArea(fresh);
    GEOSGeom_destroy_r(h, fresh);
  }
  interval.area_km2 = coverageAreaKm2(interval.area);
  intervals_.push_back(std::move(interval));
  total_km2_ = coverageAreaKm2(this->total());
}

void CoverageAccumulator::finish() {
  if (interval_start_ && !geos_->pending.empty()) closeInterval();
}

CoverageArea CoverageAccumulator::total() const { return geos_->total ? toArea(geos_->total) : CoverageArea{}; }

CoverageArea CoverageAccumulator::toArea(const void* geometry) const {
  GEOSContextHandle_t h = geos_->h;
  const auto* g = static_cast<const GEOSGeometry*>(geometry);
  CoverageArea area;
  auto ring = [&](const GEOSGeometry* r, bool outer) {
    const GEOSCoordSequence* seq = GEOSGeom_getCoordSeq_r(h, r);
    unsigned n = 0;
    GEOSCoordSeq_getSize_r(h, seq, &n);
    std::vector<std::array<double, 2>> xy(n);
    double twice_area = 0.0;
    for (unsigned i = 0; i < n; ++i) GEOSCoordSeq_getXY_r(h, seq, i, &xy[i][0], &xy[i][1]);
    for (unsigned i = 0; i + 1 < n; ++i) twice_area += xy[i][0] * xy[i + 1][1] - xy[i + 1][0] * xy[i][1];
    // RFC 7946: outer rings counter-clockwise (positive), holes clockwise.
    if ((twice_area > 0) != outer) std::reverse(xy.begin(), xy.end());
    CoverageRing out;
    for (const auto& p : xy) out.push_back(geos_->geodetic(p[0], p[1]));
    return out;
  };
  const int parts = GEOSGetNumGeometries_r(h, g);
  for (int i = 0; i < parts; ++i) {
    const GEOSGeometry* part = GEOSGetGeometryN_r(h, g, i);
    if (GEOSGeomTypeId_r(h, part) != GEOS_POLYGON || GEOSisEmpty_r(h, part) == 1) continue;
    CoveragePolygon polygon;
    polygon.rings.push_back(ring(GEOSGetExteriorRing_r(h, part), true));
    for (int k = 0; k < GEOSGetNumInteriorRings_r(h, part); ++k) {
      polygon.rings.push_back(ring(GEOSGetInteriorRingN_r(h, part, k), false));
    }
    area.push_back(std::move(polygon));
  }
  return area;
}

double coverageAreaKm2(const CoverageArea& area) {
  double total_m2 = 0.0;
  for (const CoveragePolygon& polygon : area) {
    // Outer rings counter-clockwise (positive), holes clockwise: they subtract.
    for (const CoverageRing& ring : polygon.rings) total_m2 += geodesicRingArea(ring);
  }
  return std::abs(total_m2) / 1e6;
}

namespace {

std::string geojsonMultiPolygon(const CoverageArea& area) {
  std::string out = "{\"type\":\"MultiPolygon\",\"coordinates\":[";
  for (std::size_t i = 0; i < area.size(); ++i) {
    out += i ? ",[" : "[";
    for (std::size_t r = 0; r < area[i].rings.size(); ++r) {
      out += r ? ",[" : "[";
      const CoverageRing& ring = area[i].rings[r];
      for (std::size_t k = 0; k < ring.size(); ++k) out += (k ? ",[" : "[") + coordinate(ring[k]) + "]";
      out += "]";
    }
    out += "]";
  }
  return out + "]}";
}

std::string kmlPolygons(const CoverageArea& area) {
  std::string out = "<MultiGeometry>";
  for (const CoveragePolygon& polygon : area) {
    out += "<Polygon><tessellate>1</tessellate>";
    for (std::size_t r = 0; r < polygon.rings.size(); ++r) {
      out += r ? "<innerBoundaryIs><LinearRing><coordinates>" : "<outerBoundaryIs><LinearRing><coordinates>";
      for (const GeodeticPoint& p : polygon.rings[r]) out += coordinate(p) + " ";
      out += r ? "</coordinates></LinearRing></innerBoundaryIs>" : "</coordinates></LinearRing></outerBoundaryIs>";
    }
    out += "</Polygon>";
  }
  return out + "</MultiGeometry>";
}

}  // namespace

std::string coverageGeojson(const CoverageAccumulator& c) {
  std::string out = "{\"type\":\"FeatureCollection\",\"features\":[";
  for (const CoverageInterval& i : c.intervals()) {
    out += "\n{\"type\":\"Feature\",\"geometry\":" + geojsonMultiPolygon(i.area) + ",\"properties\":{\"kind\":\"interval\"," +
           "\"start\":\"" + isoTime(i.start, 1) + "\",\"end\":\"" + isoTime(i.end, 1) + "\",\"area_km2\":" +
           fixed(i.area_km2, 4) + "}},";
  }
  const double start = c.intervals().empty() ? 0.0 : c.intervals().front().start;
  const double end = c.intervals().empty() ? 0.0 : c.intervals().back().end;
  out += "\n{\"type\":\"Feature\",\"geometry\":" + geojsonMultiPolygon(c.total()) +
         ",\"properties\":{\"kind\":\"flight\",\"start\":\"" + isoTime(start, 1) + "\",\"end\":\"" + isoTime(end, 1) +
         "\",\"area_km2\":" + fixed(c.totalKm2(), 4) + ",\"detect_range_m\":[" + fixed(c.config().detect_range_m[0], 1) +
         "," + fixed(c.config().detect_range_m[1], 1) + "],\"footprints\":" + std::to_string(c.footprints()) + "}}";
  return out + "\n]}\n";
}

std::string coverageKml(const CoverageAccumulator& c) {
  std::string k =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\"><Document>"
      "<name>area searched</name>\n"
      "<Style id=\"interval\"><LineStyle><color>ff00a5ff</color><width>1</width></LineStyle>"
      "<PolyStyle><color>4000a5ff</color></PolyStyle></Style>\n"
      "<Style id=\"flight\"><LineStyle><color>ffff8000</color><width>2</width></LineStyle>"
      "<PolyStyle><color>30ff8000</color></PolyStyle></Style>\n";
  for (const CoverageInterval& i : c.intervals()) {
    k += "<Placemark><name>searched " + isoTime(i.start, 0) + " (" + fixed(i.area_km2, 3) +
         " km2 new)</name><TimeSpan><begin>" + isoTime(i.start, 1) + "</begin><end>" + isoTime(i.end, 1) +
         "</end></TimeSpan><styleUrl>#interval</styleUrl>" + kmlPolygons(i.area) + "</Placemark>\n";
  }
  k += "<Placemark><name>area searched, whole flight (" + fixed(c.totalKm2(), 3) + " km2, ground range " +
       fixed(c.config().detect_range_m[0], 0) + "-" + fixed(c.config().detect_range_m[1], 0) +
       " m)</name><styleUrl>#flight</styleUrl>" + kmlPolygons(c.total()) + "</Placemark>\n";
  return k + "</Document></kml>\n";
}

}  // namespace sea_target_geolocation
