/**
 * @file stream_csv.h
 * @brief The CSV files of the INS, pod and detection streams (docs/formats.md; their
 * columns in csv_schema.h): readers (every row a sample, a refusal or a failed record)
 * and writers.
 */
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sea_target_geolocation/io/csv.h"
#include "sea_target_geolocation/io/csv_schema.h"
#include "sea_target_geolocation/core/streams.h"

namespace sea_target_geolocation {

/// detections.csv a row at a time, so that memory does not grow with the log
/// (`process` streams it; an hour of flight is a million rows). Throws CsvError when
/// the file cannot be read or lacks a column; a malformed row is a record with a
/// failure.
class DetectionCsvReader : public DetectionSource {
 public:
  explicit DetectionCsvReader(const std::string& path);
  const DetectionRecord* next() override;
  double progress() const override { return reader_.progress(); }
  std::vector<std::string> notes() const override { return reader_.notes(); }
  std::size_t sizeBytes() const { return reader_.sizeBytes(); }

 private:
  CsvReader reader_;
  std::array<std::optional<std::size_t>, csv_schema::kDetections.size()> columns_;
  CsvRow row_;
  DetectionRecord record_;
};

/// The three stream CSVs: INS and pod read, detections.csv streamed.
std::unique_ptr<RecordedInput> openCsvInput(const std::string& ins, const std::string& pod,
                                            const std::string& detections);
/// Readers; malformed rows and refused samples go to streams.rejected_* (pose
/// streams) or become DetectionRecords with a failure (detections), never silently
/// dropped.
void readInsCsv(const std::string& path, RecordedStreams& streams);
void readPodCsv(const std::string& path, RecordedStreams& streams);
std::vector<DetectionRecord> readDetectionsCsv(const std::string& path);
/// Writers of the same formats (used by the simulator and `convert`).
void writeInsCsv(const std::string& path, const std::vector<InsSample>& samples);
void writePodCsv(const std::string& path, const std::vector<PodSample>& samples);
void writeDetectionsCsv(const std::string& path, const std::vector<Detection>& detections);

/// Stamps as written by every writer: decimal seconds, microseconds (LCM's unit).
void appendStamp(std::string& out, double stamp);

/// @p value rounded to @p decimals exactly as the CSV writers and readers round it.
double quantize(double value, int decimals);

}  // namespace sea_target_geolocation
