// Grasp-space search (sections 4.3 and 6): for every (roll, tilt, opening width) the cloud is
// transformed into the grasp frame, discretised into an accumulated height grid, every window
// is classified, the indicators are weighted (section 4.2) and the best cells become grasps.
#pragma once

#include "haf_grasp/core/classifier.hpp"
#include "haf_grasp/core/features.hpp"
#include "haf_grasp/core/grasp_balance.hpp"
#include "haf_grasp/core/grasp_centering.hpp"
#include "haf_grasp/core/height_grid.hpp"
#include "haf_grasp/core/table_frame.hpp"
#include "haf_grasp/core/termination.hpp"
#include "haf_grasp/core/types.hpp"
#include "haf_grasp/core/weighting.hpp"
#include "haf_grasp/core/window_grid.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Geometry>

#include <atomic>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace haf_grasp {

/// Bad input that makes detection impossible (as opposed to "no grasp found").
class DetectionError : public std::runtime_error {
 public:
  enum class Code {
    kEmptyCloud,
    kNoFinitePoints,
    kNoPointsInSearchArea,
    kTableNotFound,
    kBadSensorOrigin,  ///< use_sensor_origin and the cloud's sensor_origin_ is not finite
  };
  DetectionError(Code code, const std::string& what) : std::runtime_error(what), code_(code) {}
  Code code() const { return code_; }

 private:
  Code code_;
};

struct DetectorParameters {
  double cell_size = 0.01;    ///< [m] height-grid cell edge (the model's training scale)
  std::vector<double> rolls;  ///< [rad] rolls to test; empty = 0..pi in 15 deg steps
  std::vector<double> tilts{
      0.0};  ///< [rad] tilt of the approach from vertical (about the closing axis)
  std::vector<double> width_fractions{1.0};  ///< pre-grasp opening fractions in (0, 1] (eq. 7)
  bool search_center_set = false;            ///< false: centre of the automatic search area
  Vec3 search_center = Vec3::Zero();         ///< [m] in the input frame (projected onto the table)
  Eigen::Vector2d search_size{
      0.0, 0.0};  ///< [m] along table x/y; 0 = automatic extent; <= kMaxSearchSize
  static constexpr double kMaxSearchSize =
      10.0;  ///< [m] per side (the dynamic_reconfigure range): bounds the grids' memory
  double max_auto_search_size =
      0.60;  ///< [m] cap of each side of the automatic area; <= kMaxSearchSize
  double max_time = std::numeric_limits<double>::infinity();  ///< [s] > 0; best-so-far after it
  double quality_threshold = 0.0;    ///< stop once a grasp scores >= this (<= 0: off)
  int top_k = 10;                    ///< grasps returned (>= 1)
  int picks_per_hypothesis = 3;      ///< grasps taken from one (roll, tilt, width) grid
  double suppression_radius = 0.03;  ///< [m] min distance of two picks in one grid
  double min_center_height = 0.02;   ///< [m] windows whose centre is lower are not classified ...
  /// [m] ... unless it is at least this high and stands flat_object_prominence above the lowest
  /// observed cell of its window (flat objects on the table; >= min_center_height: off).
  double flat_object_height = 0.01;
  double flat_object_prominence = 0.01;  ///< [m]
  double max_opening_width = 0.10;       ///< [m] fully open gripper the model was trained for
  /// Added, for the final ranking only, to the score of a grasp from a tilted or narrowed
  /// hypothesis (the `full` search's; the search model classifies them when the folder has
  /// one). The two models' eq. 5 values are not calibrated against each other, and the judge
  /// holds vertical, fully open grasps far more often (README, "Ranking the full search"):
  /// -20 lets a tilted or narrowed grasp come first only where no vertical one scores within 20
  /// of it. The returned scores stay eq. 5 values; 0 = one ranking of the raw scores.
  double search_score_offset = -20.0;
  /// The returned grasps move along their closing axis to the middle of the object between
  /// their fingers (centerGrasp(); centering.max_shift = 0: the window centres, as the paper),
  /// and grasps whose open fingers cannot reach centering.min_reach down are left out, the next
  /// ranked ones taking their place (checkFingers(); min_reach = 0: off).
  CenteringParameters centering;
  /// Grasps that would hold the object far from its estimated centre of mass along the fingers
  /// (it turns about the closing line) are left out too (checkBalance(); balance.max_moment = 0:
  /// off).
  BalanceParameters balance;
  /// The cloud's sensor_origin_ (PCL's field; zero, the default, for a cloud in the camera's
  /// frame; loadCloud() leaves it zero) is the sensor's position [m, input frame]: a returned
  /// grasp's finger zones must then be seen centering.min_seen deep, not only be empty
  /// (checkFingers() with a sensor). false = empty zones are free (clouds fused from several
  /// views, or whose origin is not the sensor's).
  bool use_sensor_origin = false;
  bool fit_table = false;  ///< estimate the table plane (input is a camera frame)
  /// A known input -> table transform (e.g. tf, or a camera pose in a z-up world with the table
  /// at z = 0); used when table_from_input_set and not fit_table.
  bool table_from_input_set = false;
  Eigen::Isometry3d table_from_input = Eigen::Isometry3d::Identity();
  TableFitParameters table_fit;
  WeightingKernel::Parameters weighting;
  int threads = 0;  ///< worker threads; 0 = hardware concurrency
  /// fromModelDir: classify through the folder's prefilter.svm first when it has one
  /// (CascadeClassifier); false = every window goes through the full model.
  bool use_prefilter = true;

