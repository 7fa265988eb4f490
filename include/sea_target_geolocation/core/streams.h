/**
 * @file streams.h
 * @brief Recorded streams as the pipeline consumes them, whatever the format: the
 * INS and pod samples, the detections (one record each, parsed or with why not),
 * what the readers refused, repaired and found damaged, and which streams were read.
 */
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/pose.h"
#include "sea_target_geolocation/core/status.h"
#include "sea_target_geolocation/core/stream_clock.h"
#include "sea_target_geolocation/core/validation.h"

namespace sea_target_geolocation {

/**
 * @brief A sample that was refused (a value out of range, a field that did not parse)
 * at a time that could still be read. No interpolation may use it or reach across it:
 * an image whose bracket would need it has no pose, with this reason.
 */
struct RefusedSample {
  double stamp = 0.0;    ///< on the stream's own clock
  const char* why = "";  ///< static or interned text (internText)
};

/// What sorting a stream found and did, for the report.
struct StreamRepairs {
  std::size_t out_of_order = 0;  ///< samples whose stamp was below the previous one
  std::size_t duplicates = 0;    ///< samples dropped because their stamp repeated
  std::size_t invalid = 0;       ///< samples refused by sampleProblem() here (readers refuse them first)
};

/// The detector gave a detection no id: empty in CSV, −1 in messages (docs/formats.md).
constexpr std::int64_t kNoDetectorId = -1;

/// One detection: a target's pixel in one image.
struct Detection {
  double stamp = 0.0;          ///< image time, seconds since the epoch
  std::int64_t frame = 0;
  std::int64_t target_id = 0;  ///< the detector's id, kNoDetectorId for none
  Pixel pixel;
  /// The pod's laser range to this target, m (none: the detection has no range).
  std::optional<double> range_m = std::nullopt;
};

/// Why a detection record could not be read, and its key fields as written (so that
/// its results row still says which detection it was).
struct RecordFailure {
  std::string why;                      ///< with the offending text, for messages
  const char* category = "";            ///< the same without it (static or interned), for counts
  std::array<std::string, 3> raw_keys;  ///< stamp, frame, target_id (printable, else empty)
};

/// A detection as read: compact (a million of them is an hour of flight), with
/// where it came from and, when it did not parse, why.
struct DetectionRecord {
  Detection detection;
  std::uint64_t position = 0;  ///< line in the CSV, event in the LCM log, message in the bag
  std::shared_ptr<const RecordFailure> failure;  ///< null when it parsed
  /// A detection that parsed but whose stamp cannot be an image time (ImageTimes): why
  /// (static or interned text), and the status it is given instead of being located.
  const char* refused = nullptr;
  Status refused_status = Status::Ok;
  bool parsed() const { return !failure; }
  const std::string& parseError() const;
};

/// A malformed row of a pose stream: reported, then skipped or fatal (--on-error).
struct RejectedRow {
  std::string where;
  std::string why;
};

/**
 * @brief What the readers of one pose stream refused, in bounded memory: the count
 * per reason, the first examples with where they were, and the time of each refused
 * sample whose stamp could be read (time matching keeps images away from them).
 */
struct StreamRejections {
  static constexpr std::size_t kMaxExamples = 20;
  static constexpr std::size_t kMaxReasons = 64;  ///< further reasons are counted as "other"
  std::uint64_t count = 0;
  std::map<std::string, std::uint64_t> reasons;
  std::vector<RejectedRow> examples;
  std::vector<RefusedSample> refused;
  /// @p category is @p why without the offending value; @p stamp when it was read.
  void add(const std::string& where, const std::string& why, const char* category, double stamp = NAN);
  /// One refusal counted under @p from is counted under @p to instead (what a sample
  /// was became clear only from the samples after it).
  void recount(const char* from, const char* to);
  bool empty() const { return count == 0; }
};

/// A recorded input that cannot be used at all (not a log of its kind, no stream of a
/// type in it, two that could be it): the message says which file and why.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Topics (bag) or channels (LCM log) to read the streams from; an empty name means
/// the stream is found by its message type, on whatever topic or channel it is.
struct StreamNames {
  std::string ins, pod, detections;
};

/// What a log holds: for each topic or channel, how many messages of each type.
class StreamCensus {
 public:
  void add(const std::string& name, const std::string& type, std::uint64_t n = 1) { counts_[name][type] += n; }
  std::uint64_t count(const std::string& name, const std::string& type) const;
  /// Message types and counts on one topic or channel (empty when it is not there).
  const std::map<std::string, std::uint64_t>& types(const std::string& name) const;
  /**
   * @brief The topic or channel to read @p type from: @p requested when given (it
   * must be in the log), else the only one that carries @p type. Throws InputError
   * naming @p origin, what was found, and @p option to choose with.
   */
  std::string choose(const std::string& type, const std::string& requested, const std::string& what,
                     const std::string& option, const std::string& origin) const;
  /// "'INS' 9000 × seageo_lcm.ins_t, 'CAM' 12 × unknown, …" (the 30 largest).
  std::string describe() const;
  bool empty() const { return counts_.empty(); }

