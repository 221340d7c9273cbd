#include "haf_grasp/core/classifier.hpp"
#include "haf_grasp/core/tree_ensemble.hpp"

#include <svm.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "haf_grasp/core/svm_model_file.hpp"

namespace haf_grasp {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

bool parseDouble(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

}  // namespace

// The parsed model as a libsvm svm_model for svm_predict_values (the reference evaluation and
// the polynomial and sigmoid kernels); its arrays are owned here, never by libsvm.
struct SvmClassifier::LibsvmModel {
  svm_model model{};
  std::vector<svm_node> nodes;
  std::vector<svm_node*> rows;
  std::vector<double> coef;
  double* coef_rows[1] = {nullptr};
  double rho = 0.0;
  int labels[2] = {0, 0};
  int nr_sv[2] = {0, 0};

  explicit LibsvmModel(const SvmModelFile& f) : coef(f.coef), rho(f.rho) {
    const int m = f.supportVectorCount();
    nodes.reserve(f.entries.size() + static_cast<std::size_t>(m));
    std::vector<std::size_t> starts;
    for (int i = 0; i < m; ++i) {
      starts.push_back(nodes.size());
      for (std::size_t k = f.row_start[i]; k < f.row_start[i + 1]; ++k)
        nodes.push_back({f.entries[k].index, f.entries[k].value});
      nodes.push_back({-1, 0.0});
    }
    for (const std::size_t start : starts) rows.push_back(&nodes[start]);
    coef_rows[0] = coef.data();
    for (int k = 0; k < 2; ++k) {
      labels[k] = f.labels[k];
      nr_sv[k] = f.nr_sv[k];
    }
    using K = SvmModelFile::Kernel;
    model.param.svm_type = C_SVC;
    model.param.kernel_type = f.kernel == K::kLinear       ? LINEAR
                              : f.kernel == K::kPolynomial ? POLY
                              : f.kernel == K::kRbf        ? RBF
                                                           : SIGMOID;
    model.param.degree = f.degree;
    model.param.gamma = f.gamma;
    model.param.coef0 = f.coef0;
    model.nr_class = 2;
    model.l = m;
    model.SV = rows.data();
    model.sv_coef = coef_rows;
    model.rho = &rho;
    model.label = labels;
    model.nSV = nr_sv;
    model.free_sv = 0;
  }
};

namespace {}  // namespace

// ---------------------------------------------------------------- RangeScaler
RangeScaler::RangeScaler(double lower, double upper, std::vector<double> min,
                         std::vector<double> max)
    : lower_(lower), upper_(upper), min_(std::move(min)), max_(std::move(max)) {
  if (min_.size() != max_.size()) throw std::invalid_argument("RangeScaler: min/max size");
  if (!(upper_ > lower_)) throw std::invalid_argument("RangeScaler: upper must exceed lower");
}

RangeScaler RangeScaler::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open range file");
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(line);
  }
  std::size_t k = 0;
  if (k < lines.size() && lines[k].rfind('y', 0) == 0) k += 3;  // target scaling section
  if (k >= lines.size() || lines[k].rfind('x', 0) != 0)
    fail(path, "not an svm-scale range file (no 'x' line)");
  ++k;
  double lower = 0.0, upper = 0.0;
  {
    if (k >= lines.size()) fail(path, "truncated range file (no bounds line)");
    std::istringstream ls(lines[k++]);
    std::string a, b, extra;
    if (!(ls >> a >> b) || (ls >> extra) || !parseDouble(a, lower) || !parseDouble(b, upper) ||
        !(upper > lower))
      fail(path, "bad 'lower upper' line");
  }
  std::vector<double> mins, maxs;
  for (; k < lines.size(); ++k) {
    std::istringstream ls(lines[k]);
    std::string a, b, c, extra;
    double idx = 0.0, mn = 0.0, mx = 0.0;
    if (!(ls >> a >> b >> c) || (ls >> extra) || !parseDouble(a, idx) || !parseDouble(b, mn) ||
        !parseDouble(c, mx))
      fail(path,
           "line " + std::to_string(k + 1) + ": expected 'index min max' with finite numbers");
    if (idx !=
        static_cast<double>(mins.size() + 1))  // compared as double: a cast of -3 would be UB
      fail(path, "line " + std::to_string(k + 1) + ": feature index " + a +
                     " out of order (expected " + std::to_string(mins.size() + 1) + ")");
    if (mx < mn) fail(path, "line " + std::to_string(k + 1) + ": max < min");
    mins.push_back(mn);
    maxs.push_back(mx);
  }
  if (mins.empty()) fail(path, "range file lists no features");
  return RangeScaler(lower, upper, std::move(mins), std::move(maxs));
}

