#include "haf_grasp/core/classifier.hpp"
#include "haf_grasp/core/svm_model_file.hpp"

#include "test_util.hpp"

#include <gtest/gtest.h>
#include <svm.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>

using namespace haf_grasp;

namespace {

std::string tempDir() {
  static const std::string d = test::scratchDir("haf_classifier_test");
  return d;
}

void quiet(const char*) {}

// Trains a small RBF model with libsvm on a known rule and writes model + range files.
struct SmallModel {
  std::string model = tempDir() + "/model.svm", range = tempDir() + "/range.txt";
  int d = 6;
  SmallModel() {
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 2.0);
    FeatureMatrix x(300, d);
    std::vector<double> y(300);
    for (int i = 0; i < 300; ++i) {
      for (int j = 0; j < d; ++j) x(i, j) = n(rng) * (j + 1);
      x(i, 4) = 7.0;  // constant feature: svm-scale semantics give 0
      y[static_cast<std::size_t>(i)] = (x(i, 0) + 0.5 * x(i, 1) - 0.2 * x(i, 2) > 0.3) ? 1 : 0;
    }
    // Negatives labelled 0 and seen first: libsvm's first label is then 0 (it only reorders
    // the pair -1/+1), so decision values have the opposite sign of "graspable".
    y[0] = 0;
    const RangeScaler scaler = RangeScaler::fit(x);
    scaler.save(range);
    FeatureMatrix xs = x;
    scaler.apply(xs);
    std::vector<std::vector<svm_node>> rows(300);
    std::vector<svm_node*> ptr;
    for (int i = 0; i < 300; ++i) {
      for (int j = 0; j < d; ++j)
        if (xs(i, j) != 0.0) rows[static_cast<std::size_t>(i)].push_back({j + 1, xs(i, j)});
      rows[static_cast<std::size_t>(i)].push_back({-1, 0});
      ptr.push_back(rows[static_cast<std::size_t>(i)].data());
    }
    svm_problem prob{300, y.data(), ptr.data()};
    svm_parameter p{};
    p.svm_type = C_SVC;
    p.kernel_type = RBF;
    p.gamma = 0.4;
    p.C = 10;
    p.cache_size = 50;
    p.eps = 1e-4;
    p.shrinking = 1;
    svm_set_print_string_function(&quiet);
    svm_model* m = svm_train(&prob, &p);
    svm_save_model(model.c_str(), m);
    svm_free_and_destroy_model(&m);
  }
};

const SmallModel& smallModel() {
  static const SmallModel m;
  return m;
}

