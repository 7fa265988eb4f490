// seageo view: the seed's locator program without Windows. Step through a recorded
// dataset (a folder of images named by their stamps, or a bag's image topic, plus the
// INS/pod/detection logs),
// see each image's INS and pod readings and its located detections, and click a pixel
// to locate it. Each click prints a CSV line with the observation it used, so that
// `seageo locate` gives the same answer. --script drives the same actions without a
// window (tests, batch work); --save writes what the window shows.
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "commands.h"
#include "inputs.h"
#include "sea_target_geolocation/bag/bag_images.h"
#include "sea_target_geolocation/reporting/image_annotation.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/core/timeline.h"
#include "sea_target_geolocation/io/output_file.h"
#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/estimation/time_matching.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation::cli {

namespace {

namespace fs = std::filesystem;

struct ViewOptions {
  std::vector<std::string> configs;
  StreamInputs inputs;
  std::string images, image_bag, image_topic, script, save;
  double tolerance_s = 0.5 / 30.0;
};

struct ImageFile {
  double stamp;
  std::string path;
};

/// The images shown, by stamp: a folder of stamped files or a bag's image topic.
class ImageSource {
 public:
  virtual ~ImageSource() = default;
  virtual std::size_t size() const = 0;
  virtual double stamp(std::size_t i) const = 0;
  virtual std::string name(std::size_t i) const = 0;
  /// 8-bit BGR, or empty with @p why.
  virtual cv::Mat load(std::size_t i, std::string& why) const = 0;
};

class FolderImages : public ImageSource {
 public:
  explicit FolderImages(std::vector<ImageFile> files) : files_(std::move(files)) {}
  std::size_t size() const override { return files_.size(); }
  double stamp(std::size_t i) const override { return files_[i].stamp; }
  std::string name(std::size_t i) const override { return fs::path(files_[i].path).filename().string(); }
  cv::Mat load(std::size_t i, std::string& why) const override {
    cv::Mat m = cv::imread(files_[i].path, cv::IMREAD_COLOR);
    if (m.empty()) why = "cannot read " + files_[i].path;
    return m;
  }

 private:
  std::vector<ImageFile> files_;
};

class BagImageSource : public ImageSource {
 public:
  BagImageSource(const std::string& path, const std::string& topic) : bag_(path, topic) {}
  std::size_t size() const override { return bag_.size(); }
  double stamp(std::size_t i) const override { return bag_.stamp(i); }
  std::string name(std::size_t i) const override { return bag_.topic() + " #" + std::to_string(i + 1); }
  cv::Mat load(std::size_t i, std::string& why) const override { return bag_.bgr(i, why); }

 private:
  BagImages bag_;
};

/// The images of @p dir whose names (without the extension) are stamps, by stamp; the
/// others are counted in @p ignored.
std::vector<ImageFile> listImages(const std::string& dir, std::size_t& ignored) {
  std::vector<ImageFile> images;
  ignored = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool image = ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff" ||
                       ext == ".bmp" || ext == ".pgm" || ext == ".ppm";
    const std::optional<double> stamp = image ? parseStamp(entry.path().stem().string()) : std::nullopt;
    if (stamp) {
      images.push_back({*stamp, entry.path().string()});
    } else {
      ++ignored;
    }
  }
  std::sort(images.begin(), images.end(), [](const ImageFile& a, const ImageFile& b) { return a.stamp < b.stamp; });
  return images;
}

const char* const kClickHeader =
    "image_stamp,u_px,v_px,status,lat_deg,lon_deg,height_m,cep95_m,ins_lat_deg,ins_lon_deg,ins_height_m,heading_deg,"
    "pitch_deg,roll_deg,pan_deg,tilt_deg,focal_mm,detail";

class Viewer {
 public:
  Viewer(const Config& config, const ViewOptions& o, std::unique_ptr<ImageSource> images, const RecordedInput& input)
      : locator_(config, loadGeoidGrids(config)),
        timeline_(PoseTimeline::recorded(config, input.streams, config.filter.enabled)),
        images_(std::move(images)),
        tolerance_s_(o.tolerance_s),
        save_(o.save) {
    auto source = input.detections();
    for (const DetectionRecord* r; (r = source->next()) != nullptr;) {
      if (r->parsed()) detections_[r->detection.stamp].push_back(r->detection);
    }
  }