RangeScaler RangeScaler::fit(const FeatureMatrix& data, double lower, double upper) {
  std::vector<double> mn(static_cast<std::size_t>(data.cols())), mx(mn.size());
  for (Eigen::Index j = 0; j < data.cols(); ++j) {
    mn[static_cast<std::size_t>(j)] = data.rows() ? data.col(j).minCoeff() : 0.0;
    mx[static_cast<std::size_t>(j)] = data.rows() ? data.col(j).maxCoeff() : 0.0;
  }
  return RangeScaler(lower, upper, std::move(mn), std::move(mx));
}

void RangeScaler::save(const std::string& path) const {
  std::ofstream out(path);
  if (!out) fail(path, "cannot write range file");
  out << std::setprecision(17) << "x\n" << lower_ << ' ' << upper_ << '\n';
  for (std::size_t i = 0; i < min_.size(); ++i)
    out << i + 1 << ' ' << min_[i] << ' ' << max_[i] << '\n';
  if (!out) fail(path, "write failed");
}

double RangeScaler::scale(int feature, double value) const {
  const double mn = min_[static_cast<std::size_t>(feature)];
  const double mx = max_[static_cast<std::size_t>(feature)];
  if (mx == mn) return 0.0;  // svm-scale omits the feature: 0 in libsvm's sparse format
  if (value == mn) return lower_;
  if (value == mx) return upper_;
  return lower_ + (upper_ - lower_) * (value - mn) / (mx - mn);
}

void RangeScaler::affine(Eigen::RowVectorXd& mul, Eigen::RowVectorXd& add) const {
  mul = Eigen::RowVectorXd::Zero(featureCount());
  add = Eigen::RowVectorXd::Zero(featureCount());
  for (int j = 0; j < featureCount(); ++j) {
    const double mn = min_[static_cast<std::size_t>(j)], mx = max_[static_cast<std::size_t>(j)];
    if (mx == mn) continue;  // svm-scale omits the feature
    mul[j] = (upper_ - lower_) / (mx - mn);
    add[j] = lower_ - mn * mul[j];
  }
}

void RangeScaler::apply(FeatureMatrix& data) const {
  if (data.cols() != featureCount())
    throw std::invalid_argument("RangeScaler: " + std::to_string(data.cols()) +
                                " features given, range file has " +
                                std::to_string(featureCount()));
  for (Eigen::Index i = 0; i < data.rows(); ++i)
    for (Eigen::Index j = 0; j < data.cols(); ++j)
      data(i, j) = scale(static_cast<int>(j), data(i, j));
}

// -------------------------------------------------------------- SvmClassifier
SvmClassifier::SvmClassifier(const std::string& model_path, const std::string& range_path,
                             int expected_features)
    : scaler_(RangeScaler::load(range_path)) {
  if (scaler_.featureCount() != expected_features)
    fail(range_path, "lists " + std::to_string(scaler_.featureCount()) +
                         " features but the feature file has " + std::to_string(expected_features) +
                         " (mismatched model)");
  const SvmModelFile file = readSvmModelFile(model_path, expected_features);
  if (file.labels[0] != 1 && file.labels[1] != 1)
    fail(model_path, "no class labelled +1 (graspable)");
  sign_ = file.labels[0] == 1 ? 1.0 : -1.0;
  rbf_ = file.kernel == SvmModelFile::Kernel::kRbf;
  gamma_ = file.gamma;
  rho_ = file.rho;
  const int m = file.supportVectorCount();
  sv_.setZero(m, expected_features);
  coef_.resize(m);
  for (int i = 0; i < m; ++i) {
    coef_[i] = static_cast<float>(file.coef[i]);
    for (std::size_t k = file.row_start[i]; k < file.row_start[i + 1]; ++k)
      sv_(i, file.entries[k].index - 1) = static_cast<float>(file.entries[k].value);
  }
  dots_ = DotKernel(sv_.data(), m, expected_features);
  // Padded to the kernel's width; padding has coefficient 0.
  coef_.conservativeResize(dots_.padded());
  coef_.tail(dots_.padded() - m).setZero();
  neg_g_sv_sq_ = Eigen::ArrayXf::Zero(dots_.padded());
  neg_g_sv_sq_.head(m) = -static_cast<float>(gamma_) * sv_.rowwise().squaredNorm().array();
  scaler_.affine(scale_mul_, scale_add_);
  if (file.kernel == SvmModelFile::Kernel::kLinear) setLinearWeights(file, model_path);
  libsvm_ = std::make_unique<LibsvmModel>(file);
}

