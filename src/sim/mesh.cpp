#include "haf_grasp/sim/mesh.hpp"

#include "haf_grasp/sim/error.hpp"

#include <Eigen/Geometry>
#include <LinearMath/btConvexHullComputer.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <tuple>

namespace haf_grasp {
namespace sim {

namespace {

std::string lowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SimError(SimErrorCode::kIo, "cannot read mesh file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Merges bit-identical vertex positions (STL stores every triangle's corners separately).
class VertexWelder {
 public:
  explicit VertexWelder(TriangleMesh& mesh) : mesh_(mesh) {}
  int add(const Eigen::Vector3d& v) {
    const auto key = std::make_tuple(v.x(), v.y(), v.z());
    const auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    const int id = static_cast<int>(mesh_.vertices.size());
    mesh_.vertices.push_back(v);
    index_.emplace(key, id);
    return id;
  }

 private:
  TriangleMesh& mesh_;
  std::map<std::tuple<double, double, double>, int> index_;
};

TriangleMesh parseBinaryStl(const std::string& data, const std::string& path) {
  std::uint32_t count = 0;
  std::memcpy(&count, data.data() + 80, 4);
  if (data.size() < 84 + 50ull * count)
    throw SimError(SimErrorCode::kBadMesh, "truncated binary STL '" + path + "'");
  TriangleMesh mesh;
  VertexWelder welder(mesh);
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* rec = data.data() + 84 + 50ull * t + 12;  // skip the facet normal
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      float xyz[3];
      std::memcpy(xyz, rec + 12 * k, 12);
      tri[k] = welder.add(Eigen::Vector3d(xyz[0], xyz[1], xyz[2]));
    }
    mesh.triangles.push_back(tri);
  }
  return mesh;
}

TriangleMesh parseAsciiStl(const std::string& data, const std::string& path) {
  TriangleMesh mesh;
  VertexWelder welder(mesh);
  std::istringstream in(data);
  std::string word;
  std::vector<int> corners;
  while (in >> word) {
    if (word == "vertex") {
      Eigen::Vector3d v;
      if (!(in >> v.x() >> v.y() >> v.z()))
        throw SimError(SimErrorCode::kBadMesh, "bad vertex line in ASCII STL '" + path + "'");
      corners.push_back(welder.add(v));
    } else if (word == "endfacet") {
      if (corners.size() != 3)
        throw SimError(SimErrorCode::kBadMesh, "facet without 3 vertices in ASCII STL '" + path + "'");
      mesh.triangles.push_back({corners[0], corners[1], corners[2]});
      corners.clear();
    }
  }
  return mesh;
}

TriangleMesh parseObj(const std::string& data, const std::string& path) {
  TriangleMesh mesh;
  std::istringstream in(data);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      Eigen::Vector3d v;
      if (!(ls >> v.x() >> v.y() >> v.z()))
        throw SimError(SimErrorCode::kBadMesh, "bad vertex at line " + std::to_string(line_no) + " of '" + path + "'");
      mesh.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> poly;
      std::string item;
      while (ls >> item) {
        const int idx = std::atoi(item.substr(0, item.find('/')).c_str());
        if (idx == 0)
          throw SimError(SimErrorCode::kBadMesh, "bad face at line " + std::to_string(line_no) + " of '" + path + "'");
        poly.push_back(idx > 0 ? idx - 1 : static_cast<int>(mesh.vertices.size()) + idx);
      }
      for (std::size_t k = 2; k < poly.size(); ++k) mesh.triangles.push_back({poly[0], poly[k - 1], poly[k]});
    }
  }
  return mesh;
}

}  // namespace

Eigen::Vector3d TriangleMesh::minCorner() const {
  Eigen::Vector3d m = vertices.front();
  for (const auto& v : vertices) m = m.cwiseMin(v);
  return m;
}

