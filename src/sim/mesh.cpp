#include "haf_grasp/sim/mesh.hpp"

#include "haf_grasp/sim/error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <tuple>

namespace haf_grasp {
namespace sim {

namespace {

std::string lowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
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
        throw SimError(SimErrorCode::kBadMesh,
                       "facet without 3 vertices in ASCII STL '" + path + "'");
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
        throw SimError(SimErrorCode::kBadMesh,
                       "bad vertex at line " + std::to_string(line_no) + " of '" + path + "'");
      mesh.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> poly;
      std::string item;
      while (ls >> item) {
        const int idx = std::atoi(item.substr(0, item.find('/')).c_str());
        if (idx == 0)
          throw SimError(SimErrorCode::kBadMesh,
                         "bad face at line " + std::to_string(line_no) + " of '" + path + "'");
        poly.push_back(idx > 0 ? idx - 1 : static_cast<int>(mesh.vertices.size()) + idx);
      }
      for (std::size_t k = 2; k < poly.size(); ++k)
        mesh.triangles.push_back({poly[0], poly[k - 1], poly[k]});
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
  for (const auto& t : other.triangles)
    triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

void validateMesh(const TriangleMesh& mesh, const std::string& what) {
  if (mesh.triangles.empty() || mesh.vertices.empty())
    throw SimError(SimErrorCode::kBadMesh, "mesh '" + what + "' has no triangles");
  for (const auto& v : mesh.vertices)
    if (!v.allFinite())
      throw SimError(SimErrorCode::kBadMesh, "mesh '" + what + "' has a non-finite vertex");
  const int n = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.triangles)
    for (int k : t)
      if (k < 0 || k >= n)
        throw SimError(SimErrorCode::kBadMesh,
                       "mesh '" + what + "' has a vertex index out of range");
  const Eigen::Vector3d extent = mesh.maxCorner() - mesh.minCorner();
  if (extent.minCoeff() < 1e-4)
    throw SimError(SimErrorCode::kBadMesh,
                   "mesh '" + what + "' is degenerate (bounding box thinner than 0.1 mm)");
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
    throw SimError(SimErrorCode::kBadMesh,
                   "unsupported mesh format '" + path + "' (expected .stl or .obj)");
  }
  validateMesh(mesh, path);
  return mesh;
}

std::vector<int> vertexComponents(const TriangleMesh& mesh) {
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
  std::map<int, int> number;
  std::vector<int> component(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    component[i] =
        number.emplace(find(static_cast<int>(i)), static_cast<int>(number.size())).first->second;
  return component;
}

std::vector<std::vector<Eigen::Vector3d>> connectedComponents(const TriangleMesh& mesh) {
  const std::vector<int> component = vertexComponents(mesh);
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const auto& t : mesh.triangles)
    for (int k : t) used[k] = true;
  std::map<int, std::size_t> slot;
  std::vector<std::vector<Eigen::Vector3d>> parts;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!used[i]) continue;
    auto it = slot.find(component[i]);
    if (it == slot.end()) {
      it = slot.emplace(component[i], parts.size()).first;
      parts.emplace_back();
    }
    parts[it->second].push_back(mesh.vertices[i]);
  }
  return parts;
}

namespace {

/// Incremental convex hull (beneath-beyond): a face list grown point by point; a point more
/// than eps outside some faces replaces them by a fan from it to their horizon.
class HullBuilder {
 public:
  HullBuilder(const std::vector<Eigen::Vector3d>& points, double eps) : p_(points), eps_(eps) {}

  bool start() {
    int a = 0;
    for (int i = 1; i < n(); ++i)
      if (p_[i].x() < p_[a].x()) a = i;
    const int b = farthest([&](int i) { return (p_[i] - p_[a]).norm(); });
    const Eigen::Vector3d ab = (p_[b] - p_[a]).normalized();
    const int c = farthest([&](int i) { return (p_[i] - p_[a]).cross(ab).norm(); });
    const Eigen::Vector3d normal = ab.cross(p_[c] - p_[a]).normalized();
    if (!normal.allFinite() || (p_[c] - p_[a]).cross(ab).norm() < eps_) return false;
    const int d = farthest([&](int i) { return std::abs((p_[i] - p_[a]).dot(normal)); });
    if (std::abs((p_[d] - p_[a]).dot(normal)) < eps_) return false;
    inside_ = (p_[a] + p_[b] + p_[c] + p_[d]) / 4.0;
    addOriented(a, b, c);
    addOriented(a, b, d);
    addOriented(a, c, d);
    addOriented(b, c, d);
    return true;
  }

