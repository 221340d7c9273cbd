// haf_detect: grasps from a PCD file, as JSON on stdout. See README.md ("haf_detect").
#include "cli_args.hpp"
#include "haf_grasp/core/grasp_detector.hpp"
#include "haf_grasp/io/cloud_io.hpp"
#include "haf_grasp/io/grasp_output.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace haf_grasp;

// The package's model folder, set by the build (cmake/haf_core.cmake); --model overrides it.
constexpr const char* kDefaultModelDir = HAF_GRASP_DEFAULT_MODEL_DIR;

// Exit codes (documented in README.md): cli::CommonExit (0-5), then these.
using namespace cli;  // NOLINT: the common exit codes
enum Exit {
  kOutsideSearchArea = 6,
  kBadModel = 7,
  kNoGrasp = 8,
  kNoTable = 9,
  kBadPose = 10,
};

using cli::UsageError;

const char* kUsageText =
    "usage: haf_detect CLOUD.pcd [CAMERA_POSE.json] [--top K] [--fit-table] [--search-center X Y "
    "Z]\n"
    "                  [--search-size SX SY] [--profile top|full] [--png FILE] [--model DIR]\n"
    "                  [--max-time S] [--threshold Q] [--threads N] [--min-height M] "
    "[--flat-height M] "
    "[--center-shift M] [--center-drop M] [--min-reach M] [--no-prefilter]\n"
    "                  [--sensor-origin X Y Z | --no-sensor-origin] [--max-moment V] "
    "[--max-tilt-fraction F]\n"
    "                  [--search-score-offset V]";

using cli::number;