  /// `top` profile: 12 rolls, tilt 0, width 1.
  static DetectorParameters top();
  /// `full` profile: tilts {0, 20, 40} deg (24 rolls over 360 deg when tilted, 12 otherwise)
  /// x widths {1, 1/2, 1/3}.
  static DetectorParameters full();
  /// Restricts the search to grasps approaching along `approach` (table frame; any length; the
  /// zero vector = no restriction): a vertical approach keeps the rolls and sets tilts {0}, any
  /// other one gives the single hypothesis (roll, tilt) of approachAngles().
  /// @throw std::invalid_argument if `approach` is not finite or does not point downwards.
  void restrictToApproach(const Vec3& approach);
  /// @throw std::invalid_argument naming the bad field.
  void validate() const;
};

/// The roll and tilt of the search hypothesis whose grasps approach along a given direction.
struct ApproachAngles {
  double roll = 0.0;  ///< [rad] in [0, 2 pi); 0 for a vertical approach
  double tilt = 0.0;  ///< [rad] in [0, pi/2)
  bool vertical() const { return tilt <= 1e-6; }
};

/// With u = approach / |approach|: tilt = acos(-u.z) and, when the tilt exceeds 1e-6 rad, the
/// roll with u = Rz(roll) Rx(tilt) (0, 0, -1) = (-sin(tilt) sin(roll), sin(tilt) cos(roll),
/// -cos(tilt)), i.e. roll = atan2(-u.x, u.y) (the convention of doc/conventions.md).
/// @throw std::invalid_argument if `approach` is zero or not finite, or points sideways or up
///        (tilt >= 90 deg).
ApproachAngles approachAngles(const Vec3& approach);

/// Everything computed for one hypothesis (kept for pictures and diagnostics).
struct HypothesisGrids {
  WindowGrid grid;           ///< heights and candidate windows
  IndicatorGrid decision;    ///< SVM decision per window centre (corner grid, NaN = skipped)
  IndicatorGrid evaluation;  ///< eq. 5 value per corner (rows+1 x cols+1)
  std::vector<Grasp> picks;  ///< best first, in the TABLE frame
  int windows_classified = 0;
};

enum class DetectionStatus {
  kOk,                ///< full search done
  kNoGrasp,           ///< full search done, nothing graspable
  kTimeout,           ///< max_time or the termination's deadline reached: best so far returned
  kCancelled,         ///< the termination's cancel token was set: best so far returned
  kThresholdReached,  ///< stopped early at quality_threshold
};
const char* toString(DetectionStatus s);

struct DetectionResult {
  std::vector<Grasp> grasps;  ///< best first, input frame
  DetectionStatus status = DetectionStatus::kNoGrasp;
  Eigen::Isometry3d table_from_input = Eigen::Isometry3d::Identity();
  Eigen::Vector2d search_center{0, 0}, search_size{0, 0};  ///< [m] table frame
  int hypotheses_total = 0, hypotheses_done = 0;
  long windows_classified = 0;
  /// ranked grasps left out because their fingers could not reach down (centering.min_reach)
  int grasps_unreachable = 0;
  /// ranked grasps left out because the object would turn about their closing line (balance)
  int grasps_unbalanced = 0;
  std::map<std::string, double> timing_ms;  ///< wall "total", summed CPU per stage
  Hypothesis best_hypothesis;
};