 private:
  std::map<std::string, std::map<std::string, std::uint64_t>> counts_;
};

/// Damage found while reading a log (LCM logs, bags): counted, with the first notes.
struct InputDamage {
  static constexpr std::size_t kMaxNotes = 20;
  std::uint64_t skipped_bytes = 0;   ///< bytes that were no event (resynchronised past)
  std::uint64_t resyncs = 0;         ///< places where reading resumed at a later event
  std::uint64_t lost_events = 0;     ///< events known lost there (from the event numbers)
  std::uint64_t truncated_bytes = 0; ///< bytes of a last event cut short
  std::vector<std::string> notes;    ///< "file: …" for the first of each
  void note(std::string text) {
    if (notes.size() < kMaxNotes) notes.push_back(std::move(text));
  }
  bool any() const { return skipped_bytes || resyncs || truncated_bytes || !notes.empty(); }
};

/// Everything `seageo process` consumes, whatever the log format.
struct RecordedStreams {
  std::vector<InsSample> ins;  ///< valid samples only (sampleProblem() is null)
  std::vector<PodSample> pod;
  std::vector<DetectionRecord> detections;
  StreamRejections rejected_ins;
  StreamRejections rejected_pod;
  std::string detections_source;         ///< the file the detections came from
  /// Where the INS and pod samples came from (a file, a log's channel, a bag's topic).
  std::string ins_source = "the INS stream", pod_source = "the pod stream";
  std::string position_name = "line";    ///< what DetectionRecord::position counts
  /// Which topics or channels were read (empty for CSV), for the report and stderr.
  std::string selection;
  InputDamage damage;
  /// What reading did that a person should know ("ins.csv:9001: a second header row …").
  std::vector<std::string> notes;
  /// "file:line" for CSV, "file: log event N" for logs, for messages.
  std::string where(const DetectionRecord& record) const;

  /// The pose streams' clocks in file order (stream_clock.h): where one went back.
  StreamClock ins_clock{clock_tolerance::kPoseStream_s};
  StreamClock pod_clock{clock_tolerance::kPoseStream_s};

  /// Every reader adds its samples here, in file order: a valid one joins its stream,
  /// any other is refused with its reason; @p where (called only then) says where it
  /// was. Refused besides the values: a sample whose stamp went back (a glitch; after a
  /// clock jump, every later one), and two samples at one stamp that disagree (two
  /// sources on one stream: which is right is unknown, so neither is used).
  template <typename Where>
  void addIns(const InsSample& sample, const Where& where) { add(sample, ins, rejected_ins, ins_clock, where); }
  template <typename Where>
  void addPod(const PodSample& sample, const Where& where) { add(sample, pod, rejected_pod, pod_clock, where); }

