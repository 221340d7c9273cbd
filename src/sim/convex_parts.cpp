#include "haf_grasp/sim/convex_parts.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>
#include <utility>

namespace haf_grasp {
namespace sim {

namespace {

/// Union-find over 0..n-1 (path halving).
class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void join(int a, int b) { parent_[find(a)] = find(b); }

 private:
  std::vector<int> parent_;
};

/// Groups 0..n-1 by key(i), in order of each group's first member.
template <class Key>
std::vector<std::vector<int>> groupBy(std::size_t n, Key key) {
  std::map<int, std::size_t> slot;
  std::vector<std::vector<int>> out;
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = slot.emplace(key(static_cast<int>(i)), out.size()).first;
    if (it->second == out.size()) out.emplace_back();
    out[it->second].push_back(static_cast<int>(i));
  }
  return out;
}

struct Piece {
  std::vector<Eigen::Vector3d> hull;  ///< hull vertices; empty if the piece spans no volume
  double volume = 0.0;                ///< [m^3]
  std::set<int> neighbours;           ///< pieces sharing a mesh vertex
  bool alive = true;
};

Piece hullPiece(const std::vector<Eigen::Vector3d>& points) {
  const TriangleMesh hull = convexHull(points);
  Piece p;
  p.hull = hull.vertices;
  p.volume = convexVolume(hull);
  return p;
}

std::vector<Eigen::Vector3d> joined(const std::vector<Eigen::Vector3d>& a,
                                    const std::vector<Eigen::Vector3d>& b) {
  std::vector<Eigen::Vector3d> out(a);
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

/// The mesh vertex indices of the given triangles, each once, ascending.
std::vector<int> vertexIds(const TriangleMesh& mesh, const std::vector<int>& triangles) {
  std::vector<int> ids;
  for (int t : triangles)
    for (int k : mesh.triangles[static_cast<std::size_t>(t)]) ids.push_back(k);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

std::vector<Eigen::Vector3d> pointsOf(const TriangleMesh& mesh, const std::vector<int>& ids) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(ids.size());
  for (int k : ids) out.push_back(mesh.vertices[static_cast<std::size_t>(k)]);
  return out;
}

/// Pieces of one component (its closed surfaces) with their neighbours. A surface that spans no
/// volume is left out if all its vertices are on other surfaces (the shared face of two hulls that
/// touch face to face); otherwise (an open sheet) there are no pieces.
std::vector<Piece> shellPieces(const TriangleMesh& mesh,
                               const std::vector<std::vector<int>>& shells) {
  std::vector<Piece> pieces;
  std::vector<std::vector<int>> flat;
  std::unordered_map<int, std::vector<int>> users;  // mesh vertex -> pieces using it
  for (const auto& shell : shells) {
    const std::vector<int> ids = vertexIds(mesh, shell);
    Piece p = hullPiece(pointsOf(mesh, ids));
    if (p.hull.empty()) {
      flat.push_back(ids);
      continue;
    }
    for (int k : ids) users[k].push_back(static_cast<int>(pieces.size()));
    pieces.push_back(std::move(p));
  }
  for (const auto& ids : flat)
    for (int k : ids)
      if (!users.count(k)) return {};
  for (const auto& u : users)
    for (int a : u.second)
      for (int b : u.second)
        if (a != b) pieces[static_cast<std::size_t>(a)].neighbours.insert(b);
  return pieces;
}

/// Merges neighbouring pieces, cheapest first, while a merge adds at most @p max_added [m^3].
void mergePieces(std::vector<Piece>& pieces, double max_added) {
  std::map<std::pair<int, int>, Piece> candidates;  // merged piece of each neighbouring pair
  auto propose = [&](int a, int b) {
    if (a > b) std::swap(a, b);
    candidates[{a, b}] = hullPiece(joined(pieces[a].hull, pieces[b].hull));
  };
  for (std::size_t a = 0; a < pieces.size(); ++a)
    for (int b : pieces[a].neighbours)
      if (static_cast<int>(a) < b) propose(static_cast<int>(a), b);
  while (!candidates.empty()) {
    auto best = candidates.end();
    double best_cost = std::numeric_limits<double>::infinity();
    for (auto it = candidates.begin(); it != candidates.end(); ++it) {
      const double cost =
          it->second.volume - pieces[it->first.first].volume - pieces[it->first.second].volume;
      if (cost < best_cost) best_cost = cost, best = it;
    }
    if (best_cost > max_added) return;
    const int a = best->first.first, b = best->first.second;
    std::set<int> neighbours = pieces[a].neighbours;
    neighbours.insert(pieces[b].neighbours.begin(), pieces[b].neighbours.end());
    neighbours.erase(a);
    neighbours.erase(b);
    pieces[a].hull = std::move(best->second.hull);
    pieces[a].volume = best->second.volume;
    pieces[a].neighbours = neighbours;
    pieces[b].alive = false;
    for (auto it = candidates.begin(); it != candidates.end();)
      it = (it->first.first == a || it->first.second == a || it->first.first == b ||
            it->first.second == b)
               ? candidates.erase(it)
               : std::next(it);
    for (int n : neighbours) {
      pieces[n].neighbours.erase(b);
      pieces[n].neighbours.insert(a);
      propose(a, n);
    }
  }
}

}  // namespace

std::vector<std::vector<int>> closedShells(const TriangleMesh& mesh) {
  std::unordered_map<std::uint64_t, std::vector<int>> edge_users;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const auto lo = static_cast<std::uint64_t>(std::min(t[k], t[(k + 1) % 3]));
      const auto hi = static_cast<std::uint64_t>(std::max(t[k], t[(k + 1) % 3]));
      edge_users[lo << 32 | hi].push_back(static_cast<int>(i));
    }
  }
  UnionFind sets(mesh.triangles.size());
  for (const auto& e : edge_users)
    if (e.second.size() == 2) sets.join(e.second[0], e.second[1]);
  return groupBy(mesh.triangles.size(), [&sets](int i) { return sets.find(i); });
}

std::vector<std::vector<Eigen::Vector3d>> convexParts(const TriangleMesh& mesh,
                                                      const ConvexPartsParameters& params) {
  // Closed surfaces grouped by their vertex-connected component, components in order of their
  // first triangle.
  const std::vector<int> component = vertexComponents(mesh);
  const std::vector<std::vector<int>> all_shells = closedShells(mesh);
  const auto by_component = groupBy(all_shells.size(), [&](int s) {
    const auto& first = mesh.triangles[static_cast<std::size_t>(all_shells[s].front())];
    return component[static_cast<std::size_t>(first[0])];
  });
  std::vector<std::vector<Eigen::Vector3d>> parts;
  for (const auto& members : by_component) {
    std::vector<std::vector<int>> shells;
    std::vector<int> all;
    for (int s : members) {
      shells.push_back(all_shells[s]);
      all.insert(all.end(), shells.back().begin(), shells.back().end());
    }
    const Piece whole = hullPiece(pointsOf(mesh, vertexIds(mesh, all)));
    std::vector<Piece> pieces =
        shells.size() > 1 ? shellPieces(mesh, shells) : std::vector<Piece>{};
    double filled = 0.0;
    for (const auto& p : pieces) filled += p.volume;
    if (pieces.empty() || whole.hull.empty() || filled >= params.max_fill * whole.volume) {
      parts.push_back(whole.hull);
      continue;
    }
    mergePieces(pieces, params.max_added_volume * whole.volume);
    for (auto& p : pieces)
      if (p.alive) parts.push_back(std::move(p.hull));
  }
  return parts;
}

}  // namespace sim
}  // namespace haf_grasp
