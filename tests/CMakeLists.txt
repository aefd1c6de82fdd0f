# One GoogleTest executable per source file; each test case becomes its own ctest entry.
# Tests link only the library they exercise, so the checkpoint contract and the
# configuration are testable without the engine.
include(GoogleTest)

function(gs_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    GS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Passive OpenMP waiting: ctest runs tests side by side on few cores, where spinning threads
  # would steal the core another test needs.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endfunction()

file(GLOB gs_test_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS test_*.cpp)
foreach(src IN LISTS gs_test_sources)
  get_filename_component(name ${src} NAME_WE)
  gs_test(${name})
  if(name MATCHES "^test_(checkpoint|journal|xdmf|digest)")
    target_link_libraries(${name} PRIVATE gs_checkpoints)
  elseif(name MATCHES "^test_config")
    target_link_libraries(${name} PRIVATE gs_app)
  elseif(name MATCHES "^test_(sweep|results_table)")
    target_link_libraries(${name} PRIVATE gs_sweep)
  elseif(name MATCHES "^test_analy(sis|ze)_")
    # The analyzer's tests link the analysis library only, never the engine.
    target_link_libraries(${name} PRIVATE gs_analysis)
  else()
    target_link_libraries(${name} PRIVATE gs_app)
  endif()
endforeach()

# The CLI tests run the simulator binary.
if(TARGET test_cli)
  add_dependencies(test_cli granular-sim)
endif()
# The packing-input tests run the simulator binary (run and check of a refused packing).
if(TARGET test_packing_input)
  add_dependencies(test_packing_input granular-sim)
endif()
# The kernel variants' test runs the simulator with GS_KERNEL_VARIANT set.
if(TARGET test_kernel_variants)
  add_dependencies(test_kernel_variants granular-sim)
endif()
# The frames tests run the simulator binary (its refusal of a bad output.frames_per_branch).
if(TARGET test_frames)
  add_dependencies(test_frames granular-sim)
endif()
# The units tests run the simulator binary (a fresh run, its console and journal).
if(TARGET test_units)
  add_dependencies(test_units granular-sim)
endif()
# The analyzer's end-to-end test makes a run with the simulator, then analyses it.
if(TARGET test_analyze_cli)
  add_dependencies(test_analyze_cli granular-analyze granular-sim)
  # The interpreter of the figures reads the CSV tables with pandas, where it has pandas.
  target_compile_definitions(test_analyze_cli PRIVATE GS_PYTHON="${GS_PYTHON}")
endif()

# The sweep's end-to-end tests run the sweep binary (and mpirun, when the build has MPI).
if(TARGET test_sweep_cli)
  add_dependencies(test_sweep_cli granular-sweep granular-analyze)
  target_link_libraries(test_sweep_cli PRIVATE gs_checkpoints)
  # Not under the sanitizers: Open MPI's own allocations at exit read as leaks to LeakSanitizer.
  if(GS_WITH_MPI AND MPIEXEC_EXECUTABLE AND NOT GS_SANITIZE)
    target_compile_definitions(test_sweep_cli PRIVATE GS_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endif()

# The results table: unit tests of the append protocol, and small sweeps run by the binaries.
if(TARGET test_results_table)
  add_dependencies(test_results_table granular-sweep granular-analyze)
  if(GS_WITH_MPI AND MPIEXEC_EXECUTABLE AND NOT GS_SANITIZE)
    target_compile_definitions(test_results_table PRIVATE GS_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endif()

# Kill anywhere (a short soak; scripts/soak runs a long one).
add_executable(kill_harness kill_harness.cpp)
target_link_libraries(kill_harness PRIVATE gs_checkpoints)
add_test(NAME KillAnywhere.ResumedAfterKillsEndsBitIdentical
         COMMAND kill_harness --sim $<TARGET_FILE:granular-sim> --kills 6 --seed 1
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/kill-work)
set_tests_properties(KillAnywhere.ResumedAfterKillsEndsBitIdentical PROPERTIES TIMEOUT 600)

# ---- The figure scripts (analyzer/plot.py, plot_network.py, plot_sweep.py) -------------------
# Python tests on synthetic results.h5 files (tests/plot_fixtures.py), run by the interpreter the
# analyzer runs its scripts with (GS_PYTHON, analyzer/CMakeLists.txt). `ctest -R plot` runs them
# alone; GS_PLOT_SCRIPTS_DIR=DIR (environment) checks the scripts in DIR instead.
foreach(case two_delta_one_mu three_by_two one_delta_three_mu missing_tables csv_tables)
  add_test(NAME plot_sweep.${case} COMMAND ${GS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_sweep.py ${case})
  set_tests_properties(plot_sweep.${case} PROPERTIES TIMEOUT 300 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endforeach()
foreach(case loops_and_cycle_ticks fabric_rose)
  add_test(NAME plot_run.${case} COMMAND ${GS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_run.py ${case})
  set_tests_properties(plot_run.${case} PROPERTIES TIMEOUT 300 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endforeach()

# One writer per run directory: runs the simulator and the analyzer beside a held lock.
if(TARGET test_one_writer)
  add_dependencies(test_one_writer granular-sim granular-analyze)
endif()

# The XDMF sidecars opened by ParaView's own reader (pvbatch under xvfb-run), with a rendered
# PNG of force chains; skipped (exit 77, saying how to install it) without ParaView.
add_test(NAME paraview.xdmf
         COMMAND ${GS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_paraview.py --sim $<TARGET_FILE:granular-sim>
                 --png ${CMAKE_CURRENT_BINARY_DIR}/paraview-force-chains.png)
set_tests_properties(paraview.xdmf PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")

# The layering of the source tree (docs/ARCHITECTURE.md): the engine opens no file and includes
# nothing above it, the analyzer nothing of the engine, no two units include each other.
add_test(NAME architecture.layers
         COMMAND ${GS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_architecture.py --root ${PROJECT_SOURCE_DIR})