int run(const std::vector<std::string>& args) {
  std::string cloud_path, pose_path, png_path, model_dir = kDefaultModelDir, profile = "top";
  DetectorParameters p = DetectorParameters::top();
  bool fit_table = false, have_center = false;
  Vec3 center = Vec3::Zero();
  Eigen::Vector2d size(0, 0);
  int top_k = p.top_k, threads = 0;
  double max_time = p.max_time, threshold = 0.0, min_height = p.min_center_height;
  double flat_height = p.flat_object_height;
  CenteringParameters centering = p.centering;
  double max_moment = p.balance.max_moment, max_tilt_fraction = p.balance.max_tilt_fraction;
  double search_score_offset = p.search_score_offset;
  bool use_prefilter = true;
  // The sensor's position, input frame: the origin of a camera-frame cloud (a camera pose file
  // or --fit-table), --sensor-origin for a table-frame one; unknown otherwise.
  std::optional<Eigen::Vector3f> sensor;
  bool no_sensor = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsageText << "\n";
      return kOk;
    } else if (a == "--top") {
      const double k = number(a, value());
      if (k < 1 || k > 10000 || k != std::floor(k))
        throw UsageError("--top must be an integer >= 1");
      top_k = static_cast<int>(k);
    } else if (a == "--fit-table") {
      fit_table = true;
    } else if (a == "--search-center") {
      for (int k = 0; k < 3; ++k) center[k] = number(a, value());
      have_center = true;
    } else if (a == "--search-size") {
      for (int k = 0; k < 2; ++k) size[k] = number(a, value());
      if (size.x() <= 0 || size.y() <= 0) throw UsageError("--search-size must be > 0 m");
    } else if (a == "--profile") {
      profile = value();
      if (profile != "top" && profile != "full") throw UsageError("--profile must be top or full");
    } else if (a == "--png") {
      png_path = value();
    } else if (a == "--model") {
      model_dir = value();
    } else if (a == "--max-time") {
      max_time = number(a, value());
      if (!(max_time > 0)) throw UsageError("--max-time must be > 0 s");
    } else if (a == "--threshold") {
      threshold = number(a, value());
    } else if (a == "--threads") {
      const double t = number(a, value());
      if (t < 0 || t > 256 || t != std::floor(t)) throw UsageError("--threads must be 0..256");
      threads = static_cast<int>(t);
    } else if (a == "--min-height") {
      min_height = number(a, value());
    } else if (a == "--flat-height") {
      flat_height = number(a, value());
    } else if (a == "--center-shift") {
      centering.max_shift = number(a, value());
      if (!(centering.max_shift >= 0.0)) throw UsageError("--center-shift must be >= 0 m");
    } else if (a == "--center-drop") {
      centering.drop = number(a, value());
      if (!(centering.drop > 0.0)) throw UsageError("--center-drop must be > 0 m");
    } else if (a == "--min-reach") {
      centering.min_reach = number(a, value());
      if (!(centering.min_reach >= 0.0)) throw UsageError("--min-reach must be >= 0 m");
    } else if (a == "--max-moment") {
      max_moment = number(a, value());
      if (!(max_moment >= 0.0)) throw UsageError("--max-moment must be >= 0 m^4");
    } else if (a == "--max-tilt-fraction") {
      max_tilt_fraction = number(a, value());
      if (!(max_tilt_fraction >= 0.0)) throw UsageError("--max-tilt-fraction must be >= 0");
    } else if (a == "--search-score-offset") {
      search_score_offset = number(a, value());  // finite
    } else if (a == "--sensor-origin") {
      Eigen::Vector3f s;
      for (int k = 0; k < 3; ++k) s[k] = static_cast<float>(number(a, value()));
      if (!s.allFinite()) throw UsageError("--sensor-origin must be finite");
      sensor = s;
    } else if (a == "--no-sensor-origin") {
      no_sensor = true;
    } else if (a == "--no-prefilter") {
      use_prefilter = false;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "'");
    } else if (cloud_path.empty()) {
      cloud_path = a;
    } else if (pose_path.empty()) {
      pose_path = a;
    } else {
      throw UsageError("unexpected argument '" + a + "' (one cloud and one camera pose at most)");
    }
  }
  if (cloud_path.empty()) throw UsageError("no cloud given");
  if (fit_table && !pose_path.empty())
    throw UsageError("--fit-table and a camera pose file exclude each other");
  if (sensor && no_sensor)
    throw UsageError("--sensor-origin and --no-sensor-origin exclude each other");
  if (!sensor && !no_sensor && (fit_table || !pose_path.empty()))
    sensor = Eigen::Vector3f::Zero();  // a camera-frame cloud

  if (profile == "full") p = DetectorParameters::full();
  p.top_k = top_k;
  p.fit_table = fit_table;
  p.search_center_set = have_center;
  p.search_center = center;
  p.search_size = size;
  p.max_time = max_time;
  p.quality_threshold = threshold;
  p.threads = threads;
  p.min_center_height = min_height;
  p.flat_object_height = flat_height;
  p.centering = centering;
  p.balance.max_moment = max_moment;
  p.balance.max_tilt_fraction = max_tilt_fraction;
  p.search_score_offset = search_score_offset;
  p.use_prefilter = use_prefilter;
  if (!pose_path.empty()) {
    p.table_from_input_set = true;
    p.table_from_input = loadCameraPose(pose_path);
  }

  p.use_sensor_origin = sensor.has_value();
  pcl::PointCloud<pcl::PointXYZ> cloud = loadCloud(cloud_path);
  if (sensor) setSensorOrigin(cloud, sensor->cast<double>());
  std::unique_ptr<GraspDetector> detector;
  try {
    detector = std::make_unique<GraspDetector>(GraspDetector::fromModelDir(model_dir, p));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  } catch (const std::exception& e) {
    std::cerr << "haf_detect: model: " << e.what() << "\n";
    return kBadModel;
  }
  const DetectionResult result = detector->detect(cloud);
  if (!png_path.empty()) writeGraspPicture(png_path, *detector, cloud, result);
  std::cout << toJson(result).dump(1) << "\n";
  if (result.grasps.empty()) {
    std::cerr << "haf_detect: no grasp found (" << toString(result.status);
    if (result.grasps_unreachable > 0)
      std::cerr << "; " << result.grasps_unreachable
                << " left out: the fingers cannot reach down or are not seen, --min-reach";
    if (result.grasps_unbalanced > 0)
      std::cerr << "; " << result.grasps_unbalanced
                << " left out: the object would turn out of the fingers, --max-moment, "
                   "--max-tilt-fraction";
    std::cerr << ")\n";
    return kNoGrasp;
  }
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const UsageError& e) {
    std::cerr << "haf_detect: " << e.what() << "\n" << kUsageText << "\n";
    return kUsage;
  } catch (const CameraPoseError& e) {
    std::cerr << "haf_detect: " << e.what() << "\n";
    return kBadPose;
  } catch (const CloudReadError& e) {
    std::cerr << "haf_detect: " << e.what() << "\n";
    return e.code() == CloudReadError::Code::kCannotOpen ? kCannotOpen : kCorruptCloud;
  } catch (const DetectionError& e) {
    std::cerr << "haf_detect: " << e.what() << "\n";
    switch (e.code()) {
      case DetectionError::Code::kEmptyCloud:
      case DetectionError::Code::kNoFinitePoints:
        return kEmptyCloud;
      case DetectionError::Code::kNoPointsInSearchArea:
        return kOutsideSearchArea;
      case DetectionError::Code::kTableNotFound:
        return kNoTable;
      case DetectionError::Code::kBadSensorOrigin:
        return kCorruptCloud;
    }
    return kInternal;
  } catch (const std::exception& e) {
    std::cerr << "haf_detect: " << e.what() << "\n";
    return kInternal;
  }
}
