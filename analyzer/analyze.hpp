#pragma once
// One run's whole analysis (Secs. III-IV) as a Report: what granular-analyze RUN writes, and
// what granular-analyze --sweep computes (and caches) for every run of a sweep.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analyzer/modulus.hpp"
#include "analyzer/report.hpp"
#include "analyzer/run_data.hpp"

namespace gs::analysis {

struct AnalyzeOptions {
  std::string cycle = "last";          // the cycle analysed: a number or "last"
  std::optional<double> tolerance;     // limit-cycle tolerance (default: the run's own)
  ModulusOptions modulus;
};

// Bad usage of a run (a cycle that does not exist, no loading cycle yet): exit code 2.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The cycle `which` ("last" or a number) of the run; throws BadInput naming the file.
const Cycle& choose_cycle(const RunData& run, const std::string& which);

// Every measure of the run at the chosen cycle: sections run, hysteresis, modulus, packing,
// network, forces, orientation, fabric, clusters, and their tables. texts/run/cache_key
// identifies the input (analysed checkpoint and its digest), the options and the producer, so
// that a stored analysis can be reused when all three are unchanged (analysis_cache_key).
Report analyze_run(const RunData& run, const Cycle& chosen, const AnalyzeOptions& options);

// "checkpoints/cycle-0012.h5 DIGEST | cycle last, tolerance run, fit 0.1-1, peak 0.05 | producer".
// `checkpoint_digest` is the analysed checkpoint's state digest.
std::string analysis_cache_key(const std::string& checkpoint_name, const std::string& checkpoint_digest,
                               const AnalyzeOptions& options);

}  // namespace gs::analysis
