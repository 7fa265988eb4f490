#include "sea_target_geolocation/stream_csv.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>

#include "row_parser.h"
#include "sea_target_geolocation/memory.h"
#include "sea_target_geolocation/numbers.h"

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
  streams.notes.insert(streams.notes.end(), reader.notes().begin(), reader.notes().end());
}

void readPodCsv(const std::string& path, RecordedStreams& streams) {
  CsvReader reader = CsvReader::open(path);
  const std::size_t c_stamp = reader.requireColumn("stamp"), c_pan = reader.requireColumn("pan_deg"),
                    c_tilt = reader.requireColumn("tilt_deg"), c_focal = reader.requireColumn("focal_mm");
  const auto c_roll = reader.column("roll_deg");  // a three-axis gimbal's (SPEC §10)
  reserveLarge(streams.pod, reader.sizeBytes() / 32);  // rows are ~50 bytes: one allocation
  CsvRow row;
  while (reader.next(row)) {
    PodSample s;
    RowParser p(reader, row);
    p.stamp(c_stamp, s.stamp);
    p.number(c_pan, s.pod.pan_deg);
    p.number(c_tilt, s.pod.tilt_deg);
    p.number(c_focal, s.pod.focal_mm);
    if (c_roll) p.number(*c_roll, s.pod.roll_deg);
    if (p.ok()) {
      streams.addPod(s, [&] { return reader.where(row); });
    } else {
      streams.rejected_pod.add(reader.where(row), p.error(), p.category(), stampOf(row, c_stamp));
    }
  }
  streams.notes.insert(streams.notes.end(), reader.notes().begin(), reader.notes().end());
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
  // roll_deg only for a gimbal that rolls: a two-axis pod's file keeps its four columns.
  const bool roll = std::any_of(samples.begin(), samples.end(), [](const PodSample& s) { return s.pod.roll_deg != 0.0; });
  std::string text = roll ? "stamp,pan_deg,tilt_deg,focal_mm,roll_deg\n" : "stamp,pan_deg,tilt_deg,focal_mm\n";
  for (const auto& s : samples) {
    appendStamp(text, s.stamp);
    text += ',';
    appendFixed(text, s.pod.pan_deg, precision::kAngle);
    text += ',';
    appendFixed(text, s.pod.tilt_deg, precision::kAngle);
    text += ',';
    appendFixed(text, s.pod.focal_mm, precision::kFocal);
    if (roll) {
      text += ',';
      appendFixed(text, s.pod.roll_deg, precision::kAngle);
    }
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