// sum_i coef_i <s_i, scaled> = <w, raw * mul + add>: one weight vector on the raw features and
// a constant, whatever the number of SVs.
void SvmClassifier::setLinearWeights(const SvmModelFile& file, const std::string& model_path) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(featureCount());
  for (int i = 0; i < file.supportVectorCount(); ++i)
    for (std::size_t k = file.row_start[i]; k < file.row_start[i + 1]; ++k)
      w[file.entries[k].index - 1] += file.coef[i] * file.entries[k].value;
  linear_w_ = w.cwiseProduct(scale_mul_.transpose());
  linear_b_ = w.dot(scale_add_.transpose()) - rho_;
  if (!linear_w_.allFinite() || !std::isfinite(linear_b_))
    fail(model_path, "linear weights are not finite");
}

SvmClassifier::~SvmClassifier() = default;
void SvmClassifier::decide(const FeatureRows& raw, Eigen::VectorXd& out) const {
  if (raw.cols() != featureCount())
    throw std::invalid_argument("SvmClassifier: " + std::to_string(raw.cols()) +
                                " features given, model has " + std::to_string(featureCount()));
  if (linear_w_.size() > 0) {
    out.noalias() = raw * linear_w_;
    out = sign_ * (out.array() + linear_b_).matrix();
    return;
  }
  if (!rbf_) {
    FeatureMatrix x = raw;
    scaler_.apply(x);
    decideWithLibsvm(x, out);
    return;
  }
  // Per-thread scratch, reused across calls: no allocation or clearing per batch.
  thread_local MatrixXfRow xf;
  thread_local std::vector<float> dots;
  if (xf.rows() < raw.rows() || xf.cols() != raw.cols()) xf.resize(raw.rows(), raw.cols());
  for (Eigen::Index i = 0; i < raw.rows(); ++i)
    xf.row(i) = (raw.row(i).array() * scale_mul_.array() + scale_add_.array()).cast<float>();
  // exp(-g |x - s|^2) with |x - s|^2 = |x|^2 + |s|^2 - 2 x.s. Windows go through in chunks so
  // that the chunk's dot products stay in cache.
  constexpr int kChunk = 128;
  const int n = static_cast<int>(raw.rows()), mp = dots_.padded();
  if (dots.size() < static_cast<std::size_t>(kChunk) * mp)
    dots.resize(static_cast<std::size_t>(kChunk) * mp);
  const float g = static_cast<float>(gamma_);
  float g_x_sq[kChunk];
  out.resize(n);
  for (int i0 = 0; i0 < n; i0 += kChunk) {
    const int len = std::min(kChunk, n - i0);
    const float* xc = xf.data() + static_cast<std::size_t>(i0) * xf.cols();
    dots_.dotProducts(xc, len, dots.data());
    for (int i = 0; i < len; ++i) g_x_sq[i] = g * xf.row(i0 + i).squaredNorm();
    dots_.rbfSums(dots.data(), len, coef_.data(), neg_g_sv_sq_.data(), 2.0f * g, g_x_sq,
                  out.data() + i0);
  }
  out = sign_ * (out.array() - rho_).matrix();
}

