#pragma once
// MPI mode (mpirun -n K granular-sweep ...): rank 0 coordinates, ranks 1..K-1 run points.
// Dynamic distribution: a worker asks for a point, runs it, reports and asks again, so runs of
// different cost (delta = 0.7 takes longer than delta = 0) balance themselves. The coordinator
// polls with MPI_Iprobe and sleeps between polls instead of busy-waiting in MPI_Recv, so it
// costs almost no CPU: on C cores run K = C + 1 ranks (Open MPI: --oversubscribe).
#include <filesystem>
#include <cstdint>
#include <string>
#include <vector>

#include "sweep/execute.hpp"

namespace gs::sweep {

// `order`: the points to run, in this order (empty: all, longest first within each seed block).
int run_mpi(const Design& d, const std::filesystem::path& dir, const ExecOptions& opt,
            const std::vector<std::int64_t>& order = {});
// A bad sweep file under mpirun: rank 0 prints the message, every rank exits with 2.
int mpi_fail_input(const std::string& what);

}  // namespace gs::sweep
