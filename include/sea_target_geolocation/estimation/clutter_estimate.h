/**
 * @file clutter_estimate.h
 * @brief The false alarms per image that association by position assumes
 * (docs/tracking.md, "Clutter seen"): the configured figure, or more when the detections
 * show more beyond doubt.
 *
 * `tracking.clutter_per_image` is what a detection left without a track costs, and what
 * a tentative track's score is judged against: set too low, clutter looks like targets.
 * A rough sea gives tens of whitecaps an image where a calm one gave none, and a
 * detector gone wild thousands, so the figure is checked against the data: the
 * detections no track explained (those that began a tentative track, the later ones of a
 * tentative track when it ends unconfirmed, and those beyond
 * `tracking.max_detections_per_image`) over the last kWindow images. Their count S is
 * Poisson; when its lower bound (S − kSigmas·√S) / kWindow per image is above the
 * configured figure, it is assumed instead. A sea that gives about what the
 * configuration says never reaches that bound (the configured figure holds, and the
 * tracks are those it gives), and the bound never assumes more clutter than was seen.
 */
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace sea_target_geolocation {

/// The one way of saying it: "more false alarms than tracking.clutter_per_image (0.50):
/// 19.8 an image seen".
std::string clutterSeenWords(double configured_per_image, double assumed_per_image);

class ClutterEstimate {
 public:
  /// Images the count runs over: a second at 30 Hz.
  static constexpr std::size_t kWindow = 30;
  /// How far below the count its lower bound lies, in Poisson σ.
  static constexpr double kSigmas = 4.0;

  explicit ClutterEstimate(double configured_per_image) : configured_(configured_per_image) {}
  /// Begins the next image's count, forgetting the image kWindow before it.
  void nextImage();
  /// @p detections of the current image that no track explained.
  void count(std::uint64_t detections);
  /// The false alarms per image to assume now: at least the configured figure.
  double perImage() const;
  /// Whether perImage() is above the configured figure.
  bool raised() const { return perImage() > configured_; }
  double configured() const { return configured_; }

 private:
  double configured_;
  std::array<std::uint64_t, kWindow> counts_{};
  std::size_t current_ = 0;
  std::uint64_t sum_ = 0;
};

}  // namespace sea_target_geolocation
