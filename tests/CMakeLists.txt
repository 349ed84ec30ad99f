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
endif()
