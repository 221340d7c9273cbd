#include "haf_grasp/sim/object.hpp"
#include "haf_grasp/core/types.hpp"

#include "haf_grasp/sim/convex_parts.hpp"
#include "haf_grasp/sim/error.hpp"

#include <dirent.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

namespace haf_grasp {
namespace sim {

Eigen::Vector3d ObjectModel::halfExtents() const {
  return 0.5 * (render_mesh.maxCorner() - render_mesh.minCorner());
}

ObjectModel makeMeshModel(const std::string& name, const std::string& source, TriangleMesh mesh,
                          double mass) {
  validateMesh(mesh, source);
  if (!(mass > 0.0) || !std::isfinite(mass))
    throw SimError(SimErrorCode::kMissingMass, "object '" + name + "' has no positive mass");
  ObjectModel model;
  model.name = name;
  model.source = source;
  model.mass = mass;
  const Eigen::Vector3d centre = 0.5 * (mesh.minCorner() + mesh.maxCorner());
  for (auto& v : mesh.vertices) v -= centre;
  model.mesh_offset = -centre;
  // Each convex part is one MuJoCo mesh geom; a flat sheet or a stray edge has no volume, so
  // the physics could not give it mass or contacts.
  auto parts = convexParts(mesh);
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (parts[k].empty())
      throw SimError(SimErrorCode::kBadMesh,
                     "mesh '" + source + "' is degenerate: part " + std::to_string(k + 1) + " of " +
                         std::to_string(parts.size()) + " spans no volume (flat or a stray edge)");
    model.convex_parts.push_back(std::move(parts[k]));
  }
  model.render_mesh = std::move(mesh);
  return model;
}

ObjectModel loadMeshModel(const std::string& path, double mass) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  name = name.substr(0, name.find_last_of('.'));
  return makeMeshModel(name, "mesh:" + path, loadMesh(path), mass);
}

std::vector<ObjectModel> loadObjectFolder(const std::string& dir) {
  DIR* d = opendir(dir.c_str());
  if (!d) throw SimError(SimErrorCode::kIo, "cannot open object folder '" + dir + "'");
  std::vector<std::string> files;
  while (dirent* e = readdir(d)) {
    std::string f = e->d_name;
    const auto dot = f.find_last_of('.');
    if (dot == std::string::npos) continue;
    std::string ext = f.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext == "stl" || ext == "obj") files.push_back(f);
  }
  closedir(d);
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw SimError(SimErrorCode::kNoObjects, "no .stl or .obj mesh in '" + dir + "'");

  const std::string tsv = dir + "/masses.tsv";
  std::ifstream in(tsv);
  if (!in) throw SimError(SimErrorCode::kIo, "cannot read '" + tsv + "'");
  std::map<std::string, double> masses;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string name, mass_text;
    std::getline(ls, name, '\t');
    std::getline(ls, mass_text);
    if (line_no == 1 && name == "name") continue;  // header
    char* end = nullptr;
    const double mass = std::strtod(mass_text.c_str(), &end);
    if (mass_text.empty() || end == mass_text.c_str())
      throw SimError(SimErrorCode::kBadInput,
                     tsv + ":" + std::to_string(line_no) + ": bad mass '" + mass_text + "'");
    masses[name] = mass;
  }

  std::vector<ObjectModel> models;
  for (const auto& f : files) {
    const std::string name = f.substr(0, f.find_last_of('.'));
    const auto it = masses.find(name);
    if (it == masses.end() || !(it->second > 0.0))
      throw SimError(SimErrorCode::kMissingMass, "object '" + name + "' (" + dir + "/" + f +
                                                     ") has no positive mass in " + tsv);
    models.push_back(loadMeshModel(dir + "/" + f, it->second));
  }
  return models;
}

ObjectModel scaledModel(const ObjectModel& m, const Eigen::Vector3d& factors) {
  if (!(factors.allFinite() && factors.minCoeff() > 0.0))
    throw SimError(SimErrorCode::kBadInput, "scaledModel: scale factors must be finite and > 0");
  ObjectModel out = m;
  for (Eigen::Vector3d& v : out.render_mesh.vertices) v = v.cwiseProduct(factors);
  for (auto& part : out.convex_parts)
    for (Eigen::Vector3d& v : part) v = v.cwiseProduct(factors);
  out.mesh_offset = m.mesh_offset.cwiseProduct(factors);
  out.mass = m.mass * factors.prod();
  char prefix[96];
  std::snprintf(prefix, sizeof(prefix), "scaled:%.17g,%.17g,%.17g:", factors.x(), factors.y(),
                factors.z());
  out.source = prefix + m.source;
  return out;
}

ObjectModel modelFromSource(const std::string& source, const std::string& name, double mass) {
  if (source.rfind("scaled:", 0) == 0) {
    Eigen::Vector3d f;
    int used = 0;
    if (std::sscanf(source.c_str() + 7, "%lf,%lf,%lf:%n", &f.x(), &f.y(), &f.z(), &used) != 3 ||
        used == 0)
      throw SimError(SimErrorCode::kBadInput, "bad scaled source '" + source + "'");
    ObjectModel m = scaledModel(modelFromSource(source.substr(7 + used), name, mass), f);
    if (mass > 0.0) m.mass = mass;  // the scaled model's own mass, as stored
    return m;
  }
  if (source.rfind("mesh:", 0) == 0) {
    ObjectModel m = loadMeshModel(source.substr(5), mass);
    m.name = name;
    return m;
  }
  if (source.rfind("procedural:", 0) == 0) {
    const std::string rest = source.substr(11);
    const auto colon = rest.find(':');
    if (colon == std::string::npos)
      throw SimError(SimErrorCode::kBadInput, "bad procedural source '" + source + "'");
    const std::string seed = rest.substr(colon + 1);
    if (seed.empty() || seed.find_first_not_of("0123456789") != std::string::npos ||
        seed.size() > 19)
      throw SimError(SimErrorCode::kBadInput,
                     "bad procedural seed in '" + source + "' (a decimal integer)");
    ObjectModel m =
        makeProcedural(proceduralKindFromString(rest.substr(0, colon)), std::stoull(seed));
    m.name = name;
    if (mass > 0.0) m.mass = mass;
    return m;
  }
  throw SimError(SimErrorCode::kBadInput, "unknown object source '" + source + "'");
}

std::uint64_t Rng::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Rng::uniform(double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);
}

int Rng::uniformInt(int lo, int hi) {
  return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
}

double Rng::gaussian() {
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

}  // namespace sim
}  // namespace haf_grasp
