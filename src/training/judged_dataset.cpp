#include "haf_grasp/training/judged_dataset.hpp"
#include "haf_grasp/core/types.hpp"

#include "haf_grasp/sim/error.hpp"
#include "haf_grasp/training/augmentation.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <thread>

namespace haf_grasp {
namespace training {
namespace {

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  sim::Rng r(a * 0x9E3779B97F4A7C15ull + b * 0xBF58476D1CE4E5B9ull + 0x94D049BB133111EBull);
  return r.next();
}

sim::SceneType pickType(const SceneMix& m, sim::Rng& rng) {
  const double w[] = {m.single, m.pile, m.packed, m.basket, m.stacked};
  const sim::SceneType t[] = {sim::SceneType::kSingle, sim::SceneType::kPile,
                              sim::SceneType::kPacked, sim::SceneType::kBasket,
                              sim::SceneType::kStacked};
  double total = 0;
  for (double x : w) total += std::max(0.0, x);
  if (!(total > 0)) throw std::invalid_argument("SceneMix: all shares are zero");
  double u = rng.uniform(0.0, total);
  for (int i = 0; i < 5; ++i) {
    u -= std::max(0.0, w[i]);
    if (u < 0) return t[i];
  }
  return t[4];
}

// Highest cell of the window's rows [r0, r1] x cols [c0, c1] (inclusive).
double maxHeight(const GridMatrix& h, int row0, int col0, int r0, int r1, int c0, int c1) {
  double m = 0;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) m = std::max(m, static_cast<double>(h(row0 + r, col0 + c)));
  return m;
}

// The fused cloud of the default views 0 and 1 (the paper's two Kinects on either side of the
// table) in the world (table) frame, cropped to the search square; zmax = highest point.
std::vector<Eigen::Vector3f> fusedCloud(const sim::Scene& scene, std::uint64_t scene_seed,
                                        const JudgedDatasetParameters& p,
                                        const sim::DepthSensor& sensor, double& zmax) {
  const int views = p.views;
  const double search_half = p.search_half;
  std::vector<Eigen::Vector3f> pts;
  zmax = 0.0;
  for (int v = 0; v < views; ++v) {
    const Eigen::Isometry3d world_T_camera = sim::cameraPose(p.camera, v);
    const sim::DepthImage image =
        sensor.render(scene, world_T_camera, mix(scene_seed, 17 + static_cast<std::uint64_t>(v)));
    for (const auto& c : sensor.toCloud(image)) {
      if (!c.allFinite()) continue;
      const Eigen::Vector3f w = (world_T_camera * c.cast<double>()).cast<float>();
      if (std::abs(w.x()) > search_half || std::abs(w.y()) > search_half) continue;
      pts.push_back(w);
      zmax = std::max(zmax, static_cast<double>(w.z()));
    }
  }
  return pts;
}

// The scene type and objects of a hard-case scene (procedural: the rim, edge and flat cases
// need the kind; the wide box is sized from the gripper).
sim::SceneType hardCaseType(HardCase c) {
  switch (c) {
    case HardCase::kSmallOnBox:
      return sim::SceneType::kStacked;
    case HardCase::kBasketWall:
      return sim::SceneType::kBasket;
    default:
      return sim::SceneType::kSingle;
  }
}

sim::ObjectSet hardCaseObjects(HardCase c, const sim::ObjectSet& procedural,
                               const sim::GripperParameters& gripper, sim::Rng& rng) {
  sim::ObjectSet set;
  switch (c) {
    case HardCase::kBowlRim:
      set.kinds = {sim::ProceduralKind::kBowl};
      return set;
    case HardCase::kBoxEdge:
      set.kinds = {sim::ProceduralKind::kBox};
      return set;
    case HardCase::kFlatOnTable:
      set.kinds = {sim::ProceduralKind::kFlat};
      return set;
    case HardCase::kWiderThanOpening: {
      const double w = gripper.max_opening;
      const Eigen::Vector3d half(rng.uniform(0.6, 0.9) * w, rng.uniform(0.6, 0.9) * w,
                                 rng.uniform(0.02, 0.06));
      set.models = {std::make_shared<const sim::ObjectModel>(
          sim::makeBoxModel("wide_box", half, rng.uniform(0.2, 0.6)))};
      return set;
    }
    default:
      return procedural;
  }
}

// Every model of @p meshes stretched along x, y, z by factors uniform in [1 - s, 1 + s].
sim::ObjectSet stretchedMeshes(const sim::ObjectSet& meshes, double s, sim::Rng& rng) {
  sim::ObjectSet out = meshes;
  for (auto& m : out.models) {
    Eigen::Vector3d f;
    for (int k = 0; k < 3; ++k) f[k] = rng.uniform(1.0 - s, 1.0 + s);
    m = std::make_shared<const sim::ObjectModel>(sim::scaledModel(*m, f));
  }
  return out;
}

// Scene s of a dataset: its seed, type, object set and the generator state after drawing them.
struct SceneDraw {
  std::uint64_t seed;
  sim::SceneType type;
  bool use_meshes;
  HardCase hard;
  sim::Rng rng;
};
SceneDraw drawScene(std::uint64_t seed, int s, const JudgedDatasetParameters& p, bool have_meshes) {
  const std::uint64_t scene_seed = mix(seed, static_cast<std::uint64_t>(s));
  sim::Rng rng(mix(scene_seed, 3));
  sim::SceneType type = pickType(p.mix, rng);
  bool use_meshes = have_meshes && rng.uniform() < p.mesh_fraction;
  HardCase hard = HardCase::kNone;
  if (p.hard_case_fraction > 0.0 && rng.uniform() < p.hard_case_fraction) {
    hard = static_cast<HardCase>(1 + rng.uniformInt(0, kHardCaseCount - 2));
    type = hardCaseType(hard);
    use_meshes = false;
  }
  return {scene_seed, type, use_meshes, hard, rng};
}

// Generates the scene (false if it cannot be generated, e.g. does not settle).
bool makeScene(const sim::ObjectSet& objects, sim::SceneType type, std::uint64_t scene_seed,
               const JudgedDatasetParameters& p, sim::Rng& rng, sim::Scene& scene) {
  sim::SceneParameters sp;
  sp.type = type;
  sp.num_objects =
      type == sim::SceneType::kSingle ? 1 : rng.uniformInt(p.min_objects, p.max_objects);
  try {
    scene = sim::generateScene(objects, sp, scene_seed);
  } catch (const sim::SimError&) {
    return false;
  }
  return true;
}

// The objects of a drawn scene.
sim::ObjectSet sceneObjects(SceneDraw& sd, const sim::ObjectSet& procedural,
                            const sim::ObjectSet* meshes, const JudgedDatasetParameters& p) {
  if (sd.hard != HardCase::kNone) return hardCaseObjects(sd.hard, procedural, p.gripper, sd.rng);
  if (!sd.use_meshes) return procedural;
  if (!(p.mesh_scale > 0.0)) return *meshes;
  return stretchedMeshes(*meshes, p.mesh_scale, sd.rng);
}

JudgedDataset oneScene(const sim::ObjectSet& objects, sim::SceneType type, HardCase hard,
                       std::uint64_t scene_seed, const JudgedDatasetParameters& p,
                       const sim::GraspJudge& judge, const sim::DepthSensor& sensor,
                       sim::Rng& rng) {
  JudgedDataset out;
  out.data.window = p.grid.window;
  out.votes = p.votes;
  sim::Scene scene;
  if (!makeScene(objects, type, scene_seed, p, rng, scene)) {
    out.scenes_failed = 1;
    return out;
  }
  out.scenes_ok = 1;
  double zmax = 0.0;
  const std::vector<Eigen::Vector3f> pts = fusedCloud(scene, scene_seed, p, sensor, zmax);
  if (pts.empty()) return out;
  SearchArea area;
  area.size = Eigen::Vector2d::Constant(2.0 * p.search_half);
  area.zmax = zmax;
  const int w = p.grid.window, half = w / 2;
  // Finger columns: from the inner face (half the opening) to the finger's outer face.
  const int f1 =
      std::clamp(half - static_cast<int>(std::floor(p.gripper.max_opening / 2 / p.grid.cell_size)),
                 0, half - 1);
  const int f0 = std::clamp(
      f1 - std::max(1, static_cast<int>(std::ceil(p.gripper.finger_thickness / p.grid.cell_size))),
      0, f1);
  const std::vector<Hypothesis> search = searchHypotheses(p);
  for (int k = 0; k < p.rolls_per_scene; ++k) {
    Hypothesis h;
    h.roll = rng.uniform(0.0, kPi);
    // Drawn only when enabled, so the vertical-only datasets (and their caches) stay the same.
    if (p.search_fraction > 0.0 && !search.empty() && rng.uniform() < p.search_fraction) {
      const Hypothesis& s =
          search[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(search.size()) - 1))];
      h.tilt = s.tilt;
      h.width_fraction = s.width_fraction;
      if (h.tilt > 0.0) h.roll = rng.uniform(0.0, 2.0 * kPi);
    }
    const WindowGrid grid = buildWindowGrid(pts, area, h, p.grid);
    if (grid.windows.empty()) continue;
    std::vector<int> focused, all(grid.windows.size());
    std::iota(all.begin(), all.end(), 0);
    for (int i : all) {
      const Window& win = grid.windows[static_cast<std::size_t>(i)];
      // Where the open fingers come down (cells just outside the opening, over the finger width).
      // The object must cover the whole 2 x 2 centre (the fingers are only a few cm wide).
      const double centre = std::min({grid.heights(win.row0 + half - 1, win.col0 + half - 1),
                                      grid.heights(win.row0 + half - 1, win.col0 + half),
                                      grid.heights(win.row0 + half, win.col0 + half - 1),
                                      grid.heights(win.row0 + half, win.col0 + half)});
      const double left = maxHeight(grid.heights, win.row0, win.col0, half - 1, half, f0, f1);
      const double right =
          maxHeight(grid.heights, win.row0, win.col0, half - 1, half, w - 1 - f1, w - 1 - f0);
      if (centre - std::max(left, right) > p.protrusion) focused.push_back(i);
    }
    std::vector<int> chosen;
    auto draw = [&](std::vector<int>& from, int n) {
      for (int j = 0; j < n && !from.empty(); ++j) {
        const int at = rng.uniformInt(0, static_cast<int>(from.size()) - 1);
        const int idx = from[static_cast<std::size_t>(at)];
        from.erase(from.begin() + at);
        if (std::find(chosen.begin(), chosen.end(), idx) == chosen.end()) chosen.push_back(idx);
      }
    };
    const int n_focus = static_cast<int>(std::lround(p.focused_fraction * p.judged_per_roll));
    draw(focused, n_focus);
    while (static_cast<int>(chosen.size()) < p.judged_per_roll && !all.empty()) draw(all, 1);

