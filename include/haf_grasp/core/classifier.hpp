// Grasp classifier interface and the libsvm back end (section 4.1).
#pragma once

#include "haf_grasp/core/dot_kernel.hpp"
#include "haf_grasp/core/features.hpp"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace haf_grasp {

struct SvmModelFile;

using FeatureRows = Eigen::Ref<const FeatureMatrix>;

/// Maps raw feature vectors to graspability decision values (> 0: graspable).
class Classifier {
 public:
  virtual ~Classifier() = default;
  /// Number of features each row must have.
  virtual int featureCount() const = 0;
  /// Decision value of every row of `raw` (unscaled features) into `out` (resized).
  /// Must be thread safe: several search threads call it concurrently.
  virtual void decide(const FeatureRows& raw, Eigen::VectorXd& out) const = 0;

  /// What the grasp search calls: a value for every row of `raw` into `out` (resized), some of
  /// which may be provisional (a cheaper stage's, <= 0); their row indices go to `provisional`
  /// (cleared first, ascending). The search asks decideListed() for the final value of the
  /// provisional rows it needs. Default: decide(), nothing provisional. Thread safe like decide().
  virtual void decideProvisional(const FeatureRows& raw, Eigen::VectorXd& out,
                                 std::vector<Eigen::Index>* provisional) const;
  /// Final values of the rows `listed` of `raw` only: out[listed[k]] gets its value, the other
  /// entries of `out` (sized like raw) are left as they are. Thread safe like decide().
  virtual void decideListed(const FeatureRows& raw, const std::vector<Eigen::Index>& listed,
                            Eigen::VectorXd& out) const;
  /// Whether decideProvisional() can leave rows provisional (the search then keeps every
  /// row's features for decideListed()). Default: false.
  virtual bool mayBeProvisional() const { return false; }
};

/// Feature scaling with svm-scale's semantics and range-file format.
class RangeScaler {
 public:
  RangeScaler() = default;
  RangeScaler(double lower, double upper, std::vector<double> min, std::vector<double> max);

  /// Reads an svm-scale range file ("x", "lower upper", then "index min max" lines; an optional
  /// leading "y" section is skipped). Indices must be 1..n with no gaps; n = featureCount().
  /// @throw std::runtime_error naming the file and the problem.
  static RangeScaler load(const std::string& path);
  /// Computes the range of each column of `data` (lower/upper = target interval).
  static RangeScaler fit(const FeatureMatrix& data, double lower = -1.0, double upper = 1.0);
  /// Writes a range file svm-scale -r can read. @throw std::runtime_error on I/O failure.
  void save(const std::string& path) const;

  int featureCount() const { return static_cast<int>(min_.size()); }
  /// svm-scale's rule: min -> lower, max -> upper, else linear; min == max -> 0 (omitted).
  double scale(int feature, double value) const;
  /// Scales every row in place. @throw std::invalid_argument on a column-count mismatch.
  void apply(FeatureMatrix& data) const;
  /// The same map as one multiply-add per feature, scaled = raw * mul + add (mul = add = 0
  /// for a constant feature); equal to scale() up to rounding, for batched evaluation.
  void affine(Eigen::RowVectorXd& mul, Eigen::RowVectorXd& add) const;

  double lower() const { return lower_; }
  double upper() const { return upper_; }
  const std::vector<double>& min() const { return min_; }
  const std::vector<double>& max() const { return max_; }

 private:
  double lower_ = -1.0;
  double upper_ = 1.0;
  std::vector<double> min_, max_;
};

/// libsvm two-class model, evaluated in-process. Loads the model once; RBF models are
/// evaluated in batches: single-precision SIMD passes for all window/support-vector dot
/// products, then a fused exp-and-sum per window (decision values equal svm_predict_values up to
/// float rounding, |error| < 1e-4 * (1 + sum|coef|) in practice; see classifier_test). Linear
/// models collapse to one weight vector (a dot product per row); other kernels go through libsvm
/// row by row. The model file is read by readSvmModelFile (svm_model_file.hpp), not by libsvm.
class SvmClassifier : public Classifier {
 public:
  /// @param expected_features the feature-file size the model must match.
  /// @throw std::runtime_error naming the file and the problem (unreadable, truncated, NaN,
  ///        not two-class, no label +1, feature count mismatch...).
  SvmClassifier(const std::string& model_path, const std::string& range_path,
                int expected_features);
  ~SvmClassifier() override;
  SvmClassifier(const SvmClassifier&) = delete;
  SvmClassifier& operator=(const SvmClassifier&) = delete;

