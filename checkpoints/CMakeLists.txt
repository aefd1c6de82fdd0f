# The on-disk contract: HDF5 checkpoints, the event journal, digests, XDMF sidecars.
# Linked by the engine and by the analyzer; depends on nothing of the engine.
add_library(gs_checkpoints STATIC checkpoint.cpp error.cpp digest.cpp schema.cpp seal.cpp journal.cpp xdmf.cpp fault.cpp persist.cpp durable.cpp run_directory.cpp
  frames.cpp segments.cpp vtk.cpp)
target_include_directories(gs_checkpoints PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gs_checkpoints PUBLIC PkgConfig::HDF5 PkgConfig::XXHASH cereal::cereal)