 private:
  template <typename Sample, typename Where>
  void add(const Sample& sample, std::vector<Sample>& stream, StreamRejections& rejected, StreamClock& clock,
           const Where& where) {
    if (const char* problem = sampleProblem(sample)) {
      rejected.add(where(), problem, problem, sample.stamp);
      return;
    }
    const bool jumped = clock.jump().has_value();
    switch (clock.add(sample.stamp, where)) {
      case StreamClock::Verdict::InOrder:
        break;
      case StreamClock::Verdict::Behind:
        rejected.add(where(), kClockGlitch, kClockGlitch);  // (its time is not the stream's: no bracket closed)
        return;
      case StreamClock::Verdict::AfterJump:
        if (!jumped) rejected.recount(kClockGlitch, kAfterClockJump);  // the sample before began the jump
        rejected.add(where(), afterJump(*clock.jump()), kAfterClockJump);
        return;
    }
    if (!stream.empty() && stream.back().stamp == sample.stamp && !sameSample(stream.back(), sample)) {
      // Both refused, at their stamp: no bracket may reach across it.
      rejected.add(where(), kConflictingSamples, kConflictingSamples, sample.stamp);
      rejected.add(std::string(where()) + " (the sample before it)", kConflictingSamples, kConflictingSamples, sample.stamp);
      stream.pop_back();
      conflicting_stamps_.push_back(sample.stamp);
      return;
    }
    if (!conflicting_stamps_.empty() && conflicting_stamps_.back() == sample.stamp) {
      rejected.add(where(), kConflictingSamples, kConflictingSamples, sample.stamp);
      return;
    }
    stream.push_back(sample);
  }
  static std::string afterJump(const ClockJump& jump);
  static bool sameSample(const InsSample& a, const InsSample& b);
  static bool sameSample(const PodSample& a, const PodSample& b);
  static constexpr const char* kClockGlitch = "stamp behind the stream's time by more than 0.1 s (a clock glitch)";
  static constexpr const char* kAfterClockJump = "after the stream's clock went back (offset to the images unknown)";
  static constexpr const char* kConflictingSamples = "two samples at one stamp disagree (two sources on one stream?)";
  std::vector<double> conflicting_stamps_;
};

/// Detections one at a time, wherever they are held.
class DetectionSource {
 public:
  virtual ~DetectionSource() = default;
  /// The next record, valid until the next call; null at the end.
  virtual const DetectionRecord* next() = 0;
  /// Fraction consumed, for progress bars.
  virtual double progress() const = 0;
  /// What reading did that a person should know (see RecordedStreams::notes), so far.
  virtual std::vector<std::string> notes() const { return {}; }
};

/**
 * @brief A recorded input, opened: the pose streams read into `streams`, the
 * detections read by a pass over the input (streamed where the format allows, so
 * memory does not grow with them; `process` makes a second pass with the filter on).
 */
class RecordedInput {
 public:
  virtual ~RecordedInput() = default;
  RecordedStreams streams;
  /// A new pass over the detections, in input order.
  virtual std::unique_ptr<DetectionSource> detections() const = 0;
};

/// Over records in memory (bags, tests).
class DetectionList : public DetectionSource {
 public:
  explicit DetectionList(const std::vector<DetectionRecord>& records) : records_(records) {}
  const DetectionRecord* next() override { return i_ < records_.size() ? &records_[i_++] : nullptr; }
  double progress() const override { return records_.empty() ? 1.0 : static_cast<double>(i_) / records_.size(); }

 private:
  const std::vector<DetectionRecord>& records_;
  std::size_t i_ = 0;
};

/// Streams read whole (bags, tests): detections from streams.detections.
std::unique_ptr<RecordedInput> inputInMemory(RecordedStreams streams);

/// A record that could not be read (@p category: @p why without the offending text).
DetectionRecord failedDetection(std::uint64_t position, std::string why, const char* category,
                                std::array<std::string, 3> raw_keys = {});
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

}  // namespace sea_target_geolocation