    for (int idx : chosen) {
      const Window& win = grid.windows[static_cast<std::size_t>(idx)];
      Grasp g = windowGrasp(grid, win, h, p.gripper.max_opening);
      if (p.centred_labels) centerGrasp(pts, g, p.centering);
      const auto t0 = std::chrono::steady_clock::now();
      const VoteResult v = judgeWithVotes(scene, g, p, judge, rng);
      out.judge_seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (int r = 0; r < w; ++r)
        for (int c = 0; c < w; ++c)
          out.data.heights.push_back(grid.heights(win.row0 + r, win.col0 + c));
      out.data.labels.push_back(v.label());
      out.scene_type.push_back(static_cast<std::uint8_t>(type));
      out.outcome.push_back(static_cast<std::uint8_t>(v.nominal));
      out.consistent.push_back(v.unanimous() ? 1 : 0);
      out.success_votes.push_back(static_cast<std::uint8_t>(v.successes));
      out.hard_case.push_back(static_cast<std::uint8_t>(hard));
    }
  }
  return out;
}

}  // namespace

std::vector<Hypothesis> searchHypotheses(const JudgedDatasetParameters& p) {
  std::vector<Hypothesis> out;
  for (double t : p.search_tilts)
    for (double f : p.search_widths)
      if (t > 0.0 || f < 1.0) out.push_back({0.0, t, f});
  return out;
}

