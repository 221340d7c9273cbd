// Object models for the simulation: a render mesh plus convex collision parts and a mass.
// Models come from a folder of meshes with masses.tsv, or are generated procedurally.
#pragma once

#include "haf_grasp/sim/mesh.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace haf_grasp {
namespace sim {

/// A rigid object. Its frame ("object frame") is the source mesh frame translated so that
/// the origin is the centre of the mesh bounding box.
struct ObjectModel {
  std::string name;    ///< e.g. "003_cracker_box" or "box_17"
  std::string source;  ///< "mesh:<path>" or "procedural:<kind>:<seed>"; reproduces the model
  double mass = 0.0;   ///< [kg]
  Eigen::Vector3d mesh_offset =
      Eigen::Vector3d::Zero();  ///< [m] source-mesh origin in the object frame
  TriangleMesh render_mesh;     ///< object frame; what the camera sees
  std::vector<std::vector<Eigen::Vector3d>>
      convex_parts;  ///< object frame; hull vertices per collision part

  Eigen::Vector3d halfExtents() const;  ///< [m] half size of the render-mesh bounding box
};

/// Builds a model from a mesh: recentres it, makes one convex collision part per
/// vertex-connected component (a convex-decomposition mesh therefore keeps its concavities).
/// @throw SimError(kBadMesh) naming @p source if some component spans no volume (flat or a stray
///        edge), SimError(kMissingMass) if the mass is not positive.
ObjectModel makeMeshModel(const std::string& name, const std::string& source, TriangleMesh mesh,
                          double mass);

/// Loads a mesh file as a model with the given mass. @throw SimError as loadMesh/makeMeshModel.
ObjectModel loadMeshModel(const std::string& path, double mass);

/// Loads every *.stl / *.obj in @p dir with its mass from @p dir/masses.tsv (header line
/// "name<TAB>mass_kg", name = file name without extension), sorted by name.
/// @throw SimError(kIo) if the folder or masses.tsv is unreadable, SimError(kMissingMass)
///        naming the object without a (positive) mass, SimError(kNoObjects) if no mesh is found,
///        SimError(kBadMesh) naming a bad mesh.
std::vector<ObjectModel> loadObjectFolder(const std::string& dir);

/// Procedural object families (random sizes, seeded).
enum class ProceduralKind { kBox, kCylinder, kSphere, kBowl, kMug, kTorus, kFlat, kConvexHull };

std::string toString(ProceduralKind kind);
/// @throw SimError(kBadInput) for an unknown name.
ProceduralKind proceduralKindFromString(const std::string& name);
const std::vector<ProceduralKind>& allProceduralKinds();

/// Generates one object of @p kind; the same (kind, seed) always gives the same model.
ObjectModel makeProcedural(ProceduralKind kind, std::uint64_t seed);

/// @p m stretched by @p factors (> 0) along the object frame's x, y and z: render mesh,
/// collision parts and mesh offset scaled, the mass by the volume factor (the product), the
/// source "scaled:<fx>,<fy>,<fz>:<m's source>" so that modelFromSource rebuilds it.
/// @throw SimError(kBadInput) if a factor is not finite and > 0.
ObjectModel scaledModel(const ObjectModel& m, const Eigen::Vector3d& factors);

/// Recreates a model from its ObjectModel::source string (mesh path, procedural spec, or a
/// scaledModel of one). @throw SimError as loadMeshModel, or kBadInput for an unknown source.
ObjectModel modelFromSource(const std::string& source, const std::string& name, double mass);

/// Small deterministic PRNG helpers (splitmix64 + xoshiro-like mixing), identical on every
/// platform, unlike std::uniform_real_distribution.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform(double lo = 0.0, double hi = 1.0);  ///< [lo, hi)
  int uniformInt(int lo, int hi);                    ///< [lo, hi]
  double gaussian();                                 ///< standard normal (Box-Muller)

 private:
  std::uint64_t state_;
};

}  // namespace sim
}  // namespace haf_grasp
