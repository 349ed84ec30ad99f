# deal.II-style tests: NAME.cc + NAME[.mpirun=N].output, compared with
# numdiff by deal.II's test macros. Every test prints the properties it
# checks (yes/no) and a few numbers rounded so that only a real regression
# changes them.
set(TEST_LIBRARIES alesph_lib)
set(TEST_TARGET alesph)
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
deal_ii_pickup_tests()
