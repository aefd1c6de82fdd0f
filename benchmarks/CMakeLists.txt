# Google Benchmark programs (not run by ctest: timings belong to benchmarks, not tests).
add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE gs_app benchmark::benchmark)

# Whole-run throughput of a short compression from a checkpoint (scripts/bench runs it beside
# LAMMPS on the same exported packing); a plain program, not a Google Benchmark.
add_executable(bench_run bench_run.cpp)
target_link_libraries(bench_run PRIVATE gs_app)
add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE gs_app benchmark::benchmark)
# What one core issues per instruction class (vector multiplies and additions, sqrt, division,
# loads, an addition's latency): the rates the compute bounds of docs/PERFORMANCE.md divide by.
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE gs_app)
