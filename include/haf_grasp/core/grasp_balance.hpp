// Grasp balance: whether the object a grasp holds would turn out of the fingers. A parallel
// gripper holds an object's weight against tipping about the closing line (the line through
// both pads) only by the pads' torsional friction, which is small; about any other axis the two
// pads' forces make a couple as wide as the object. A grasp far from the object's centre of
// mass along the fingers (a lying bottle taken by its neck, the corner of a heavy board) lets
// the object swing down between the pads: the judge's largest single-object failure after the
// centring and finger checks (README, "Grasp balance").
//
// No object model and no segmentation: the grasped object is estimated as the surface seen
// around the grasp centre, connected to it without a step, each height-grid cell a column down
// to the table (its volume, for a uniform density) at its distance from the closing line.
#pragma once

#include "haf_grasp/core/types.hpp"

#include <Eigen/Core>

#include <vector>

namespace haf_grasp {

struct BalanceParameters {
  /// [m^4] the largest |volume moment| about the closing line a grasp may hold; 0 = off (the
  /// whole check is off when max_tilt_fraction is 0 too).
  /// Times density and g it is the torque the pads must resist: 2.5e-5 m^4 is 0.25 N m for
  /// water's density (README, "Grasp balance": measured on the training objects)
  double max_moment = 2.5e-5;
  /// [m] the grasped surface is looked for this far from the centre (the lever's reach: a
  /// lying bottle, a board) ...
  double radius = 0.16;
  /// [m] ... and at most this far along the closing axis (0: the whole disc): what lies beyond
  /// the open fingers there is mostly a neighbour, and has no lever about the closing line
  double half_width = 0.06;
  double cell_size = 0.01;   ///< [m] edge of the grid the surface is measured on
  double max_step = 0.015;   ///< [m] neighbouring cells differing more are different surfaces
  double min_height = 0.01;  ///< [m] cells lower than this above the table are the table
  /// how far along the closing axis the grasped surface's centre (its columns' centroid, on
  /// the whole disc: no half_width) may lie from the grasp centre, as a fraction of the
  /// grasp's opening (opening_width: a narrowed grasp's own); 0 = off. At 0.5 the centroid is
  /// at a finger (4 cm for the 8 cm gripper open, 5 cm for the server's 10 cm): beyond
  /// it the object reaches around the finger (a plate or a bowl taken at its rim with the
  /// fingers closing radially, a bottle by a thin part of its head) and hangs from the thin
  /// wall the pads clamp: the pads' friction couple against tipping about the axis across the
  /// closing line is only as wide as that wall. A centroid, not a moment, since a thin wall's
  /// weight is unknown: the same cut holds for a light cup's rim within the fingers and refuses
  /// the plate's. Relative to the opening since the geometry is: an absolute 4 cm refused half
  /// the rim grasps a 10 cm hand holds (README, "Grasp balance")
  double max_tilt_fraction = 0.5;
};

enum class BalanceOutcome {
  kBalanced,    ///< |moment| <= max_moment and |tilt_lever| <= tilt_limit (those on)
  kOff,         ///< max_moment = 0 and max_tilt_fraction = 0
  kNoSurface,   ///< no cell near the centre is as high as the grasp (nothing to measure)
  kUnbalanced,  ///< the object would turn about the closing line
  kTipping,     ///< the object would tip about the axis across the closing line
};
const char* toString(BalanceOutcome o);

struct BalanceCheck {
  BalanceOutcome outcome = BalanceOutcome::kOff;
  double volume = 0.0;  ///< [m^3] of the connected surface's columns
  /// [m^4] signed: sum of column volume times (r x -z) . closing, r from the grasp centre to
  /// the column (gravity's torque about the closing line, per unit density and g)
  double moment = 0.0;
  /// [m] moment / volume: the estimated centre of mass's distance from the closing line
  double lever() const { return volume > 0.0 ? moment / volume : 0.0; }
  /// [m] signed: the centroid of the columns on the whole disc along the closing axis, from
  /// the grasp centre (0 unless the tilt check ran: max_tilt_fraction > 0 and balanced)
  double tilt_lever = 0.0;
  /// [m] max_tilt_fraction times the grasp's opening (0 unless the tilt check ran)
  double tilt_limit = 0.0;
};

/// Measures the surface @p grasp (table frame, like @p points) holds: a grid of cell_size
/// cells, each the highest point above min_height in it, those within radius of the grasp
/// centre and half_width of it along the closing axis (the region); from
/// the cells within one cell of the centre at most max_step below the centre's height, the
/// cells reached through neighbours (4-connected) differing by at most max_step. The moment is
/// sum(height * cell area * d), d the cell centre's signed horizontal distance from the closing
/// line (the lever of gravity about it: (r x -z) . closing). kUnbalanced if |moment| >
/// max_moment. A neighbour touching the object at its height is counted with it (a pile's
/// grasp is judged more strictly than the object alone); cells the sensor did not see are not.
/// Then, if max_tilt_fraction > 0, the same fill on the whole disc: a balanced grasp is kTipping
/// if its columns' centroid lies more than max_tilt_fraction times the grasp's opening_width
/// from the grasp centre along the closing axis.
/// Throws std::invalid_argument when the tilt check is on and the grasp has no opening width.
BalanceCheck checkBalance(const std::vector<Eigen::Vector3f>& points, const Grasp& grasp,
                          const BalanceParameters& params);

}  // namespace haf_grasp
