#include "sea_target_geolocation/streams.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

#include <sys/stat.h>

#include "sea_target_geolocation/memory.h"
#include "sea_target_geolocation/numbers.h"
#include "sea_target_geolocation/output_file.h"
#include "sea_target_geolocation/text.h"

namespace sea_target_geolocation {

namespace {

std::optional<std::int64_t> parseInteger(std::string_view text) {
  std::int64_t value = 0;
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

/// Parses the named fields of a row; the first failure is kept as text (with the
/// offending field, for messages) and as a category (without it, for counts).
class RowParser {
 public:
  RowParser(const CsvReader& reader, const CsvRow& row) : reader_(reader), row_(row) {
    if (row.error) {
      fail(row.error, "");
    } else if (!reader.complete(row)) {
      fail("wrong number of fields", "expected " + std::to_string(reader.header().size()) + " fields, found " +
                                         std::to_string(row.fields.size()));
    }
  }
  void number(std::size_t column, double& into) { field(column, "not a number", into, parseNumber); }
  void stamp(std::size_t column, double& into) { field(column, "not a time stamp", into, parseStamp); }
  void integer(std::size_t column, std::int64_t& into) { field(column, "not an integer", into, parseInteger); }
  bool ok() const { return category_ == nullptr; }
  const std::string& error() const { return error_; }
  const char* category() const { return category_; }

 private:
  template <typename T, typename Parse>
  void field(std::size_t column, const char* what, T& into, Parse parse) {
    if (!ok()) return;
    if (auto v = parse(row_.fields[column])) {
      into = *v;
      return;
    }
    const std::string kind = "column '" + reader_.header()[column] + "': " + what;
    fail(internText(kind), kind + ": " + quotedForMessage(row_.fields[column]));
  }
  void fail(const char* category, std::string error) {
    category_ = category;
    error_ = error.empty() ? category : std::move(error);
  }
  const CsvReader& reader_;
  const CsvRow& row_;
  std::string error_;
  const char* category_ = nullptr;
};

/// The stamp of a row that did not parse, if that field did: the refused sample still
/// closes its bracket.
double stampOf(const CsvRow& row, std::size_t column) {
  if (row.error || column >= row.fields.size()) return NAN;
  return parseStamp(row.fields[column]).value_or(NAN);
}

void writeFile(const std::string& path, const std::string& text) { writeFileAtomically(path, text); }

}  // namespace

void appendStamp(std::string& out, double stamp) { appendFixed(out, stamp, precision::kStamp); }

double quantize(double value, int decimals) {
  std::string text;
  appendFixed(text, value, decimals);
  return *parseNumber(text);
}

void readInsCsv(const std::string& path, RecordedStreams& streams) {
  CsvReader reader = CsvReader::open(path);
  const std::size_t c_stamp = reader.requireColumn("stamp"), c_lat = reader.requireColumn("lat_deg"),
                    c_lon = reader.requireColumn("lon_deg"), c_h = reader.requireColumn("height_m"),
                    c_heading = reader.requireColumn("heading_deg"), c_pitch = reader.requireColumn("pitch_deg"),
                    c_roll = reader.requireColumn("roll_deg");
  reserveLarge(streams.ins, reader.sizeBytes() / 64);  // rows are ~90 bytes: one allocation
  CsvRow row;
  while (reader.next(row)) {
    InsSample s;
    RowParser p(reader, row);
    p.stamp(c_stamp, s.stamp);
    p.number(c_lat, s.pose.lat_deg);
    p.number(c_lon, s.pose.lon_deg);
    p.number(c_h, s.pose.height_m);
    p.number(c_heading, s.pose.heading_deg);
    p.number(c_pitch, s.pose.pitch_deg);
    p.number(c_roll, s.pose.roll_deg);
    if (p.ok()) {
      streams.addIns(s, [&] { return reader.where(row); });
    } else {
      streams.rejected_ins.add(reader.where(row), p.error(), p.category(), stampOf(row, c_stamp));
    }
  }
}

void readPodCsv(const std::string& path, RecordedStreams& streams) {
  CsvReader reader = CsvReader::open(path);
  const std::size_t c_stamp = reader.requireColumn("stamp"), c_pan = reader.requireColumn("pan_deg"),
                    c_tilt = reader.requireColumn("tilt_deg"), c_focal = reader.requireColumn("focal_mm");
  reserveLarge(streams.pod, reader.sizeBytes() / 32);  // rows are ~50 bytes: one allocation
  CsvRow row;
  while (reader.next(row)) {
    PodSample s;
    RowParser p(reader, row);
    p.stamp(c_stamp, s.stamp);
    p.number(c_pan, s.pod.pan_deg);
    p.number(c_tilt, s.pod.tilt_deg);
    p.number(c_focal, s.pod.focal_mm);
    if (p.ok()) {
      streams.addPod(s, [&] { return reader.where(row); });
    } else {
      streams.rejected_pod.add(reader.where(row), p.error(), p.category(), stampOf(row, c_stamp));
    }
  }
}

void StreamRejections::add(const std::string& where, const std::string& why, const char* category, double stamp) {
  ++count;
  if (reasons.size() < kMaxReasons || reasons.count(category)) {
    ++reasons[category];
  } else {
    ++reasons["other reasons"];
  }
  if (examples.size() < kMaxExamples) examples.push_back({where, why});
  if (std::isfinite(stamp)) refused.push_back({stamp, category});
}

const std::string& DetectionRecord::parseError() const {
  static const std::string none;
  return failure ? failure->why : none;
}

std::string RecordedStreams::where(const DetectionRecord& record) const {
  if (position_name == "line") return detections_source + ":" + std::to_string(record.position);
  return detections_source + ": " + position_name + " " + std::to_string(record.position);
}

DetectionRecord failedDetection(std::uint64_t position, std::string why, const char* category,
                                std::array<std::string, 3> raw_keys) {
  DetectionRecord r;
  r.detection.pixel = {NAN, NAN};
  r.position = position;
  for (auto& key : raw_keys) key = std::string(printableField(key));  // never binary into an output field
  r.failure = std::make_shared<const RecordFailure>(RecordFailure{std::move(why), category, std::move(raw_keys)});
  return r;
}

DetectionCsvReader::DetectionCsvReader(const std::string& path)
    : reader_(CsvReader::open(path)),
      c_stamp_(reader_.requireColumn("stamp")),
      c_frame_(reader_.requireColumn("frame")),
      c_id_(reader_.requireColumn("target_id")),
      c_u_(reader_.requireColumn("u_px")),
      c_v_(reader_.requireColumn("v_px")) {}

const DetectionRecord* DetectionCsvReader::next() {
  if (!reader_.next(row_)) return nullptr;
  record_ = DetectionRecord();
  record_.position = row_.line;
  RowParser p(reader_, row_);
  p.stamp(c_stamp_, record_.detection.stamp);
  p.integer(c_frame_, record_.detection.frame);
  p.integer(c_id_, record_.detection.target_id);
  p.number(c_u_, record_.detection.pixel.u);
  p.number(c_v_, record_.detection.pixel.v);
  if (!p.ok()) {
    std::array<std::string, 3> raw;
    const std::size_t columns[] = {c_stamp_, c_frame_, c_id_};
    for (int k = 0; k < 3; ++k) {
      if (columns[k] < row_.fields.size()) raw[k] = std::string(row_.fields[columns[k]]);
    }
    record_ = failedDetection(row_.line, p.error(), p.category(), std::move(raw));
  }
  return &record_;
}

std::vector<DetectionRecord> readDetectionsCsv(const std::string& path) {
  DetectionCsvReader reader(path);
  std::vector<DetectionRecord> out;
  reserveLarge(out, reader.sizeBytes() / 40);  // rows are ~50 bytes: one allocation
  while (const DetectionRecord* r = reader.next()) out.push_back(*r);
  return out;
}

void TruthTable::add(std::int64_t target_id, std::optional<double> stamp, const GeodeticPoint& point) {
  tracks_[target_id].push_back({stamp.value_or(0.0), point});
  if (!stamp) static_[target_id] = true;
}

void TruthTable::finish() {
  for (auto& [id, track] : tracks_) {
    std::stable_sort(track.begin(), track.end(), [](const Entry& a, const Entry& b) { return a.stamp < b.stamp; });
  }
}

std::vector<std::int64_t> TruthTable::targets() const {
  std::vector<std::int64_t> ids;
  for (const auto& [id, track] : tracks_) ids.push_back(id);
  return ids;
}

std::optional<GeodeticPoint> TruthTable::at(std::int64_t target_id, double stamp) const {
  const auto it = tracks_.find(target_id);
  if (it == tracks_.end() || it->second.empty()) return std::nullopt;
  const auto& track = it->second;
  if (static_.count(target_id) || track.size() == 1) return track.front().point;
  if (stamp < track.front().stamp || stamp > track.back().stamp) return std::nullopt;
  const auto upper = std::upper_bound(track.begin(), track.end(), stamp,
                                      [](double t, const Entry& e) { return t < e.stamp; });
  if (upper == track.end()) return track.back().point;
  const Entry& b = *upper;
  const Entry& a = *(upper - 1);
  const double w = b.stamp > a.stamp ? (stamp - a.stamp) / (b.stamp - a.stamp) : 0.0;
  GeodeticPoint p;
  p.lat_deg = a.point.lat_deg + w * (b.point.lat_deg - a.point.lat_deg);
  p.lon_deg = a.point.lon_deg + w * wrapDeg180(b.point.lon_deg - a.point.lon_deg);
  p.height_m = a.point.height_m + w * (b.point.height_m - a.point.height_m);
  return p;
}

TruthTable readTruthCsv(const std::string& path) {
  CsvReader reader = CsvReader::open(path);
  const std::size_t c_id = reader.requireColumn("target_id"), c_lat = reader.requireColumn("lat_deg"),
                    c_lon = reader.requireColumn("lon_deg"), c_h = reader.requireColumn("height_m");
  const auto c_stamp = reader.column("stamp");
  TruthTable truth;
  std::map<std::int64_t, std::size_t> first_line;  // without stamps, one row per target
  CsvRow row;
  while (reader.next(row)) {
    RowParser p(reader, row);
    std::int64_t id = 0;
    GeodeticPoint point;
    double stamp = 0.0;
    p.integer(c_id, id);
    p.number(c_lat, point.lat_deg);
    p.number(c_lon, point.lon_deg);
    p.number(c_h, point.height_m);
    if (c_stamp) p.stamp(*c_stamp, stamp);
    // Truth is the yardstick: a bad truth row is an error, not something to skip.
    if (!p.error().empty()) throw CsvError(reader.where(row) + ": " + p.error());
    if (!(std::abs(point.lat_deg) <= 90.0) || !std::isfinite(point.lon_deg) || !std::isfinite(point.height_m)) {
      throw CsvError(reader.where(row) + ": truth position is not a valid latitude/longitude/height");
    }
    if (!c_stamp && !first_line.emplace(id, row.line).second) {
      throw CsvError(reader.where(row) + ": a second row for target " + std::to_string(id) + " (first at line " +
                     std::to_string(first_line[id]) + ") and no 'stamp' column: a moving target needs stamps, a " +
                     "static one a single row");
    }
    truth.add(id, c_stamp ? std::optional<double>(stamp) : std::nullopt, point);
  }
  truth.finish();
  return truth;
}

void writeInsCsv(const std::string& path, const std::vector<InsSample>& samples) {
  std::string text = "stamp,lat_deg,lon_deg,height_m,heading_deg,pitch_deg,roll_deg\n";
  for (const auto& s : samples) {
    appendStamp(text, s.stamp);
    const double v[] = {s.pose.lat_deg, s.pose.lon_deg, s.pose.height_m, s.pose.heading_deg, s.pose.pitch_deg,
                        s.pose.roll_deg};
    // 1e-10° ≈ 10 µm, angles to 1e-8° (≈ 0.1 mm at 1 km even at grazing incidence).
    const int d[] = {precision::kLatLon, precision::kLatLon, precision::kHeight,
                     precision::kAngle,  precision::kAngle,  precision::kAngle};
    for (int k = 0; k < 6; ++k) {
      text += ',';
      appendFixed(text, v[k], d[k]);
    }
    text += '\n';
  }
  writeFile(path, text);
}

void writePodCsv(const std::string& path, const std::vector<PodSample>& samples) {
  std::string text = "stamp,pan_deg,tilt_deg,focal_mm\n";
  for (const auto& s : samples) {
    appendStamp(text, s.stamp);
    text += ',';
    appendFixed(text, s.pod.pan_deg, precision::kAngle);
    text += ',';
    appendFixed(text, s.pod.tilt_deg, precision::kAngle);
    text += ',';
    appendFixed(text, s.pod.focal_mm, precision::kFocal);
    text += '\n';
  }
  writeFile(path, text);
}

void writeDetectionsCsv(const std::string& path, const std::vector<Detection>& detections) {
  std::string text = "stamp,frame,target_id,u_px,v_px\n";
  for (const auto& d : detections) {
    appendStamp(text, d.stamp);
    text += ',' + std::to_string(d.frame) + ',' + std::to_string(d.target_id) + ',';
    appendFixed(text, d.pixel.u, precision::kPixel);
    text += ',';
    appendFixed(text, d.pixel.v, precision::kPixel);
    text += '\n';
  }
  writeFile(path, text);
}

void writeTruthCsv(const std::string& path, const TruthTable& truth) {
  bool moving = false;
  for (auto id : truth.targets()) moving |= !truth.isStatic(id);
  std::string text = moving ? "stamp,target_id,lat_deg,lon_deg,height_m\n" : "target_id,lat_deg,lon_deg,height_m\n";
  for (auto id : truth.targets()) {
    for (const auto& e : truth.track(id)) {
      if (moving) {
        appendStamp(text, e.stamp);
        text += ',';
      }
      text += std::to_string(id) + ',';
      appendFixed(text, e.point.lat_deg, precision::kLatLon);
      text += ',';
      appendFixed(text, e.point.lon_deg, precision::kLatLon);
      text += ',';
      appendFixed(text, e.point.height_m, precision::kHeight);
      text += '\n';
    }
  }
  writeFile(path, text);
}

std::uint64_t StreamCensus::count(const std::string& name, const std::string& type) const {
  const auto n = counts_.find(name);
  if (n == counts_.end()) return 0;
  const auto t = n->second.find(type);
  return t == n->second.end() ? 0 : t->second;
}

const std::map<std::string, std::uint64_t>& StreamCensus::types(const std::string& name) const {
  static const std::map<std::string, std::uint64_t> none;
  const auto n = counts_.find(name);
  return n == counts_.end() ? none : n->second;
}

std::string StreamCensus::choose(const std::string& type, const std::string& requested, const std::string& what,
                                 const std::string& option, const std::string& origin) const {
  if (!requested.empty()) {
    if (counts_.count(requested)) return requested;
    throw InputError(origin + ": no " + what + " '" + requested + "' (" + option + ") in it; it holds " + describe());
  }
  std::vector<std::string> carriers;
  for (const auto& [name, types] : counts_) {
    if (types.count(type)) carriers.push_back(name);
  }
  if (carriers.size() == 1) return carriers.front();
  if (carriers.empty()) {
    throw InputError(origin + ": no " + type + " messages in it; it holds " +
                     (counts_.empty() ? std::string("nothing") : describe()) + "; name the " + what + " with " +
                     option);
  }
  std::string list;
  for (const auto& name : carriers) list += (list.empty() ? "'" : ", '") + name + "' (" + std::to_string(count(name, type)) + ")";
  throw InputError(origin + ": " + type + " messages on several " + what + "s: " + list + "; choose one with " + option);
}

std::string StreamCensus::describe() const {
  std::vector<std::pair<std::uint64_t, std::string>> entries;
  for (const auto& [name, types] : counts_) {
    for (const auto& [type, n] : types) {
      entries.push_back({n, quotedForMessage(name, 64) + " " + std::to_string(n) + " × " + type});
    }
  }
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::string out;
  for (std::size_t i = 0; i < entries.size() && i < 30; ++i) out += (i ? ", " : "") + entries[i].second;
  if (entries.size() > 30) out += ", … (" + std::to_string(entries.size() - 30) + " more)";
  return out;
}

namespace {

class CsvInput : public RecordedInput {
 public:
  explicit CsvInput(std::string detections) : path_(std::move(detections)) {}
  std::unique_ptr<DetectionSource> detections() const override { return std::make_unique<DetectionCsvReader>(path_); }

 private:
  std::string path_;
};

class MemoryInput : public RecordedInput {
 public:
  std::unique_ptr<DetectionSource> detections() const override {
    return std::make_unique<DetectionList>(streams.detections);
  }
};

}  // namespace

std::unique_ptr<RecordedInput> openCsvInput(const std::string& ins, const std::string& pod,
                                            const std::string& detections) {
  struct stat info {};
  std::unique_ptr<RecordedInput> input;
  if (::stat(detections.c_str(), &info) == 0 && S_ISREG(info.st_mode)) {
    DetectionCsvReader check(detections);  // a missing column fails now, before any work
    input = std::make_unique<CsvInput>(detections);
  } else {
    // A pipe is read once: its detections are held.
    input = std::make_unique<MemoryInput>();
    input->streams.detections = readDetectionsCsv(detections);
  }
  readInsCsv(ins, input->streams);
  readPodCsv(pod, input->streams);
  input->streams.detections_source = detections;
  return input;
}

std::unique_ptr<RecordedInput> inputInMemory(RecordedStreams streams) {
  auto input = std::make_unique<MemoryInput>();
  input->streams = std::move(streams);
  return input;
}

}  // namespace sea_target_geolocation