std::string writeFile(const std::string& name, const std::string& text) {
  return test::writeFile(tempDir(), name, text);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string loadError(const std::string& model, const std::string& range, int d) {
  try {
    SvmClassifier c(model, range, d);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(RangeScaler, FollowsSvmScaleFormula) {
  const RangeScaler s(-1.0, 1.0, {0.0, 2.0, 5.0}, {10.0, 2.0, 6.0});
  EXPECT_DOUBLE_EQ(s.scale(0, 0.0), -1.0);  // min -> lower
  EXPECT_DOUBLE_EQ(s.scale(0, 10.0), 1.0);  // max -> upper
  EXPECT_DOUBLE_EQ(s.scale(0, 2.5), -1.0 + 2.0 * 2.5 / 10.0);
  EXPECT_DOUBLE_EQ(s.scale(0, 15.0), 2.0);   // svm-scale does not clip
  EXPECT_DOUBLE_EQ(s.scale(1, 123.0), 0.0);  // min == max: feature omitted -> 0
  EXPECT_DOUBLE_EQ(s.scale(2, 5.5), 0.0);
  const RangeScaler t(0.0, 1.0, {-2.0}, {2.0});
  EXPECT_DOUBLE_EQ(t.scale(0, 1.0), 0.75);
}

TEST(RangeScaler, ReadsSvmScaleFilesAndRejectsBadOnes) {
  const RangeScaler s =
      RangeScaler::load(writeFile("r1.txt", "y\n-1 1\n0 5\nx\n0 1\n1 -3 3\n2 0 0.5\n"));
  ASSERT_EQ(s.featureCount(), 2);
  EXPECT_DOUBLE_EQ(s.lower(), 0.0);
  EXPECT_DOUBLE_EQ(s.scale(0, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(s.scale(1, 0.25), 0.5);
  auto err = [](const std::string& text) {
    try {
      RangeScaler::load(writeFile("bad.txt", text));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string p = tempDir() + "/bad.txt";
  EXPECT_EQ(err("hello\n"), p + ": not an svm-scale range file (no 'x' line)");
  EXPECT_EQ(err("x\n-1 1\n1 0 nan\n"),
            p + ": line 3: expected 'index min max' with finite numbers");
  EXPECT_EQ(err("x\n-1 1\n2 0 1\n"), p + ": line 3: feature index 2 out of order (expected 1)");
  EXPECT_EQ(err("x\n-1 1\n"), p + ": range file lists no features");
  EXPECT_EQ(err("x\n"), p + ": truncated range file (no bounds line)");
}

TEST(SvmClassifier, BatchedDecisionEqualsSvmPredictValues) {
  const SmallModel& sm = smallModel();
  SvmClassifier c(sm.model, sm.range, sm.d);
  ASSERT_TRUE(c.isRbf());
  svm_model* ref = svm_load_model(sm.model.c_str());
  ASSERT_NE(ref, nullptr);
  int labels[2];
  svm_get_labels(ref, labels);
  ASSERT_EQ(labels[0], 0);  // the classifier must flip libsvm's sign

  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 3.0);
  FeatureMatrix raw(333, sm.d);  // not a multiple of any block size
  for (int i = 0; i < raw.rows(); ++i)
    for (int j = 0; j < sm.d; ++j) raw(i, j) = n(rng) * (j + 1);
  Eigen::VectorXd fast;
  c.decide(raw, fast);
  std::vector<std::pair<const char*, Eigen::VectorXd>> impls;
  for (auto impl : {DotKernel::Impl::kPortable, DotKernel::Impl::kAvx2, DotKernel::Impl::kAvx512}) {
    if (!DotKernel::supported(impl)) continue;
    c.setKernelImplementation(impl);
    impls.emplace_back(impl == DotKernel::Impl::kPortable ? "portable"
                       : impl == DotKernel::Impl::kAvx2   ? "avx2"
                                                          : "avx512",
                       Eigen::VectorXd());
    c.decide(raw, impls.back().second);
  }
  c.setKernelImplementation(DotKernel::Impl::kAuto);
  std::cout << "kernel in use: " << DotKernel::implementation() << "\n";

  int agree = 0;
  for (int i = 0; i < raw.rows(); ++i) {
    // Independent svm-scale: value -> lower + (upper-lower)(v-min)/(max-min), skip min == max.
    std::vector<svm_node> nodes;
    for (int j = 0; j < sm.d; ++j) {
      const double mn = c.scaler().min()[j], mx = c.scaler().max()[j];
      if (mn == mx) continue;
      const double v = raw(i, j) == mn   ? -1.0
                       : raw(i, j) == mx ? 1.0
                                         : -1.0 + 2.0 * (raw(i, j) - mn) / (mx - mn);
      nodes.push_back({j + 1, v});
    }
    nodes.push_back({-1, 0});
    double dec = 0;
    svm_predict_values(ref, nodes.data(), &dec);
    const double expected = -dec;  // first label is 0 (not graspable)
    const double tol = 1e-5 * (1.0 + c.coefficientSum());
    EXPECT_NEAR(fast[i], expected, tol) << "row " << i;
    for (const auto& [name, values] : impls)
      EXPECT_NEAR(values[i], expected, tol) << name << " row " << i;
    agree += (fast[i] > 0) == (expected > 0);
    EXPECT_EQ(svm_predict(ref, nodes.data()) > 0, expected > 0);
  }
  EXPECT_EQ(agree, raw.rows());
  // The libsvm fallback path gives the same numbers.
  FeatureMatrix scaled = raw;
  c.scaler().apply(scaled);
  Eigen::VectorXd lib;
  c.decideWithLibsvm(scaled, lib);
  EXPECT_LT((lib - fast).cwiseAbs().maxCoeff(), 1e-5 * (1.0 + c.coefficientSum()));
  svm_free_and_destroy_model(&ref);
}

TEST(SvmClassifier, RefusesCorruptOrMismatchedFiles) {
  const SmallModel& sm = smallModel();
  const std::string text = readFile(sm.model);
  // Truncated: drop the last support-vector lines.
  const std::string truncated = writeFile("trunc.svm", text.substr(0, text.size() * 2 / 3));
  EXPECT_NE(loadError(truncated, sm.range, sm.d).find("(truncated?)"), std::string::npos)
      << loadError(truncated, sm.range, sm.d);
  EXPECT_EQ(
      loadError(writeFile("garbage.svm", "\x7f\x45LF garbage\n"), sm.range, sm.d),
      tempDir() + "/garbage.svm: line 1: unknown header line '\x7f\x45LF' (not a libsvm model?)");
  std::string nan_text = text;
  const auto sv = nan_text.find("SV\n");
  nan_text.replace(nan_text.find(":", sv), 1, ":nan ");
  EXPECT_NE(loadError(writeFile("nan.svm", nan_text), sm.range, sm.d)
                .find("support vector 1: value 'nan' is not a finite number"),
            std::string::npos);
  // Model uses 6 features; a feature file of 3 does not match it.
  const std::string r3 = writeFile("r3.txt", "x\n-1 1\n1 0 1\n2 0 1\n3 0 1\n");
  EXPECT_NE(loadError(sm.model, r3, 3).find("(mismatched model)"), std::string::npos);
  EXPECT_EQ(loadError(sm.model, sm.range, 8),
            sm.range + ": lists 6 features but the feature file has 8 (mismatched model)");
  EXPECT_EQ(loadError(tempDir() + "/missing.svm", sm.range, sm.d),
            tempDir() + "/missing.svm: cannot open SVM model");
}

TEST(SvmClassifier, LinearModelCollapsesToOneWeightVector) {
  // Range: every feature in [0, 2] -> [-1, 1], i.e. scaled = raw - 1.
  const std::string range = writeFile("lin_range.txt", "x\n-1 1\n1 0 2\n2 0 2\n3 0 2\n");
  // w = 0.5 (1, 2, 0) - 0.25 (2, 0, 4) = (0, 1, -1); decision = w . scaled - rho, rho = 0.5.
  const std::string model =
      writeFile("lin.svm",
                "svm_type c_svc\nkernel_type linear\nnr_class 2\ntotal_sv 2\nrho 0.5\n"
                "label 1 -1\nnr_sv 1 1\nSV\n0.5 1:1 2:2\n-0.25 1:2 3:4\n");
  SvmClassifier c(model, range, 3);
  FeatureMatrix raw(3, 3);
  raw << 1, 2, 0,  // scaled (0, 1, -1): 1 + 1 - 0.5 = 1.5
      2, 0, 2,     // scaled (1, -1, 1): -1 - 1 - 0.5 = -2.5
      1, 1, 1;     // scaled (0, 0, 0): -0.5
  Eigen::VectorXd out, ref;
  c.decide(raw, out);
  ASSERT_EQ(out.size(), 3);
  EXPECT_NEAR(out[0], 1.5, 1e-12);
  EXPECT_NEAR(out[1], -2.5, 1e-12);
  EXPECT_NEAR(out[2], -0.5, 1e-12);
  FeatureMatrix scaled = raw;
  c.scaler().apply(scaled);
  c.decideWithLibsvm(scaled, ref);
  EXPECT_LT((out - ref).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SvmClassifier, PolynomialAndSigmoidKernelsFollowLibsvmsFormulas) {
  // Identity scaling on [-1, 1]; SVs s1 = (1, 0) with coefficient 1, s2 = (0, 1) with -0.5;
  // rho 0.25; x = (0.5, 1): x.s1 = 0.5, x.s2 = 1.
  const std::string range = writeFile("id_range.txt", "x\n-1 1\n1 -1 1\n2 -1 1\n");
  const std::string sv =
      "nr_class 2\ntotal_sv 2\nrho 0.25\nlabel 1 -1\nnr_sv 1 1\nSV\n"
      "1 1:1\n-0.5 2:1\n";
  FeatureMatrix raw(1, 2);
  raw << 0.5, 1.0;
  Eigen::VectorXd out, ref;
  // Polynomial (gamma x.s + coef0)^degree: 1.25^2 - 0.5 * 1.5^2 - 0.25 = 0.1875.
  SvmClassifier poly(writeFile("poly.svm",
                               "svm_type c_svc\nkernel_type polynomial\ndegree 2\n"
                               "gamma 0.5\ncoef0 1\n" +
                                   sv),
                     range, 2);
  poly.decide(raw, out);
  EXPECT_NEAR(out[0], 0.1875, 1e-12);
  // Sigmoid tanh(gamma x.s + coef0).
  SvmClassifier sigmoid(
      writeFile("sigmoid.svm", "svm_type c_svc\nkernel_type sigmoid\ngamma 0.5\ncoef0 1\n" + sv),
      range, 2);
  sigmoid.decide(raw, out);
  EXPECT_NEAR(out[0], std::tanh(1.25) - 0.5 * std::tanh(1.5) - 0.25, 1e-12);
  // RBF exp(-gamma |x - s|^2): |x - s1|^2 = 1.25, |x - s2|^2 = 0.25.
  SvmClassifier rbf(writeFile("rbf2.svm", "svm_type c_svc\nkernel_type rbf\ngamma 0.5\n" + sv),
                    range, 2);
  rbf.decide(raw, out);
  EXPECT_NEAR(out[0], std::exp(-0.625) - 0.5 * std::exp(-0.125) - 0.25, 1e-6);
  // Labels "-1 1": libsvm's value is for -1, the classifier's for +1.
  std::string flipped = "svm_type c_svc\nkernel_type rbf\ngamma 0.5\n" + sv;
  flipped.replace(flipped.find("label 1 -1"), 10, "label -1 1");
  SvmClassifier rbf_flipped(writeFile("rbf_flipped.svm", flipped), range, 2);
  rbf_flipped.decide(raw, ref);
  EXPECT_NEAR(ref[0], -out[0], 1e-6);
}

TEST(SvmModelFile, ReadsWhatSvmSaveModelWritesAsLibsvmDoes) {
  const SmallModel& sm = smallModel();
  const SvmModelFile f = readSvmModelFile(sm.model, sm.d);
  svm_model* ref = svm_load_model(sm.model.c_str());
  ASSERT_NE(ref, nullptr);
  EXPECT_EQ(f.kernel, SvmModelFile::Kernel::kRbf);
  EXPECT_EQ(f.gamma, ref->param.gamma);
  EXPECT_EQ(f.rho, ref->rho[0]);
  EXPECT_EQ(f.labels[0], ref->label[0]);
  EXPECT_EQ(f.labels[1], ref->label[1]);
  EXPECT_EQ(f.nr_sv[0], ref->nSV[0]);
  EXPECT_EQ(f.nr_sv[1], ref->nSV[1]);
  ASSERT_EQ(f.supportVectorCount(), ref->l);
  ASSERT_EQ(f.row_start.size(), static_cast<std::size_t>(ref->l) + 1);
  for (int i = 0; i < ref->l; ++i) {
    EXPECT_EQ(f.coef[i], ref->sv_coef[0][i]) << "SV " << i;
    std::size_t k = f.row_start[i];
    for (const svm_node* p = ref->SV[i]; p->index != -1; ++p, ++k) {
      ASSERT_LT(k, f.row_start[i + 1]) << "SV " << i;
      EXPECT_EQ(f.entries[k].index, p->index);
      EXPECT_EQ(f.entries[k].value, p->value);
    }
    EXPECT_EQ(k, f.row_start[i + 1]) << "SV " << i;
  }
  svm_free_and_destroy_model(&ref);
}

TEST(SvmModelFile, RefusesMalformedHeadersNamingTheLine) {
  struct Case {
    std::string header, sv, expect;
  };
  const std::string ok_sv = "1 1:0.5\n-1 2:0.5\n";
  const std::string base = "nr_class 2\ntotal_sv 2\nrho 0\nlabel 1 -1\n";
  for (const Case& c : {
           Case{"kernel_type rbf\ngamma 1\n" + base + "nr_sv 1 1 1\n", ok_sv,
                "line 8: 'nr_sv' takes 2 value(s), found 3"},
           Case{"kernel_type rbf\n" + base + "nr_sv 1 1\n", ok_sv, "header lacks 'gamma'"},
           Case{"kernel_type rbf\ngamma 1\n" + base, ok_sv, "header lacks 'nr_sv'"},
           Case{"kernel_type polynomial\ngamma 1\ncoef0 0\n" + base + "nr_sv 1 1\n", ok_sv,
                "header lacks 'degree'"},
           Case{"kernel_type sigmoid\ngamma 1\n" + base + "nr_sv 1 1\n", ok_sv,
                "header lacks 'coef0'"},
           Case{"kernel_type precomputed\n" + base + "nr_sv 1 1\n", ok_sv,
                "line 2: kernel_type 'precomputed' is not linear, polynomial, rbf or sigmoid"},
           Case{"kernel_type rbf\ngamma 0\n" + base + "nr_sv 1 1\n", ok_sv,
                "line 3: gamma must be > 0"},
           Case{"kernel_type linear\n" + base + "nr_sv 2 1\n", ok_sv,
                "nr_sv 2 + 1 is not total_sv 2"},
           Case{"kernel_type linear\n" + base + "nr_sv 1 1\n", ok_sv + "1 1:1\n",
                "line 11: more support vectors than total_sv 2"},
           Case{"kernel_type linear\n" + base + "nr_sv 1 1\n", "1 2:0.5 1:0.5\n-1 2:0.5\n",
                "line 9: support vector 1: indices not increasing"},
           Case{"kernel_type linear\n" + base + "nr_sv 1 1\n", "1 1:0.5 2\n-1 2:0.5\n",
                "support vector 1: bad entry '2' (no ':')"},
       }) {
    const std::string path =
        writeFile("bad_header.svm", "svm_type c_svc\n" + c.header + "SV\n" + c.sv);
    const std::string error = loadError(path, writeFile("id2.txt", "x\n-1 1\n1 -1 1\n2 -1 1\n"), 2);
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.header << "\n -> " << error;
  }
  // label 0 1 (libsvm's first label 0) is fine; two equal labels are not.
  const std::string same = writeFile(
      "same_labels.svm", "svm_type c_svc\nkernel_type linear\n" + std::string("nr_class 2\n") +
                             "total_sv 2\nrho 0\nlabel 1 1\nnr_sv 1 1\nSV\n" + ok_sv);
  EXPECT_NE(loadError(same, writeFile("id2.txt", "x\n-1 1\n1 -1 1\n2 -1 1\n"), 2)
                .find("both classes have the same label"),
            std::string::npos);
}

namespace {
// A stage with a known decision rule that records how many rows it was asked about.
class RuleStage : public Classifier {
 public:
  RuleStage(int d, int column, double offset) : d_(d), column_(column), offset_(offset) {}
  int featureCount() const override { return d_; }
  void decide(const FeatureRows& raw, Eigen::VectorXd& out) const override {
    rows_seen += raw.rows();
    out = raw.col(column_).array() + offset_;
  }
  mutable long rows_seen = 0;

 private:
  int d_, column_;
  double offset_;
};
}  // namespace

TEST(CascadeClassifier, RejectedRowsKeepTheFirstStageValueAndNeverReachTheFullModel) {
  auto first = std::make_shared<RuleStage>(2, 0, 0.0);  // pass iff column 0 > 0
  auto full = std::make_shared<RuleStage>(2, 1, 10.0);  // column 1 + 10
  const CascadeClassifier cascade(first, full);
  FeatureMatrix x(5, 2);
  x << -1, 1,    // rejected: -1
      2, 3,      // passes: 13
      0, 5,      // 0 is not > 0: rejected, 0
      0.5, -20,  // passes: full says -10
      -3, 7;     // rejected: -3
  Eigen::VectorXd out;
  cascade.decide(x, out);
  ASSERT_EQ(out.size(), 5);
  EXPECT_DOUBLE_EQ(out[0], -1);
  EXPECT_DOUBLE_EQ(out[1], 13);
  EXPECT_DOUBLE_EQ(out[2], 0);
  EXPECT_DOUBLE_EQ(out[3], -10);
  EXPECT_DOUBLE_EQ(out[4], -3);
  EXPECT_EQ(first->rows_seen, 5);
  EXPECT_EQ(full->rows_seen, 2);
  // Nothing passes: the full model is not called at all.
  FeatureMatrix none(2, 2);
  none << -1, 0, -2, 0;
  cascade.decide(none, out);
  EXPECT_EQ(full->rows_seen, 2);
  EXPECT_DOUBLE_EQ(out[1], -2);
  EXPECT_THROW(CascadeClassifier(std::make_shared<RuleStage>(3, 0, 0.0), full),
               std::invalid_argument);
  EXPECT_THROW(CascadeClassifier(nullptr, full), std::invalid_argument);
}
