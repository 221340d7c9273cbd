// Grasp centring along the closing axis. A HAF pick is the centre of a classified 14 x 14 cm
// window, found on a 1 cm grid: the object under it is rarely centred between the fingers. A
// finger that lands on the object's top stops the approach high on it, and a finger that
// touches first pushes the object; both make grasps slip (the benchmark's largest failure).
// centerGrasp() moves the grasp, within a bound, to the middle of the object's extent along
// the closing axis, measured on the points between the fingers.
#pragma once

#include "haf_grasp/core/types.hpp"

#include <Eigen/Core>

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

}  // namespace haf_grasp
