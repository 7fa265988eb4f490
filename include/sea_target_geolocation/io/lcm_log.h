/**
 * @file lcm_log.h
 * @brief LCM log files (docs/formats.md): our own reader and writer of the lcm-logger file
 * format, and a log as a pipeline input (streams found by message type on any channel).
 */
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sea_target_geolocation/io/lcm_codec.h"
#include "sea_target_geolocation/core/streams.h"

namespace sea_target_geolocation {

/// One event of an LCM log file.
struct LcmLogEvent {
  std::int64_t number = 0;     ///< the event number as written
  std::int64_t timestamp = 0;  ///< µs, when the logger received it
  std::string_view channel;    ///< valid until the next read
  std::string_view data;
  std::uint64_t offset = 0;    ///< of its header in the file
  std::uint64_t index = 0;     ///< 0, 1, 2 … in the order read
};

/**
 * @brief Reads an LCM log (lcm-logger's format) event by event in bounded memory.
 *
 * Each event is a 28-byte big-endian header — sync word 0xEDA1DA01, event number
 * (int64), timestamp (int64), channel length (int32), data length (int32) — then the
 * channel name and the data. Where the bytes are not an event (a flipped byte, a
 * length past the end of the file) the reader searches for the next sync word that
 * starts a plausible event and resumes there; the skipped bytes and the events lost
 * (from the event numbers) are counted in damage(), and a last event cut short is
 * reported. Throws InputError when the file cannot be read, is empty, or is not an
 * LCM log (naming what it looks like: a rosbag, gzip, text).
 */
class LcmLogReader {
 public:
  explicit LcmLogReader(const std::string& path);
  ~LcmLogReader();
  LcmLogReader(const LcmLogReader&) = delete;
  LcmLogReader& operator=(const LcmLogReader&) = delete;

  /// The next event; false at the end of the file.
  bool next(LcmLogEvent& event);
  /// Back to the first event; false for a pipe (read once).
  bool rewind();
  bool rewindable() const { return seekable_; }
  double progress() const;
  const InputDamage& damage() const { return damage_; }
  const std::string& path() const { return path_; }

  /// Largest channel name and data an event may have (bigger is taken as damage).
  static constexpr std::size_t kMaxChannel = 255;
  static constexpr std::size_t kMaxData = 64u << 20;

 private:
  bool fill(std::size_t bytes);          ///< at least @p bytes buffered from pos_ (false at EOF)
  enum class Header { kEvent, kDamaged, kTruncated, kEnd };
  Header readHeader(LcmLogEvent& event, std::size_t& length);
  /// What the bytes at begin_ are: a whole event (its length in @p length), damage,
  /// or an event cut short by the end of the file.
  Header check(std::size_t& length);
  /// For resynchronising: a whole event followed by another event or by the end.
  bool plausibleAt(std::size_t& length);
  /// Moves begin_ to the next place after @p from_offset (at most @p limit bytes on)
  /// where a plausible event starts; false if there is none.
  bool resync(std::uint64_t from_offset, std::uint64_t limit);
  std::string path_;
  int fd_ = -1;
  bool seekable_ = false;
  std::uint64_t file_size_ = 0;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;    ///< buffered bytes [begin_, end_)
  std::uint64_t buffer_offset_ = 0;    ///< file offset of buffer_[0]
  bool eof_ = false;
  std::uint64_t index_ = 0;
  std::int64_t last_number_ = -1;
  bool resynced_ = false;
  std::uint64_t skipped_from_ = 0;
  InputDamage damage_;
};

/**
 * @brief An LCM log as the pipeline reads it. Without names, each stream is found by
 * its type's fingerprint on whatever channel carries it (two channels with the same
 * type are an error: choose with --ins-channel etc.). Events on the chosen channels
 * that do not decode are refused and counted (a detections event becomes one
 * INVALID_INPUT record); events on other channels are only counted. The INS and pod
 * samples are read into memory; the detections are streamed by a second pass (a
 * pipe is read once and its detections held). Throws InputError when the file is
 * not an LCM log or yields no INS, no pod or no detections messages, naming the
 * channels it holds with their types and counts.
 */
std::unique_ptr<RecordedInput> openLcmLog(const std::string& path, const StreamNames& names = StreamNames());

/// The same with every detection read into streams.detections (convert, calibrate).
RecordedStreams readLcmLog(const std::string& path, const StreamNames& names = StreamNames());

/**
 * @brief Writes the streams of a flight as an LCM log, events in time order, through
 * an OutputFile (the log appears under its name only when complete). Throws
 * OutputError naming the file and the reason.
 */
void writeLcmLog(const std::string& path, const std::vector<InsSample>& ins, const std::vector<PodSample>& pod,
                 const std::vector<Detection>& detections, const LcmChannels& channels = LcmChannels());

}  // namespace sea_target_geolocation
