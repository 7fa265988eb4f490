/**
 * @file klv_streams.h
 * @brief MISB ST 0601 in the locator's terms (docs/cli.md): a packet is one INS sample
 * and one pod sample at its time stamp, under the standard's conventions —
 * installation identity, pan = sensor relative azimuth (clockwise), tilt = sensor
 * relative elevation (up), roll = sensor relative roll (clockwise), platform angles
 * in our INS Euler form, heights ellipsoidal (tag 104 or 75, else tag 15 through the
 * geoid `ins.geoid`), focal length from the horizontal field of view and the camera
 * width. And back: the packets of a flight, for `simulate`.
 */
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/io/klv.h"
#include "sea_target_geolocation/core/pose.h"
#include "sea_target_geolocation/core/streams.h"

namespace sea_target_geolocation {

/// The configuration's pod and installation set to ST 0601's: identity installation,
/// pan cw, tilt up, roll cw, INS heights ellipsoidal (the reader converts MSL ones),
/// no stream time offsets (a packet's pose is at its own time stamp).
void applyKlvConventions(Config& config);

/// The producer's own answer in one packet, for the consistency report.
/// One ST 0601 packet as the INS and pod samples `process --klv` makes of it (stamp:
/// tag 2's, s), each absent with the reason (the tag missing): the one mapping, offline
/// and in the live KlvBridge. The samples are not yet validated (sampleProblem).
struct KlvSamples {
  std::optional<InsSample> ins;
  std::optional<PodSample> pod;
  const char* ins_missing = nullptr;
  const char* pod_missing = nullptr;
};
KlvSamples klvSamples(const klv::UasPacket& packet, double stamp, const CameraConfig& camera, const GeoidModel& geoid);

struct KlvProducerView {
  double stamp = 0.0;
  std::uint64_t offset = 0;                ///< where the packet began
  std::optional<GeodeticPoint> frame_centre;  ///< tags 23, 24 and 78 (HAE) or 25 via the geoid
  std::optional<double> slant_range_m;     ///< tag 21
  std::optional<InsPose> ins;              ///< the packet's samples, when they were valid
  std::optional<PodAngles> pod;
  std::string problem;                     ///< why not, when one of them is missing
};

/// A KLV recording, opened: streams.ins and .pod from its packets, the detections
/// from a detections CSV on the KLV time stamps' clock.
class KlvInput : public RecordedInput {
 public:
  std::vector<KlvProducerView> producer;  ///< every packet whose checksum held, in file order
  klv::ReadStats stats;
  /// `--klv-surface frame-centre`: the frame-centre height (HAE) of the last packet
  /// at or before @p stamp; none when that packet has none (the sea is used then).
  std::optional<double> frameCentreHeightAt(double stamp) const;
};

/**
 * @brief Opens @p klv_path (raw KLV or MPEG-TS) with @p detections_path. Packets
 * without a time stamp or a quantity a sample needs are refused with the reason (in
 * streams.rejected_ins / rejected_pod); damage (checksums, cut ends) is in
 * streams.damage. @p config must have applyKlvConventions applied. Throws InputError
 * or CsvError when a file cannot be used.
 */
std::unique_ptr<KlvInput> openKlvInput(const std::string& klv_path, const std::string& detections_path,
                                       const Config& config, bool slant_range_measured = false);
/// With @p slant_range_measured (`--klv-range`: the producer's tag 21 is a laser
/// rangefinder's, not a terrain model's), a packet's slant range is the laser range of
/// the detections within this angle of its image centre (a pod rangefinder's beam is
/// 0.5-1 mrad wide) that have none of their own.
constexpr double kLaserBeam_rad = 1e-3;
/// The packets alone (`locate --klv`): no detections.
std::unique_ptr<KlvInput> openKlvInput(const std::string& klv_path, const Config& config);

/// The image centre located with each packet's pose, beside the producer's frame
/// centre and slant range.
struct KlvConsistency {
  double stamp = 0.0;
  Geolocation ours;                   ///< the centre pixel, located
  KlvProducerView theirs;
  std::optional<double> distance_m;   ///< geodesic, ours → theirs, when both exist
  std::optional<double> slant_difference_m;  ///< ours − theirs
};
std::vector<KlvConsistency> klvConsistency(const Config& config, const KlvInput& input);
/// klv_consistency.csv and the report's section, from klvConsistency().
std::string klvConsistencyCsv(const std::vector<KlvConsistency>& rows);
std::string klvConsistencyMarkdown(const std::vector<KlvConsistency>& rows, const klv::ReadStats& stats);

/// One packet for an image: the platform pose, the gimbal (in @p config's conventions,
/// turned into ST 0601's whatever the installation), the fields of view, and the frame
/// centre and slant range this locator gives for the image centre (absent when it
/// does not reach the sea).
klv::UasPacket klvPacketOf(const Config& config, const Geolocator& locator, double stamp, const InsPose& ins,
                           const PodAngles& pod);

}  // namespace sea_target_geolocation
