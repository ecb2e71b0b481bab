# GrainFrac's tests. Each asserts a physical or numerical fact with a
# tolerance that can fail: an analytical solution, a conservation law,
# np=1 against np=2, or the exact wording of an error. The whole-run tests are
# Python scripts (standard library only) that drive the grainfrac executable;
# the unit tests are one C++ program linked against the library.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(GRAINFRAC_MPIEXEC NAMES mpirun mpiexec REQUIRED)

# The unit tests: one file per concept (tests/unit_*.cc), each case defined
# and registered by GRAINFRAC_UNIT_TEST(name); the names are read from the
# files, so that a case is named in one place.
file(GLOB GRAINFRAC_UNIT_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/unit_*.cc)
add_executable(grainfrac-unit-tests ${GRAINFRAC_UNIT_TEST_SOURCES})
target_link_libraries(grainfrac-unit-tests grainfrac_library)
deal_ii_setup_target(grainfrac-unit-tests)

set(GRAINFRAC_UNIT_TESTS)
foreach(source ${GRAINFRAC_UNIT_TEST_SOURCES})
  file(STRINGS ${source} registrations
    REGEX "^[ \t]*GRAINFRAC_UNIT_TEST\\([A-Za-z_0-9]+\\)")
  foreach(registration ${registrations})
    string(REGEX REPLACE ".*GRAINFRAC_UNIT_TEST\\(([A-Za-z_0-9]+)\\).*" "\\1" name
      "${registration}")
    list(APPEND GRAINFRAC_UNIT_TESTS ${name})
  endforeach()
endforeach()
# Cases that compare a partition with the serial one run on two ranks.
set(GRAINFRAC_TWO_RANK_UNIT_TESTS voronoi_partition)
foreach(unit_test ${GRAINFRAC_UNIT_TESTS})
  if(NOT unit_test IN_LIST GRAINFRAC_TWO_RANK_UNIT_TESTS)
    add_test(NAME unit/${unit_test} COMMAND grainfrac-unit-tests ${unit_test})
  endif()
endforeach()