Grasp windowGrasp(const WindowGrid& grid, const Window& win, const Hypothesis& h,
                  double max_opening) {
  const Eigen::Matrix3d rot = grid.table_from_grasp.linear();
  Grasp g;
  g.center = win.center;
  // Vertical: the exact axes (bit-identical to the vertical-only labels of earlier datasets).
  g.approach = h.tilt == 0.0 ? Eigen::Vector3d(0, 0, -1) : Eigen::Vector3d(rot.col(2) * -1.0);
  g.closing = h.tilt == 0.0 ? Eigen::Vector3d(std::cos(h.roll), std::sin(h.roll), 0.0)
                            : Eigen::Vector3d(rot.col(0));
  g.roll = h.roll;
  g.tilt = h.tilt;
  g.width_fraction = h.width_fraction;
  g.opening_width = h.width_fraction * max_opening;
  g.finger_points = {g.center - 0.5 * g.opening_width * g.closing,
                     g.center + 0.5 * g.opening_width * g.closing};
  return g;
}

Grasp perturbed(const Grasp& g, double shift, double angle, sim::Rng& rng) {
  Grasp out = g;
  out.center += Eigen::Vector3d(rng.uniform(-shift, shift), rng.uniform(-shift, shift),
                                rng.uniform(-shift, shift));
  const double axis_angle = rng.uniform(0.0, 2.0 * kPi);
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(rng.uniform(-angle, angle), Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(rng.uniform(-angle, angle),
                         Eigen::Vector3d(std::cos(axis_angle), std::sin(axis_angle), 0.0)))
          .toRotationMatrix();
  out.approach = r * g.approach;
  out.closing = r * g.closing;
  return out;
}

