// Grasp proposal methods measured by the benchmark: an abstract interface, the baselines
// (random, highest), and an external command (any detector that prints haf_detect JSON).
#pragma once

#include "haf_grasp/core/types.hpp"
#include "haf_grasp/sim/gripper.hpp"
#include "haf_grasp/sim/object.hpp"

#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <vector>

namespace haf_grasp {
namespace sim {

/// One rendered view handed to a method.
struct View {
  std::vector<Eigen::Vector3f> cloud;  ///< organised, camera frame, NaN = missing
  int width = 0, height = 0;
  Eigen::Isometry3d world_T_camera = Eigen::Isometry3d::Identity();
  int views = 1;             ///< camera images fused into cloud (> 1: no single sensor position)
  std::string pcd_path;      ///< the same cloud on disk (written only if a method needs files)
  std::string pose_path;     ///< camera pose file (cameraPoseJson)
  double search_half = 0.3;  ///< [m] grasps are searched in [-h, h]^2 of the table (world x, y)
};

struct Proposal {
  std::vector<Grasp> grasps;  ///< best first, WORLD frame
  std::string error;          ///< non-empty: the method failed on this view (recorded, round stops)
};

/// A grasp proposal method. propose() must be thread-safe: the benchmark calls it from
/// several threads at once, each with its own Rng.
class GraspMethod {
 public:
  virtual ~GraspMethod() = default;
  virtual std::string name() const = 0;
  virtual bool needsFiles() const { return false; }  ///< true: View::pcd_path/pose_path must exist
  virtual Proposal propose(const View& view, Rng& rng) const = 0;
};

/// World-frame points of the view above the table (z > min_height) inside the search square.
std::vector<Eigen::Vector3d> observedPoints(const View& view, double min_height = 0.01);

/// Baseline: a vertical top grasp at a random observed point, random roll, fully open.
class RandomTopGrasp : public GraspMethod {
 public:
  explicit RandomTopGrasp(double opening) : opening_(opening) {}
  std::string name() const override { return "random"; }
  Proposal propose(const View& view, Rng& rng) const override;

 private:
  double opening_;
};

/// Baseline: a vertical top grasp at the highest observed point, closing across the short
/// side of the points around it (principal axes in the table plane), fully open.
class HighestTopGrasp : public GraspMethod {
 public:
  explicit HighestTopGrasp(double opening) : opening_(opening) {}
  std::string name() const override { return "highest"; }
  Proposal propose(const View& view, Rng& rng) const override;

 private:
  double opening_;
};

/// Runs `COMMAND <pcd> <camera_pose.json>` through /bin/sh and parses haf_detect's JSON
/// ({"grasps": [{"center", "approach", "closing", "opening_width", ...}]}) from stdout.
/// Grasps are in the frame of the PCD (camera frame), as haf_detect reports them, unless
/// the JSON has "frame": "world" or "table"; they are transformed to the world frame.
/// A non-zero exit status with valid JSON on stdout is accepted (haf_detect exits non-zero
/// when it finds no grasp); without valid JSON it is a detector error, recorded per round.
/// A detector that takes only the cloud can be wrapped: cmd:"sh -c 'haf_detect \"$0\"
/// --fit-table'".
class CommandMethod : public GraspMethod {
 public:
  CommandMethod(std::string command, double default_opening)
      : command_(std::move(command)), opening_(default_opening) {}
  std::string name() const override { return "cmd:" + command_; }
  bool needsFiles() const override { return true; }
  Proposal propose(const View& view, Rng& rng) const override;

 private:
  std::string command_;
  double opening_;
};

/// Parses haf_detect JSON; grasps are transformed by @p world_T_frame unless the JSON says
/// its frame is the world/table frame. @throw SimError(kDetector) for malformed JSON.
std::vector<Grasp> parseDetectorJson(const std::string& text,
                                     const Eigen::Isometry3d& world_T_frame,
                                     double default_opening);

}  // namespace sim
}  // namespace haf_grasp