  std::size_t size() const { return images_->size(); }
  std::size_t index() const { return index_; }
  void show(std::size_t i) {
    index_ = std::min(i, images_->size() - 1);
    render();
  }
  const cv::Mat& view() const { return view_; }

  /// Locates (u, v) of the image shown, prints the CSV line, draws it.
  void click(double u, double v) {
    const double stamp = images_->stamp(index_);
    const ImagePose pose = timeline_.at(stamp, true);
    const Geolocation g = locator_.locate(poseGeometry(locator_, pose), {u, v});
    const InsPose ins = pose.platform.value_or(InsPose{});
    const bool known = pose.platform.has_value();
    auto value = [&](double x, int decimals) { return known ? fixed(x, decimals) : std::string(); };
    if (!header_printed_) std::cout << kClickHeader << "\n";
    header_printed_ = true;
    std::cout << fixed(stamp, 6) << "," << fixed(u, 3) << "," << fixed(v, 3) << "," << statusName(g.status)
              << "," << (g.ok() ? fixed(g.lat_deg, 9) : "") << "," << (g.ok() ? fixed(g.lon_deg, 9) : "") << ","
              << (g.ok() ? fixed(g.height_m, 3) : "") << "," << (g.ok() ? fixed(g.cep95_m, 3) : "") << ","
              << value(ins.lat_deg, 9) << "," << value(ins.lon_deg, 9) << "," << value(ins.height_m, 3) << ","
              << value(ins.heading_deg, 6) << "," << value(ins.pitch_deg, 6) << "," << value(ins.roll_deg, 6) << ","
              << value(pose.pod.pan_deg, 6) << "," << value(pose.pod.tilt_deg, 6) << ","
              << value(pose.pod.focal_mm, 6) << "," << (g.ok() ? "" : g.detail) << std::endl;
    ImageMark mark{u, v, "click", g.ok() ? positionLine(g.lat_deg, g.lon_deg, g.cep95_m) : statusName(g.status), g.ok(),
                   true};
    clicks_[index_].push_back(mark);
    render();
  }

  /// Writes the view to --save/@p name (or the image's own stamp): a file name, not a
  /// path, .png when it has no extension, never one of the inputs. Empty, or why not.
  std::string save(std::string name) const {
    if (save_.empty()) return "nothing saved (give --save DIR)";
    if (name.empty()) name = fixed(images_->stamp(index_), 6) + ".png";
    if (name.find('/') != std::string::npos || name == "." || name == "..") {
      return "'" + name + "' is a path: save takes a file name (the folder is --save's)";
    }
    if (fs::path(name).extension().empty()) name += ".png";
    if (!cv::haveImageWriter(name)) return "no image format for '" + name + "' (png, jpg, tif, bmp, ppm)";
    const std::string path = save_ + "/" + name;
    for (const std::string& input : inputs_) {
      if (sameFile(path, input)) return path + " is the input " + input + ": it would be replaced";
    }
    std::vector<unsigned char> bytes;
    if (!cv::imencode(fs::path(name).extension().string(), view_, bytes)) return "the view could not be encoded as " + name;
    fs::create_directories(save_);
    writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
    return "";
  }
  /// Files that a saved view must never replace.
  void protect(std::vector<std::string> inputs) { inputs_ = std::move(inputs); }

