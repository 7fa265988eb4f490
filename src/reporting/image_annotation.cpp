#include "sea_target_geolocation/reporting/image_annotation.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sea_target_geolocation {

void drawImageMark(cv::Mat& bgr, const ImageMark& mark, int box_px) {
  const double font = std::max(0.35, bgr.cols / 1600.0);
  const cv::Scalar colour = mark.ok ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255);
  const cv::Point centre(static_cast<int>(std::lround(mark.u_px)), static_cast<int>(std::lround(mark.v_px)));
  const cv::Point half(box_px / 2, box_px / 2);
  if (mark.cross) {
    cv::line(bgr, centre - cv::Point(half.x, 0), centre + cv::Point(half.x, 0), colour, 1, cv::LINE_AA);
    cv::line(bgr, centre - cv::Point(0, half.y), centre + cv::Point(0, half.y), colour, 1, cv::LINE_AA);
  } else {
    cv::rectangle(bgr, centre - half, centre + half, colour, 2);  // leaves the target itself visible
  }
  cv::putText(bgr, mark.title, centre + cv::Point(box_px / 2 + 3, -4), cv::FONT_HERSHEY_SIMPLEX, font, colour, 1,
              cv::LINE_AA);
  cv::putText(bgr, mark.detail, centre + cv::Point(box_px / 2 + 3, 12), cv::FONT_HERSHEY_SIMPLEX, font * 0.8, colour,
              1, cv::LINE_AA);
}

void drawBanner(cv::Mat& bgr, const std::vector<std::string>& lines) {
  if (lines.empty()) return;
  const double font = std::max(0.4, bgr.cols / 1800.0);
  const int step = static_cast<int>(std::lround(22 * font / 0.5));
  int width = 0;
  for (const std::string& line : lines) {
    int baseline = 0;
    width = std::max(width, cv::getTextSize(line, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline).width);
  }
  const cv::Rect band(0, 0, std::min(bgr.cols, width + 12), std::min(bgr.rows, step * static_cast<int>(lines.size()) + 8));
  cv::Mat roi = bgr(band);
  roi *= 0.35;  // darken under the text
  for (std::size_t i = 0; i < lines.size(); ++i) {
    cv::putText(bgr, lines[i], {6, step * static_cast<int>(i + 1)}, cv::FONT_HERSHEY_SIMPLEX, font,
                {255, 255, 255}, 1, cv::LINE_AA);
  }
}

std::string positionLine(double lat_deg, double lon_deg, double cep95_m) {
  char text[96];
  std::snprintf(text, sizeof text, "%.5f %.5f +-%.0f m", lat_deg, lon_deg, cep95_m);
  return text;
}

}  // namespace sea_target_geolocation
