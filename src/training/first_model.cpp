#include "haf_grasp/training/first_model.hpp"

#include <svm.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <thread>

namespace haf_grasp {
namespace training {
namespace {
constexpr double kPi = 3.14159265358979323846;

void quiet(const char*) {}

struct SvmData {
  std::vector<std::vector<svm_node>> rows;
  std::vector<svm_node*> ptrs;
  std::vector<double> labels;
  svm_problem problem{};
  SvmData(const FeatureMatrix& x, const std::vector<int>& y, const std::vector<int>& idx) {
    rows.resize(idx.size());
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const Eigen::Index i = idx[k];
      for (Eigen::Index j = 0; j < x.cols(); ++j)
        if (x(i, j) != 0.0) rows[k].push_back({static_cast<int>(j) + 1, x(i, j)});
      rows[k].push_back({-1, 0.0});
      labels.push_back(y[static_cast<std::size_t>(i)]);
    }
    for (auto& r : rows) ptrs.push_back(r.data());
    problem.l = static_cast<int>(idx.size());
    problem.y = labels.data();
    problem.x = ptrs.data();
  }
};

svm_parameter baseParameters() {
  svm_parameter p{};
  p.svm_type = C_SVC;
  p.kernel_type = RBF;
  p.cache_size = 500;
  p.eps = 1e-3;
  p.shrinking = 1;
  p.probability = 0;
  return p;
}

}  // namespace

int Dataset::positives() const {
  return static_cast<int>(std::count(labels.begin(), labels.end(), 1));
}

void Dataset::append(const Dataset& other) {
  heights.insert(heights.end(), other.heights.begin(), other.heights.end());
  labels.insert(labels.end(), other.labels.begin(), other.labels.end());
}

Dataset generateDataset(std::uint64_t seed, const DatasetParameters& params) {
  const int w = params.grid.window;
  std::vector<Dataset> per_scene(static_cast<std::size_t>(params.scenes));
  GeometricRule rule(params.rule);
  auto work = [&](int s) {
    const std::uint64_t scene_seed = seed + static_cast<std::uint64_t>(s);
    std::mt19937_64 rng(scene_seed * 7919 + 13);
    const SyntheticScene scene = generateScene(scene_seed, params.scene);
    const auto cloud = sampleCloud(scene, params.sensor, rng);
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(cloud.size());
    for (const auto& p : cloud.points) pts.emplace_back(p.x, p.y, p.z);
    SearchArea area;
    area.size = Eigen::Vector2d(0.42, 0.42);
    area.zmax = scene.maxHeight();
    Dataset& out = per_scene[static_cast<std::size_t>(s)];
    out.window = w;
    for (int k = 0; k < params.rolls; ++k) {
      Hypothesis h;
      h.roll = kPi * k / params.rolls;
      const WindowGrid grid = buildWindowGrid(pts, area, h, params.grid);
      const Eigen::Vector2d closing(std::cos(h.roll), std::sin(h.roll));
      std::vector<std::size_t> pos, neg;
      for (std::size_t i = 0; i < grid.windows.size(); ++i)
        (rule.graspable(scene, grid.windows[i].center.head<2>(), closing) ? pos : neg).push_back(i);
      std::shuffle(pos.begin(), pos.end(), rng);
      std::shuffle(neg.begin(), neg.end(), rng);
      auto keep = [&](const std::vector<std::size_t>& from, int label) {
        const std::size_t n = std::min<std::size_t>(from.size(), params.max_per_class_per_view);
        for (std::size_t j = 0; j < n; ++j) {
          const Window& win = grid.windows[from[j]];
          for (int r = 0; r < w; ++r)
            for (int c = 0; c < w; ++c) out.heights.push_back(grid.heights(win.row0 + r, win.col0 + c));
          out.labels.push_back(label);
        }
      };
      keep(pos, 1);
      keep(neg, -1);
    }
  };
  const int threads = params.threads > 0 ? params.threads
                                         : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t]() {
      for (int s = t; s < params.scenes; s += threads) work(s);
    });
  for (auto& t : pool) t.join();

  Dataset all;
  all.window = w;
  for (const auto& d : per_scene) all.append(d);
  // Balance: subsample the larger class (seeded).
  std::vector<std::size_t> pos, neg;
  for (std::size_t i = 0; i < all.size(); ++i) (all.labels[i] > 0 ? pos : neg).push_back(i);
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::shuffle(pos.begin(), pos.end(), rng);
  std::shuffle(neg.begin(), neg.end(), rng);
  const std::size_t n = std::min(pos.size(), neg.size());
  std::vector<std::size_t> keep(pos.begin(), pos.begin() + static_cast<long>(n));
  keep.insert(keep.end(), neg.begin(), neg.begin() + static_cast<long>(n));
  std::sort(keep.begin(), keep.end());
  Dataset out;
  out.window = w;
  const std::size_t cells = static_cast<std::size_t>(w) * w;
  for (std::size_t i : keep) {
    out.heights.insert(out.heights.end(), all.heights.begin() + static_cast<long>(i * cells),
                       all.heights.begin() + static_cast<long>((i + 1) * cells));
    out.labels.push_back(all.labels[i]);
  }
  return out;
}

