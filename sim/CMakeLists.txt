# The configuration: the parameter table, TOML parsing and validation (no engine dependency).
add_library(gs_config STATIC config.cpp)
target_include_directories(gs_config PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(gs_config PUBLIC tomlplusplus::tomlplusplus cereal::cereal)
if(GS_WITH_SUNDIALS)
  # Lets the configuration refuse integrator.method = "arkode" / "cvode" in a build without them.
  target_compile_definitions(gs_config PUBLIC GS_HAVE_SUNDIALS)
endif()

# The engine: state, model, contact laws, neighbours, forces, kicks, integrators, measures and
# the protocol. It opens no file and links nothing of the checkpoint contract: it reports its
# transitions as events (checkpoints/event.hpp, a header-only value type) and leaves every
# file to the application (app/). tests/test_architecture.py checks both.
add_library(gs_engine STATIC
  column.cpp system.cpp verlet.cpp kicks.cpp kernel.cpp neighbors.cpp forces.cpp model.cpp measure.cpp generate.cpp
  protocol.cpp stationarity.cpp integrator.cpp make_integrator.cpp)
target_link_libraries(gs_engine PUBLIC gs_config Eigen3::Eigen)
# The step loop's kernels: std::sqrt without errno (the result is the same correctly rounded
# value; errno is never read) so that the pair loop vectorises (docs/PERFORMANCE.md). The
# kernels' files also without trapping math (no program reads the floating-point exception
# flags): GCC may then evaluate both arms of a select, which is what lets the loops with
# selects vectorise without AVX-512's masks, i.e. in the avx2 and baseline variants. Neither
# flag changes a value (docs/DETERMINISM.md).
set_source_files_properties(system.cpp verlet.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
set_source_files_properties(forces.cpp kicks.cpp measure.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
if(GS_WITH_SUNDIALS)
  # The validation integrators (ARKODE ERKStep, CVODE Adams); optional, see docs/INTEGRATORS.md.
  target_sources(gs_engine PRIVATE sundials_integrators.cpp)
  target_link_libraries(gs_engine PRIVATE SUNDIALS::arkode_shared SUNDIALS::cvode_shared
                        SUNDIALS::nvecserial_shared SUNDIALS::sunnonlinsolfixedpoint_shared)
endif()
if(GS_WITH_OPENMP)
  target_link_libraries(gs_engine PUBLIC OpenMP::OpenMP_CXX)
endif()
