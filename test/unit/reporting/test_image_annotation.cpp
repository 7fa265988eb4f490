// Labels on a camera image: a crowd of detections and a click, each label readable — no
// label over another or over a box — and inside the image.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "sea_target_geolocation/reporting/image_annotation.h"

namespace sea_target_geolocation {
namespace {

TEST(ImageMarks, LabelsOfACrowdNeitherOverlapNorHideBoxes) {
  cv::Mat image(512, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  // The demo flight's first image: four targets within 220 px, labels 170 px wide, and
  // a click between two of them.
  std::vector<ImageMark> marks{{318.7, 256.4, "1", "38.86271 121.64228 +-27 m", true},
                               {225.6, 249.6, "2", "38.86331 121.64150 +-29 m", true},
                               {436.5, 263.2, "3", "38.86212 121.64323 +-26 m", true},
                               {374.1, 239.3, "4", "38.86386 121.64298 +-31 m", true},
                               {300.0, 262.0, "click", "38.86237 121.64207 +-26 m", true, true}};
  const int box = 24;
  const auto labels = drawImageMarks(image, marks, box);
  ASSERT_EQ(labels.size(), marks.size());
  const cv::Rect inside(0, 0, image.cols, image.rows);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    EXPECT_EQ(labels[i] & inside, labels[i]) << "label " << i << " leaves the image";
    for (std::size_t j = i + 1; j < labels.size(); ++j) {
      EXPECT_EQ((labels[i] & labels[j]).area(), 0) << "labels " << i << " and " << j << " overlap";
    }
    for (const ImageMark& m : marks) {
      const cv::Rect b(cvRound(m.u_px) - box / 2, cvRound(m.v_px) - box / 2, box, box);
      EXPECT_EQ((labels[i] & b).area(), 0) << "label " << i << " hides a box";
    }
  }
  // A lone mark keeps its label right of its box.
  cv::Mat empty(512, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  const auto lone = drawImageMarks(empty, {{100, 100, "7", "detail", true}}, box);
  EXPECT_EQ(lone[0].x, 100 + box / 2 + 3);
}

}  // namespace
}  // namespace sea_target_geolocation