FeatureMatrix computeFeatures(const Dataset& data, const FeatureSet& features) {
  const int w = data.window;
  if (features.window() != w) throw std::invalid_argument("computeFeatures: window mismatch");
  FeatureMatrix x(static_cast<Eigen::Index>(data.size()), features.size());
  GridMatrix g(w, w);
  AccumulatedGrid ah;
  const std::size_t cells = static_cast<std::size_t>(w) * w;
  for (std::size_t i = 0; i < data.size(); ++i) {
    std::copy(data.heights.begin() + static_cast<long>(i * cells),
              data.heights.begin() + static_cast<long>((i + 1) * cells), g.data());
    ah.compute(g);
    features.evaluate(ah, 0, 0, x.row(static_cast<Eigen::Index>(i)).data());
  }
  return x;
}

TrainReport trainSvm(const FeatureMatrix& x_raw, const std::vector<int>& y,
                     const TrainParameters& p, const std::string& model_path,
                     const std::string& range_path) {
  svm_set_print_string_function(&quiet);
  const RangeScaler scaler = RangeScaler::fit(x_raw);
  FeatureMatrix x = x_raw;
  scaler.apply(x);
  std::vector<int> idx(y.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::mt19937_64 rng(p.seed);
  std::shuffle(idx.begin(), idx.end(), rng);
  std::vector<int> cv_idx(idx.begin(), idx.begin() + std::min<long>(p.cv_examples, static_cast<long>(idx.size())));
  std::vector<int> train_idx(idx.begin(), idx.begin() + std::min<long>(p.max_train, static_cast<long>(idx.size())));

  TrainReport report;
  {
    SvmData cv(x, y, cv_idx);
    double best = -1;
    for (double c : p.c_grid) {
      for (double gf : p.gamma_factors) {
        svm_parameter param = baseParameters();
        param.C = c;
        param.gamma = gf / static_cast<double>(x.cols());
        std::vector<double> target(cv_idx.size());
        std::srand(static_cast<unsigned>(p.seed));  // libsvm's fold split uses rand()
        svm_cross_validation(&cv.problem, &param, p.folds, target.data());
        int correct = 0;
        for (std::size_t i = 0; i < target.size(); ++i) correct += target[i] == cv.labels[i];
        const double acc = correct / static_cast<double>(target.size());
        if (acc > best + 1e-12) {
          best = acc;
          report.c = c;
          report.gamma = param.gamma;
        }
      }
    }
    report.cv_accuracy = best;
  }
  SvmData train(x, y, train_idx);
  svm_parameter param = baseParameters();
  param.C = report.c;
  param.gamma = report.gamma;
  if (const char* err = svm_check_parameter(&train.problem, &param))
    throw std::runtime_error(std::string("libsvm: ") + err);
  svm_model* model = svm_train(&train.problem, &param);
  report.support_vectors = model->l;
  report.train_examples = static_cast<int>(train_idx.size());
  const int rc = svm_save_model(model_path.c_str(), model);
  svm_free_and_destroy_model(&model);
  if (rc != 0) throw std::runtime_error(model_path + ": cannot write model");
  scaler.save(range_path);
  return report;
}

Metrics evaluate(const Classifier& c, const FeatureMatrix& x, const std::vector<int>& y) {
  Eigen::VectorXd dec;
  c.decide(x, dec);
  Metrics m;
  for (Eigen::Index i = 0; i < dec.size(); ++i) {
    const bool pred = dec[i] > 0, truth = y[static_cast<std::size_t>(i)] > 0;
    if (pred && truth) ++m.tp;
    else if (pred) ++m.fp;
    else if (truth) ++m.fn;
    else ++m.tn;
  }
  return m;
}

}  // namespace training
}  // namespace haf_grasp
