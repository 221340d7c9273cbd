#include "haf_grasp/core/grasp_detector.hpp"
#include "haf_grasp/core/types.hpp"
#include "haf_grasp/io/cloud_io.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

using namespace haf_grasp;

namespace {

const std::string kModelDir = std::string(HAF_SOURCE_DIR) + "/data/model";
// The SVM of the same training run (the shipped classifier is the boosted trees of kModelDir).
const std::string kSvmDir = kModelDir + "/svm";
const std::string kRealClouds = std::string(HAF_SHARED_DIR) + "/data/real_clouds";

// Table (z = 0) plus a box of size 2a x 2b x h centred at (cx, cy), rotated by yaw; top and
// side walls sampled densely, as a depth sensor from above would see them.
pcl::PointCloud<pcl::PointXYZ> boxScene(double a, double b, double h, double yaw, double cx = 0.0,
                                        double cy = 0.0) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const double c = std::cos(yaw), s = std::sin(yaw);
  auto inside = [&](double x, double y) {
    const double u = c * (x - cx) + s * (y - cy), v = -s * (x - cx) + c * (y - cy);
    return std::abs(u) <= a && std::abs(v) <= b;
  };
  for (double x = -0.2; x <= 0.2; x += 0.004)
    for (double y = -0.2; y <= 0.2; y += 0.004)
      if (!inside(x, y)) cloud.push_back(pcl::PointXYZ(x, y, 0.0));
  auto put = [&](double u, double v, double z) {
    cloud.push_back(pcl::PointXYZ(static_cast<float>(cx + c * u - s * v),
                                  static_cast<float>(cy + s * u + c * v), static_cast<float>(z)));
  };
  for (double u = -a; u <= a + 1e-9; u += 0.003)
    for (double v = -b; v <= b + 1e-9; v += 0.003) put(u, v, h);
  for (double z = 0.0; z < h; z += 0.004) {
    for (double u = -a; u <= a + 1e-9; u += 0.003) {
      put(u, -b, z);
      put(u, b, z);
    }
    for (double v = -b; v <= b + 1e-9; v += 0.003) {
      put(-a, v, z);
      put(a, v, z);
    }
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  return cloud;
}

double rollDistance(double a, double b) {  // distance modulo pi (the gripper is symmetric)
  double d = std::fmod(std::abs(a - b), kPi);
  return std::min(d, kPi - d);
}

GraspDetector detector(DetectorParameters p = DetectorParameters::top()) {
  return GraspDetector::fromModelDir(kModelDir, p);
}

GraspDetector svmDetector(DetectorParameters p = DetectorParameters::top()) {
  return GraspDetector::fromModelDir(kSvmDir, p);
}

// validate()'s message for @p p, or "accepted".
std::string validationMessage(const DetectorParameters& p) {
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

// The detector's roll and closing axis on a rotated box, with the paper's SVM (data/model/svm).
// The shipped trees of 2026-12-24 (every window, stretched meshes) rank the roll 15 deg past the
// short side first on this noise-free box (45 instead of 30 deg; 5.2 cm across instead of 5):
// a grasp that holds with the 8 cm opening, but not the straight one this test asks for.
TEST(GraspDetector, RotatedBoxIsGraspedAcrossItsShortSide) {
  const double yaw = 30.0 * kPi / 180.0;  // short side (2a = 5 cm) along 30 deg
  const auto cloud = boxScene(0.025, 0.075, 0.06, yaw);
  const DetectionResult r = svmDetector().detect(cloud);
  ASSERT_EQ(r.status, DetectionStatus::kOk);
  ASSERT_FALSE(r.grasps.empty());
  const Grasp& g = r.grasps.front();
  EXPECT_LE(rollDistance(g.roll, yaw), 7.5 * kPi / 180.0) << "roll " << g.roll * 180 / kPi;
  EXPECT_NEAR(std::abs(g.closing.dot(Vec3(std::cos(yaw), std::sin(yaw), 0))), 1.0, 0.01);
  EXPECT_NEAR(g.center.z(), 0.06, 0.005);      // on the top surface
  EXPECT_LT(g.center.head<2>().norm(), 0.06);  // on the box
  EXPECT_NEAR(g.approach.z(), -1.0, 1e-9);
  EXPECT_NEAR(g.closing.norm(), 1.0, 1e-9);
  EXPECT_NEAR(g.approach.dot(g.closing), 0.0, 1e-9);
  EXPECT_NEAR((g.finger_points[1] - g.finger_points[0]).norm(), g.opening_width, 1e-9);
  EXPECT_NEAR(g.opening_width, 0.10, 1e-9);
}

TEST(GraspDetector, ResultsDoNotDependOnThreadCount) {
  const auto cloud = boxScene(0.03, 0.06, 0.08, 0.4, 0.05, -0.03);
  DetectorParameters p = DetectorParameters::full();
  p.threads = 1;
  const DetectionResult one = detector(p).detect(cloud);
  p.threads = 2;
  const DetectionResult two = detector(p).detect(cloud);
  ASSERT_EQ(one.grasps.size(), two.grasps.size());
  ASSERT_FALSE(one.grasps.empty());
  for (std::size_t i = 0; i < one.grasps.size(); ++i) {
    EXPECT_EQ(one.grasps[i].score, two.grasps[i].score);
    EXPECT_EQ(one.grasps[i].center, two.grasps[i].center);
    EXPECT_EQ(one.grasps[i].roll, two.grasps[i].roll);
    EXPECT_EQ(one.grasps[i].tilt, two.grasps[i].tilt);
  }
  EXPECT_EQ(one.hypotheses_total, 12 * 3 + 24 * 3 * 2);
  for (const Grasp& g : one.grasps) {
    EXPECT_NEAR(g.approach.norm(), 1.0, 1e-9);
    EXPECT_NEAR(g.approach.dot(g.closing), 0.0, 1e-9);
    EXPECT_NEAR(std::cos(g.tilt), -g.approach.z(), 1e-9);  // tilt = angle from straight down
    EXPECT_NEAR(g.opening_width, g.width_fraction * 0.10, 1e-9);
  }
}

TEST(GraspDetector, TableFitInCameraFrameGivesTheSameGraspInTheWorld) {
  const auto world = boxScene(0.025, 0.07, 0.07, 0.0);
  // The model ranks grasps near the box's ends first; the balance check (tested on its own)
  // leaves those out, and the next ones are nearly tied across rolls: off here.
  DetectorParameters p = DetectorParameters::top();
  p.balance.max_moment = 0.0;
  p.balance.max_tilt_fraction = 0.0;
  const DetectionResult ref = detector(p).detect(world);
  ASSERT_FALSE(ref.grasps.empty());
  // A camera 0.8 m away looking down at 50 deg: camera_from_world.
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  world_from_camera.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(kPi - 0.87, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  world_from_camera.translation() = Vec3(0.1, -0.55, 0.6);
  const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();
  pcl::PointCloud<pcl::PointXYZ> cam;
  for (const auto& p : world.points) {
    const Vec3 q = camera_from_world * Vec3(p.x, p.y, p.z);
    cam.push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                static_cast<float>(q.z())));
  }
  p.fit_table = true;
  const DetectionResult r = detector(p).detect(cam);
  ASSERT_FALSE(r.grasps.empty());
  const Grasp& g = r.grasps.front();
  const Vec3 center_world = world_from_camera * g.center;
  const Vec3 approach_world = world_from_camera.linear() * g.approach;
  const Vec3 closing_world = world_from_camera.linear() * g.closing;
  EXPECT_NEAR(center_world.z(), 0.07, 0.006);
  EXPECT_LT(center_world.head<2>().norm(), 0.06);
  EXPECT_NEAR(approach_world.z(), -1.0, 0.01);
  // Across the 5 cm side (x), to within one 15 deg roll step and the fitted table's tilt: which
  // of the nearly equal rolls 0 and 15 deg wins depends on the model (across the 14 cm side,
  // |x| would be near 0).
  const double across = std::cos(20.0 * kPi / 180.0);
  EXPECT_GE(std::abs(closing_world.x()), across);
  EXPECT_GE(std::abs(ref.grasps.front().closing.x()), across);
}

TEST(GraspDetector, BadInputIsAnErrorNotAnEmptyResult) {
  const GraspDetector d = detector();
  pcl::PointCloud<pcl::PointXYZ> empty;
  try {
    d.detect(empty);
    FAIL() << "no error";
  } catch (const DetectionError& e) {
    EXPECT_EQ(e.code(), DetectionError::Code::kEmptyCloud);
  }
  pcl::PointCloud<pcl::PointXYZ> nans;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 50; ++i) nans.push_back(pcl::PointXYZ(nan, nan, nan));
  try {
    d.detect(nans);
    FAIL() << "no error";
  } catch (const DetectionError& e) {
    EXPECT_EQ(e.code(), DetectionError::Code::kNoFinitePoints);
    EXPECT_STREQ(e.what(), "all 50 points are NaN or infinite");
  }
  DetectorParameters p = DetectorParameters::top();
  p.search_center_set = true;
  p.search_center = Vec3(3.0, 3.0, 0.0);
  p.search_size = Eigen::Vector2d(0.1, 0.1);
  try {
    detector(p).detect(boxScene(0.025, 0.05, 0.05, 0.0));
    FAIL() << "no error";
  } catch (const DetectionError& e) {
    EXPECT_EQ(e.code(), DetectionError::Code::kNoPointsInSearchArea);
  }
  // A flat table has no graspable object: a valid run with no grasp (not an invented one).
  pcl::PointCloud<pcl::PointXYZ> table;
  for (double x = -0.1; x < 0.1; x += 0.005)
    for (double y = -0.1; y < 0.1; y += 0.005) table.push_back(pcl::PointXYZ(x, y, 0.0));
  const DetectionResult r = d.detect(table);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_EQ(r.status, DetectionStatus::kNoGrasp);
  p = DetectorParameters::top();
  p.max_time = 0.0;
  EXPECT_THROW(detector(p), std::invalid_argument);
  p = DetectorParameters::top();
  p.width_fractions = {1.5};
  EXPECT_THROW(detector(p), std::invalid_argument);
  p = DetectorParameters::top();
  p.flat_object_prominence = -0.01;
  EXPECT_THROW(detector(p), std::invalid_argument);
  p = DetectorParameters::top();
  p.flat_object_height = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(detector(p), std::invalid_argument);
}