Eigen::Vector3d TriangleMesh::maxCorner() const {
  Eigen::Vector3d m = vertices.front();
  for (const auto& v : vertices) m = m.cwiseMax(v);
  return m;
}

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Vector3d& offset) {
  const int base = static_cast<int>(vertices.size());
  for (const auto& v : other.vertices) vertices.push_back(v + offset);
  for (const auto& t : other.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

void validateMesh(const TriangleMesh& mesh, const std::string& what) {
  if (mesh.triangles.empty() || mesh.vertices.empty())
    throw SimError(SimErrorCode::kBadMesh, "mesh '" + what + "' has no triangles");
  for (const auto& v : mesh.vertices)
    if (!v.allFinite()) throw SimError(SimErrorCode::kBadMesh, "mesh '" + what + "' has a non-finite vertex");
  const int n = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.triangles)
    for (int k : t)
      if (k < 0 || k >= n) throw SimError(SimErrorCode::kBadMesh, "mesh '" + what + "' has a vertex index out of range");
  const Eigen::Vector3d extent = mesh.maxCorner() - mesh.minCorner();
  if (extent.minCoeff() < 1e-4)
    throw SimError(SimErrorCode::kBadMesh, "mesh '" + what + "' is degenerate (bounding box thinner than 0.1 mm)");
}

TriangleMesh loadMesh(const std::string& path) {
  const std::string data = readFile(path);
  const std::string ext = lowerExtension(path);
  TriangleMesh mesh;
  if (ext == "obj") {
    mesh = parseObj(data, path);
  } else if (ext == "stl") {
    // Binary STL is recognised by its size; some binary files also start with "solid".
    std::uint32_t count = 0;
    if (data.size() >= 84) std::memcpy(&count, data.data() + 80, 4);
    const bool binary = data.size() >= 84 && data.size() == 84 + 50ull * count;
    if (binary) {
      mesh = parseBinaryStl(data, path);
    } else if (data.compare(0, 5, "solid") == 0) {
      mesh = parseAsciiStl(data, path);
    } else if (data.size() >= 84) {
      mesh = parseBinaryStl(data, path);
    } else {
      throw SimError(SimErrorCode::kBadMesh, "'" + path + "' is neither a binary nor an ASCII STL");
    }
  } else {
    throw SimError(SimErrorCode::kBadMesh, "unsupported mesh format '" + path + "' (expected .stl or .obj)");
  }
  validateMesh(mesh, path);
  return mesh;
}

std::vector<std::vector<Eigen::Vector3d>> connectedComponents(const TriangleMesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&parent](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (const auto& t : mesh.triangles) {
    parent[find(t[0])] = find(t[1]);
    parent[find(t[2])] = find(t[1]);
  }
  std::map<int, std::size_t> slot;
  std::vector<std::vector<Eigen::Vector3d>> parts;
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const auto& t : mesh.triangles)
    for (int k : t) used[k] = true;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!used[i]) continue;
    const int root = find(static_cast<int>(i));
    auto it = slot.find(root);
    if (it == slot.end()) {
      it = slot.emplace(root, parts.size()).first;
      parts.emplace_back();
    }
    parts[it->second].push_back(mesh.vertices[i]);
  }
  return parts;
}

TriangleMesh convexHull(const std::vector<Eigen::Vector3d>& points) {
  TriangleMesh hull;
  if (points.size() < 4) return hull;
  std::vector<double> coords;
  coords.reserve(points.size() * 3);
  for (const auto& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  btConvexHullComputer computer;
  computer.compute(coords.data(), 3 * sizeof(double), static_cast<int>(points.size()), 0.0, 0.0);
  if (computer.vertices.size() < 4 || computer.faces.size() < 4) return hull;
  for (int i = 0; i < computer.vertices.size(); ++i) {
    const btVector3& v = computer.vertices[i];
    hull.vertices.emplace_back(v.x(), v.y(), v.z());
  }
  for (int f = 0; f < computer.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &computer.edges[computer.faces[f]];
    const int a = first->getSourceVertex();
    const btConvexHullComputer::Edge* e = first->getNextEdgeOfFace();
    while (e->getTargetVertex() != a) {
      hull.triangles.push_back({a, e->getSourceVertex(), e->getTargetVertex()});
      e = e->getNextEdgeOfFace();
    }
  }
  if (convexVolume(hull) < 1e-12) return TriangleMesh{};
  return hull;
}

double convexVolume(const TriangleMesh& hull) {
  if (hull.vertices.empty()) return 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& v : hull.vertices) c += v;
  c /= static_cast<double>(hull.vertices.size());
  double volume = 0.0;
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d a = hull.vertices[t[0]] - c, b = hull.vertices[t[1]] - c, d = hull.vertices[t[2]] - c;
    volume += std::abs(a.dot(b.cross(d))) / 6.0;
  }
  return volume;
}

}  // namespace sim
}  // namespace haf_grasp