VoteResult judgeWithVotes(const sim::Scene& scene, const Grasp& g, const JudgedDatasetParameters& p,
                          const sim::GraspJudge& judge, sim::Rng& rng) {
  VoteResult v;
  v.votes = p.votes;
  v.nominal = judge.judge(scene, g).outcome;
  v.successes = v.nominal == sim::GraspOutcome::kSuccess;
  for (int j = 1; j < p.votes; ++j)
    v.successes += judge.judge(scene, perturbed(g, p.vote_shift, p.vote_angle, rng)).outcome ==
                   sim::GraspOutcome::kSuccess;
  return v;
}

const char* toString(HardCase c) {
  static const char* names[] = {"none",
                                "bowl rim",
                                "box edge",
                                "flat object on the table",
                                "small object on a box",
                                "next to a basket wall",
                                "wider than the opening"};
  const int i = static_cast<int>(c);
  return i >= 0 && i < kHardCaseCount ? names[i] : "?";
}

void JudgedDataset::append(const JudgedDataset& o) {
  data.window = o.data.window;
  votes = o.votes;
  success_votes.insert(success_votes.end(), o.success_votes.begin(), o.success_votes.end());
  hard_case.insert(hard_case.end(), o.hard_case.begin(), o.hard_case.end());
  data.append(o.data);
  scene_type.insert(scene_type.end(), o.scene_type.begin(), o.scene_type.end());
  outcome.insert(outcome.end(), o.outcome.begin(), o.outcome.end());
  consistent.insert(consistent.end(), o.consistent.begin(), o.consistent.end());
  scenes_ok += o.scenes_ok;
  scenes_failed += o.scenes_failed;
  judge_seconds += o.judge_seconds;
}

