// The tracks' part of report.md and report.json (track_log.h).
#include <sstream>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/reporting/results_writer.h"
#include "sea_target_geolocation/reporting/track_log.h"

namespace sea_target_geolocation {

namespace {

std::string orDash(const std::optional<double>& value, int decimals) {
  return value ? fixed(*value, decimals) : std::string("–");
}

}  // namespace

std::optional<std::string> clutterSeenWarning(const TrackLog& tracks) {
  const AssociationCounts& a = tracks.associationCounts();
  if (a.clutter_raised_images == 0) return std::nullopt;
  return clutterSeenWords(tracks.config().clutter_per_image, a.clutter_assumed_max) + " at most, in " +
         std::to_string(a.clutter_raised_images) + " of " + std::to_string(a.images) +
         " images: association assumed what they showed, so that clutter does not confirm tracks (set "
         "tracking.clutter_per_image to what this sea gives)";
}

namespace {

/// `position` association: what it did with the detections, in words.
std::string associationWords(const TrackLog& tracks) {
  const AssociationCounts& a = tracks.associationCounts();
  std::ostringstream md;
  md << "Association by position (`tracking.association: position`; the detector's ids play no part): over "
     << a.images << " images, " << a.assigned << " detections fed a track, " << a.seeded
     << " began a tentative track and " << a.outliers
     << " fell just outside a confirmed track's gate (its outliers). " << tracks.unconfirmedTracks()
     << " tentative tracks (" << tracks.unconfirmedDetections()
     << " detections: clutter, or targets seen too briefly) were never confirmed; their detections have no "
        "`track_id` in results.csv.";
  if (a.merged > 0) md << " " << a.merged << " tracks were found to be another's target and merged into it (" << a.merged_confirmed << " of them confirmed).";
  if (a.vague_dropped > 0) md << " " << a.vague_dropped << " confirmed tracks coasted until their 1σ passed `tracking.max_sigma_m` and were dropped.";
  if (a.vague_detections > 0) {
    md << " " << a.vague_detections << " detections were too vague to track (their 1σ past `tracking.max_sigma_m`: "
       << "near the horizon a pixel spans kilometres): located (results.csv), not tracked.";
  }
  if (a.capped > 0) {
    md << " **" << a.capped << " detections in " << a.capped_images
       << " images were beyond `tracking.max_detections_per_image`**: located (results.csv), not tracked.";
  }
  if (const auto seen = clutterSeenWarning(tracks)) md << " **The detections showed " << *seen << ".**";
  md << "\n\n";
  return md.str();
}

/// The calibration's health check over the run, in words (calibration_health.h).
std::string healthWords(const TrackLog& tracks) {
  const TrackLog::HealthLog& h = tracks.health();
  std::ostringstream md;
  md << "Calibration health (`tracking.health_*`): the confirmed tracks' mean NIS over each "
     << fixed(tracks.config().health_window_s, 0) << " s of image time";
  if (!h.worst.enough && !h.worst.landmarks_enough) return md.str() + ": too few track updates to judge.\n\n";
  if (h.warnings == 0) return md.str() + " stayed within its limit — at most " + h.worst.describe() + ".\n\n";
  md << ": **the installation or a latency has changed** (or the configured σ are too small): beyond its limit in "
     << h.warnings << " s, first at " << isoTime(*h.first_warning, 1) << "; at most " << h.worst.describe()
     << ". Check with `seageo calibrate --from-flight` before trusting the positions.\n\n";
  return md.str();
}

/// What the track life and the limits left out, in words (empty: nothing).
std::string leftOut(const TrackLog& tracks) {
  if (tracks.config().association == Association::Position) return associationWords(tracks);
  std::ostringstream md;
  if (tracks.associationCounts().no_id > 0) {
    md << tracks.associationCounts().no_id << " located detections had no detector id and were not tracked "
       << "(`tracking.association: detector_id`; `position` needs none).\n\n";
  }
  if (tracks.unconfirmedTracks() > 0) {
    md << tracks.unconfirmedTracks() << " tracks (" << tracks.unconfirmedDetections()
       << " located detections) ended before they were confirmed (`tracking.confirm_hits` detections within "
          "`tracking.confirm_window` images): they are in results.csv, not here";
    if (tracks.latest().empty() || tracks.unconfirmedTracks() > 10 * tracks.latest().size()) {
      md << ". **So many unconfirmed tracks mean the detector's ids do not last from image to image** (a new id per "
            "detection?)";
    }
    md << ".\n\n";
  }
  if (tracks.tracksBeyondLimit() > 0) {
    md << tracks.tracksBeyondLimit() << " confirmed tracks of ids beyond the first " << TrackLog::kMaxTargets
       << " are in tracks.csv and tracks.nmea only.\n\n";
  }
  return md.str();
}

}  // namespace

std::string targetsMarkdown(const TrackLog* tracks, bool enabled) {
  std::ostringstream md;
  md << "## Targets\n\n";
  if (!enabled) return md.str() + "Tracking is off (`tracking.enabled: false`).\n\n";
  if (!tracks || tracks->latest().empty()) {
    const AssociationCounts* a = tracks ? &tracks->associationCounts() : nullptr;
    const bool any = tracks && (tracks->unconfirmedTracks() || a->assigned || a->seeded || a->no_id || a->capped);
    return md.str() + (any ? "No track was confirmed.\n\n" + leftOut(*tracks) : std::string("No target was located.\n\n"));
  }
  const bool truth = !tracks->targetTruth().empty();
  md << "Where each target was at its latest detection (its track: drift filtered over every detection).\n\n"
     << "| target | latitude | longitude | latitude | longitude | last fix (UTC) | drift m/s | course ° | CEP95 m | detections | outliers |"
     << (truth ? " track error m | single-detection median error m | drift error m/s |" : "") << "\n"
     << "|---:|---:|---:|---|---|---|---:|---:|---:|---:|---:|" << (truth ? "---:|---:|---:|" : "") << "\n";
  for (const auto& [id, s] : tracks->latest()) {
    md << "| " << id << " | " << fixed(s.position.lat_deg, 6) << " | " << fixed(s.position.lon_deg, 6) << " | "
       << degreesDecimalMinutes(s.position.lat_deg, true) << " | " << degreesDecimalMinutes(s.position.lon_deg, false)
       << " | " << isoTime(s.last_fix, 1) << " | " << fixed(s.speed(), 2) << " | " << fixed(s.courseDeg(), 0) << " | "
       << fixed(s.cep95_m, 1) << " | " << s.detections << " | " << s.rejected << " |";
    if (truth) {
      const auto found = tracks->targetTruth().find(id);
      std::optional<double> error, single, drift;
      if (found != tracks->targetTruth().end()) {
        if (found->second.latest) error = found->second.latest->error_m, drift = found->second.latest->vel_error_mps;
        if (!found->second.single_frame_m.empty()) single = found->second.single_frame_m.percentile(50);
      }
      md << " " << orDash(error, 2) << " | " << orDash(single, 2) << " | " << orDash(drift, 3) << " |";
    }
    md << "\n";
  }
  md << "\n" << leftOut(*tracks) << healthWords(*tracks);
  if (tracks->late() > 0) {
    md << tracks->late() << " located detections came more than `tracking.reorder_s` out of time order and were "
       << "not used by the tracks (they are in results.csv).\n\n";
  }
  return md.str();
}

namespace {

/// "Tracking score": GOSPA and the rest against the targets in view (track_score.h).
std::string scoreMarkdown(const TrackScore& score) {
  if (score.times == 0) return "";
  std::ostringstream md;
  const double t = static_cast<double>(score.times);
  md << "\n### Tracking score\n\nAgainst the targets in view (located within `tracking.output_interval_s` before each "
        "row time), at "
     << score.times << " row times: GOSPA (c = " << fixed(kGospaCutoff_m, 0) << " m, p = 2, α = 2) mean "
     << fixed(score.meanDistance(), 2) << " m, median " << fixed(score.distance_m.percentile(50), 2) << " m, p95 "
     << fixed(score.distance_m.percentile(95), 2) << " m; per row time its localisation, missed and false parts "
     << fixed(score.localisation_m2 / t, 1) << ", " << fixed(score.missed_m2 / t, 1) << " and "
     << fixed(score.false_m2 / t, 1) << " m² (GOSPA² is their sum). " << score.targets() << " targets seen, "
     << score.targetsNeverTracked() << " never tracked; " << score.id_switches << " id switches; "
     << fixed(score.false_track_s, 0) << " s of confirmed tracks on no target in view";
  if (!score.time_to_track_s.empty()) {
    md << "; from first detection to a track: median " << fixed(score.time_to_track_s.percentile(50), 2) << " s, max "
       << fixed(score.time_to_track_s.percentile(100), 2) << " s";
  }
  md << ".\n";
  return md.str();
}

}  // namespace

std::string trackAccuracyMarkdown(const TrackLog& tracks) {
  const TrackAccuracy& a = tracks.accuracy();
  if (a.rows == 0) return tracks.score() ? scoreMarkdown(*tracks.score()) : "";
  std::ostringstream md;
  md << "## Tracks against truth\n\n"
     << "Over the rows of tracks.csv from each track age on; the plain average is the mean of the target's "
        "detections so far, the single-detection errors are those of results.csv.\n\n"
     << "| track age | rows | track p95 m | plain average p95 m | single detection p95 m |\n|---|---:|---:|---:|---:|\n";
  for (const auto& bin : a.by_age) {
    if (bin.track_m.empty()) continue;
    md << "| ≥ " << fixed(bin.from_s, 0) << " s | " << bin.track_m.size() << " | " << fixed(bin.track_m.percentile(95), 2)
       << " | " << fixed(bin.average_m.percentile(95), 2) << " | " << fixed(a.single_frame_m.percentile(95), 2) << " |\n";
  }
  md << "\nDrift: RMS error " << (a.vel_rows ? fixed(a.velocityRms(), 3) + " m/s over " + std::to_string(a.vel_rows) + " rows"
                                             : std::string("– (no track 60 s old)"))
     << " of tracks 60 s or older. Consistency: " << fixed(100.0 * a.coverage95(), 1)
     << " % of " << a.rows << " rows have the truth inside their 95 % ellipse (ideally 95 %), mean NEES "
     << fixed(a.meanNees(), 2) << " (ideally 2).\n";
  if (tracks.score()) md << scoreMarkdown(*tracks.score());
  return md.str();
}

namespace {

void appendLatestJson(std::string& j, const TrackLog& tracks) {
  bool first = true;
  for (const auto& [id, s] : tracks.latest()) {
    j += first ? "\n    " : ",\n    ";
    first = false;
    j += "{\"target_id\": " + std::to_string(id) + ", \"last_fix\": " + fixed(s.last_fix, 6) + ", \"last_fix_utc\": ";
    appendJsonString(j, isoTime(s.last_fix, 3));
    j += ", \"lat_deg\": " + fixed(s.position.lat_deg, 9) + ", \"lon_deg\": " + fixed(s.position.lon_deg, 9) + ", \"lat_dm\": ";
    appendJsonString(j, degreesDecimalMinutes(s.position.lat_deg, true));
    j += ", \"lon_dm\": ";
    appendJsonString(j, degreesDecimalMinutes(s.position.lon_deg, false));
    j += ", \"vel_east_mps\": " + fixed(s.vel_east_mps, 4) + ", \"vel_north_mps\": " + fixed(s.vel_north_mps, 4) +
         ", \"speed_mps\": " + fixed(s.speed(), 4) + ", \"course_deg\": " + fixed(s.courseDeg(), 2) +
         ", \"sigma_east_m\": " + fixed(s.sigmaEast(), 4) + ", \"sigma_north_m\": " + fixed(s.sigmaNorth(), 4) +
         ", \"corr_east_north\": " + fixed(s.correlationEastNorth(), 4) + ", \"cep95_m\": " + fixed(s.cep95_m, 4) +
         ", \"detections\": " + std::to_string(s.detections) + ", \"rejected\": " + std::to_string(s.rejected) +
         ", \"restarts\": " + std::to_string(s.restarts);
    const auto found = tracks.targetTruth().find(id);
    if (found != tracks.targetTruth().end() && found->second.latest) {
      j += ", \"error_m\": " + fixed(found->second.latest->error_m, 4) +
           ", \"vel_error_mps\": " + fixed(found->second.latest->vel_error_mps, 4);
    }
    j += "}";
  }
}

}  // namespace

namespace {

/// `position` association's counts and, with truth, the tracking score.
void appendAssociationJson(std::string& j, const TrackLog& tracks) {
  const AssociationCounts& a = tracks.associationCounts();
  j += ", \"association\": {\"mode\": \"position\", \"images\": " + std::to_string(a.images) +
       ", \"assigned\": " + std::to_string(a.assigned) + ", \"seeded\": " + std::to_string(a.seeded) +
       ", \"outliers\": " + std::to_string(a.outliers) + ", \"capped\": " + std::to_string(a.capped) +
       ", \"capped_images\": " + std::to_string(a.capped_images) + ", \"merged\": " + std::to_string(a.merged) +
       ", \"merged_confirmed\": " + std::to_string(a.merged_confirmed) +
       ", \"vague_dropped\": " + std::to_string(a.vague_dropped) +
       ", \"vague_detections\": " + std::to_string(a.vague_detections) +
       ", \"ambiguous_images\": " + std::to_string(a.ambiguous_images) +
       ", \"close_calls\": " + std::to_string(a.close_calls) +
       ", \"clutter_per_image\": " + fixed(tracks.config().clutter_per_image, 4) +
       ", \"clutter_raised_images\": " + std::to_string(a.clutter_raised_images) +
       ", \"clutter_assumed_max\": " + fixed(a.clutter_assumed_max, 4) + "}";
  const TrackScore* score = tracks.score();
  if (!score || score->times == 0) return;
  const double t = static_cast<double>(score->times);
  j += ", \"score\": {\"times\": " + std::to_string(score->times) + ", \"gospa_mean_m\": " +
       fixed(score->meanDistance(), 4) + ", \"gospa_p95_m\": " + fixed(score->distance_m.percentile(95), 4) +
       ", \"localisation_m2\": " + fixed(score->localisation_m2 / t, 4) + ", \"missed_m2\": " +
       fixed(score->missed_m2 / t, 4) + ", \"false_m2\": " + fixed(score->false_m2 / t, 4) +
       ", \"targets\": " + std::to_string(score->targets()) + ", \"targets_never_tracked\": " +
       std::to_string(score->targetsNeverTracked()) + ", \"id_switches\": " + std::to_string(score->id_switches) +
       ", \"false_track_s\": " + fixed(score->false_track_s, 3) + ", \"time_to_track_max_s\": " +
       (score->time_to_track_s.empty() ? std::string("null") : fixed(score->time_to_track_s.percentile(100), 4)) + "}";
}

}  // namespace

void appendTracksJson(std::string& j, const TrackLog* tracks, bool enabled) {
  j += "{\"enabled\": ";
  j += enabled ? "true" : "false";
  j += ", \"latest\": [";
  if (tracks) appendLatestJson(j, *tracks);
  j += "]";
  if (tracks) j += ", \"late\": " + std::to_string(tracks->late());
  if (tracks && (tracks->unconfirmedTracks() > 0 || tracks->tracksBeyondLimit() > 0)) {
    j += ", \"unconfirmed_tracks\": " + std::to_string(tracks->unconfirmedTracks()) +
         ", \"unconfirmed_detections\": " + std::to_string(tracks->unconfirmedDetections()) +
         ", \"tracks_beyond_limit\": " + std::to_string(tracks->tracksBeyondLimit());
  }
  if (tracks && tracks->config().association == Association::Position) appendAssociationJson(j, *tracks);
  if (tracks) {
    const TrackLog::HealthLog& h = tracks->health();
    j += ", \"calibration_health\": {\"window_s\": " + fixed(tracks->config().health_window_s, 3) +
         ", \"nis_limit\": " + fixed(tracks->config().health_nis_limit, 3) + ", \"judged\": " +
         (h.worst.enough || h.worst.landmarks_enough ? "true" : "false") + ", \"worst_mean_nis\": " +
         (h.worst.enough ? fixed(h.worst.mean_nis, 4) : std::string("null")) + ", \"warning_s\": " +
         std::to_string(h.warnings) + ", \"first_warning\": " +
         (h.first_warning ? fixed(*h.first_warning, 6) : std::string("null")) + ", \"landmark_rows\": " +
         std::to_string(h.worst.landmark_rows) + ", \"landmark_mean_nis\": " +
         (h.worst.landmarks_enough ? fixed(h.worst.landmark_mean_nis, 4) : std::string("null")) + "}";
  }
  if (tracks && tracks->accuracy().rows > 0) {
    const TrackAccuracy& a = tracks->accuracy();
    j += ", \"accuracy\": {\"rows\": " + std::to_string(a.rows) + ", \"coverage95\": " + fixed(a.coverage95(), 4) +
         ", \"mean_nees\": " + fixed(a.meanNees(), 4) + ", \"velocity_rms_mps\": " + fixed(a.velocityRms(), 4) +
         ", \"velocity_rows\": " + std::to_string(a.vel_rows) + ", \"single_detection_p95_m\": " +
         fixed(a.single_frame_m.percentile(95), 4) + ", \"by_age\": [";
    bool first = true;
    for (const auto& bin : a.by_age) {
      if (bin.track_m.empty()) continue;
      j += first ? "" : ", ";
      first = false;
      j += "{\"from_s\": " + fixed(bin.from_s, 0) + ", \"rows\": " + std::to_string(bin.track_m.size()) +
           ", \"track_p95_m\": " + fixed(bin.track_m.percentile(95), 4) +
           ", \"average_p95_m\": " + fixed(bin.average_m.percentile(95), 4) + "}";
    }
    j += "]}";
  }
  j += "}";
}

}  // namespace sea_target_geolocation
