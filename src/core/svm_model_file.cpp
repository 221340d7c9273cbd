#include "haf_grasp/core/svm_model_file.hpp"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace haf_grasp {
namespace {

class ModelText {
 public:
  explicit ModelText(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw std::runtime_error(path + ": cannot open SVM model");
  }

  /// The next line with a token on it, split into tokens; false at the end of the file.
  bool next(std::vector<std::string>& tokens) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_no_;
      if (line.find('\0') != std::string::npos) fail("NUL byte (not a text file?)");
      std::istringstream ls(line);
      tokens.clear();
      for (std::string t; ls >> t;) tokens.push_back(t);
      if (!tokens.empty()) return true;
    }
    if (in_.bad()) fail("read error");
    return false;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(path_ + ": line " + std::to_string(line_no_) + ": " + what);
  }
  [[noreturn]] void failFile(const std::string& what) const {
    throw std::runtime_error(path_ + ": " + what);
  }

  // `where` starts the message ("support vector 3: ").
  double number(const std::string& s, const std::string& where = "") const {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
      fail(where + "'" + s + "' is not a finite number");
    return v;
  }

  long integer(const std::string& s, long lo, long hi, const std::string& where = "") const {
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size()) fail(where + "'" + s + "' is not an integer");
    if (errno == ERANGE || v < lo || v > hi)
      fail(where + "'" + s + "' out of range [" + std::to_string(lo) + ", " + std::to_string(hi) +
           "]");
    return v;
  }

 private:
  std::string path_;
  std::ifstream in_;
  long line_no_ = 0;
};

SvmModelFile::Kernel kernelNamed(const ModelText& text, const std::string& name) {
  if (name == "linear") return SvmModelFile::Kernel::kLinear;
  if (name == "polynomial") return SvmModelFile::Kernel::kPolynomial;
  if (name == "rbf") return SvmModelFile::Kernel::kRbf;
  if (name == "sigmoid") return SvmModelFile::Kernel::kSigmoid;
  text.fail("kernel_type '" + name + "' is not linear, polynomial, rbf or sigmoid");
}

// The number of values each header key takes.
const std::map<std::string, std::size_t>& headerKeys() {
  static const std::map<std::string, std::size_t> keys = {
      {"svm_type", 1}, {"kernel_type", 1}, {"degree", 1},   {"gamma", 1},
      {"coef0", 1},    {"nr_class", 1},    {"total_sv", 1}, {"rho", 1},
      {"label", 2},    {"nr_sv", 2},       {"probA", 1},    {"probB", 1}};
  return keys;
}

void readHeaderLine(const ModelText& text, const std::vector<std::string>& t, SvmModelFile& m,
                    long& total_sv) {
  const std::string& key = t[0];
  if (key == "svm_type") {
    if (t[1] != "c_svc") text.fail("svm_type must be c_svc (a two-class classifier)");
  } else if (key == "kernel_type") {
    m.kernel = kernelNamed(text, t[1]);
  } else if (key == "degree") {
    m.degree = static_cast<int>(text.integer(t[1], 0, 100));
  } else if (key == "gamma") {
    m.gamma = text.number(t[1]);
    if (!(m.gamma > 0.0)) text.fail("gamma must be > 0");
  } else if (key == "coef0") {
    m.coef0 = text.number(t[1]);
  } else if (key == "nr_class") {
    if (t[1] != "2") text.fail("nr_class must be 2, not '" + t[1] + "'");
  } else if (key == "total_sv") {
    total_sv = text.integer(t[1], 1, 100000000);
  } else if (key == "rho") {
    m.rho = text.number(t[1]);
  } else if (key == "label" || key == "nr_sv") {
    auto& pair = key == "label" ? m.labels : m.nr_sv;
    const long lo = key == "label" ? INT_MIN : 0;
    for (int k = 0; k < 2; ++k) pair[k] = static_cast<int>(text.integer(t[k + 1], lo, INT_MAX));
  } else {  // probA, probB: probability estimates, not used here
    text.number(t[1]);
  }
}