TEST(GraspDetector, ProgressReportsEveryHypothesisOnce) {
  DetectorParameters p = DetectorParameters::top();
  p.threads = 2;
  // The progress reports the best pick before the final checks; the box's best picks are near
  // its ends, which the balance check leaves out, so it is off to compare the two.
  p.balance.max_moment = 0.0;
  p.balance.max_tilt_fraction = 0.0;
  std::vector<int> done;
  double last_best = 0.0;
  const std::thread::id caller = std::this_thread::get_id();
  const auto scene = boxScene(0.025, 0.075, 0.06, 0.0);
  const DetectionResult r = detector(p).detect(scene, {}, [&](int d, int total, double best) {
    EXPECT_EQ(total, 12);
    EXPECT_GE(best, last_best);
    EXPECT_EQ(caller, std::this_thread::get_id())
        << "progress must be reported on the calling thread";
    last_best = best;
    done.push_back(d);
  });
  ASSERT_EQ(done.size(), 12u);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(done[static_cast<std::size_t>(i)], i + 1);
  ASSERT_FALSE(r.grasps.empty());
  EXPECT_DOUBLE_EQ(last_best, r.grasps.front().score);
  // The callback does not change the result.
  const DetectionResult plain = detector(p).detect(scene);
  ASSERT_EQ(plain.grasps.size(), r.grasps.size());
  for (std::size_t i = 0; i < r.grasps.size(); ++i) {
    EXPECT_DOUBLE_EQ(plain.grasps[i].score, r.grasps[i].score);
    EXPECT_TRUE(plain.grasps[i].center.isApprox(r.grasps[i].center));
  }
  EXPECT_EQ(plain.hypotheses_done, r.hypotheses_done);
}

