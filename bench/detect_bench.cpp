// Detection speed on the shared Kinect clouds (whole-scene search area), top and full
// profiles. Run with `make bench`; the medians go into README.md.
#include "haf_grasp/core/grasp_detector.hpp"
#include "haf_grasp/io/cloud_io.hpp"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

namespace {

using namespace haf_grasp;

const std::string kClouds = std::string(HAF_SHARED_DIR) + "/data/real_clouds/";
// HAF_BENCH_MODEL=DIR benchmarks another model folder (e.g. data/model/svm).
const std::string kModel = std::getenv("HAF_BENCH_MODEL")
                               ? std::getenv("HAF_BENCH_MODEL")
                               : std::string(HAF_SOURCE_DIR) + "/data/model";

const pcl::PointCloud<pcl::PointXYZ>& cloud(const std::string& name) {
  static std::map<std::string, pcl::PointCloud<pcl::PointXYZ>> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, loadCloud(kClouds + name + ".pcd")).first;
  return it->second;
}

void detect(benchmark::State& state, const std::string& name, bool full, int threads,
            bool prefilter = true) {
  if (!std::filesystem::exists(kClouds + name + ".pcd")) {
    state.SkipWithError(("no " + kClouds + name + ".pcd").c_str());
    return;
  }
  DetectorParameters p = full ? DetectorParameters::full() : DetectorParameters::top();
  p.threads = threads;
  p.use_prefilter = prefilter;  // false: every window through the full SVM (no first stage)
  const GraspDetector d = GraspDetector::fromModelDir(kModel, p);
  const auto& c = cloud(name);
  long windows = 0;
  for (auto _ : state) {
    const DetectionResult r = d.detect(c);
    windows = r.windows_classified;
    benchmark::DoNotOptimize(r.grasps.data());
  }
  state.counters["windows"] = static_cast<double>(windows);
}

}  // namespace

BENCHMARK_CAPTURE(detect, table1_top, std::string("table1_kinect"), false, 0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(detect, table2_top, std::string("table2_kinect"), false, 0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(detect, table1_full, std::string("table1_kinect"), true, 0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(detect, table2_full, std::string("table2_kinect"), true, 0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(detect, table1_top_1thread, std::string("table1_kinect"), false, 1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(detect, table1_top_no_prefilter, std::string("table1_kinect"), false, 0, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(detect, table1_full_no_prefilter, std::string("table1_kinect"), true, 0, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