set(GRAINFRAC_TEST_ENVIRONMENT
  "GRAINFRAC=$<TARGET_FILE:grainfrac>"
  "GRAINFRAC_MPIEXEC=${GRAINFRAC_MPIEXEC}"
  "GRAINFRAC_PARAMETER_FILES=${CMAKE_SOURCE_DIR}/parameter_files"
  "OMPI_ALLOW_RUN_AS_ROOT=1"
  "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  "OMPI_MCA_rmaps_base_oversubscribe=1")

# Cases that hold on any partition run on one rank and again on three.
set(GRAINFRAC_THREE_RANK_UNIT_TESTS sweep_versus_passes specimen_ties_split)
foreach(unit_test ${GRAINFRAC_THREE_RANK_UNIT_TESTS})
  add_test(NAME unit/${unit_test}/np3
    COMMAND ${GRAINFRAC_MPIEXEC} -np 3 $<TARGET_FILE:grainfrac-unit-tests>
            ${unit_test})
  set_tests_properties(unit/${unit_test}/np3 PROPERTIES
    ENVIRONMENT "${GRAINFRAC_TEST_ENVIRONMENT}")
endforeach()

foreach(unit_test ${GRAINFRAC_TWO_RANK_UNIT_TESTS})
  add_test(NAME unit/${unit_test}
    COMMAND ${GRAINFRAC_MPIEXEC} -np 2 $<TARGET_FILE:grainfrac-unit-tests>
            ${unit_test})
  set_tests_properties(unit/${unit_test} PROPERTIES
    ENVIRONMENT "${GRAINFRAC_TEST_ENVIRONMENT}")
endforeach()

foreach(case wave_in_bar energy_conservation stability mpi_consistency
             bad_input user_plugin static_reaction
             fracture_energy initial_crack weibull_partition dynamic_break
             traction_separation brazilian_test brazilian_disc
             compression_test spalling_test spalling_bar crack_tip
             heterogeneity_study uniaxial_compression restart input_fuzz
             named_instances benchmark_operators grain_structure granite_gbm pre_stress
             triaxial_compression dynamic_pre_stress strength_definitions
             mineral_phases platen_friction step_order extrinsic_intact
             extrinsic_insertion)
  add_test(NAME run/${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_${case}.py)
  set_tests_properties(run/${case} PROPERTIES
    ENVIRONMENT "${GRAINFRAC_TEST_ENVIRONMENT}"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    TIMEOUT 600)
endforeach()
# Every shipped parameter file against its baselines, one entry each, so that
# one file's failure does not hide another's; run/parameter_files checks that
# files and baselines match one to one.
file(GLOB GRAINFRAC_SHIPPED_PARAMETER_FILES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/parameter_files/*.prm
  ${CMAKE_SOURCE_DIR}/parameter_files/*.json)
add_test(NAME run/parameter_files
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_parameter_files.py)
set(GRAINFRAC_PARAMETER_FILE_TESTS run/parameter_files)
foreach(parameter_file ${GRAINFRAC_SHIPPED_PARAMETER_FILES})
  get_filename_component(name ${parameter_file} NAME)
  add_test(NAME run/parameter_file/${name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_parameter_files.py
            ${name})
  list(APPEND GRAINFRAC_PARAMETER_FILE_TESTS run/parameter_file/${name})
endforeach()
set_tests_properties(${GRAINFRAC_PARAMETER_FILE_TESTS} PROPERTIES
  ENVIRONMENT "${GRAINFRAC_TEST_ENVIRONMENT}"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  TIMEOUT 600)

# The HDF5 output is read with Debian's python3-h5py, which belongs to the
# system Python (another python3 may come first on the PATH).
find_program(GRAINFRAC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin
  NO_DEFAULT_PATH REQUIRED)
add_test(NAME run/hdf5_output
  COMMAND ${GRAINFRAC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_hdf5_output.py)
set_tests_properties(run/hdf5_output PROPERTIES
  ENVIRONMENT "${GRAINFRAC_TEST_ENVIRONMENT}"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  TIMEOUT 600)
# The spalling bar against the 1-D chain of contrib/spalling_chain.py, which
# needs NumPy (Debian's, with python3-h5py).
add_test(NAME run/spalling_dispersion
  COMMAND ${GRAINFRAC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_spalling_dispersion.py)
set_tests_properties(run/spalling_dispersion PROPERTIES
  ENVIRONMENT "${GRAINFRAC_TEST_ENVIRONMENT}"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  TIMEOUT 600)

set_tests_properties(run/mpi_consistency run/weibull_partition
  run/heterogeneity_study run/spalling_bar run/restart run/input_fuzz
  run/hdf5_output run/benchmark_operators run/granite_gbm run/pre_stress
  run/brazilian_test run/platen_friction run/step_order run/extrinsic_intact
  run/extrinsic_insertion
  PROPERTIES
  PROCESSORS 2)
# The example plugins are built the way a user builds them: against GrainFrac
# installed from this build, out of the source tree.
set_property(TEST run/user_plugin APPEND PROPERTY ENVIRONMENT
  "GRAINFRAC_BUILD_DIR=${CMAKE_BINARY_DIR}"
  "GRAINFRAC_PLUGIN_SOURCE=${CMAKE_SOURCE_DIR}/contrib/plugin_example"
  "GRAINFRAC_CMAKE=${CMAKE_COMMAND}"
  "GRAINFRAC_DEAL_II_DIR=${deal.II_DIR}")

find_program(GRAINFRAC_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(GRAINFRAC_CLANG_FORMAT)
  add_test(NAME formatting
    COMMAND bash ${CMAKE_SOURCE_DIR}/contrib/format.sh --check
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(formatting PROPERTIES
    ENVIRONMENT "CLANG_FORMAT=${GRAINFRAC_CLANG_FORMAT}")
endif()
