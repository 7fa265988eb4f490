#include "sea_target_geolocation/reporting/image_annotation.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sea_target_geolocation {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar colourOf(const ImageMark& mark) { return mark.ok ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255); }

cv::Point centreOf(const ImageMark& mark) {
  return {static_cast<int>(std::lround(mark.u_px)), static_cast<int>(std::lround(mark.v_px))};
}

void drawBox(cv::Mat& bgr, const ImageMark& mark, int box_px) {
  const cv::Point centre = centreOf(mark), half(box_px / 2, box_px / 2);
  if (mark.cross) {
    cv::line(bgr, centre - cv::Point(half.x, 0), centre + cv::Point(half.x, 0), colourOf(mark), 1, cv::LINE_AA);
    cv::line(bgr, centre - cv::Point(0, half.y), centre + cv::Point(0, half.y), colourOf(mark), 1, cv::LINE_AA);
  } else {
    cv::rectangle(bgr, centre - half, centre + half, colourOf(mark), 2);  // leaves the target itself visible
  }
}

/// The places a label of @p size may take around a box at @p centre, nearest first.
std::vector<cv::Point> candidates(const cv::Point& centre, const cv::Size& size, int box_px) {
  const int gap = box_px / 2 + 3;
  std::vector<cv::Point> out{
      {centre.x + gap, centre.y - size.height / 2},               // right
      {centre.x - gap - size.width, centre.y - size.height / 2},  // left
      {centre.x - size.width / 2, centre.y - gap - size.height},  // above
      {centre.x - size.width / 2, centre.y + gap}};               // below
  for (int k = 1; k <= 8; ++k) {
    const int step = k * (size.height + 2);
    out.push_back({centre.x + gap, centre.y - size.height / 2 + step});
    out.push_back({centre.x + gap, centre.y - size.height / 2 - step});
    out.push_back({centre.x - gap - size.width, centre.y - size.height / 2 + step});
    out.push_back({centre.x - gap - size.width, centre.y - size.height / 2 - step});
  }
  return out;
}

}  // namespace

std::vector<cv::Rect> drawImageMarks(cv::Mat& bgr, const std::vector<ImageMark>& marks, int box_px) {
  // (a title 12 px high at 1:1 on a 640 px IR image, where a crew reads it: Hershey simplex
  // digits are 22 px high at scale 1)
  const double font = std::max(0.55, bgr.cols / 1600.0);
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  std::vector<cv::Rect> taken;  // the boxes, then each label placed
  for (const ImageMark& m : marks) {
    drawBox(bgr, m, box_px);
    taken.push_back(cv::Rect(centreOf(m) - cv::Point(box_px / 2, box_px / 2), cv::Size(box_px, box_px)));
  }
  std::vector<cv::Rect> labels;
  for (const ImageMark& m : marks) {
    int baseline = 0;
    const cv::Size title = cv::getTextSize(m.title, kFont, font, 1, &baseline);
    const cv::Size detail = cv::getTextSize(m.detail, kFont, font * 0.8, 1, &baseline);
    const int line = std::max(title.height, detail.height) + 5;
    const cv::Size size(std::max(title.width, detail.width) + 6, 2 * line + 4);
    const cv::Point centre = centreOf(m);
    const auto places = candidates(centre, size, box_px);
    cv::Rect chosen(places.front(), size);
    for (const cv::Point& p : places) {
      const cv::Rect r(p, size);
      const bool free = (r & image) == r && std::none_of(taken.begin(), taken.end(), [&](const cv::Rect& t) {
        return (r & t).area() > 0;
      });
      if (free) {
        chosen = r;
        break;
      }
    }
    if (chosen.tl() != places.front()) {  // away from its box: a leader back to it
      const cv::Point to(std::clamp(centre.x, chosen.x, chosen.x + chosen.width),
                         std::clamp(centre.y, chosen.y, chosen.y + chosen.height));
      cv::line(bgr, centre, to, colourOf(m), 1, cv::LINE_AA);
    }
    const cv::Rect band = chosen & image;
    if (band.area() > 0) {
      cv::Mat roi = bgr(band);
      roi *= 0.45;  // darken under the text, so that it reads on any image
    }
    cv::putText(bgr, m.title, chosen.tl() + cv::Point(3, line), kFont, font, colourOf(m), 1, cv::LINE_AA);
    cv::putText(bgr, m.detail, chosen.tl() + cv::Point(3, 2 * line), kFont, font * 0.8, colourOf(m), 1, cv::LINE_AA);
    taken.push_back(chosen);
    labels.push_back(chosen);
  }
  return labels;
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
