# The analyzer: a library of pure measures (one file per measure) and the granular-analyze
# binary. It reads runs only through the checkpoint contract (gs_checkpoints) and never links
# the engine, so any stored run can be re-analysed by any later analyzer.
file(GLOB gs_analysis_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM gs_analysis_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(gs_analysis STATIC ${gs_analysis_sources})
target_include_directories(gs_analysis PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(gs_analysis PUBLIC gs_checkpoints Eigen3::Eigen tomlplusplus::tomlplusplus cereal::cereal)

# The figures are drawn by analyzer/plot.py with Debian's matplotlib and h5py. Debian's
# interpreter is preferred over whatever python3 comes first on PATH (a pyenv shim, a venv),
# which often lacks them; GS_PYTHON (cache or environment) overrides both.
if(EXISTS /usr/bin/python3)
  set(gs_default_python /usr/bin/python3)
else()
  find_program(gs_default_python NAMES python3)
  if(NOT gs_default_python)
    set(gs_default_python python3)
  endif()
endif()
set(GS_PYTHON "${gs_default_python}" CACHE STRING "Python interpreter that runs analyzer/plot.py")

add_executable(granular-analyze main.cpp)
target_link_libraries(granular-analyze PRIVATE gs_analysis CLI11::CLI11)
target_compile_definitions(granular-analyze PRIVATE
  GS_ANALYZER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" GS_PYTHON="${GS_PYTHON}")

# plot.py (and the Section IV figures' plot_network.py) sit beside the installed binary,
# where granular-analyze looks first; in the build tree it falls back to the source dir.
include(GNUInstallDirs)
install(TARGETS granular-analyze RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB gs_plot_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plot*.py)
install(FILES ${gs_plot_scripts} DESTINATION ${CMAKE_INSTALL_BINDIR})
