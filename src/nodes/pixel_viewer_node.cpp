// The clickable viewer (pixel_viewer.h) in an OpenCV window: click to locate, q to quit.
// A node only: the window needs the main thread. Remap `image` to the camera or (the
// default of the launch files' use) the overlay.
#include <opencv2/highgui.hpp>
#include <ros/ros.h>

#include "sea_target_geolocation/ros/pixel_viewer.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "pixel_viewer");
  ros::NodeHandle nh, pnh("~");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  sea_target_geolocation::PixelViewer viewer(nh, pnh);
  const std::string window = "seageo: click to locate";
  cv::namedWindow(window, cv::WINDOW_AUTOSIZE);
  cv::setMouseCallback(
      window,
      [](int event, int x, int y, int, void* self) {
        if (event == cv::EVENT_LBUTTONDOWN) static_cast<sea_target_geolocation::PixelViewer*>(self)->click(x, y);
      },
      &viewer);
  while (ros::ok()) {
    const cv::Mat frame = viewer.frame();
    if (!frame.empty()) cv::imshow(window, frame);
    const int key = cv::waitKey(30);
    if (key == 'q' || key == 27) break;
  }
  return 0;
}