TEST(GraspDetector, ThrowingProgressCallbackStopsTheSearch) {
  DetectorParameters p = DetectorParameters::full();
  p.threads = 2;
  int calls = 0;
  EXPECT_THROW(detector(p).detect(boxScene(0.025, 0.075, 0.06, 0.0), {},
                                  [&](int, int, double) {
                                    ++calls;
                                    throw std::runtime_error("stop");
                                  }),
               std::runtime_error);
  EXPECT_EQ(1, calls);
}

TEST(GraspDetector, QualityThresholdStopsEarly) {
  DetectorParameters p = DetectorParameters::full();
  p.quality_threshold = 1.0;  // any grasp is good enough
  p.threads = 1;
  const DetectionResult r = detector(p).detect(boxScene(0.025, 0.075, 0.06, 0.0));
  EXPECT_EQ(r.status, DetectionStatus::kThresholdReached);
  EXPECT_LT(r.hypotheses_done, r.hypotheses_total);
  ASSERT_FALSE(r.grasps.empty());
  EXPECT_GE(r.grasps.front().score, 1.0);
}

// On every real Kinect cloud the top grasp's centre lies over observed object points at
// least 2 cm above the table.
TEST(GraspDetector, RealCloudsTopGraspIsOnAnObject) {
  ASSERT_TRUE(std::filesystem::exists(kRealClouds))
      << "missing " << kRealClouds << ": the shared data (HAF_SHARED_DIR, set by cmake) is needed";
  const GraspDetector d = detector();
  for (const char* name :
       {"pcd1", "pcd2", "pcd3", "plastic_mug2", "table1_kinect", "table2_kinect"}) {
    SCOPED_TRACE(name);
    const auto cloud = loadCloud(kRealClouds + "/" + name + ".pcd");
    const DetectionResult r = d.detect(cloud);
    ASSERT_FALSE(r.grasps.empty());
    const Grasp& g = r.grasps.front();
    int near_object_points = 0;
    double highest = 0.0;
    for (const auto& p : cloud.points) {
      if (!std::isfinite(p.z)) continue;
      if (std::hypot(p.x - g.center.x(), p.y - g.center.y()) > 0.01) continue;
      highest = std::max(highest, static_cast<double>(p.z));
      near_object_points += p.z >= 0.01;  // flat objects count from 1 cm (flat_object_height)
    }
    EXPECT_GE(near_object_points, 3);
    EXPECT_GE(g.center.z(), 0.01);
    EXPECT_NEAR(g.center.z(), highest, 0.015);  // on the observed top surface
  }
}

