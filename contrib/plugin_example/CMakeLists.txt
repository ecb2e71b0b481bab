# A GrainFrac plugin built against an installed GrainFrac:
#   cmake -S contrib/plugin_example -B plugin-build -DGrainFrac_DIR=PREFIX/lib/cmake/GrainFrac
#   cmake --build plugin-build
# gives plugin-build/libgrainfrac-momentum.so, named in a parameter file by
#   set Additional shared libraries = /path/to/libgrainfrac-momentum.so
cmake_minimum_required(VERSION 3.13.4)

find_package(GrainFrac REQUIRED HINTS ${GRAINFRAC_DIR} $ENV{GRAINFRAC_DIR})
deal_ii_initialize_cached_variables()
project(grainfrac_momentum CXX)

add_library(grainfrac-momentum MODULE momentum.cc)
grainfrac_setup_plugin(grainfrac-momentum)
