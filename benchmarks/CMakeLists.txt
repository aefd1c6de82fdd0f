# Google Benchmark programs (not run by ctest: timings belong to benchmarks, not tests).
add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE gs_engine benchmark::benchmark)