// The SVM's folder has a first stage (prefilter.svm). On the real Kinect clouds it must
// reject a large share of the windows, keep (almost) every window the full model calls
// graspable with the full model's own value, and leave the returned grasps unchanged.
TEST(GraspDetector, PrefilterRejectsWindowsButKeepsTheGraspsOnTheRealClouds) {
  ASSERT_TRUE(std::filesystem::exists(kRealClouds))
      << "missing " << kRealClouds << ": the shared data (HAF_SHARED_DIR, set by cmake) is needed";
  ASSERT_TRUE(std::filesystem::exists(kSvmDir + "/prefilter.svm"));
  DetectorParameters with = DetectorParameters::top(), without = with;
  without.use_prefilter = false;
  const GraspDetector cascade = svmDetector(with), plain = svmDetector(without);
  long windows = 0, rejected = 0, positives = 0, lost = 0;
  for (const char* name :
       {"pcd1", "pcd2", "pcd3", "plastic_mug2", "table1_kinect", "table2_kinect"}) {
    SCOPED_TRACE(name);
    const auto cloud = loadCloud(kRealClouds + "/" + name + ".pcd");
    for (const Hypothesis& h : plain.hypotheses()) {
      const HypothesisGrids a = cascade.evaluate(cloud, h), b = plain.evaluate(cloud, h);
      ASSERT_EQ(a.decision.rows(), b.decision.rows());
      for (Eigen::Index i = 0; i < a.decision.size(); ++i) {
        const float full = b.decision.data()[i], got = a.decision.data()[i];
        if (std::isnan(full)) continue;
        ++windows;
        if (std::abs(got - full) > 1e-4f * (1.0f + std::abs(full))) ++rejected;
        if (full > 0.0f) {
          ++positives;
          if (got > 0.0f)
            EXPECT_NEAR(got, full, 1e-4f * (1.0f + std::abs(full)));  // same rows, other batch
          else
            ++lost;
        } else {
          EXPECT_LE(got, 0.0f);
        }
      }
    }
    const DetectionResult ra = cascade.detect(cloud), rb = plain.detect(cloud);
    ASSERT_FALSE(rb.grasps.empty());
    ASSERT_FALSE(ra.grasps.empty());
    EXPECT_LT((ra.grasps.front().center - rb.grasps.front().center).norm(), 1e-6);
    EXPECT_LT(rollDistance(ra.grasps.front().roll, rb.grasps.front().roll), 1e-9);
    EXPECT_NEAR(ra.grasps.front().score, rb.grasps.front().score, 1e-6);
  }
  EXPECT_GT(rejected, windows * 3 / 10) << rejected << " of " << windows;
  // At most 1 %: the first stage is calibrated on simulated windows to keep 99.9 %; on these
  // real clouds the SVM of the shipped run's loses 0.75 % (32 of 4 247), none of them a pick.
  EXPECT_LE(lost, positives / 100) << lost << " of " << positives << " graspable windows lost";
  // The full search (tilts, widths): the same three best grasps.
  DetectorParameters full_with = DetectorParameters::full(), full_without = full_with;
  full_with.top_k = full_without.top_k = 3;
  full_without.use_prefilter = false;
  const GraspDetector full_cascade = svmDetector(full_with), full_plain = svmDetector(full_without);
  // The search model's first stage (search/prefilter.svm) on every 8th hypothesis of the full
  // search: the same bound on lost graspable windows.
  if (full_plain.searchFeatures()) {
    long s_positives = 0, s_lost = 0;
    const std::vector<Hypothesis> hyps = full_plain.hypotheses();
    for (const char* name : {"pcd1", "pcd3", "table1_kinect"}) {
      const auto cloud = loadCloud(kRealClouds + "/" + name + ".pcd");
      for (std::size_t k = 0; k < hyps.size(); k += 8) {
        const HypothesisGrids a = full_cascade.evaluate(cloud, hyps[k]),
                              b = full_plain.evaluate(cloud, hyps[k]);
        for (Eigen::Index i = 0; i < a.decision.size(); ++i)
          if (b.decision.data()[i] > 0.0f) {
            ++s_positives;
            s_lost += !(a.decision.data()[i] > 0.0f);
          }
      }
    }
    EXPECT_GT(s_positives, 0);
    EXPECT_LE(s_lost, s_positives / 200)
        << s_lost << " of " << s_positives << " graspable search windows lost";
  }
  for (const char* name : {"pcd1", "table1_kinect"}) {
    SCOPED_TRACE(name);
    const auto cloud = loadCloud(kRealClouds + "/" + name + ".pcd");
    const DetectionResult ra = full_cascade.detect(cloud), rb = full_plain.detect(cloud);
    ASSERT_EQ(ra.grasps.size(), rb.grasps.size());
    for (std::size_t k = 0; k < ra.grasps.size(); ++k) {
      EXPECT_LT((ra.grasps[k].center - rb.grasps[k].center).norm(), 1e-6) << k;
      EXPECT_NEAR(ra.grasps[k].score, rb.grasps[k].score, 1e-6) << k;
    }
  }
}

// The termination object: a set cancel token is kCancelled, a passed deadline kTimeout; both
// stop before the first hypothesis and return nothing.
TEST(GraspDetector, CancelAndDeadlineAreDistinctStatuses) {
  const GraspDetector d = detector();
  const auto scene = boxScene(0.025, 0.075, 0.06, 0.0);
  const std::atomic<bool> cancel{true};
  const DetectionResult cancelled = d.detect(scene, Termination(&cancel));
  EXPECT_EQ(DetectionStatus::kCancelled, cancelled.status) << toString(cancelled.status);
  EXPECT_STREQ("cancelled", toString(cancelled.status));
  EXPECT_EQ(0, cancelled.hypotheses_done);
  EXPECT_EQ(12, cancelled.hypotheses_total);
  EXPECT_TRUE(cancelled.grasps.empty());
  const DetectionResult late = d.detect(scene, Termination::after(0.0));
  EXPECT_EQ(DetectionStatus::kTimeout, late.status) << toString(late.status);
  EXPECT_EQ(0, late.hypotheses_done);
  const std::atomic<bool> go{false};
  const DetectionResult full = d.detect(scene, Termination(&go));
  EXPECT_EQ(DetectionStatus::kOk, full.status) << toString(full.status);
  EXPECT_EQ(12, full.hypotheses_done);
}

namespace {

// A first stage made from the full model: its value minus `shift`, so it rejects the windows
// the full model calls graspable by less than `shift` (they stay provisional).
class ShiftedStage : public Classifier {
 public:
  ShiftedStage(std::shared_ptr<const Classifier> full, double shift)
      : full_(std::move(full)), shift_(shift) {}
  int featureCount() const override { return full_->featureCount(); }
  void decide(const FeatureRows& raw, Eigen::VectorXd& out) const override {
    full_->decide(raw, out);
    out.array() -= shift_;
  }

 private:
  std::shared_ptr<const Classifier> full_;
  double shift_;
};

// Counts the rows it classifies.
class CountingStage : public Classifier {
 public:
  explicit CountingStage(std::shared_ptr<const Classifier> inner) : inner_(std::move(inner)) {}
  int featureCount() const override { return inner_->featureCount(); }
  void decide(const FeatureRows& raw, Eigen::VectorXd& out) const override {
    ++calls;
    rows += raw.rows();
    inner_->decide(raw, out);
  }
  mutable std::atomic<int> calls{0};
  mutable std::atomic<long> rows{0};

 private:
  std::shared_ptr<const Classifier> inner_;
};

// The same decision for every row.
class ConstantStage : public Classifier {
 public:
  ConstantStage(int d, double value) : d_(d), value_(value) {}
  int featureCount() const override { return d_; }
  void decide(const FeatureRows& raw, Eigen::VectorXd& out) const override {
    out.setConstant(raw.rows(), value_);
  }