 private:
  void render() {
    const double stamp = images_->stamp(index_);
    std::string why;
    view_ = images_->load(index_, why);
    std::vector<std::string> banner{"image " + std::to_string(index_ + 1) + "/" + std::to_string(images_->size()) +
                                    "  " + isoTime(stamp, 3) + "  " + images_->name(index_)};
    if (view_.empty()) {
      view_ = cv::Mat(512, 640, CV_8UC3, cv::Scalar(40, 40, 40));
      banner.push_back("(image not shown: " + why + ")");
    }
    const ImagePose pose = timeline_.at(stamp, true);
    if (pose.platform) {
      const InsPose& i = *pose.platform;
      char line[160];
      std::snprintf(line, sizeof line, "INS %.6f %.6f %.1f m  hdg %.2f  pitch %.2f  roll %.2f", i.lat_deg, i.lon_deg,
                    i.height_m, i.heading_deg, i.pitch_deg, i.roll_deg);
      banner.push_back(line);
      std::snprintf(line, sizeof line, "pod pan %.3f  tilt %.3f  focal %.1f mm", pose.pod.pan_deg, pose.pod.tilt_deg,
                    pose.pod.focal_mm);
      banner.push_back(line);
    }
    if (!pose.ok()) banner.push_back(std::string("NO_POSE: ") + pose.why);
    const PoseGeometry geometry = poseGeometry(locator_, pose);
    const auto detections = timeline::nearestWithin(detections_, stamp, tolerance_s_, nullptr);
    std::vector<ImageMark> marks;
    if (detections != detections_.end()) {
      for (const Detection& d : detections->second) {
        const Geolocation g = locator_.locate(geometry, d.pixel, std::nullopt, LocateOptions(), d.range_m);
        marks.push_back({d.pixel.u, d.pixel.v, std::to_string(d.target_id),
                         g.ok() ? positionLine(g.lat_deg, g.lon_deg, g.cep95_m) : statusName(g.status), g.ok()});
      }
      banner.push_back(std::to_string(detections->second.size()) + " detections");
    }
    banner.push_back("click: locate   n/p: next/previous   s: save   q: quit");
    drawBanner(view_, banner);
    // The detections' and the clicks' labels placed together: none hides another.
    marks.insert(marks.end(), clicks_[index_].begin(), clicks_[index_].end());
    drawImageMarks(view_, marks);
  }

  Geolocator locator_;
  PoseTimeline timeline_;
  std::unique_ptr<ImageSource> images_;
  std::map<double, std::vector<Detection>> detections_;  ///< by image stamp
  std::map<std::size_t, std::vector<ImageMark>> clicks_;
  double tolerance_s_;
  std::string save_;
  std::vector<std::string> inputs_;
  std::size_t index_ = 0;
  cv::Mat view_;
  bool header_printed_ = false;
};

/// The script's actions: image N (1-based) | next | prev | click U V | save [NAME].
int runScript(Viewer& viewer, const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << "seageo view: cannot read the script " << path << "\n";
    return kExitUsage;
  }
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    std::string action;
    if (!(words >> action) || action[0] == '#') continue;
    double a = 0, b = 0;
    std::string name;
    if (action == "image" && words >> a) {
      if (!(a >= 1 && a <= static_cast<double>(viewer.size()))) {
        std::cerr << "seageo view: " << path << ":" << number << ": images are numbered from 1 to " << viewer.size()
                  << ", not " << a << "\n";
        return kExitUsage;
      }
      viewer.show(static_cast<std::size_t>(a) - 1);
    } else if (action == "next") {
      viewer.show(viewer.index() + 1);
    } else if (action == "prev") {
      viewer.show(viewer.index() == 0 ? 0 : viewer.index() - 1);
    } else if (action == "click" && words >> a >> b) {
      viewer.click(a, b);
    } else if (action == "save") {
      words >> name;
      if (const std::string why = viewer.save(name); !why.empty()) {
        std::cerr << "seageo view: " << path << ":" << number << ": " << why << "\n";
        return kExitFailure;
      }
    } else {
      std::cerr << "seageo view: " << path << ":" << number << ": not an action: " << line << "\n";
      return kExitUsage;
    }
  }
  return kExitOk;
}