JudgedDataset generateJudgedDataset(const sim::ObjectSet& procedural, const sim::ObjectSet* meshes,
                                    const JudgedDatasetParameters& p, std::uint64_t seed,
                                    const std::function<void(int, int)>& progress) {
  if (p.scenes < 1) throw std::invalid_argument("generateJudgedDataset: scenes must be >= 1");
  if (p.min_objects < 1 || p.max_objects < p.min_objects)
    throw std::invalid_argument("generateJudgedDataset: need 1 <= min_objects <= max_objects");
  if (p.rolls_per_scene < 1 || p.judged_per_roll < 1)
    throw std::invalid_argument(
        "generateJudgedDataset: rolls_per_scene and judged_per_roll must be >= 1");
  if (p.votes < 1 || p.votes % 2 == 0 || p.votes > 255)
    throw std::invalid_argument("generateJudgedDataset: votes must be odd, in [1, 255]");
  if (!(p.search_fraction >= 0.0 && p.search_fraction <= 1.0))
    throw std::invalid_argument("generateJudgedDataset: search_fraction must be in [0, 1]");
  for (double t : p.search_tilts)
    if (!(t >= 0.0 && t < kPi / 2))
      throw std::invalid_argument("generateJudgedDataset: search_tilts must be in [0, 90) deg");
  for (double f : p.search_widths)
    if (!(f > 0.0 && f <= 1.0))
      throw std::invalid_argument("generateJudgedDataset: search_widths must be in (0, 1]");
  if (p.search_fraction > 0.0 && searchHypotheses(p).empty())
    throw std::invalid_argument(
        "generateJudgedDataset: search_fraction > 0 needs a tilt > 0 or a width < 1");
  const bool have_meshes = meshes && !meshes->models.empty();
  const sim::GraspJudge judge(p.gripper, p.judge);
  const sim::DepthSensor sensor;
  std::vector<JudgedDataset> per_scene(static_cast<std::size_t>(p.scenes));
  std::atomic<int> next{0}, done{0};
  std::mutex progress_mutex;
  auto worker = [&]() {
    for (int s = next++; s < p.scenes; s = next++) {
      SceneDraw sd = drawScene(seed, s, p, have_meshes);
      const sim::ObjectSet objects = sceneObjects(sd, procedural, meshes, p);
      per_scene[static_cast<std::size_t>(s)] =
          oneScene(objects, sd.type, sd.hard, sd.seed, p, judge, sensor, sd.rng);
      const int d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(d, p.scenes);
      }
    }
  };
  const int threads = p.threads > 0
                          ? p.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  JudgedDataset all;
  all.data.window = p.grid.window;
  all.votes = p.votes;
  for (const auto& d : per_scene) all.append(d);
  return all;
}

std::vector<std::vector<Eigen::Vector3f>> sceneClouds(const sim::ObjectSet& procedural,
                                                      const sim::ObjectSet* meshes,
                                                      const JudgedDatasetParameters& p,
                                                      std::uint64_t seed, int first, int count) {
  if (first < 0 || count < 0)
    throw std::invalid_argument("sceneClouds: first and count must be >= 0");
  const bool have_meshes = meshes && !meshes->models.empty();
  const sim::DepthSensor sensor;
  std::vector<std::vector<Eigen::Vector3f>> clouds(static_cast<std::size_t>(count));
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int k = next++; k < count; k = next++) {
      SceneDraw sd = drawScene(seed, first + k, p, have_meshes);
      const sim::ObjectSet objects = sceneObjects(sd, procedural, meshes, p);
      sim::Scene scene;
      if (!makeScene(objects, sd.type, sd.seed, p, sd.rng, scene)) continue;
      double zmax = 0.0;
      clouds[static_cast<std::size_t>(k)] = fusedCloud(scene, sd.seed, p, sensor, zmax);
    }
  };
  const int threads = p.threads > 0
                          ? p.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return clouds;
}