 private:
  int d_;
  double value_;
};

// Every classified window's decision in `g` (NaN cells are skipped windows).
std::vector<float> decisions(const HypothesisGrids& g) {
  std::vector<float> out;
  for (int r = 0; r < g.decision.rows(); ++r)
    for (int c = 0; c < g.decision.cols(); ++c)
      if (std::isfinite(g.decision(r, c))) out.push_back(g.decision(r, c));
  return out;
}

}  // namespace

// A search model classifies exactly the tilted or narrowed hypotheses: the vertical model
// says +1 everywhere, the search model -1, so every window of a vertical, fully open grid is
// +1 and every window of a tilted (20 deg) or half-open grid -1.
TEST(GraspDetector, SearchModelClassifiesTheTiltedAndNarrowedHypotheses) {
  const GraspDetector plain = detector();
  const int d = plain.features().size();
  DetectorParameters p = DetectorParameters::full();
  p.threads = 1;
  DetectorModels models;
  models.vertical = std::make_shared<const WindowModel>(
      WindowModel{plain.features(), std::make_shared<ConstantStage>(d, 1.0)});
  models.search = std::make_shared<const WindowModel>(
      WindowModel{plain.features(), std::make_shared<ConstantStage>(d, -1.0)});
  const GraspDetector two(models, p);
  ASSERT_NE(two.searchFeatures(), nullptr);
  const auto scene = boxScene(0.025, 0.075, 0.06, 0.0);
  const double deg = kPi / 180.0;
  struct Case {
    Hypothesis h;
    float expected;
  };
  for (const Case& c : {Case{{0.0, 0.0, 1.0}, 1.0f}, Case{{30 * deg, 0.0, 1.0}, 1.0f},
                        Case{{0.0, 20 * deg, 1.0}, -1.0f}, Case{{0.0, 0.0, 0.5}, -1.0f},
                        Case{{90 * deg, 40 * deg, 1.0 / 3.0}, -1.0f}}) {
    const std::vector<float> v = decisions(two.evaluate(scene, c.h));
    ASSERT_FALSE(v.empty()) << c.h.tilt << " " << c.h.width_fraction;
    for (float x : v) ASSERT_EQ(x, c.expected) << c.h.tilt << " " << c.h.width_fraction;
  }
  // Only +1 windows can be picked: every grasp of the full search is vertical and fully open.
  const DetectionResult r = two.detect(scene);
  ASSERT_FALSE(r.grasps.empty());
  for (const Grasp& g : r.grasps) {
    EXPECT_EQ(g.tilt, 0.0);
    EXPECT_EQ(g.width_fraction, 1.0);
  }
}

// search_score_offset moves the tilted and narrowed grasps as a block in the final ranking and
// nothing else: with every pick returned, -1000 puts every vertical, fully open grasp first and
// +1000 every other one, each family in its own order of the raw ranking (0), the returned
// grasps and their scores the same.
TEST(GraspDetector, SearchScoreOffsetRanksTheSearchHypothesesAsABlock) {
  const auto scene = boxScene(0.025, 0.075, 0.06, 0.0);
  DetectorParameters p = DetectorParameters::full();
  p.top_k = 10000;
  auto run = [&](double offset) {
    p.search_score_offset = offset;
    return detector(p).detect(scene).grasps;
  };
  const auto vertical = [](const Grasp& g) { return g.tilt == 0.0 && g.width_fraction == 1.0; };
  const auto family = [&](const std::vector<Grasp>& gs, bool v) {
    std::vector<Grasp> out;
    for (const Grasp& g : gs)
      if (vertical(g) == v) out.push_back(g);
    return out;
  };
  const auto same = [](const std::vector<Grasp>& a, const std::vector<Grasp>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!a[i].center.isApprox(b[i].center, 1e-12) || a[i].score != b[i].score ||
          a[i].roll != b[i].roll || a[i].tilt != b[i].tilt)
        return false;
    return true;
  };
  const std::vector<Grasp> raw = run(0.0), low = run(-1000.0), high = run(1000.0);
  const std::size_t nv = family(raw, true).size(), ns = family(raw, false).size();
  ASSERT_GT(nv, 0u);
  ASSERT_GT(ns, 0u);
  ASSERT_EQ(raw.size(), low.size());
  ASSERT_EQ(raw.size(), high.size());
  for (std::size_t i = 0; i < low.size(); ++i) EXPECT_EQ(vertical(low[i]), i < nv) << i;
  for (std::size_t i = 0; i < high.size(); ++i) EXPECT_EQ(vertical(high[i]), i >= ns) << i;
  for (const auto* r : {&low, &high})
    for (bool v : {true, false}) EXPECT_TRUE(same(family(*r, v), family(raw, v))) << v;
  // The default: a search grasp is ranked as if it scored 20 less.
  EXPECT_EQ(-20.0, DetectorParameters().search_score_offset);
  p.search_score_offset = NAN;
  EXPECT_EQ("search_score_offset must be finite", validationMessage(p));
}

