#include "haf_grasp/core/classifier.hpp"

#include <svm.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace haf_grasp {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

bool parseDouble(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(v);
}

// Checks a libsvm model file before libsvm's loader sees it: libsvm does not detect a
// truncated support-vector section or NaN values, and would read past its buffers.
void validateModelFile(const std::string& path, int expected_features) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open SVM model");
  std::string line;
  long total_sv = -1;
  int nr_class = -1;
  bool have_sv = false, have_rho = false, have_label = false;
  std::string kernel;
  std::set<std::string> seen;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key)) continue;
    if (key == "SV") {
      have_sv = true;
      break;
    }
    // libsvm allocates a header array each time its key appears and frees only the last.
    if (!seen.insert(key).second) fail(path, "'" + key + "' appears twice in the header");
    std::string value;
    std::vector<std::string> values;
    while (ls >> value) values.push_back(value);
    double v = 0.0;
    if (key == "svm_type") {
      if (values.size() != 1 || values[0] != "c_svc")
        fail(path, "svm_type must be c_svc (a two-class classifier)");
    } else if (key == "kernel_type") {
      if (values.size() != 1) fail(path, "bad kernel_type line");
      kernel = values[0];
    } else if (key == "nr_class") {
      // Compared as double before any cast: a cast of an out-of-range double is undefined.
      if (values.size() != 1 || !parseDouble(values[0], v)) fail(path, "bad nr_class");
      nr_class = v == 2.0 ? 2 : -1;
    } else if (key == "total_sv") {
      if (values.size() != 1 || !parseDouble(values[0], v) || !(v >= 1 && v <= 1e9))
        fail(path, "bad total_sv");
      total_sv = static_cast<long>(v);
    } else if (key == "rho" || key == "gamma" || key == "coef0" || key == "degree" ||
               key == "probA" || key == "probB" || key == "label" || key == "nr_sv") {
      if (values.empty()) fail(path, "'" + key + "' has no value");
      for (const auto& s : values)
        if (!parseDouble(s, v)) fail(path, "'" + key + "' has a non-numeric or NaN value");
      if (key == "rho") have_rho = true;
      if (key == "label") have_label = true;
      if (key == "gamma" && !(v > 0.0)) fail(path, "gamma must be > 0");
    } else {
      fail(path, "unknown header line '" + key + "' (not a libsvm model?)");
    }
  }
  if (!have_sv) fail(path, "no 'SV' section (truncated or not a libsvm model)");
  if (nr_class != 2) fail(path, "nr_class must be 2");
  if (total_sv < 1 || !have_rho || !have_label) fail(path, "header lacks total_sv, rho or label");
  if (kernel.empty()) fail(path, "header lacks kernel_type");
  long rows = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tok;
    if (!(ls >> tok)) continue;
    ++rows;
    double coef = 0.0;
    if (!parseDouble(tok, coef))
      fail(path, "support vector " + std::to_string(rows) + ": bad coefficient");
    int last = 0;
    while (ls >> tok) {
      const auto colon = tok.find(':');
      double idx = 0.0, val = 0.0;
      if (colon == std::string::npos || !parseDouble(tok.substr(0, colon), idx) ||
          !parseDouble(tok.substr(colon + 1), val))
        fail(path, "support vector " + std::to_string(rows) + ": bad entry '" + tok + "'");
      if (!(idx >= 1.0 && idx <= 2147483647.0))
        fail(path, "support vector " + std::to_string(rows) + ": feature index '" +
                       tok.substr(0, colon) + "' out of range");
      const int i = static_cast<int>(idx);
      if (i <= last)
        fail(path, "support vector " + std::to_string(rows) + ": indices not increasing");
      if (i > expected_features)
        fail(path, "support vector " + std::to_string(rows) + " uses feature " + std::to_string(i) +
                       " but the feature file has only " + std::to_string(expected_features) +
                       " (mismatched model)");
      last = i;
    }
  }
  if (rows != total_sv)
    fail(path, "expected " + std::to_string(total_sv) + " support vectors, found " +
                   std::to_string(rows) + " (truncated?)");
}

}  // namespace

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
  validateModelFile(model_path, expected_features);
  model_ = svm_load_model(model_path.c_str());
  if (!model_) fail(model_path, "libsvm could not load the model");
  // The destructor does not run when the constructor throws: free the model on a failure below.
  struct FreeOnThrow {
    svm_model*& model;
    bool armed = true;
    ~FreeOnThrow() {
      if (armed) svm_free_and_destroy_model(&model);
    }
  } guard{model_};
  if (svm_get_nr_class(model_) != 2) fail(model_path, "not a two-class model");
  int labels[2];
  svm_get_labels(model_, labels);
  if (labels[0] != 1 && labels[1] != 1) fail(model_path, "no class labelled +1 (graspable)");
  sign_ = labels[0] == 1 ? 1.0 : -1.0;
  rbf_ = model_->param.kernel_type == RBF;
  gamma_ = model_->param.gamma;
  rho_ = model_->rho[0];
  const int m = model_->l;
  sv_.setZero(m, expected_features);
  coef_.resize(m);
  for (int i = 0; i < m; ++i) {
    coef_[i] = static_cast<float>(model_->sv_coef[0][i]);
    for (const svm_node* p = model_->SV[i]; p->index != -1; ++p) {
      // libsvm's own reading can differ from validateModelFile's: check again what it read.
      if (p->index < 1 || p->index > expected_features)
        fail(model_path, "support vector feature index out of range");
      sv_(i, p->index - 1) = static_cast<float>(p->value);
    }
  }
  dots_ = DotKernel(sv_.data(), m, expected_features);
  // Padded to the kernel's width; padding has coefficient 0.
  coef_.conservativeResize(dots_.padded());
  coef_.tail(dots_.padded() - m).setZero();
  neg_g_sv_sq_ = Eigen::ArrayXf::Zero(dots_.padded());
  neg_g_sv_sq_.head(m) = -static_cast<float>(gamma_) * sv_.rowwise().squaredNorm().array();
  scaler_.affine(scale_mul_, scale_add_);
  if (model_->param.kernel_type == LINEAR) {
    // sum_i coef_i <s_i, scaled> = <w, raw * mul + add>: one weight vector on the raw features
    // and a constant, whatever the number of SVs.
    Eigen::VectorXd w = Eigen::VectorXd::Zero(expected_features);
    for (int i = 0; i < m; ++i)
      for (const svm_node* p = model_->SV[i]; p->index != -1; ++p)
        w[p->index - 1] += model_->sv_coef[0][i] * p->value;
    linear_w_ = w.cwiseProduct(scale_mul_.transpose());
    linear_b_ = w.dot(scale_add_.transpose()) - rho_;
    if (!linear_w_.allFinite() || !std::isfinite(linear_b_))
      fail(model_path, "linear weights are not finite");
  }
  guard.armed = false;
}

SvmClassifier::~SvmClassifier() {
  if (model_) svm_free_and_destroy_model(&model_);
}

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
    svm_predict_values(model_, nodes.data(), &dec);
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
  return {dir + "/features.txt", dir + "/range.txt", dir + "/model.svm", dir + "/prefilter.svm"};
}

std::shared_ptr<const Classifier> loadClassifier(const ModelFiles& files, int expected_features,
                                                 bool use_prefilter) {
  std::shared_ptr<const Classifier> svm =
      std::make_shared<SvmClassifier>(files.model, files.range, expected_features);
  if (!use_prefilter || !std::ifstream(files.prefilter).good()) return svm;
  return std::make_shared<CascadeClassifier>(
      std::make_shared<SvmClassifier>(files.prefilter, files.range, expected_features), svm);
}

}  // namespace haf_grasp