/// Called once per finished hypothesis with (done, total, best score so far): done = 1, 2, ...
/// in order, best score non-decreasing. The calls come from the thread that called detect()
/// (which then only merges; the search runs on `threads` worker threads), never overlap and do
/// not hold up the search. A callback that throws stops the search; detect() rethrows.
using ProgressCallback = std::function<void(int done, int total, double best_score)>;

/// A feature set and the classifier of its feature vectors.
struct WindowModel {
  FeatureSet features;
  std::shared_ptr<const Classifier> classifier;
};

/// The models of a model folder: features.txt / range.txt / model.svm (+ prefilter.svm) and,
/// when the folder has search/ with such files, the search model of the tilted and narrowed
/// hypotheses. Immutable and shared: detectors made from it with other parameters share it.
struct DetectorModels {
  std::shared_ptr<const WindowModel> vertical;
  std::shared_ptr<const WindowModel> search;  ///< null: the vertical model everywhere
  /// @throw std::runtime_error naming the file and problem.
  static DetectorModels load(const std::string& model_dir, bool use_prefilter);
};

/// Sets @p cloud's sensor_origin_ (PCL's field, w = 0) to @p origin [m, the cloud's frame]: the
/// position DetectorParameters::use_sensor_origin reads.
void setSensorOrigin(pcl::PointCloud<pcl::PointXYZ>& cloud, const Eigen::Vector3d& origin);

/// The HAF/SHAF grasp detector. Immutable after construction; detect() may be called from
/// several threads.
class GraspDetector {
 public:
  /// @throw std::invalid_argument if the classifier does not match the feature set or the
  ///        parameters are invalid.
  GraspDetector(FeatureSet features, std::shared_ptr<const Classifier> classifier,
                DetectorParameters params);
  /// A model folder's models (DetectorModels::load, or built), shared, with these parameters.
  /// A search model classifies the hypotheses that are tilted or narrowed (tilt > 0 or
  /// width_fraction < 1); the vertical, fully open ones keep the vertical model.
  /// @throw std::invalid_argument as above, or if the two window sizes differ.
  GraspDetector(const DetectorModels& models, DetectorParameters params);

  /// Loads features.txt, range.txt and model.svm from `model_dir`, and prefilter.svm as the
  /// first stage of a CascadeClassifier when it exists and params.use_prefilter is set. When
  /// `model_dir`/search/ holds such a folder too, it is the model of the tilted and narrowed
  /// hypotheses (the search model).
  /// @throw std::runtime_error naming the file and problem.
  static GraspDetector fromModelDir(const std::string& model_dir, DetectorParameters params);

  /// Full search. @throw DetectionError on unusable input (empty, all-NaN, nothing in the
  /// search area, no table when fit_table is set).
  /// @param stop polled between hypotheses, together with parameters().max_time: when its
  ///        token is set the search returns the best so far with kCancelled, at its deadline
  ///        (or max_time) with kTimeout.
  DetectionResult detect(const pcl::PointCloud<pcl::PointXYZ>& cloud, const Termination& stop = {},
                         const ProgressCallback& progress = {}) const;

  /// Recomputes the grids of one hypothesis on `cloud` (for pictures); same input rules.
  HypothesisGrids evaluate(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                           const Hypothesis& hypothesis) const;

  const DetectorParameters& parameters() const { return params_; }
  const FeatureSet& features() const { return features_; }
  /// The search model's features, or nullptr when all hypotheses use features().
  const FeatureSet* searchFeatures() const { return search_ ? &search_->features : nullptr; }
  std::vector<Hypothesis> hypotheses() const;

 private:
  struct Prepared;
  Prepared prepare(const pcl::PointCloud<pcl::PointXYZ>& cloud) const;
  HypothesisGrids run(const Prepared& prep, const Hypothesis& h,
                      std::map<std::string, double>* cpu_ms) const;
  void setSearchModel(std::shared_ptr<const WindowModel> search);

  FeatureSet features_;
  std::shared_ptr<const Classifier> classifier_;
  std::shared_ptr<const WindowModel> search_;  ///< null: features_ / classifier_ everywhere
  DetectorParameters params_;
  WeightingKernel kernel_;
};

}  // namespace haf_grasp
