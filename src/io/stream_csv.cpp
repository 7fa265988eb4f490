#include "sea_target_geolocation/io/stream_csv.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>

#include "row_parser.h"
#include "sea_target_geolocation/core/memory.h"
#include "sea_target_geolocation/core/numbers.h"

namespace sea_target_geolocation {

using csv_rows::RowParser;
using csv_rows::stampOf;
using csv_rows::writeFile;

void appendStamp(std::string& out, double stamp) { appendFixed(out, stamp, precision::kStamp); }

double quantize(double value, int decimals) {
  std::string text;
  appendFixed(text, value, decimals);
  return *parseNumber(text);
}

namespace {

using namespace csv_schema;

/// The fields of one row: @p values, each with the decimals of its column.
void appendRow(std::string& text, const CsvColumn* columns, std::initializer_list<double> values) {
  std::size_t k = 0;
  for (double v : values) {
    if (k > 0) text += ',';
    appendFixed(text, v, columns[k++].decimals);
  }
  text += '\n';
}

}  // namespace

void readInsCsv(const std::string& path, RecordedStreams& streams) {
  CsvReader reader = CsvReader::open(path);
  const auto c = findColumns(reader, kIns);
  reserveLarge(streams.ins, reader.sizeBytes() / 64);  // rows are ~90 bytes: one allocation
  CsvRow row;
  while (reader.next(row)) {
    InsSample s;
    RowParser p(reader, row);
    p.stamp(*c[kInsStamp], s.stamp);
    p.number(*c[kInsLat], s.pose.lat_deg);
    p.number(*c[kInsLon], s.pose.lon_deg);
    p.number(*c[kInsHeight], s.pose.height_m);
    p.number(*c[kInsHeading], s.pose.heading_deg);
    p.number(*c[kInsPitch], s.pose.pitch_deg);
    p.number(*c[kInsRoll], s.pose.roll_deg);
    if (p.ok()) {
      streams.addIns(s, [&] { return reader.where(row); });
    } else {
      streams.rejected_ins.add(reader.where(row), p.error(), p.category(), stampOf(row, *c[kInsStamp]));
    }
  }
  streams.notes.insert(streams.notes.end(), reader.notes().begin(), reader.notes().end());
}

void readPodCsv(const std::string& path, RecordedStreams& streams) {
  CsvReader reader = CsvReader::open(path);
  const auto c = findColumns(reader, kPod);
  reserveLarge(streams.pod, reader.sizeBytes() / 32);  // rows are ~50 bytes: one allocation
  CsvRow row;
  while (reader.next(row)) {
    PodSample s;
    RowParser p(reader, row);
    p.stamp(*c[kPodStamp], s.stamp);
    p.number(*c[kPodPan], s.pod.pan_deg);
    p.number(*c[kPodTilt], s.pod.tilt_deg);
    p.number(*c[kPodFocal], s.pod.focal_mm);
    if (c[kPodRoll]) p.number(*c[kPodRoll], s.pod.roll_deg);
    if (p.ok()) {
      streams.addPod(s, [&] { return reader.where(row); });
    } else {
      streams.rejected_pod.add(reader.where(row), p.error(), p.category(), stampOf(row, *c[kPodStamp]));
    }
  }
  streams.notes.insert(streams.notes.end(), reader.notes().begin(), reader.notes().end());
}

DetectionCsvReader::DetectionCsvReader(const std::string& path)
    : reader_(CsvReader::open(path)), columns_(findColumns(reader_, kDetections)) {}

const DetectionRecord* DetectionCsvReader::next() {
  if (!reader_.next(row_)) return nullptr;
  record_ = DetectionRecord();
  record_.position = row_.line;
  RowParser p(reader_, row_);
  const auto& c = columns_;
  p.stamp(*c[kDetStamp], record_.detection.stamp);
  p.integer(*c[kDetFrame], record_.detection.frame);
  // No id (an empty field, no column): the detector does not keep ids (docs/formats.md).
  // (a short row is the parser's error: the field is read only when the row has it)
  const auto target = c[kDetTarget];
  if (target && (!p.ok() || *target >= row_.fields.size() || !row_.fields[*target].empty())) {
    p.integer(*target, record_.detection.target_id);
  } else {
    record_.detection.target_id = kNoDetectorId;
  }
  p.number(*c[kDetU], record_.detection.pixel.u);
  p.number(*c[kDetV], record_.detection.pixel.v);
  // A laser range where the pod ranged this target; empty where it did not.
  const auto range = c[kDetRange];
  if (range && p.ok() && *range < row_.fields.size() && !row_.fields[*range].empty()) {
    double metres = 0.0;
    p.number(*range, metres);
    record_.detection.range_m = metres;
  }
  if (!p.ok()) {
    std::array<std::string, 3> raw;
    const std::optional<std::size_t> columns[] = {c[kDetStamp], c[kDetFrame], c[kDetTarget]};
    for (int k = 0; k < 3; ++k) {
      if (columns[k] && *columns[k] < row_.fields.size()) raw[k] = std::string(row_.fields[*columns[k]]);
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

void writeInsCsv(const std::string& path, const std::vector<InsSample>& samples) {
  std::string text = csvHeader(kIns);
  for (const auto& s : samples) {
    const InsPose& p = s.pose;
    appendRow(text, kIns.data(), {s.stamp, p.lat_deg, p.lon_deg, p.height_m, p.heading_deg, p.pitch_deg, p.roll_deg});
  }
  writeFile(path, text);
}

void writePodCsv(const std::string& path, const std::vector<PodSample>& samples) {
  // roll_deg only for a gimbal that rolls: a two-axis pod's file keeps its four columns.
  const bool roll = std::any_of(samples.begin(), samples.end(), [](const PodSample& s) { return s.pod.roll_deg != 0.0; });
  std::string text = roll ? csvHeader(kPod) : csvHeader(kPod, {kPodRoll});
  static_assert(kPodRoll == kPod.size() - 1, "the optional roll is the last column");
  for (const auto& s : samples) {
    if (roll) {
      appendRow(text, kPod.data(), {s.stamp, s.pod.pan_deg, s.pod.tilt_deg, s.pod.focal_mm, s.pod.roll_deg});
    } else {
      appendRow(text, kPod.data(), {s.stamp, s.pod.pan_deg, s.pod.tilt_deg, s.pod.focal_mm});
    }
  }
  writeFile(path, text);
}

void writeDetectionsCsv(const std::string& path, const std::vector<Detection>& detections) {
  // range_m only for a pod that ranged: a file without ranges keeps its five columns.
  const bool ranged = std::any_of(detections.begin(), detections.end(), [](const Detection& d) { return d.range_m.has_value(); });
  static_assert(kDetRange == kDetections.size() - 1, "the optional range is the last column");
  std::string text = ranged ? csvHeader(kDetections) : csvHeader(kDetections, {kDetRange});
  for (const auto& d : detections) {
    appendStamp(text, d.stamp);
    text += ',' + std::to_string(d.frame) + ',' + (d.target_id == kNoDetectorId ? std::string() : std::to_string(d.target_id)) + ',';
    appendFixed(text, d.pixel.u, kDetections[kDetU].decimals);
    text += ',';
    appendFixed(text, d.pixel.v, kDetections[kDetV].decimals);
    if (ranged) {
      text += ',';
      if (d.range_m) appendFixed(text, *d.range_m, kDetections[kDetRange].decimals);
    }
    text += '\n';
  }
  writeFile(path, text);
}

namespace {

class CsvInput : public RecordedInput {
 public:
  explicit CsvInput(std::string detections) : path_(std::move(detections)) {}
  std::unique_ptr<DetectionSource> detections() const override { return std::make_unique<DetectionCsvReader>(path_); }

 private:
  std::string path_;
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
    RecordedStreams held;
    held.detections = readDetectionsCsv(detections);
    input = inputInMemory(std::move(held));
  }
  readInsCsv(ins, input->streams);
  readPodCsv(pod, input->streams);
  input->streams.detections_source = detections;
  input->streams.ins_source = ins;
  input->streams.pod_source = pod;
  return input;
}

}  // namespace sea_target_geolocation