void SvmClassifier::decideWithLibsvm(const FeatureMatrix& scaled, Eigen::VectorXd& out) const {
  out.resize(scaled.rows());
  std::vector<svm_node> nodes(static_cast<std::size_t>(scaled.cols()) + 1);
  for (Eigen::Index i = 0; i < scaled.rows(); ++i) {
    std::size_t n = 0;
    for (Eigen::Index j = 0; j < scaled.cols(); ++j) {
      if (scaled(i, j) == 0.0) continue;  // sparse, as svm-scale writes it
      nodes[n].index = static_cast<int>(j) + 1;
      nodes[n].value = scaled(i, j);
      ++n;
    }
    nodes[n].index = -1;
    double dec = 0.0;
    svm_predict_values(&libsvm_->model, nodes.data(), &dec);
    out[i] = sign_ * dec;
  }
}

CascadeClassifier::CascadeClassifier(std::shared_ptr<const Classifier> first,
                                     std::shared_ptr<const Classifier> full)
    : first_(std::move(first)), full_(std::move(full)) {
  if (!first_ || !full_) throw std::invalid_argument("CascadeClassifier: null stage");
  if (first_->featureCount() != full_->featureCount())
    throw std::invalid_argument(
        "CascadeClassifier: first stage has " + std::to_string(first_->featureCount()) +
        " features, the full classifier " + std::to_string(full_->featureCount()));
}

namespace {

// `classifier` on the rows `listed` of `raw`, written to out[listed[k]].
void decideRows(const Classifier& classifier, const FeatureRows& raw,
                const std::vector<Eigen::Index>& listed, Eigen::VectorXd& out) {
  if (listed.empty()) return;
  // Per-thread scratch, grown once: the listed rows and their values.
  thread_local FeatureMatrix rows;
  thread_local Eigen::VectorXd values;
  const Eigen::Index m = static_cast<Eigen::Index>(listed.size());
  if (rows.rows() < m || rows.cols() != raw.cols())
    rows.resize(std::max(m, rows.rows()), raw.cols());
  for (Eigen::Index k = 0; k < m; ++k) rows.row(k) = raw.row(listed[static_cast<std::size_t>(k)]);
  classifier.decide(rows.topRows(m), values);
  for (Eigen::Index k = 0; k < m; ++k) out[listed[static_cast<std::size_t>(k)]] = values[k];
}

}  // namespace

void Classifier::decideProvisional(const FeatureRows& raw, Eigen::VectorXd& out,
                                   std::vector<Eigen::Index>* provisional) const {
  decide(raw, out);
  provisional->clear();
}

void Classifier::decideListed(const FeatureRows& raw, const std::vector<Eigen::Index>& listed,
                              Eigen::VectorXd& out) const {
  decideRows(*this, raw, listed, out);
}

void CascadeClassifier::decide(const FeatureRows& raw, Eigen::VectorXd& out) const {
  thread_local std::vector<Eigen::Index> rejected;  // per-thread scratch, grown once
  decideProvisional(raw, out, &rejected);
}

void CascadeClassifier::decideProvisional(const FeatureRows& raw, Eigen::VectorXd& out,
                                          std::vector<Eigen::Index>* provisional) const {
  first_->decide(raw, out);
  thread_local std::vector<Eigen::Index> pass;  // per-thread scratch, grown once
  pass.clear();
  provisional->clear();
  for (Eigen::Index i = 0; i < out.size(); ++i) (out[i] > 0.0 ? pass : *provisional).push_back(i);
  decideListed(raw, pass, out);
}

void CascadeClassifier::decideListed(const FeatureRows& raw,
                                     const std::vector<Eigen::Index>& listed,
                                     Eigen::VectorXd& out) const {
  decideRows(*full_, raw, listed, out);
}

ModelFiles ModelFiles::inFolder(const std::string& dir) {
  return {dir + "/features.txt", dir + "/range.txt", dir + "/model.svm", dir + "/prefilter.svm",
          dir + "/model.trees"};
}

std::shared_ptr<const Classifier> loadClassifier(const ModelFiles& files, int expected_features,
                                                 bool use_prefilter) {
  std::shared_ptr<const Classifier> full;
  if (std::ifstream(files.trees).good())
    full = std::make_shared<TreeClassifier>(files.trees, expected_features);
  else
    full = std::make_shared<SvmClassifier>(files.model, files.range, expected_features);
  if (!use_prefilter || !std::ifstream(files.prefilter).good()) return full;
  return std::make_shared<CascadeClassifier>(
      std::make_shared<SvmClassifier>(files.prefilter, files.range, expected_features), full);
}

}  // namespace haf_grasp
