# The application around the engine: the runner (the protocol driven from checkpoint to
# checkpoint, the journal, the writer lock), the mapping between the engine's state and the
# checkpoint contract (snapshot), the input files (configuration, packings: CSV, LAMMPS data
# files, checkpoints), LAMMPS export, tiling, the integrator comparison, the host's
# description, and the granular-sim command line. Everything that opens a file on the
# simulator's side lives here.
add_library(gs_app STATIC
  config_file.cpp host.cpp packing_input.cpp packing_file.cpp lammps.cpp snapshot.cpp runner.cpp tile.cpp integrator_compare.cpp
  frames.cpp)
target_link_libraries(gs_app PUBLIC gs_engine gs_checkpoints PkgConfig::XXHASH Threads::Threads)

add_executable(granular-sim main.cpp)
target_link_libraries(granular-sim PRIVATE gs_app CLI11::CLI11)
