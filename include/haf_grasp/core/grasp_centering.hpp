// Grasp centring along the closing axis. A HAF pick is the centre of a classified 14 x 14 cm
// window, found on a 1 cm grid: the object under it is rarely centred between the fingers. A
// finger that lands on the object's top stops the approach high on it, and a finger that
// touches first pushes the object; both make grasps slip (the benchmark's largest failure).
// centerGrasp() moves the grasp, within a bound, to the middle of the object's extent along
// the closing axis, measured on the points between the fingers.
#pragma once

#include "haf_grasp/core/types.hpp"

#include <Eigen/Core>

#include <limits>
#include <optional>
#include <vector>

namespace haf_grasp {

struct CenteringParameters {
  double max_shift = 0.02;  ///< [m] along the closing axis; 0 = off
  /// [m] points this far below the grasp centre are not its object (its top face): measured
  /// on the training objects, 5 mm beats 1, 1.5, 2 and 3 cm (README)
  double drop = 0.005;
  double finger_width = 0.02;  ///< [m] band of points, across the closing axis, that is looked at
  double finger_thickness = 0.01;  ///< [m] the shifted fingers' outer faces must be clear
  double resolution = 0.005;       ///< [m] bins along the closing axis; a gap of one is bridged
  double clearance = 0.002;        ///< [m] the object must fit the opening with this per finger
  /// [m] a grasp whose open fingers cannot reach this far below its centre, or to the table if
  /// that is nearer, is not returned (checkFingers()); 0 = off
  double min_reach = 0.03;
  /// [m] reaching the table means reaching this close to it (the sensor's noise)
  double table_margin = 0.005;
  /// [m] with a sensor position, each finger zone must be seen this far below the centre (or
  /// to the required depth, if nearer): an empty zone the sensor cannot see into is hidden,
  /// not free. Half of min_reach: requiring all of it also drops rim grasps whose inner
  /// finger goes into a cup behind its near wall (README, "Seen finger zones")
  double min_seen = 0.015;
  /// rise over run: the grasped surface must not slope across the closing line steeper than
  /// this (45 deg; a ball's flank, where the fingers squeeze it out sideways): measured
  /// between the highest points of the band's two halves near the centre (checkFingers());
  /// 0 = off
  double max_cross_slope = 1.0;
};

enum class CenteringOutcome {
  kShifted,        ///< moved (by up to max_shift)
  kCentred,        ///< already in the middle (|shift| < resolution / 2)
  kOff,            ///< max_shift = 0
  kNoObject,       ///< no raised point at the grasp centre
  kTooWide,        ///< the object does not fit between the fingers, or reaches past them
  kFingerBlocked,  ///< a shifted finger would land on something else
};
const char* toString(CenteringOutcome o);

struct CenteringResult {
  CenteringOutcome outcome = CenteringOutcome::kOff;
  double shift = 0.0;  ///< [m] along grasp.closing (0 unless kShifted)
};

/// Centres @p grasp (table frame, like @p points; approach, closing and opening_width set) on
/// the object between its fingers: the points within finger_width / 2 of the closing line, at
/// most drop below the centre, binned along the closing axis; the run of bins through the
/// centre (gaps of one bin bridged) is the object. If it is bounded within the reach (half
/// the opening + max_shift) on both sides, fits the opening with the clearance, and the
/// shifted fingers' zones (inner face to outer face) hold no other raised point, the centre
/// moves to the run's middle (clamped to max_shift) at the same height, and finger_points
/// follow. Otherwise the grasp is left as it is.
CenteringResult centerGrasp(const std::vector<Eigen::Vector3f>& points, Grasp& grasp,
                            const CenteringParameters& params);

enum class FingerOutcome {
  kClear,    ///< the fingers reach down far enough
  kOff,      ///< min_reach = 0
  kBlocked,  ///< a finger lands on something before it reaches the required depth
  kUnseen,   ///< nothing is in the way, but the sensor does not see that deep into a zone
  kSteep,    ///< the grasped surface slopes across the closing line (max_cross_slope)
};
const char* toString(FingerOutcome o);

struct FingerCheck {
  FingerOutcome outcome = FingerOutcome::kOff;
  double required = 0.0;  ///< [m] min(min_reach, height - table_margin), >= 0
  double reach = 0.0;     ///< [m] how far below the centre the open fingers get (+inf: free)
  /// [m] how far below the centre the sensor sees into both zones: the deepest any line of
  /// sight (sensor to a point) is inside a zone, the smaller of the two zones' (+inf: no
  /// sensor given; looked at only for a clear grasp, and only until min_seen is seen)
  double seen = std::numeric_limits<double>::infinity();
  /// rise over run of the grasped surface across the closing line, >= 0 (0: not measured)
  double cross_slope = 0.0;
};

/// Whether @p grasp's open fingers can go far enough down, @p height [m] being its centre's
/// height above the table: to min_reach below the centre, or to table_margin above the table
/// if that is nearer: the fingers' zones (the band of finger_width across the closing line,
/// from each open finger's inner face to its outer one) must hold no point above that depth.
/// An object wider than the opening (a ball's cap between the fingers) or a neighbour as high
/// as the grasped top fails it: the fingers would stop high and pinch the top, which slips.
/// The grasped surface must not slope across the closing line steeper than max_cross_slope
/// (the highest points of the band's two halves within finger_width / 2 of the centre, above
/// the table, taken finger_width / 2 apart): kSteep otherwise.
/// With the @p sensor position (same frame) an empty zone is not taken for free space: each
/// zone must be seen, down to min(min_seen, required), by a line of sight from the sensor to
/// a point (passing through it or ending in it), or the check is kUnseen. The far side of an
/// object wider than the opening (a ball) is hidden by the object; the zone behind a low
/// neighbour is seen over it, the zone behind a high one is not.
FingerCheck checkFingers(const std::vector<Eigen::Vector3f>& points, const Grasp& grasp,
                         double height, const CenteringParameters& params,
                         const std::optional<Eigen::Vector3f>& sensor = std::nullopt);

struct GraspFit {
  CenteringResult centering;
  FingerCheck fingers;
};

/// centerGrasp() then checkFingers() on the centred grasp, from one pass over @p points (the
/// detector's per-grasp cost): the same outcomes, up to where the 5 mm bins fall.
GraspFit centerAndCheck(const std::vector<Eigen::Vector3f>& points, Grasp& grasp, double height,
                        const CenteringParameters& params,
                        const std::optional<Eigen::Vector3f>& sensor = std::nullopt);

}  // namespace haf_grasp
