#pragma once
/// Reading a libsvm model file (the text svm-train and svm_save_model write) without libsvm's
/// loader. libsvm's svm_load_model trusts its input: a NUL byte in a support-vector line makes
/// it call strtod on a null pointer, a repeated or misplaced header key leaks, and several
/// malformed headers read past its arrays. The model folder is user input, so it is parsed
/// here, strictly, and a bad file is refused with its line number.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace haf_grasp {

/// A two-class C-SVC model as the file states it.
struct SvmModelFile {
  enum class Kernel { kLinear, kPolynomial, kRbf, kSigmoid };
  struct Entry {
    int index = 0;  // feature, 1-based as in the file
    double value = 0.0;
  };

  Kernel kernel = Kernel::kRbf;
  int degree = 0;      // polynomial kernels only
  double gamma = 0.0;  // polynomial, RBF and sigmoid kernels
  double coef0 = 0.0;  // polynomial and sigmoid kernels
  double rho = 0.0;
  std::array<int, 2> labels{{0, 0}};   // the decision value is positive for labels[0]
  std::array<int, 2> nr_sv{{0, 0}};    // support vectors of each label, in file order
  std::vector<double> coef;            // one coefficient per support vector
  std::vector<Entry> entries;          // all support vectors' entries, row after row
  std::vector<std::size_t> row_start;  // support vector i is entries[row_start[i], row_start[i+1])

  int supportVectorCount() const { return static_cast<int>(coef.size()); }
};

/// Parses `path`. Every support-vector index must lie in [1, expected_features] and increase
/// along its row; every number must be finite; the header must hold each key once: svm_type
/// c_svc, kernel_type linear|polynomial|rbf|sigmoid, nr_class 2, total_sv, rho, label, nr_sv,
/// and the kernel's gamma / degree / coef0 (probA and probB are allowed and ignored).
/// @throw std::runtime_error "<path>: line N: <problem>" (or "<path>: <problem>").
SvmModelFile readSvmModelFile(const std::string& path, int expected_features);

}  // namespace haf_grasp
