# deal.II-style tests: NAME.cc + NAME[.mpirun=N].output, compared with
# numdiff by deal.II's test macros. Every test prints the properties it
# checks (yes/no) and a few numbers rounded so that only a real regression
# changes them.
set(TEST_LIBRARIES alesph_lib)
set(TEST_TARGET alesph)
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
deal_ii_pickup_tests()

# Open MPI refuses to start as root unless told; CI runs as root.
get_property(_alesph_tests DIRECTORY PROPERTY TESTS)
if(_alesph_tests)
  set_tests_properties(${_alesph_tests} PROPERTIES ENVIRONMENT
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  # tests that share an executable (NAME and NAME.mpirun=2) each run make on
  # it; never let two of them do so at once
  foreach(_t ${_alesph_tests})
    string(REGEX REPLACE "^tests/([^.]+)\\..*$" "\\1" _base "${_t}")
    set_tests_properties(${_t} PROPERTIES RESOURCE_LOCK "alesph_exe_${_base}")
  endforeach()
endif()

# Build every test executable with the project (make's parallel build), so
# that ctest -j never builds the same executable from two tests at once
# (NAME.output and NAME.mpirun=2.output share one executable).
file(GLOB _alesph_test_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} *.cc)
add_custom_target(alesph_test_executables ALL)
foreach(_src ${_alesph_test_sources})
  get_filename_component(_name ${_src} NAME_WE)
  foreach(_build debug release)
    if(TARGET tests.${_name}.${_build})
      add_dependencies(alesph_test_executables tests.${_name}.${_build})
    endif()
  endforeach()
endforeach()

# Every prm file and the benchmarks' variants write finite monitors, with the
# energy balance wherever the run does not say it cannot close
# (tests/monitors_finite.py; the application binary, a few steps each).
add_test(NAME tests/monitors_finite
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/monitors_finite.py
          $<TARGET_FILE:alesph> ${CMAKE_SOURCE_DIR}/prm
          ${CMAKE_CURRENT_BINARY_DIR}/monitors_finite)
set_tests_properties(tests/monitors_finite PROPERTIES ENVIRONMENT
  "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# Docs that match the code (tests/docs_match.py): every parameter path that
# README.md, doc/*.md and the prm files' comments name exists, and every
# `Name = value` of the README is accepted by the parser.
add_test(NAME tests/docs_match
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_match.py
          $<TARGET_FILE:alesph> ${CMAKE_SOURCE_DIR})
set_tests_properties(tests/docs_match PROPERTIES ENVIRONMENT
  "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

# G - Output/Format = hdf5 (issue 25): the HDF5 + XDMF output holds the VTU
# output's fields, resumes, survives SIGKILL, and scripts/render.py draws it
# where ParaView is installed (tests/hdf5_output.py). It needs numpy and h5py:
# Debian's python3 (/usr/bin), which has python3-numpy and python3-h5py,
# rather than a python3 found first on the PATH.
find_program(ALESPH_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ALESPH_SYSTEM_PYTHON3)
  find_program(ALESPH_SYSTEM_PYTHON3 python3)
endif()
add_test(NAME tests/hdf5_output
  COMMAND ${ALESPH_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/hdf5_output.py
          $<TARGET_FILE:alesph> ${DEAL_II_MPIEXEC} ${CMAKE_SOURCE_DIR}/scripts
          ${CMAKE_CURRENT_BINARY_DIR}/hdf5_output)
set_tests_properties(tests/hdf5_output PROPERTIES ENVIRONMENT
  "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
