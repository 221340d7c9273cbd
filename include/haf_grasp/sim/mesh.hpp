// Triangle meshes: STL (binary and ASCII) and Wavefront OBJ loading, validation, connected
// components and convex hulls. All coordinates are in metres.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace haf_grasp {
namespace sim {

/// An indexed triangle soup. Winding is not relied upon anywhere in the simulation.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;      ///< [m]
  std::vector<std::array<int, 3>> triangles;  ///< indices into vertices

  Eigen::Vector3d minCorner() const;  ///< [m] axis-aligned bounding box; requires vertices
  Eigen::Vector3d maxCorner() const;  ///< [m]
  /// Appends @p other, with its vertices translated by @p offset.
  void append(const TriangleMesh& other, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero());
};

/// Loads an STL (binary or ASCII, detected from the content) or OBJ (by extension) file.
/// Identical vertex positions are merged so that connectivity is explicit.
/// @throw SimError(kIo) if the file cannot be read,
///        SimError(kBadMesh) if it cannot be parsed or is degenerate (see validateMesh).
TriangleMesh loadMesh(const std::string& path);

/// @throw SimError(kBadMesh) naming @p what if the mesh has no triangles, a non-finite vertex,
///        an index out of range, or a bounding box thinner than 0.1 mm in some axis.
void validateMesh(const TriangleMesh& mesh, const std::string& what);

/// The vertex-connected component of each vertex (vertices joined through triangles), numbered
/// 0, 1, ... in order of each component's first vertex; a vertex no triangle uses is alone.
std::vector<int> vertexComponents(const TriangleMesh& mesh);

/// Splits the mesh into vertex-connected components; returns each component's vertex set
/// (vertices that no triangle uses are left out).
std::vector<std::vector<Eigen::Vector3d>> connectedComponents(const TriangleMesh& mesh);

/// Convex hull of @p points as a closed triangle mesh (incremental beneath-beyond algorithm).
/// Returns an empty mesh if the points span no volume (fewer than 4 non-coplanar points).
TriangleMesh convexHull(const std::vector<Eigen::Vector3d>& points);

/// [m^3] volume of a closed convex mesh (tetrahedra from its vertex centroid).
double convexVolume(const TriangleMesh& hull);

}  // namespace sim
}  // namespace haf_grasp