// Reads up to the "SV" line; returns total_sv.
long readHeader(ModelText& text, SvmModelFile& m) {
  std::map<std::string, bool> seen;
  long total_sv = 0;
  bool have_sv = false;
  std::vector<std::string> t;
  while (!have_sv && text.next(t)) {
    if (t[0] == "SV") {
      if (t.size() != 1) text.fail("'SV' line has more on it");
      have_sv = true;
      continue;
    }
    const auto key = headerKeys().find(t[0]);
    if (key == headerKeys().end())
      text.fail("unknown header line '" + t[0] + "' (not a libsvm model?)");
    if (seen[t[0]]) text.fail("'" + t[0] + "' appears twice in the header");
    seen[t[0]] = true;
    if (t.size() != key->second + 1)
      text.fail("'" + t[0] + "' takes " + std::to_string(key->second) + " value(s), found " +
                std::to_string(t.size() - 1));
    readHeaderLine(text, t, m, total_sv);
  }
  if (!have_sv) text.failFile("no 'SV' section (truncated or not a libsvm model)");
  for (const char* k : {"svm_type", "kernel_type", "nr_class", "total_sv", "rho", "label", "nr_sv"})
    if (!seen[k]) text.failFile(std::string("header lacks '") + k + "'");
  using K = SvmModelFile::Kernel;
  if (m.kernel != K::kLinear && !seen["gamma"]) text.failFile("header lacks 'gamma'");
  if (m.kernel == K::kPolynomial && !seen["degree"]) text.failFile("header lacks 'degree'");
  if ((m.kernel == K::kPolynomial || m.kernel == K::kSigmoid) && !seen["coef0"])
    text.failFile("header lacks 'coef0'");
  if (m.labels[0] == m.labels[1]) text.failFile("both classes have the same label");
  if (static_cast<long>(m.nr_sv[0]) + m.nr_sv[1] != total_sv)
    text.failFile("nr_sv " + std::to_string(m.nr_sv[0]) + " + " + std::to_string(m.nr_sv[1]) +
                  " is not total_sv " + std::to_string(total_sv));
  return total_sv;
}

void readSupportVector(const ModelText& text, const std::vector<std::string>& t,
                       int expected_features, SvmModelFile& m) {
  const std::string row = "support vector " + std::to_string(m.coef.size() + 1);
  m.coef.push_back(text.number(t[0], row + ": coefficient "));
  m.row_start.push_back(m.entries.size());
  long last = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const auto colon = t[k].find(':');
    if (colon == std::string::npos) text.fail(row + ": bad entry '" + t[k] + "' (no ':')");
    const long index = text.integer(t[k].substr(0, colon), 1, INT_MAX, row + ": index ");
    if (index <= last) text.fail(row + ": indices not increasing");
    if (index > expected_features)
      text.fail(row + " uses feature " + std::to_string(index) + " but the feature file has only " +
                std::to_string(expected_features) + " (mismatched model)");
    last = index;
    m.entries.push_back(
        {static_cast<int>(index), text.number(t[k].substr(colon + 1), row + ": value ")});
  }
}

}  // namespace

SvmModelFile readSvmModelFile(const std::string& path, int expected_features) {
  ModelText text(path);
  SvmModelFile m;
  const long total_sv = readHeader(text, m);
  std::vector<std::string> t;
  while (text.next(t)) {
    if (static_cast<long>(m.coef.size()) == total_sv)
      text.fail("more support vectors than total_sv " + std::to_string(total_sv));
    readSupportVector(text, t, expected_features, m);
  }
  m.row_start.push_back(m.entries.size());
  if (static_cast<long>(m.coef.size()) != total_sv)
    text.failFile("expected " + std::to_string(total_sv) + " support vectors, found " +
                  std::to_string(m.coef.size()) + " (truncated?)");
  return m;
}

}  // namespace haf_grasp
