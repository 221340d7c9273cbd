// The training pipeline's report: report.md (data, model, Tables 2-5, section 5.2, the
// benchmark), its pictures (report_*.png) and MANIFEST.md, all from one PipelineReport.
#pragma once

#include "haf_grasp/training/pipeline.hpp"

#include <string>

namespace haf_grasp {
namespace training {

/// Writes report.md, report_top20_features.png, report_accuracy_vs_features.png,
/// report_bench_gsr.png (when there is a benchmark) and MANIFEST.md into @p out_dir.
/// @throw std::runtime_error naming the file that cannot be written.
void writeReport(const PipelineReport& report, const std::string& out_dir);

}  // namespace training
}  // namespace haf_grasp