  int featureCount() const override { return scaler_.featureCount(); }
  void decide(const FeatureRows& raw, Eigen::VectorXd& out) const override;

  /// libsvm's own per-row evaluation of already scaled rows (the reference for tests).
  void decideWithLibsvm(const FeatureMatrix& scaled, Eigen::VectorXd& out) const;
  const RangeScaler& scaler() const { return scaler_; }
  int supportVectorCount() const { return static_cast<int>(sv_.rows()); }
  double coefficientSum() const { return coef_.abs().sum(); }
  /// Forces one kernel implementation (tests compare them against libsvm).
  void setKernelImplementation(DotKernel::Impl impl) { dots_.setImplementation(impl); }
  bool isRbf() const { return rbf_; }

 private:
  struct LibsvmModel;  // the parsed model in libsvm's form, for svm_predict_values
  void setLinearWeights(const SvmModelFile& file, const std::string& model_path);

  std::unique_ptr<LibsvmModel> libsvm_;
  RangeScaler scaler_;
  bool rbf_ = false;
  double gamma_ = 0.0;
  double rho_ = 0.0;
  double sign_ = 1.0;  // +1 if libsvm's first label is the graspable class (+1)
  using MatrixXfRow = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  MatrixXfRow sv_;                            // support vectors, dense
  Eigen::ArrayXf coef_;                       // their coefficients (padded with 0)
  Eigen::ArrayXf neg_g_sv_sq_;                // -gamma * |s|^2 (padded with 0)
  Eigen::RowVectorXd scale_mul_, scale_add_;  // scaled = raw * mul + add (the range file)
  Eigen::VectorXd linear_w_;  // linear kernel: (sum_i coef_i s_i) * mul (empty otherwise)
  double linear_b_ = 0.0;     // and its constant: (sum_i coef_i s_i) . add - rho
  DotKernel dots_;            // all window . support-vector products
};

/// Two-stage classifier for detection speed. A cheap first stage sees every row; rows it
/// rejects (decision <= 0) keep its decision value and never reach the full classifier, the
/// others get the full classifier's value. The grasp search uses positive decisions only
/// (eq. 5 weights indicators and margins of graspable windows), so the search is unchanged
/// wherever the first stage passes every window the full classifier calls graspable; the
/// training pipeline calibrates it to pass 99.9 % of them (haf_train, prefilter.svm).
class CascadeClassifier : public Classifier {
 public:
  /// @throw std::invalid_argument if a stage is null or their feature counts differ.
  CascadeClassifier(std::shared_ptr<const Classifier> first,
                    std::shared_ptr<const Classifier> full);
  int featureCount() const override { return full_->featureCount(); }
  void decide(const FeatureRows& raw, Eigen::VectorXd& out) const override;
  /// The first stage's values; the rows it rejects are provisional.
  void decideProvisional(const FeatureRows& raw, Eigen::VectorXd& out,
                         std::vector<Eigen::Index>* provisional) const override;
  /// The full classifier on the rows @p listed of @p raw only.
  void decideListed(const FeatureRows& raw, const std::vector<Eigen::Index>& listed,
                    Eigen::VectorXd& out) const override;
  bool mayBeProvisional() const override { return true; }
  const Classifier& first() const { return *first_; }
  const Classifier& full() const { return *full_; }

 private:
  std::shared_ptr<const Classifier> first_, full_;
};

/// The files of a model folder: features.txt, then either model.trees (gradient-boosted trees,
/// tree_ensemble.hpp) or range.txt and model.svm, and the optional first stage prefilter.svm (a
/// libsvm model on the range-scaled features, threshold folded into rho).
struct ModelFiles {
  std::string features, range, model, prefilter, trees;
  static ModelFiles inFolder(const std::string& dir);
};

/// The classifier of a model folder: its trees if it has a model.trees, else its SVM; behind
/// the first stage when the folder has a prefilter.svm and @p use_prefilter is set
/// (CascadeClassifier).
/// @throw std::runtime_error naming the file and the problem.
std::shared_ptr<const Classifier> loadClassifier(const ModelFiles& files, int expected_features,
                                                 bool use_prefilter = true);

}  // namespace haf_grasp
