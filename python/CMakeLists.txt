# granular_solids: the Python package (docs/PYTHON.md). The extension module _core binds the
# project's own libraries (configuration, runner, checkpoints, journal, analyzer); the
# pure-Python files of granular_solids/ wrap it (numpy arrays with units, pandas DataFrames).
# The package is assembled in BUILD/python/granular_solids, importable with
# PYTHONPATH=BUILD/python, and installed into Python's dist-packages under the install prefix.
pybind11_add_module(_core MODULE NO_EXTRAS core.cpp)
target_link_libraries(_core PRIVATE gs_app gs_analysis)
# The static libraries' symbols stay inside the module.
target_link_options(_core PRIVATE -Wl,--exclude-libs,ALL)
set(gs_package_dir ${CMAKE_CURRENT_BINARY_DIR}/granular_solids)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${gs_package_dir})

file(GLOB gs_package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/granular_solids/*.py)
set(gs_package_copies "")
foreach(src IN LISTS gs_package_sources)
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${gs_package_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${gs_package_dir}/${name}
                     DEPENDS ${src} VERBATIM)
  list(APPEND gs_package_copies ${gs_package_dir}/${name})
endforeach()
add_custom_target(granular_solids ALL DEPENDS _core ${gs_package_copies})

# Installed beside the interpreter's other packages under the prefix: Debian's python reads
# PREFIX/lib/python3.X/dist-packages (/usr/local by default), other builds site-packages.
execute_process(COMMAND ${Python_EXECUTABLE} -c
  "import sys; print('dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages')"
  OUTPUT_VARIABLE gs_site_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
set(GS_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/${gs_site_dir}"
    CACHE STRING "Where cmake --install puts granular_solids, relative to the install prefix")
install(TARGETS _core LIBRARY DESTINATION ${GS_PYTHON_INSTALL_DIR}/granular_solids COMPONENT python)
install(FILES ${gs_package_sources} DESTINATION ${GS_PYTHON_INSTALL_DIR}/granular_solids COMPONENT python)

# Tests: tests/python/test_*.py, one ctest entry per file (python.config, python.run, ...), run
# by pytest with the package of the build tree; and examples/python/first_study.py on a tiny
# design (python.first_study).
if(GS_BUILD_TESTS)
  set(gs_python_env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "GS_BUILD_DIR=${PROJECT_BINARY_DIR}"
      "GS_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "GS_PYTHON_INSTALL_DIR=${GS_PYTHON_INSTALL_DIR}"
      "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg" "OMP_WAIT_POLICY=PASSIVE")
  file(GLOB gs_python_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(test IN LISTS gs_python_tests)
    get_filename_component(name ${test} NAME_WE)
    string(REGEX REPLACE "^test_" "" name ${name})
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest-${name} ${test})
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 600 ENVIRONMENT "${gs_python_env}")
  endforeach()
  set(gs_study ${CMAKE_CURRENT_BINARY_DIR}/first-study)
  add_test(NAME python.first_study
           COMMAND sh -c "rm -rf '${gs_study}' && '${Python_EXECUTABLE}' '${PROJECT_SOURCE_DIR}/examples/python/first_study.py' '${gs_study}' --tiny")
  set_tests_properties(python.first_study PROPERTIES TIMEOUT 600 ENVIRONMENT "${gs_python_env}")
endif()
