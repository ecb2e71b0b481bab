# GrainFrac: cohesive fracture of grain assemblies with explicit dynamics.
#
# The library (libgrainfrac) holds all logic; the executables `grainfrac` and
# `grainfrac-benchmark` and the unit-test driver are thin programs that link it.
# The library is shared so that plugins register themselves at load time and
# user plugins (loaded with dlopen) see the same registries.
cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED
  HINTS ${DEAL_II_DIR} ../ ../../ $ENV{DEAL_II_DIR})

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Debug or Release" FORCE)
endif()
deal_ii_initialize_cached_variables()
project(grainfrac VERSION 0.4 LANGUAGES CXX)
set(GRAINFRAC_VERSION ${PROJECT_VERSION})
include(GNUInstallDirs)

foreach(_feature MPI P4EST TRILINOS)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR "GrainFrac needs deal.II configured with ${_feature}.")
  endif()
endforeach()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# The hot kernels get their SIMD from GCC vector types of a fixed width, not
# from deal.II (Debian's build has no vectorisation). The default target is
# x86-64-v3 (AVX2 + FMA, every x86 CPU since 2013); set GRAINFRAC_CPU_TARGET to
# "native" or "x86-64-v4" (AVX-512) for a faster local build, or "x86-64" for
# the most portable one. GCC's loop distribution is off: it turns the
# kernels' copies of a batch into memcpy and memset calls (rep movs on x86),
# whose stores the next vector loads cannot forward, which cost the step a
# fifth of its time (doc/benchmark.md).
set(GRAINFRAC_CPU_TARGET "x86-64-v3" CACHE STRING "Value of -march for GrainFrac's own code")
set(GRAINFRAC_SIMD_WIDTH "4" CACHE STRING "Doubles per SIMD batch in the kernels (4 or 8)")

file(GLOB_RECURSE GRAINFRAC_LIBRARY_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/*.cc)

# The default case is built into the program, so that `grainfrac` with no
# argument runs it from any folder.
file(READ ${CMAKE_SOURCE_DIR}/parameter_files/default.prm GRAINFRAC_DEFAULT_CASE)
configure_file(${CMAKE_SOURCE_DIR}/source/simulator/default_case.cc.in
  ${CMAKE_BINARY_DIR}/generated/default_case.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/parameter_files/default.prm)

# The translation units with the hot loops are built with -O3 (deal.II's
# release flags use -O2), which lets GCC unroll and keep the small fixed-size
# loops of the kernels in registers: the grain operator, its ties, the
# interface set, the update, and every interface law, found by its name
# (source/interfaces/*_law.cc, but for the two base classes, whose loops are
# not per step), so that a new law needs no entry here. A plugin's law sets
# its own flags in its own build (contrib/plugin_example). The benchmark is
# built alike: it instantiates the same kernel templates, and a shared
# library's calls may bind to the program's copies, so that at -O2 it would
# measure other code than a run executes.
file(GLOB GRAINFRAC_LAW_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/interfaces/*_law.cc)
list(REMOVE_ITEM GRAINFRAC_LAW_SOURCES
  ${CMAKE_SOURCE_DIR}/source/interfaces/interface_law.cc
  ${CMAKE_SOURCE_DIR}/source/interfaces/damage_law.cc)
set_source_files_properties(
  ${CMAKE_SOURCE_DIR}/source/grains/elastic_grain_operator.cc
  ${CMAKE_SOURCE_DIR}/source/interfaces/interface_set.cc
  ${CMAKE_SOURCE_DIR}/source/time_integration/central_difference.cc
  ${CMAKE_SOURCE_DIR}/source/grains/grain_node_ties.cc
  ${GRAINFRAC_LAW_SOURCES}
  ${CMAKE_SOURCE_DIR}/benchmarks/operator_benchmark.cc
  PROPERTIES COMPILE_OPTIONS "-O3")

add_library(grainfrac_library SHARED ${GRAINFRAC_LIBRARY_SOURCES}
  ${CMAKE_BINARY_DIR}/generated/default_case.cc)
set_target_properties(grainfrac_library PROPERTIES OUTPUT_NAME grainfrac)
target_include_directories(grainfrac_library PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(grainfrac_library PUBLIC GRAINFRAC_SIMD_WIDTH=${GRAINFRAC_SIMD_WIDTH})
target_compile_options(grainfrac_library PUBLIC -march=${GRAINFRAC_CPU_TARGET} -fno-tree-loop-distribute-patterns -Wall -Wextra)
target_link_libraries(grainfrac_library ${CMAKE_DL_LIBS})
deal_ii_setup_target(grainfrac_library)

add_executable(grainfrac applications/grainfrac.cc)
target_link_libraries(grainfrac grainfrac_library)
deal_ii_setup_target(grainfrac)

add_executable(grainfrac-benchmark benchmarks/operator_benchmark.cc)
target_link_libraries(grainfrac-benchmark grainfrac_library)
# The curved case's mesh (--cylinder-mesh overrides it).
target_compile_definitions(grainfrac-benchmark PRIVATE
  GRAINFRAC_BENCHMARK_CYLINDER_MESH="${CMAKE_CURRENT_SOURCE_DIR}/parameter_files/ucs_cylinder.msh")
deal_ii_setup_target(grainfrac-benchmark)

# `cmake --install build --prefix DIR' puts the programs, the library, the
# headers and a CMake package in DIR, against which plugins are built with
# find_package(GrainFrac) and GRAINFRAC_SETUP_PLUGIN (doc/plugins.md).
set_target_properties(grainfrac grainfrac-benchmark PROPERTIES
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS grainfrac_library EXPORT GrainFracTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS grainfrac grainfrac-benchmark
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/grainfrac DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(GRAINFRAC_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/GrainFrac)
install(EXPORT GrainFracTargets NAMESPACE GrainFrac::
  DESTINATION ${GRAINFRAC_PACKAGE_DIR})
configure_file(cmake/GrainFracConfig.cmake.in
  ${CMAKE_BINARY_DIR}/GrainFracConfig.cmake @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/GrainFracConfig.cmake
  DESTINATION ${GRAINFRAC_PACKAGE_DIR})
set_target_properties(grainfrac_library PROPERTIES EXPORT_NAME grainfrac)

enable_testing()
add_subdirectory(tests)
