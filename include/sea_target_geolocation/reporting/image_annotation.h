/**
 * @file image_annotation.h
 * @brief Located targets drawn on a camera image, one way for every tool that shows
 * images (the live ImageOverlay, the pixel viewer, `seageo view`): a box around the
 * pixel — green when located, red when not — with the id above and the position or the
 * status below, and a banner of text lines in the top-left corner.
 */
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace sea_target_geolocation {

struct ImageMark {
  double u_px = 0.0, v_px = 0.0;
  std::string title;   ///< above the box (the target id)
  std::string detail;  ///< below it ("lat lon ±CEP95 m", or the status)
  bool ok = true;      ///< green box when located, red otherwise
  bool cross = false;  ///< a cross instead of a box (an operator's click)
};

/**
 * @brief Draws @p marks on @p bgr (8-bit, 3 channels) with boxes of @p box_px: every box
 * first, then each mark's two-line label on a dark band where it hides no other label and
 * no box — to the right of its box if that is free, else left, above, below, then further
 * out in steps of a label's height — with a leader line when it sits away from its box.
 * Where no free place is left (a crowd of marks), the label goes to its right all the same.
 * The label rectangles used are returned (tests check that they are apart).
 */
std::vector<cv::Rect> drawImageMarks(cv::Mat& bgr, const std::vector<ImageMark>& marks, int box_px = 24);

/// Draws @p lines in the top-left corner of @p bgr on a dark band, so that they read on
/// any image.
void drawBanner(cv::Mat& bgr, const std::vector<std::string>& lines);

/// "38.86123 121.64456 ±17 m": the detail line of a located target.
std::string positionLine(double lat_deg, double lon_deg, double cep95_m);

}  // namespace sea_target_geolocation