int runWindow(Viewer& viewer) {
  const char* const window = "seageo view";
  cv::namedWindow(window, cv::WINDOW_AUTOSIZE);
  cv::setMouseCallback(
      window,
      [](int event, int x, int y, int, void* self) {
        if (event == cv::EVENT_LBUTTONDOWN) static_cast<Viewer*>(self)->click(x, y);
      },
      &viewer);
  for (;;) {
    cv::imshow(window, viewer.view());
    const int key = cv::waitKey(30);
    if (key == 'q' || key == 27 || cv::getWindowProperty(window, cv::WND_PROP_VISIBLE) < 1) break;
    if (key == 'n' || key == ' ' || key == 83) viewer.show(viewer.index() + 1);
    if (key == 'p' || key == 8 || key == 81) viewer.show(viewer.index() == 0 ? 0 : viewer.index() - 1);
    if (key == 's') {
      if (const std::string why = viewer.save(""); !why.empty()) std::cerr << "seageo view: " << why << "\n";
    }
  }
  return kExitOk;
}

/// Every file the run reads (a saved view must replace none).
std::vector<std::string> inputFiles(const ViewOptions& o) {
  std::vector<std::string> files(o.configs.begin(), o.configs.end());
  for (const std::string* p : {&o.inputs.ins, &o.inputs.pod, &o.inputs.detections, &o.inputs.lcm_log, &o.inputs.bag,
                               &o.inputs.klv, &o.image_bag, &o.script}) {
    if (!p->empty()) files.push_back(*p);
  }
  std::error_code error;
  if (!o.images.empty()) {
    for (const auto& entry : fs::directory_iterator(o.images, error)) files.push_back(entry.path().string());
  }
  return files;
}

int runView(const ViewOptions& o) {
  const std::optional<Config> config = loadCommandConfig(o.configs, "view");
  if (!config) return kExitUsage;
  if (const std::string usage = o.inputs.usageError(); !usage.empty()) {
    std::cerr << "seageo view: " << usage << "\n";
    return kExitUsage;
  }
  if (o.images.empty() == o.image_bag.empty()) {
    std::cerr << "seageo view: give the images: --images DIR or --image-bag BAG\n";
    return kExitUsage;
  }
  std::size_t ignored = 0;
  std::unique_ptr<ImageSource> images;
  std::unique_ptr<RecordedInput> input;
  try {
    if (!o.images.empty()) {
      images = std::make_unique<FolderImages>(listImages(o.images, ignored));
    } else {
      images = std::make_unique<BagImageSource>(o.image_bag, o.image_topic);
    }
    input = o.inputs.open();
  } catch (const std::exception& e) {
    std::cerr << "seageo view: " << e.what() << "\n";
    return kExitFailure;
  }
  if (ignored > 0) {
    std::cerr << "seageo view: " << ignored << " files in " << o.images << " are not images named by a stamp: not shown\n";
  }
  if (images->size() == 0) {
    std::cerr << "seageo view: no image named by its stamp (e.g. 1682906400.533333.png) in " << o.images << "\n";
    return kExitFailure;
  }
  reportInputProblems(input->streams, false, "view");
  if (!o.save.empty() && !o.images.empty() && sameFile(o.save, o.images)) {
    std::cerr << "seageo view: --save " << o.save << " is the --images folder: a saved view would replace an image\n";
    return kExitUsage;
  }
  Viewer viewer(*config, o, std::move(images), *input);
  viewer.protect(inputFiles(o));
  viewer.show(0);
  return o.script.empty() ? runWindow(viewer) : runScript(viewer, o.script);
}

}  // namespace

Runner addViewCommand(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand(
      "view", "Step through recorded images with their INS/pod readings and located detections; click to locate");
  addConfigOption(cmd, o->configs);
  o->inputs.addOptions(cmd);
  cmd->add_option("--images", o->images, "Folder of images named by their stamps (1682906400.533333.png)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--image-bag", o->image_bag, "Or: a bag with the camera images (sensor_msgs/Image)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--image-topic", o->image_topic, "--image-bag: the image topic (default: its only image topic)");
  cmd->add_option("--match-tolerance-s", o->tolerance_s,
                  "An image meets the detections stamped nearest to it within this (default half a frame at 30 Hz)");
  cmd->add_option("--script", o->script,
                  "No window: run the actions of this file (image N, next, prev, click U V, save [NAME])")
      ->check(CLI::ExistingFile);
  cmd->add_option("--save", o->save, "Folder the views are saved to (key s, or the script's save)");
  return [o] { return runView(*o); };
}

}  // namespace sea_target_geolocation::cli
