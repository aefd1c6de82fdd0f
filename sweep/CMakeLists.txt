# granular-sweep: many runs of one design, resumable, in turn, as Slurm array tasks or over
# MPI ranks (docs/SWEEP.md). The library (design, identity digests, manifest, point status,
# execution, the plain mode, the results table's rows) is MPI-free and tested without it; only
# the binary links MPI.
# It links the analysis library too: the process that finishes a run analyses it into its row
# of the results table.
add_library(gs_sweep STATIC design.cpp execute.cpp identity.cpp manifest.cpp plain_mode.cpp progress.cpp results.cpp)
target_link_libraries(gs_sweep PUBLIC gs_app gs_analysis tomlplusplus::tomlplusplus PkgConfig::XXHASH)

add_executable(granular-sweep main.cpp)
target_link_libraries(granular-sweep PRIVATE gs_sweep CLI11::CLI11)
if(GS_WITH_MPI)
  target_sources(granular-sweep PRIVATE mpi_mode.cpp)
  target_link_libraries(granular-sweep PRIVATE MPI::MPI_CXX)
  target_compile_definitions(granular-sweep PRIVATE GS_HAVE_MPI)
endif()