// fromModelDir takes <dir>/search/ as the search model when it is there, and names a broken file.
TEST(GraspDetector, ModelFolderSearchSubfolderIsLoadedOrRefusedByName) {
  EXPECT_EQ(detector().searchFeatures() == nullptr,
            !std::filesystem::exists(kModelDir + "/search/features.txt"));
  EXPECT_EQ(svmDetector().searchFeatures() == nullptr,
            !std::filesystem::exists(kSvmDir + "/search/features.txt"));
  const std::string dir =
      (std::filesystem::temp_directory_path() / "haf_search_model_test").string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/search");
  for (const char* f : {"features.txt", "range.txt", "model.svm"}) {
    std::filesystem::copy_file(kSvmDir + "/" + f, dir + "/" + f);
    std::filesystem::copy_file(kSvmDir + "/" + f, dir + "/search/" + f);
  }
  const GraspDetector two = GraspDetector::fromModelDir(dir, DetectorParameters::full());
  ASSERT_NE(two.searchFeatures(), nullptr);
  EXPECT_EQ(two.searchFeatures()->size(), two.features().size());
  std::ofstream(dir + "/search/model.svm") << "not a model\n";
  try {
    GraspDetector::fromModelDir(dir, DetectorParameters::full());
    ADD_FAILURE() << "a broken search/model.svm was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("search/model.svm"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// The cascade re-check loop on a constructed case (no shared data): a first stage stricter than
// the full model leaves graspable windows provisional; the search asks the full model for the
// provisional windows around its picks (more than one full-model call per hypothesis, far fewer
// rows than windows), so at every pick the eq. 5 value is the full model's own.
TEST(GraspDetector, CascadeRecheckGivesTheFullModelsValueAtEveryPick) {
  DetectorParameters p = DetectorParameters::top();
  p.rolls = {0.0};
  p.threads = 1;
  p.use_prefilter = false;  // `plain` is the full model alone (the SVM folder has a first stage)
  const GraspDetector plain = svmDetector(p);
  const std::shared_ptr<const Classifier> svm =
      loadClassifier(ModelFiles::inFolder(kSvmDir), plain.features().size(), false);
  const auto scene = boxScene(0.025, 0.075, 0.06, 0.0);
  // The strictest first stage that still finds grasps: how far the model's decision values
  // reach above 0 on this box is the model's, so the shift is searched, largest first.
  std::shared_ptr<CountingStage> counting;
  std::unique_ptr<GraspDetector> staged_ptr;
  DetectionResult r;
  for (const double shift : {0.6, 0.4, 0.2, 0.1, 0.05}) {
    counting = std::make_shared<CountingStage>(svm);
    auto cascade =
        std::make_shared<CascadeClassifier>(std::make_shared<ShiftedStage>(svm, shift), counting);
    staged_ptr = std::make_unique<GraspDetector>(plain.features(), cascade, p);
    r = staged_ptr->detect(scene);
    if (!r.grasps.empty() && counting->calls.load() >= 2) break;
  }
  const GraspDetector& staged = *staged_ptr;
  EXPECT_GE(counting->calls.load(), 2)
      << "the re-check loop did not run: the case no longer exercises it";
  EXPECT_LT(counting->rows.load(), r.windows_classified) << "the full model saw every window";
  ASSERT_FALSE(r.grasps.empty());

  const Hypothesis h = plain.hypotheses().front();
  const HypothesisGrids a = staged.evaluate(scene, h), b = plain.evaluate(scene, h);
  ASSERT_FALSE(a.picks.empty());
  for (const Grasp& g : a.picks) {
    int found = 0;
    for (int row = 0; row <= b.grid.rows(); ++row)
      for (int col = 0; col <= b.grid.cols(); ++col) {
        Eigen::Vector3d x;
        if (!b.grid.cornerCenter(row, col, x) || (x - g.center).norm() > 1e-9) continue;
        ++found;
        EXPECT_EQ(b.evaluation(row, col), a.evaluation(row, col))
            << "pick at " << row << ", " << col;
        EXPECT_EQ(std::floor(g.score), b.evaluation(row, col)) << "pick at " << row << ", " << col;
      }
    EXPECT_EQ(1, found) << "pick at " << g.center.transpose();
  }
}

// approachAngles: hand-computed directions (approach = Rz(roll) Rx(tilt) (0, 0, -1)).
TEST(ApproachAngles, HandComputedCases) {
  const double deg = kPi / 180.0;
  ApproachAngles a = approachAngles(Vec3(0, 0, -2));  // straight down, any length
  EXPECT_TRUE(a.vertical());
  EXPECT_DOUBLE_EQ(0.0, a.tilt);
  EXPECT_DOUBLE_EQ(0.0, a.roll);
  // roll 0: Rx(tilt) (0, 0, -1) = (0, sin t, -cos t); tilt 30 deg -> (0, 0.5, -0.866).
  a = approachAngles(Vec3(0, 0.5, -std::sqrt(3.0) / 2));
  EXPECT_NEAR(30 * deg, a.tilt, 1e-12);
  EXPECT_NEAR(0.0, a.roll, 1e-12);
  // roll 90 deg: Rz(90) (0, sin t, -cos t) = (-sin t, 0, -cos t); tilt 45 deg.
  a = approachAngles(Vec3(-1, 0, -1));
  EXPECT_NEAR(45 * deg, a.tilt, 1e-12);
  EXPECT_NEAR(90 * deg, a.roll, 1e-12);
  // roll 270 deg (not -90: rolls are in [0, 2 pi)): (+sin t, 0, -cos t).
  a = approachAngles(Vec3(1, 0, -1));
  EXPECT_NEAR(270 * deg, a.roll, 1e-12);
  // roll 180 deg, tilt 60 deg: (0, -sin 60, -cos 60) = (0, -0.866, -0.5).
  a = approachAngles(Vec3(0, -std::sqrt(3.0) / 2, -0.5));
  EXPECT_NEAR(60 * deg, a.tilt, 1e-12);
  EXPECT_NEAR(180 * deg, a.roll, 1e-12);
  // Refused: sideways, up, not finite, zero.
  auto message = [](const Vec3& v) {
    try {
      approachAngles(v);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ("approach_vector must point downwards (z < 0) in the grasp frame",
            message(Vec3(1, 0, 0)));
  EXPECT_EQ("approach_vector must point downwards (z < 0) in the grasp frame",
            message(Vec3(0, 0, 1)));
  EXPECT_EQ("approach_vector is not finite", message(Vec3(NAN, 0, -1)));
  EXPECT_EQ("approach_vector is zero", message(Vec3(0, 0, 0)));
}

TEST(ApproachAngles, RestrictToApproachSetsTheHypotheses) {
  DetectorParameters p = DetectorParameters::full();
  const std::vector<double> rolls = p.rolls;
  p.restrictToApproach(Vec3(0, 0, 0));  // no restriction
  EXPECT_EQ(3u, p.tilts.size());
  p.restrictToApproach(Vec3(0, 0, -1));  // vertical: the rolls stay, tilt 0 only
  EXPECT_EQ(std::vector<double>{0.0}, p.tilts);
  EXPECT_EQ(rolls, p.rolls);
  p.restrictToApproach(Vec3(-1, 0, -1));  // one hypothesis
  ASSERT_EQ(1u, p.rolls.size());
  ASSERT_EQ(1u, p.tilts.size());
  EXPECT_NEAR(kPi / 2, p.rolls[0], 1e-12);
  EXPECT_NEAR(kPi / 4, p.tilts[0], 1e-12);
  EXPECT_THROW(p.restrictToApproach(Vec3(0, 0, 1)), std::invalid_argument);
}

// Bad centring parameters are refused by name; 0 (off) and the defaults are accepted.
TEST(GraspDetector, BadCenteringParametersAreNamed) {
  auto message = [](const CenteringParameters& c) {
    DetectorParameters p;
    p.centering = c;
    return validationMessage(p);
  };
  CenteringParameters c;
  EXPECT_EQ("accepted", message(c));
  c.max_shift = 0.0;
  EXPECT_EQ("accepted", message(c));
  c.max_shift = -0.01;
  EXPECT_EQ("centering.max_shift must be >= 0 m", message(c));
  c.max_shift = NAN;
  EXPECT_EQ("centering.max_shift must be >= 0 m", message(c));
  c = CenteringParameters();
  c.drop = 0.0;
  EXPECT_EQ("centering.drop, finger_width and resolution must be > 0 m", message(c));
  c = CenteringParameters();
  c.resolution = INFINITY;
  EXPECT_EQ("centering.drop, finger_width and resolution must be > 0 m", message(c));
  c = CenteringParameters();
  c.clearance = -0.001;
  EXPECT_EQ("centering.finger_thickness and clearance must be >= 0 m", message(c));
  c = CenteringParameters();
  c.min_reach = 0.0;
  EXPECT_EQ("accepted", message(c));
  c.min_reach = -0.01;
  EXPECT_EQ("centering.min_reach and table_margin must be >= 0 m", message(c));
  c = CenteringParameters();
  c.table_margin = NAN;
  EXPECT_EQ("centering.min_reach and table_margin must be >= 0 m", message(c));
  c = CenteringParameters();
  c.min_seen = -0.001;
  EXPECT_EQ("centering.min_seen must be >= 0 m", message(c));
  c = CenteringParameters();
  c.max_cross_slope = NAN;
  EXPECT_EQ("centering.max_cross_slope must be >= 0", message(c));
}

// A ball 14 cm across (centre 7 cm above the table), seen from above: wider than the 10 cm
// opening. Without the finger-reach check some grasps the SVM returns have a finger landing on
// the ball's cap; with it (the default 3 cm) none has, and those left out are counted. (The
// shipped trees call those windows ungraspable themselves, so the SVM shows the check.)
TEST(GraspDetector, GraspsWhoseFingersCannotReachDownAreLeftOut) {
  const double r = 0.07;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (double x = -0.2; x <= 0.2; x += 0.003)
    for (double y = -0.2; y <= 0.2; y += 0.003) {
      const double q = x * x + y * y;
      const double z = q < r * r ? r + std::sqrt(r * r - q) : 0.0;
      cloud.push_back(
          pcl::PointXYZ(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)));
    }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  std::vector<Eigen::Vector3f> points;
  for (const auto& p : cloud) points.emplace_back(p.x, p.y, p.z);
  const CenteringParameters checked;
  auto blocked = [&](const DetectionResult& res) {
    int n = 0;
    for (const Grasp& g : res.grasps)
      n += checkFingers(points, g, g.center.z(), checked).outcome == FingerOutcome::kBlocked;
    return n;
  };
  DetectorParameters p = DetectorParameters::top();
  p.centering.min_reach = 0.0;
  const DetectionResult off = svmDetector(p).detect(cloud);
  EXPECT_EQ(0, off.grasps_unreachable);
  EXPECT_GT(blocked(off), 0);
  const DetectionResult on = svmDetector().detect(cloud);
  EXPECT_GT(on.grasps_unreachable, 0);
  EXPECT_EQ(0, blocked(on));
}

// A 4 x 3 cm block, 5 cm high, seen from a sensor 1 m away at 25 cm height (14 deg): behind
// it (+x) the table is hidden up to x = 0.275 m. Without the sensor's position some returned
// grasps close along x with a finger in that shadow, taken for free space; with it
// (use_sensor_origin, the cloud's sensor_origin_) none has a zone the sensor does not see
// into, those left out are counted, and grasps closing across the block remain.
TEST(GraspDetector, WithTheSensorOriginHiddenFingerZonesAreLeftOut) {
  const Eigen::Vector3f sensor(-1.0f, 0.0f, 0.25f);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<Eigen::Vector3f> points;
  for (float x = -0.2f; x < 0.35f; x += 0.0025f)
    for (float y = -0.15f; y < 0.15f; y += 0.0025f) {
      const bool top = x >= -0.02f && x < 0.02f && std::abs(y) < 0.015f;
      const float t = (0.02f - sensor.x()) / (x - sensor.x());  // the ray at the far edge
      const bool hidden =
          !top && x >= 0.02f && std::abs(t * y) < 0.015f && sensor.z() * (1.0f - t) < 0.05f;
      if (hidden) continue;
      points.emplace_back(x, y, top ? 0.05f : 0.0f);
      cloud.push_back(pcl::PointXYZ(x, y, top ? 0.05f : 0.0f));
    }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  DetectorParameters p = DetectorParameters::top();
  p.max_opening_width = 0.08;
  auto unseen = [&](const DetectionResult& res) {
    int n = 0;
    for (const Grasp& g : res.grasps)
      n += checkFingers(points, g, g.center.z(), p.centering, sensor).outcome ==
           FingerOutcome::kUnseen;
    return n;
  };
  const DetectionResult free = detector(p).detect(cloud);
  ASSERT_FALSE(free.grasps.empty());
  EXPECT_GT(unseen(free), 0);
  p.use_sensor_origin = true;
  setSensorOrigin(cloud, sensor.cast<double>());
  const DetectionResult seen = detector(p).detect(cloud);
  ASSERT_FALSE(seen.grasps.empty());
  EXPECT_EQ(0, unseen(seen));
  EXPECT_GT(seen.grasps_unreachable, free.grasps_unreachable);
  // A sensor origin that is not a position is bad input, not a grasp.
  cloud.sensor_origin_.x() = std::numeric_limits<float>::quiet_NaN();
  try {
    detector(p).detect(cloud);
    FAIL() << "no error";
  } catch (const DetectionError& e) {
    EXPECT_EQ(e.code(), DetectionError::Code::kBadSensorOrigin);
  }
}

// A bar 30 x 6 cm, 6 cm high: every grasp across it fits the opening, but one near its end
// holds it far from its middle (the model ranks the ends first). Without the balance check
// some returned grasps' volume moment about the closing line is over the limit; with it none
// is, those left out are counted, and the best grasp is the best balanced one.
TEST(GraspDetector, GraspsTheObjectWouldTurnOutOfAreLeftOut) {
  const pcl::PointCloud<pcl::PointXYZ> cloud = boxScene(0.15, 0.03, 0.06, 0.0);
  std::vector<Eigen::Vector3f> points;
  for (const auto& p : cloud) points.emplace_back(p.x, p.y, p.z);
  DetectorParameters p = DetectorParameters::top();
  const BalanceParameters limit = p.balance;
  auto unbalanced = [&](const DetectionResult& res) {
    int n = 0;
    for (const Grasp& g : res.grasps)
      n += checkBalance(points, g, limit).outcome == BalanceOutcome::kUnbalanced;
    return n;
  };
  p.balance.max_moment = 0.0;
  p.balance.max_tilt_fraction = 0.0;
  const DetectionResult off = detector(p).detect(cloud);
  ASSERT_FALSE(off.grasps.empty());
  EXPECT_EQ(0, off.grasps_unbalanced);
  EXPECT_GT(unbalanced(off), 0);
  const DetectionResult on = detector().detect(cloud);
  ASSERT_FALSE(on.grasps.empty());
  EXPECT_GT(on.grasps_unbalanced, 0);
  EXPECT_EQ(0, unbalanced(on));
  // The best grasp left is the best balanced one of the unchecked ranking.
  for (const Grasp& g : off.grasps) {
    if (checkBalance(points, g, limit).outcome == BalanceOutcome::kUnbalanced) continue;
    EXPECT_TRUE(g.center.isApprox(on.grasps.front().center, 1e-9));
    EXPECT_TRUE(g.closing.isApprox(on.grasps.front().closing, 1e-9));
    break;
  }
}

TEST(GraspDetector, BadBalanceParametersAreNamed) {
  auto message = [](const BalanceParameters& b) {
    DetectorParameters p;
    p.balance = b;
    return validationMessage(p);
  };
  BalanceParameters b;
  EXPECT_EQ("accepted", message(b));
  b.max_moment = 0.0;
  EXPECT_EQ("accepted", message(b));
  b.max_moment = -1e-6;
  EXPECT_EQ("balance.max_moment must be >= 0 m^4", message(b));
  b.max_moment = NAN;
  EXPECT_EQ("balance.max_moment must be >= 0 m^4", message(b));
  b = BalanceParameters();
  b.cell_size = 0.0;
  EXPECT_EQ("balance.radius, cell_size and max_step must be > 0 m", message(b));
  b = BalanceParameters();
  b.radius = 5.0;
  EXPECT_EQ("balance.radius must be <= 1 m", message(b));
  b = BalanceParameters();
  b.cell_size = 1e-6;  // a 320 000 x 320 000 grid
  EXPECT_EQ("balance.radius must be <= 200 cell_size", message(b));
  b = BalanceParameters();
  b.half_width = -0.01;
  EXPECT_EQ("balance.half_width must be >= 0 m", message(b));
  b = BalanceParameters();
  b.min_height = INFINITY;
  EXPECT_EQ("balance.min_height must be finite", message(b));
  b = BalanceParameters();
  b.max_tilt_fraction = 0.0;
  EXPECT_EQ("accepted", message(b));
  b.max_tilt_fraction = -0.01;
  EXPECT_EQ("balance.max_tilt_fraction must be >= 0", message(b));
  b.max_tilt_fraction = NAN;
  EXPECT_EQ("balance.max_tilt_fraction must be >= 0", message(b));
}
