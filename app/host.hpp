#pragma once
// The host a run ran on, as the journal's run_started event, --version and the benchmarks
// name it: the CPU model (from /proc/cpuinfo, which is why this is not in the engine) and the
// kernel variant running on it (sim/kernel.hpp).
#include <string>

namespace gs {

// The CPU's model name as /proc/cpuinfo and lscpu give it, else CPUID's brand string, with
// family and model ("AMD EPYC (family 26, model 2)"); "unknown" off x86-64.
std::string cpu_model();
// Two lines for --version: the variant and the variants built, the CPU model and its flags.
std::string kernel_report();

}  // namespace gs
