cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED
  HINTS ${deal.II_DIR} ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
if(NOT DEAL_II_WITH_MPI OR NOT DEAL_II_WITH_P4EST)
  message(FATAL_ERROR "alesph needs deal.II configured with MPI and p4est.")
endif()

deal_ii_initialize_cached_variables()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug or Release" FORCE)
endif()

project(alesph CXX)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# AddressSanitizer and UndefinedBehaviorSanitizer for every target (library,
# application, benchmarks, tests): cmake -DALESPH_SANITIZE=ON; see
# doc/architecture.md, "Sanitizers", for the command and the recorded run.
option(ALESPH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(ALESPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# One library holds all of alesph; the application and every test link it.
# It is an OBJECT library: every object file goes into every executable, so
# the scenes, which register themselves through static initialisers and are
# referenced by nothing else, are never dropped by the linker (as they would
# be from a static archive).
file(GLOB_RECURSE ALESPH_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/*.cc)
add_library(alesph_lib OBJECT ${ALESPH_SOURCES})
target_include_directories(alesph_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_options(alesph_lib PRIVATE -Wall -Wextra)
# The pair loops are the hot path: let the compiler use the machine's vector
# units and fused multiply-add (results then differ from a generic build at
# round-off only).
option(ALESPH_NATIVE "Optimise for the build machine (-march=native)" ON)
# fast: fused multiply-adds where the compiler finds them (default); off:
# none, so that two builds of the same arithmetic agree to the last bit
# wherever the code lives (benchmarks/compare_builds.sh)
set(ALESPH_FP_CONTRACT "fast" CACHE STRING "-ffp-contract=fast|off")
# deal_ii_setup_target() appends deal.II's release flags, which end in -O2:
# our -O3 has to come after them, or the last -O wins and the library (the
# pair loops) is compiled at -O2 (it was, up to session 6, while the
# executables got -O3)
deal_ii_setup_target(alesph_lib)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(alesph_lib PUBLIC -O3
    -ffp-contract=${ALESPH_FP_CONTRACT})
  if(ALESPH_NATIVE)
    target_compile_options(alesph_lib PUBLIC -march=native)
  endif()
  # deal.II's flags carry Debian's -g: debug information for every deal.II
  # template we instantiate. Without it a library file compiles in 22% less
  # time and its object is 11x smaller (source/scenes/coining.cc: 7.27 ->
  # 5.65 s, 3.1 -> 0.28 MB); the code is the same. Function names stay for
  # perf. -DALESPH_DEBUG_INFO=ON keeps -g (and ALESPH_SANITIZE does, for
  # the sanitizers' file:line).
  option(ALESPH_DEBUG_INFO "Keep debug information in Release builds" OFF)
  if(NOT ALESPH_DEBUG_INFO AND NOT ALESPH_SANITIZE)
    target_compile_options(alesph_lib PUBLIC -g0)
  endif()
endif()
target_precompile_headers(alesph_lib PRIVATE
  ${CMAKE_SOURCE_DIR}/include/alesph/base/pch.h)

add_executable(alesph applications/alesph.cc)
target_link_libraries(alesph alesph_lib)
target_compile_options(alesph PRIVATE -Wall -Wextra)
deal_ii_setup_target(alesph)

add_executable(alesph_throughput benchmarks/throughput.cc)
target_link_libraries(alesph_throughput alesph_lib)
deal_ii_setup_target(alesph_throughput)

add_executable(alesph_large_runs benchmarks/large_runs.cc)
target_link_libraries(alesph_large_runs alesph_lib)
deal_ii_setup_target(alesph_large_runs)

add_executable(alesph_pair_loops benchmarks/pair_loops.cc)
target_link_libraries(alesph_pair_loops alesph_lib)
deal_ii_setup_target(alesph_pair_loops)

add_executable(alesph_plastic_update benchmarks/plastic_update.cc)
target_link_libraries(alesph_plastic_update alesph_lib)
deal_ii_setup_target(alesph_plastic_update)

enable_testing()
add_subdirectory(tests)