JudgedDataset balanced(const JudgedDataset& in, std::uint64_t seed, bool consistent_only) {
  std::vector<std::size_t> pos, neg;
  for (std::size_t i = 0; i < in.data.size(); ++i) {
    if (consistent_only && !in.consistent[i]) continue;
    (in.data.labels[i] > 0 ? pos : neg).push_back(i);
  }
  sim::Rng rng(mix(seed, 99));
  auto shuffle = [&](std::vector<std::size_t>& v) {
    for (std::size_t i = v.size(); i > 1; --i)
      std::swap(v[i - 1], v[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(i) - 1))]);
  };
  shuffle(pos);
  shuffle(neg);
  const std::size_t n = std::min(pos.size(), neg.size());
  std::vector<std::size_t> keep(pos.begin(), pos.begin() + static_cast<long>(n));
  keep.insert(keep.end(), neg.begin(), neg.begin() + static_cast<long>(n));
  std::sort(keep.begin(), keep.end());
  JudgedDataset out;
  out.data = in.data.rows(keep);
  out.scenes_ok = in.scenes_ok;
  out.scenes_failed = in.scenes_failed;
  out.judge_seconds = in.judge_seconds;
  out.votes = in.votes;
  for (std::size_t i : keep) {
    out.success_votes.push_back(in.success_votes[i]);
    out.hard_case.push_back(in.hard_case[i]);
    out.scene_type.push_back(in.scene_type[i]);
    out.outcome.push_back(in.outcome[i]);
    out.consistent.push_back(in.consistent[i]);
  }
  return out;
}

double NeighbourAgreement::accuracy() const {
  const int n = std::accumulate(windows.begin(), windows.end(), 0);
  return n > 0 ? std::accumulate(agreeing.begin(), agreeing.end(), 0) / static_cast<double>(n)
               : 0.0;
}

NeighbourAgreement neighbourAgreement(const Dataset& train, const Dataset& test,
                                      std::vector<double> edges, int threads) {
  if (train.window != test.window)
    throw std::invalid_argument("neighbourAgreement: window mismatch");
  if (train.size() == 0) throw std::invalid_argument("neighbourAgreement: no training windows");
  if (!std::is_sorted(edges.begin(), edges.end()))
    throw std::invalid_argument("neighbourAgreement: unsorted edges");
  AugmentParameters mirrors_only;
  mirrors_only.height_scales.clear();
  mirrors_only.truncate_keep_rows = 0;
  mirrors_only.invert_positives = false;
  const Dataset ref = augment(train, mirrors_only);
  const std::size_t cells = static_cast<std::size_t>(test.window) * test.window;
  std::vector<int> bin(test.size()), agree(test.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    for (std::size_t i = next++; i < test.size(); i = next++) {
      const float* a = test.heights.data() + i * cells;
      double best = std::numeric_limits<double>::infinity();
      int label = 0;
      for (std::size_t j = 0; j < ref.size(); ++j) {
        const float* b = ref.heights.data() + j * cells;
        double d = 0.0;
        for (std::size_t k = 0; k < cells && d < best; ++k) {
          const double e = static_cast<double>(a[k]) - b[k];
          d += e * e;
        }
        if (d < best) {
          best = d;
          label = ref.labels[j];
        }
      }
      const double rms = std::sqrt(best / static_cast<double>(cells));
      bin[i] = static_cast<int>(std::upper_bound(edges.begin(), edges.end(), rms) - edges.begin());
      agree[i] = label == test.labels[i];
    }
  };
  const int t =
      threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int k = 0; k < t; ++k) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  NeighbourAgreement out;
  out.windows.assign(edges.size() + 1, 0);
  out.agreeing.assign(edges.size() + 1, 0);
  for (std::size_t i = 0; i < test.size(); ++i) {
    ++out.windows[static_cast<std::size_t>(bin[i])];
    out.agreeing[static_cast<std::size_t>(bin[i])] += agree[i];
  }
  out.upper_edges = std::move(edges);
  return out;
}

void splitObjects(const sim::ObjectSet& all, int every_kth, sim::ObjectSet& first,
                  sim::ObjectSet& second) {
  if (every_kth < 2) throw std::invalid_argument("splitObjects: every_kth must be >= 2");
  auto models = all.models;
  std::sort(models.begin(), models.end(),
            [](const auto& a, const auto& b) { return a->name < b->name; });
  first.models.clear();
  second.models.clear();
  for (std::size_t i = 0; i < models.size(); ++i)
    (i % static_cast<std::size_t>(every_kth) == static_cast<std::size_t>(every_kth) - 1 ? second
                                                                                        : first)
        .models.push_back(models[i]);
}

}  // namespace training
}  // namespace haf_grasp
