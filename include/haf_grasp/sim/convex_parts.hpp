// Collision parts of a mesh: the convex pieces MuJoCo collides. A convex decomposition stored as
// one mesh (the shared YCB meshes are V-HACD hulls that touch at vertices and edges) is split into
// its closed surfaces, and neighbouring pieces are merged while their union is nearly convex, so a
// cup stays hollow while a solid object stays one or a few pieces. All coordinates in metres.
#pragma once

#include "haf_grasp/sim/mesh.hpp"

#include <Eigen/Core>

#include <vector>

namespace haf_grasp {
namespace sim {

struct ConvexPartsParameters {
  /// A vertex-connected component is split only if its closed surfaces' hulls hold less than this
  /// fraction of the component's hull volume (a cup, a plate, a clamp); a solid one (a box, a
  /// ball, a can) stays its hull. 0 never splits (the judge before issue 14's hollow-object
  /// session).
  double max_fill = 0.6;
  /// Largest volume a merge of two neighbouring pieces may add (the hull of their union minus
  /// both pieces), as a fraction of their vertex-connected component's hull volume. 0 merges only
  /// pieces whose union is already convex; 1 merges each component into its hull.
  double max_added_volume = 0.02;
};

/// Splits the mesh into closed surfaces: triangles joined through edges that exactly two triangles
/// use (inside one closed surface every edge is such an edge; where two surfaces touch an edge is
/// used by four or more, and at a shared vertex not at all). Returns each surface's triangle
/// indices.
std::vector<std::vector<int>> closedShells(const TriangleMesh& mesh);

/// The mesh's collision parts (hull vertex sets). A hollow vertex-connected component (see
/// ConvexPartsParameters::max_fill) is split into its closed surfaces, and touching surfaces are
/// merged, cheapest first, while a merge adds at most max_added_volume. Any other component, or
/// one with a surface that spans no volume (an open sheet), is one part, its hull. A part that
/// spans no volume is an empty vector.
std::vector<std::vector<Eigen::Vector3d>> convexParts(const TriangleMesh& mesh,
                                                      const ConvexPartsParameters& params = {});

}  // namespace sim
}  // namespace haf_grasp