  void addPoint(int i) {
    std::vector<std::size_t> visible;
    for (std::size_t f = 0; f < faces_.size(); ++f)
      if (faces_[f].alive && faces_[f].normal.dot(p_[i]) - faces_[f].offset > eps_)
        visible.push_back(f);
    if (visible.empty()) return;
    std::set<std::pair<int, int>> edges;
    for (std::size_t f : visible) {
      const auto& v = faces_[f].v;
      for (int k = 0; k < 3; ++k) edges.emplace(v[k], v[(k + 1) % 3]);
      faces_[f].alive = false;
    }
    for (const auto& e : edges)
      if (!edges.count({e.second, e.first})) add(e.first, e.second, i);
    if (faces_.size() > 4 * alive() + 64) compact();
  }

  TriangleMesh mesh() const {
    TriangleMesh hull;
    std::map<int, int> index;
    for (const auto& f : faces_) {
      if (!f.alive) continue;
      std::array<int, 3> t{};
      for (int k = 0; k < 3; ++k) {
        auto it = index.find(f.v[k]);
        if (it == index.end()) {
          it = index.emplace(f.v[k], static_cast<int>(hull.vertices.size())).first;
          hull.vertices.push_back(p_[f.v[k]]);
        }
        t[k] = it->second;
      }
      hull.triangles.push_back(t);
    }
    return hull;
  }

 private:
  struct Face {
    std::array<int, 3> v;
    Eigen::Vector3d normal;
    double offset;
    bool alive;
  };
  int n() const { return static_cast<int>(p_.size()); }
  template <class F>
  int farthest(F distance) const {
    int best = 0;
    for (int i = 1; i < n(); ++i)
      if (distance(i) > distance(best)) best = i;
    return best;
  }
  void add(int a, int b, int c) {
    Eigen::Vector3d normal = (p_[b] - p_[a]).cross(p_[c] - p_[a]);
    const double len = normal.norm();
    normal = len > 0.0 ? Eigen::Vector3d(normal / len) : Eigen::Vector3d::Zero();
    faces_.push_back({{a, b, c}, normal, normal.dot(p_[a]), true});
  }
  void addOriented(int a, int b, int c) {
    const Eigen::Vector3d normal = (p_[b] - p_[a]).cross(p_[c] - p_[a]);
    if (normal.dot(inside_ - p_[a]) > 0.0) std::swap(b, c);
    add(a, b, c);
  }
  std::size_t alive() const {
    return static_cast<std::size_t>(
        std::count_if(faces_.begin(), faces_.end(), [](const Face& f) { return f.alive; }));
  }
  void compact() {
    faces_.erase(
        std::remove_if(faces_.begin(), faces_.end(), [](const Face& f) { return !f.alive; }),
        faces_.end());
  }

  const std::vector<Eigen::Vector3d>& p_;
  double eps_;
  Eigen::Vector3d inside_ = Eigen::Vector3d::Zero();
  std::vector<Face> faces_;
};

}  // namespace

TriangleMesh convexHull(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) return TriangleMesh{};
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    if (!p.allFinite()) return TriangleMesh{};
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double scale = (hi - lo).norm();
  if (!(scale > 0.0)) return TriangleMesh{};
  HullBuilder builder(points, 1e-9 * scale);
  if (!builder.start()) return TriangleMesh{};
  // Farthest points first: the hull grows fast and most points are then inside.
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return (points[a] - centre).squaredNorm() > (points[b] - centre).squaredNorm();
  });
  for (int i : order) builder.addPoint(i);
  TriangleMesh hull = builder.mesh();
  if (hull.triangles.size() < 4 || convexVolume(hull) < 1e-12) return TriangleMesh{};
  return hull;
}

double convexVolume(const TriangleMesh& hull) {
  if (hull.vertices.empty()) return 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& v : hull.vertices) c += v;
  c /= static_cast<double>(hull.vertices.size());
  double volume = 0.0;
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d a = hull.vertices[t[0]] - c, b = hull.vertices[t[1]] - c,
                          d = hull.vertices[t[2]] - c;
    volume += std::abs(a.dot(b.cross(d))) / 6.0;
  }
  return volume;
}

}  // namespace sim
}  // namespace haf_grasp
