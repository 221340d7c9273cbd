// The model folder: features.txt, range.txt, model.svm, prefilter.svm and model.trees (one
// input, the five files split on the marker line "%%%%"; an empty prefilter or trees part means
// no such file: with a model.trees the folder's classifier is the trees, else the SVM),
// through GraspDetector::fromModelDir(). haf_detect reports every std::runtime_error as a bad
// model (exit 7) and std::invalid_argument as a bad option; anything else is a finding.
#include <sys/stat.h>

#include <cstdio>

#include "fuzz_util.hpp"
#include "haf_grasp/core/grasp_detector.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    const std::string d = haf_fuzz::scratchDir() + "/model";
    mkdir(d.c_str(), 0700);
    return d;
  }();
  const auto parts = haf_fuzz::splitParts(data, size, 5);
  haf_fuzz::writeScratch("model/features.txt", parts[0]);
  haf_fuzz::writeScratch("model/range.txt", parts[1]);
  haf_fuzz::writeScratch("model/model.svm", parts[2]);
  auto optional = [](const char* name, const std::string& bytes) {
    if (bytes.empty())
      std::remove((dir + "/" + name).c_str());
    else
      haf_fuzz::writeScratch(std::string("model/") + name, bytes);
  };
  optional("prefilter.svm", parts[3]);
  optional("model.trees", parts[4]);
  try {
    haf_grasp::GraspDetector::fromModelDir(dir, haf_grasp::DetectorParameters::top());
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
