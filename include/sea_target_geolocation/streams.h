/**
 * @file streams.h
 * @brief The recorded streams of SPEC §4 (ins.csv, pod.csv, detections.csv,
 * truth.csv) as core types, and their CSV readers.
 */
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sea_target_geolocation/csv.h"
#include "sea_target_geolocation/observations.h"
#include "sea_target_geolocation/time_matching.h"

namespace sea_target_geolocation {

/// One detection: a target's pixel in one image.
struct Detection {
  double stamp = 0.0;          ///< image time, seconds since the epoch
  std::int64_t frame = 0;
  std::int64_t target_id = 0;
  Pixel pixel;
};

/// Why a detection record could not be read, and its key fields as written (so that
/// its results row still says which detection it was).
struct RecordFailure {
  std::string why;
  std::array<std::string, 3> raw_keys;  ///< stamp, frame, target_id
};

/// A detection as read: compact (a million of them is an hour of flight), with
/// where it came from and, when it did not parse, why.
struct DetectionRecord {
  Detection detection;
  std::uint64_t position = 0;  ///< line in the CSV, event in the LCM log, message in the bag
  std::shared_ptr<const RecordFailure> failure;  ///< null when it parsed
  bool parsed() const { return !failure; }
  const std::string& parseError() const;
};

/// A malformed row of a pose stream: reported, then skipped or fatal (--on-error).
struct RejectedRow {
  std::string where;
  std::string why;
};

/// Surveyed or simulated truth per target: one static position, or a track.
class TruthTable {
 public:
  void add(std::int64_t target_id, std::optional<double> stamp, const GeodeticPoint& point);
  /// Sorts the tracks; call once after the last add().
  void finish();
  /// The truth of a target at a time: static, or interpolated on its track (nothing
  /// outside the track's time span or for unknown targets).
  std::optional<GeodeticPoint> at(std::int64_t target_id, double stamp) const;
  bool empty() const { return tracks_.empty(); }
  std::vector<std::int64_t> targets() const;
  struct Entry {
    double stamp;
    GeodeticPoint point;
  };
  const std::vector<Entry>& track(std::int64_t target_id) const { return tracks_.at(target_id); }
  bool isStatic(std::int64_t target_id) const { return static_.count(target_id) != 0; }

 private:
  std::map<std::int64_t, std::vector<Entry>> tracks_;
  std::map<std::int64_t, bool> static_;
};

/// Everything `seageo process` consumes, whatever the log format.
struct RecordedStreams {
  std::vector<InsSample> ins;
  std::vector<PodSample> pod;
  std::vector<DetectionRecord> detections;
  std::vector<RejectedRow> rejected_ins;
  std::vector<RejectedRow> rejected_pod;
  std::string detections_source;         ///< the file the detections came from
  std::string position_name = "line";    ///< what DetectionRecord::position counts
  /// "file:line" for CSV, "file: log event N" for logs, for messages.
  std::string where(const DetectionRecord& record) const;
};

/// Detections one at a time, wherever they are held.
class DetectionSource {
 public:
  virtual ~DetectionSource() = default;
  /// The next record, valid until the next call; null at the end.
  virtual const DetectionRecord* next() = 0;
  /// Fraction consumed, for progress bars.
  virtual double progress() const = 0;
};

/// Over records in memory (LCM logs, bags, tests).
class DetectionList : public DetectionSource {
 public:
  explicit DetectionList(const std::vector<DetectionRecord>& records) : records_(records) {}
  const DetectionRecord* next() override { return i_ < records_.size() ? &records_[i_++] : nullptr; }
  double progress() const override { return records_.empty() ? 1.0 : static_cast<double>(i_) / records_.size(); }

 private:
  const std::vector<DetectionRecord>& records_;
  std::size_t i_ = 0;
};

/// detections.csv a row at a time, so that memory does not grow with the log
/// (`process` streams it; an hour of flight is a million rows). Throws CsvError when
/// the file cannot be read or lacks a column; a malformed row is a record with a
/// failure.
class DetectionCsvReader : public DetectionSource {
 public:
  explicit DetectionCsvReader(const std::string& path);
  const DetectionRecord* next() override;
  double progress() const override { return reader_.progress(); }
  std::size_t sizeBytes() const { return reader_.sizeBytes(); }

 private:
  CsvReader reader_;
  std::size_t c_stamp_, c_frame_, c_id_, c_u_, c_v_;
  CsvRow row_;
  DetectionRecord record_;
};

/// Readers; malformed rows come back in @p rejected (pose streams) or as
/// DetectionRecords with a failure (detections), never silently dropped.
std::vector<InsSample> readInsCsv(const std::string& path, std::vector<RejectedRow>& rejected);
std::vector<PodSample> readPodCsv(const std::string& path, std::vector<RejectedRow>& rejected);
std::vector<DetectionRecord> readDetectionsCsv(const std::string& path);
/// A record that could not be read.
DetectionRecord failedDetection(std::uint64_t position, std::string why, std::array<std::string, 3> raw_keys = {});
TruthTable readTruthCsv(const std::string& path);

/// Calls @p image(first, last) for each run of detections that share stamp and frame
/// (one image: one LCM or ROS message).
template <typename Function>
void forEachImage(const std::vector<Detection>& detections, Function image) {
  for (std::size_t i = 0; i < detections.size();) {
    std::size_t j = i + 1;
    while (j < detections.size() && detections[j].stamp == detections[i].stamp && detections[j].frame == detections[i].frame) {
      ++j;
    }
    image(i, j);
    i = j;
  }
}

/// Writers of the same formats (used by the simulator and `convert`).
void writeInsCsv(const std::string& path, const std::vector<InsSample>& samples);
void writePodCsv(const std::string& path, const std::vector<PodSample>& samples);
void writeDetectionsCsv(const std::string& path, const std::vector<Detection>& detections);
void writeTruthCsv(const std::string& path, const TruthTable& truth);

/// Stamps as written by every writer: decimal seconds, microseconds (LCM's unit).
void appendStamp(std::string& out, double stamp);

/// Decimals each writer keeps: stamps 6 (1 µs), lat/lon 10, heights 4, angles 8,
/// focal 4, pixels 6. The simulator rounds its output to these, so a flight written
/// as CSV, LCM log or bag carries bit-identical numbers.
namespace precision {
constexpr int kStamp = 6, kLatLon = 10, kHeight = 4, kAngle = 8, kFocal = 4, kPixel = 6;
}
/// @p value rounded to @p decimals exactly as the CSV writers and readers round it.
double quantize(double value, int decimals);

}  // namespace sea_target_geolocation
