cmake_minimum_required(VERSION 3.25)
project(pistonopt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PISTONOPT_BUILD_TESTS "Build the GoogleTest suite" ON)
# The unit-label tests. The Makefile's release tree leaves them out: make test
# runs them once, in the sanitizer build (make check-sanitize), and the release
# tree the tests that need its speed or its programs (verification, slow, the
# scripts, the examples, the installation).
option(PISTONOPT_UNIT_TESTS "Build the unit-label tests" ON)
option(PISTONOPT_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(PISTONOPT_BUILD_EXAMPLES "Build the library examples (examples/)" ON)
option(PISTONOPT_WERROR "Treat warnings as errors" OFF)
option(PISTONOPT_BUILD_PYTHON
       "Build the Python module (python/) when pybind11 and Python 3 are found" ON)
if(PISTONOPT_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static libraries go into the module
endif()

# --- The linker: LLVM's lld when installed (Debian's lld, which make installs).
# It links the ~60 programs of a build (tests, benchmarks, examples) in about
# half of GNU ld's time. -DPISTONOPT_LLD=OFF keeps the compiler's default. ---
option(PISTONOPT_LLD "Link with lld when it is installed" ON)
if(PISTONOPT_LLD)
  find_program(PISTONOPT_LLD_PROGRAM NAMES ld.lld)
  if(PISTONOPT_LLD_PROGRAM)
    add_link_options(-fuse-ld=lld)
  endif()
endif()
# --- end linker ---

# --- Sanitizers: `make test` runs the unit tests in such a build. ---
option(PISTONOPT_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
if(PISTONOPT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# --- end sanitizers ---

# --- Fuzzing: libFuzzer targets tests/fuzz/*_fuzzer.cc, needs clang
# (cmake -DCMAKE_CXX_COMPILER=clang++ -DPISTONOPT_FUZZ=ON, usually with
# PISTONOPT_SANITIZE=ON). The coverage instrumentation goes into the code the
# fuzzers read input with (pistonopt_optim, pistonopt_app and the targets), not
# into the simulator, whose loops it would slow down for every other test of
# that build. ---
option(PISTONOPT_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(PISTONOPT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PISTONOPT_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_link_options(-fsanitize=fuzzer-no-link)
endif()
function(pistonopt_fuzz_coverage target)
  if(PISTONOPT_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()
# --- end fuzzing ---

# --- Install layout (cmake --install BUILD --prefix P): bin/pistonopt, the
# static libraries, the headers under include/pistonopt (included as
# "model/...", "optim/...", "app/..."), the CMake package (find_package(pistonopt):
# pistonopt::model, pistonopt::optim, pistonopt::app), the gnuplot scripts and the
# MPI plug-in. The executable finds the last two relative to its own directory
# (app/install_dirs.h). ---
include(GNUInstallDirs)
set(PISTONOPT_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/pistonopt)
set(PISTONOPT_INSTALL_PLOTSDIR ${CMAKE_INSTALL_DATADIR}/pistonopt/plots)
set(PISTONOPT_INSTALL_PLUGINDIR ${CMAKE_INSTALL_LIBDIR}/pistonopt)
set(PISTONOPT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/pistonopt)
# The path from the executable's directory to dir (relative to the prefix, or absolute).
function(pistonopt_from_bindir dir out)
  cmake_path(ABSOLUTE_PATH dir BASE_DIRECTORY ${CMAKE_INSTALL_PREFIX} OUTPUT_VARIABLE full)
  file(RELATIVE_PATH relative ${CMAKE_INSTALL_FULL_BINDIR} ${full})
  set(${out} ${relative} PARENT_SCOPE)
endfunction()
pistonopt_from_bindir(${PISTONOPT_INSTALL_PLOTSDIR} PISTONOPT_PLOTS_FROM_BINDIR)
pistonopt_from_bindir(${PISTONOPT_INSTALL_PLUGINDIR} PISTONOPT_PLUGIN_FROM_BINDIR)
# --- end install layout ---

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Boost (header-only): Boost.Math's Gauss-Kronrod quadrature (model/greenwood_tripp.cc),
# Boost.Random's Sobol sequence (optim/design_sampling.cc).
find_package(Boost 1.74 REQUIRED)
find_package(tomlplusplus 3.3 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
# NLopt's C++ API (nlopt.hpp) is header-only over the C library (Debian:
# libnlopt-cxx-dev); its config also exists as NLopt::nlopt_cxx.
find_package(NLopt 2.7 REQUIRED)
if(TARGET NLopt::nlopt)
  set(PISTONOPT_NLOPT_TARGET NLopt::nlopt)
else()
  set(PISTONOPT_NLOPT_TARGET NLopt::nlopt_cxx)
endif()
find_package(Ceres 2.1 REQUIRED)
# pagmo2 (Debian: libpagmo-dev): NSGA-II and the hypervolume of `pistonopt pareto`.
find_package(Pagmo 2.18 REQUIRED)
# zlib (Debian: zlib1g-dev): the compressed data arrays of the ParaView series
# (app/vtk_output.cc).
find_package(ZLIB 1.2 REQUIRED)

# --- Precompiled headers: the standard library and Eigen for the simulator, the
# design layer and the application, pybind11 for the Python module, GoogleTest
# and Eigen for the tests, parsed once per target (for the tests once for all of
# them) instead of once per file. Not CLI11, toml++ or nlohmann-json for
# pistonopt_app: precompiled, they cost its files more to load than they spend
# parsing what they include (gcc 12 and clang 14 alike).
# -DPISTONOPT_PCH=OFF compiles every file on its own includes. ---
option(PISTONOPT_PCH "Precompile the shared external headers of each layer" ON)
set(PISTONOPT_STD_HEADERS <algorithm> <cmath> <cstddef> <filesystem> <fstream> <functional>
                          <map> <optional> <sstream> <stdexcept> <string> <string_view> <vector>)
function(pistonopt_precompile target)
  if(PISTONOPT_PCH)
    target_precompile_headers(${target} PRIVATE ${PISTONOPT_STD_HEADERS} ${ARGN})
  endif()
endfunction()
# --- end precompiled headers ---

# In a find_program VALIDATOR function(result candidate): the candidate python3
# is rejected unless it imports `module`.
macro(pistonopt_require_python_module result candidate module)
  execute_process(COMMAND ${candidate} -c "import ${module}" RESULT_VARIABLE status
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT status EQUAL 0)
    set(${result} FALSE PARENT_SCOPE)
  endif()
endmacro()

function(pistonopt_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(PISTONOPT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Three libraries, dependencies one way: app -> optim -> model.
# pistonopt_model: the simulator, pure numerics on SI structs (no files, no keys).
file(GLOB PISTONOPT_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cc)
add_library(pistonopt_model ${PISTONOPT_MODEL_SOURCES})
add_library(pistonopt::model ALIAS pistonopt_model)
# The headers of a library (every *.h under its directory), included from the
# top of the source tree, or of include/pistonopt when installed; exported as
# pistonopt::<layer>.
function(pistonopt_public_headers target layer)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.h)
  list(FILTER headers EXCLUDE REGEX ".*/optim/plugin/.*")  # the drivers plug-in's own
  target_sources(${target} PUBLIC FILE_SET HEADERS BASE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                 FILES ${headers})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer})
endfunction()
pistonopt_public_headers(pistonopt_model model)
target_compile_features(pistonopt_model PUBLIC cxx_std_20)
target_link_libraries(pistonopt_model PUBLIC Eigen3::Eigen PRIVATE Boost::headers)
pistonopt_warnings(pistonopt_model)
pistonopt_precompile(pistonopt_model <Eigen/Core> <Eigen/SparseCore>)

# pistonopt_optim: key registry, figures, design problem, drivers, Pareto,
# designs of experiments and sensitivity indices (Boost.Random's Sobol); the
# optimisation libraries are private, no file format is read or written here.
# Ceres and pagmo2 are not linked: they are in the drivers plug-in below,
# loaded at first use (optim/driver_library.h).
file(GLOB PISTONOPT_OPTIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/optim/*.cc)
add_library(pistonopt_optim ${PISTONOPT_OPTIM_SOURCES})
add_library(pistonopt::optim ALIAS pistonopt_optim)
pistonopt_public_headers(pistonopt_optim optim)
target_link_libraries(pistonopt_optim PUBLIC pistonopt::model
                                      PRIVATE ${PISTONOPT_NLOPT_TARGET} Boost::headers
                                              ${CMAKE_DL_LIBS})
# Where the drivers plug-in is looked for after the host's places: the install
# tree's LIBDIR/pistonopt, then this build tree.
target_compile_definitions(pistonopt_optim PRIVATE
    PISTONOPT_DRIVERS_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/pistonopt"
    PISTONOPT_DRIVERS_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
pistonopt_warnings(pistonopt_optim)
pistonopt_precompile(pistonopt_optim <Eigen/Core> <Eigen/SparseCore>)
pistonopt_fuzz_coverage(pistonopt_optim)

# The drivers plug-in, libpistonopt_drivers.so beside the executable: Ceres and
# pagmo2 behind plain callbacks (optim/plugin/), so that a process that does not
# run them does not load them. Only its entry is exported.
file(GLOB PISTONOPT_DRIVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/optim/plugin/*.cc)
add_library(pistonopt_drivers MODULE ${PISTONOPT_DRIVERS_SOURCES})
target_include_directories(pistonopt_drivers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pistonopt_drivers PRIVATE Ceres::ceres Pagmo::pagmo)
set_target_properties(pistonopt_drivers PROPERTIES PREFIX "lib" OUTPUT_NAME pistonopt_drivers
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
pistonopt_warnings(pistonopt_drivers)
# Everything that links the design layer finds the plug-in built.
add_dependencies(pistonopt_optim pistonopt_drivers)

# pistonopt_app: TOML, CSV and JSON, reports and plots, the commands of the CLI.
file(GLOB_RECURSE PISTONOPT_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cc)
list(FILTER PISTONOPT_APP_SOURCES EXCLUDE REGEX ".*/app/main\\.cc$")
list(FILTER PISTONOPT_APP_SOURCES EXCLUDE REGEX ".*/app/cluster/mpi_plugin\\.cc$")
add_library(pistonopt_app ${PISTONOPT_APP_SOURCES})
add_library(pistonopt::app ALIAS pistonopt_app)
pistonopt_public_headers(pistonopt_app app)
target_link_libraries(pistonopt_app PUBLIC pistonopt::optim PRIVATE tomlplusplus::tomlplusplus CLI11::CLI11
                                              nlohmann_json::nlohmann_json)
# The git commit of the build (app/version.h), written at every build into the
# build tree's app/build_commit.h.
add_custom_target(pistonopt_build_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/app/build_commit.h
                          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_commit.cmake
                  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/app/build_commit.h
                  COMMENT "git commit of the build")
add_dependencies(pistonopt_app pistonopt_build_commit)
target_include_directories(pistonopt_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The gnuplot scripts of the plots, read at run time (app/output.h, plot_scripts_dir):
# an installed executable's, else the source tree's; and where an installed
# executable has the MPI plug-in (app/cluster/ranks.cc).
target_compile_definitions(pistonopt_app PRIVATE
                           PISTONOPT_PLOTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/app/plots"
                           PISTONOPT_PLOTS_FROM_BINDIR="${PISTONOPT_PLOTS_FROM_BINDIR}"
                           PISTONOPT_PLUGIN_FROM_BINDIR="${PISTONOPT_PLUGIN_FROM_BINDIR}"
                           PISTONOPT_VERSION="${PROJECT_VERSION}")
pistonopt_warnings(pistonopt_app)
pistonopt_precompile(pistonopt_app <Eigen/Core> <Eigen/SparseCore>)
pistonopt_fuzz_coverage(pistonopt_app)
# Files, text and the command line, no loops that matter: -O1 compiles them in
# about 75 % of the time of -O3 (CLI11's file in 55 %), and under the
# sanitizers -O0 in half the time of -O1 with the unit tests' run time
# unchanged; the simulator and the design layer keep the build type's flags.
if(PISTONOPT_SANITIZE)
  target_compile_options(pistonopt_app PRIVATE -O0)
else()
  target_compile_options(pistonopt_app PRIVATE $<$<CONFIG:Release>:-O1>)
endif()

target_link_libraries(pistonopt_app PRIVATE ${CMAKE_DL_LIBS})
target_link_libraries(pistonopt_app PRIVATE ZLIB::ZLIB)

add_executable(pistonopt app/main.cc)
target_link_libraries(pistonopt PRIVATE pistonopt::app)
pistonopt_warnings(pistonopt)

# MPI (app/cluster/): a plug-in beside the executable, loaded only by a process
# an MPI launcher started, so that no other run loads the MPI libraries.
option(PISTONOPT_MPI "Build the MPI plug-in when MPI is found" ON)
if(PISTONOPT_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only
  find_package(MPI COMPONENTS CXX)
endif()
if(PISTONOPT_MPI AND MPI_CXX_FOUND)
  add_library(pistonopt_mpi MODULE app/cluster/mpi_plugin.cc)
  target_include_directories(pistonopt_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(pistonopt_mpi PRIVATE MPI::MPI_CXX)
  set_target_properties(pistonopt_mpi PROPERTIES PREFIX "lib" OUTPUT_NAME pistonopt_mpi
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  pistonopt_warnings(pistonopt_mpi)
  add_dependencies(pistonopt pistonopt_mpi)
  find_program(PISTONOPT_MPIEXEC NAMES mpiexec mpirun HINTS ${MPIEXEC_EXECUTABLE})
else()
  message(STATUS "MPI not found (or PISTONOPT_MPI=OFF): no MPI plug-in, runs use threads only")
endif()

# --- Install (see the install layout above). The package's config finds the
# libraries the static ones link (cmake/pistonoptConfig.cmake.in). ---
install(TARGETS pistonopt_model pistonopt_optim pistonopt_app EXPORT pistonoptTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        FILE_SET HEADERS DESTINATION ${PISTONOPT_INSTALL_INCLUDEDIR})
install(TARGETS pistonopt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS pistonopt_drivers LIBRARY DESTINATION ${PISTONOPT_INSTALL_PLUGINDIR})
if(TARGET pistonopt_mpi)
  install(TARGETS pistonopt_mpi LIBRARY DESTINATION ${PISTONOPT_INSTALL_PLUGINDIR})
endif()
install(DIRECTORY app/plots/ DESTINATION ${PISTONOPT_INSTALL_PLOTSDIR})
install(EXPORT pistonoptTargets NAMESPACE pistonopt:: DESTINATION ${PISTONOPT_INSTALL_CMAKEDIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/pistonoptConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/pistonoptConfig.cmake
                              INSTALL_DESTINATION ${PISTONOPT_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pistonoptConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pistonoptConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/pistonoptConfigVersion.cmake
        DESTINATION ${PISTONOPT_INSTALL_CMAKEDIR})
# --- end install ---

# Library examples: examples/NAME.cc -> build/examples/NAME.
if(PISTONOPT_BUILD_EXAMPLES)
  file(GLOB PISTONOPT_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.cc)
  foreach(source ${PISTONOPT_EXAMPLE_SOURCES})
    get_filename_component(name ${source} NAME_WE)
    add_executable(example_${name} ${source})
    set_target_properties(example_${name} PROPERTIES OUTPUT_NAME ${name}
                          RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/examples)
    target_link_libraries(example_${name} PRIVATE pistonopt::app)
    pistonopt_warnings(example_${name})
  endforeach()
endif()

if(PISTONOPT_BUILD_TESTS)
  enable_testing()
  find_package(GTest 1.12 REQUIRED)
  include(GoogleTest)
  # One executable per test file, linked against the lowest layer it includes
  # (a physics test links pistonopt_model only). Files named
  # *_verification_test.cc are the slower convergence/verification studies and
  # get the "verification" label, the rest "unit", but for the tests whose
  # suite name ends in "Slow" (whole optimisations and fronts): label "slow".
  # The test code itself is assertions around library calls: -O1 compiles it in
  # about 60 % of the time of -O3, and under the sanitizers -O0 halves it again
  # and leaves the run time as it is; the libraries keep the build type's flags.
  # Not -O0 in Release: the libraries are static, the linker keeps the first copy
  # of each shared template function, the test's, and the library code would run
  # it unoptimised (the release tests take 30 % more CPU time).
  if(PISTONOPT_SANITIZE)
    set(PISTONOPT_TEST_OPT -O0)
  else()
    set(PISTONOPT_TEST_OPT $<$<CONFIG:Release>:-O1>)
  endif()
  function(pistonopt_add_test source)
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    file(STRINGS ${source} app_includes REGEX "#include \"(app/|tests/cli_|tests/child_process)")
    file(STRINGS ${source} optim_includes REGEX "#include \"(optim/|tests/coarse_pareto)")
    if(app_includes)
      set(layer pistonopt::app)
    elseif(optim_includes)
      set(layer pistonopt::optim)
    else()
      set(layer pistonopt::model)
    endif()
    target_link_libraries(${name} PRIVATE ${layer} GTest::gtest GTest::gtest_main)
    target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
    target_compile_definitions(${name} PRIVATE
      PISTONOPT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      PISTONOPT_BINARY="$<TARGET_FILE:pistonopt>")
    pistonopt_warnings(${name})
    # One precompiled header (GoogleTest, Eigen) for every test program: the first one
    # builds it, the others (same compile flags) reuse it.
    get_property(pch_owner GLOBAL PROPERTY PISTONOPT_TEST_PCH_OWNER)
    if(NOT PISTONOPT_PCH)
    elseif(pch_owner)
      target_precompile_headers(${name} REUSE_FROM ${pch_owner})
    else()
      pistonopt_precompile(${name} <gtest/gtest.h> <Eigen/Core> <Eigen/SparseCore>)
      set_property(GLOBAL PROPERTY PISTONOPT_TEST_PCH_OWNER ${name})
    endif()
    target_compile_options(${name} PRIVATE ${PISTONOPT_TEST_OPT})
    if(name MATCHES "_verification_test$")
      set(label verification)
    else()
      set(label unit)
    endif()
    if(PISTONOPT_UNIT_TESTS OR label STREQUAL "verification")
      gtest_discover_tests(${name} TEST_FILTER "-*Slow.*" PROPERTIES LABELS ${label}
                           DISCOVERY_TIMEOUT 60)
    endif()
    gtest_discover_tests(${name} TEST_FILTER "*Slow.*" PROPERTIES LABELS slow
                         DISCOVERY_TIMEOUT 60)
  endfunction()
  file(GLOB PISTONOPT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cc)
  if(PISTONOPT_SANITIZE)  # make check-sanitize runs the unit tests only
    list(FILTER PISTONOPT_TEST_SOURCES EXCLUDE REGEX ".*_verification_test\\.cc$")
  endif()
  if(NOT PISTONOPT_UNIT_TESTS)  # only the files with verification or slow tests
    foreach(source ${PISTONOPT_TEST_SOURCES})
      file(STRINGS ${source} slow_suites REGEX "^TEST(_F|_P)?\\([A-Za-z0-9_]*Slow,")
      if(NOT slow_suites AND NOT source MATCHES "_verification_test\\.cc$")
        list(REMOVE_ITEM PISTONOPT_TEST_SOURCES ${source})
      endif()
    endforeach()
  endif()
  foreach(source ${PISTONOPT_TEST_SOURCES})
    pistonopt_add_test(${source})
  endforeach()
  # CLI tests run the executable.
  foreach(source ${PISTONOPT_TEST_SOURCES})
    get_filename_component(name ${source} NAME_WE)
    add_dependencies(${name} pistonopt)
  endforeach()
  # Any python3 runs it (the standard library only): not find_package(Python3),
  # which would choose the interpreter before python/ chooses the module's.
  find_program(PISTONOPT_SCRIPT_PYTHON NAMES python3)
  if(TARGET pistonopt_mpi AND PISTONOPT_MPIEXEC AND PISTONOPT_SCRIPT_PYTHON)
    # sample, pareto, optimise and study under mpiexec against the threaded runs.
    add_test(NAME mpi_matches_threads
             COMMAND ${PISTONOPT_SCRIPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/mpi/mpi_matches_threads.py
                     $<TARGET_FILE:pistonopt> ${PISTONOPT_MPIEXEC} ${CMAKE_CURRENT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/mpi-test)
    set_tests_properties(mpi_matches_threads PROPERTIES LABELS mpi TIMEOUT 600)
  endif()
  # The report.html of every command in a browser (headless Chromium), its
  # screenshots read with matplotlib: the first python3 on the PATH that has
  # it, else any (the test then says what is missing, as it does without
  # Chromium; make deps installs both).
  function(pistonopt_python_has_matplotlib result candidate)
    pistonopt_require_python_module(${result} ${candidate} matplotlib.image)
  endfunction()
  find_program(PISTONOPT_BROWSER_TEST_PYTHON NAMES python3
               VALIDATOR pistonopt_python_has_matplotlib)
  if(NOT PISTONOPT_BROWSER_TEST_PYTHON)
    set(PISTONOPT_BROWSER_TEST_PYTHON ${PISTONOPT_SCRIPT_PYTHON})
  endif()
  if(PISTONOPT_BROWSER_TEST_PYTHON AND NOT PISTONOPT_SANITIZE)
    add_test(NAME report_in_browser
             COMMAND ${PISTONOPT_BROWSER_TEST_PYTHON}
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/browser/report_in_browser.py
                     $<TARGET_FILE:pistonopt> ${CMAKE_CURRENT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/browser-test)
    set_tests_properties(report_in_browser PROPERTIES LABELS browser TIMEOUT 300)
  endif()
  # simulate --vtk read back (tests/vtk; a unit test, so not in a tree without
  # them): with VTK's own XML reader when a python3 imports vtk (Debian:
  # python3-vtk9), else by its XML and base64 only.
  function(pistonopt_python_has_vtk result candidate)
    pistonopt_require_python_module(${result} ${candidate} vtk)
  endfunction()
  set(vtk_test ${CMAKE_CURRENT_SOURCE_DIR}/tests/vtk/vtk_series_matches_cycle.py
               $<TARGET_FILE:pistonopt> ${CMAKE_CURRENT_SOURCE_DIR}
               ${CMAKE_CURRENT_BINARY_DIR}/vtk-test)
  if(PISTONOPT_UNIT_TESTS)
    find_program(PISTONOPT_VTK_PYTHON NAMES python3 VALIDATOR pistonopt_python_has_vtk)
    if(PISTONOPT_VTK_PYTHON)
      add_test(NAME vtk_series_matches_cycle
               COMMAND ${PISTONOPT_VTK_PYTHON} ${vtk_test} --vtk-reader)
    elseif(PISTONOPT_SCRIPT_PYTHON)
      message(STATUS "vtk_series_matches_cycle without VTK's reader: no python3 imports vtk "
                     "(Debian: python3-vtk9)")
      add_test(NAME vtk_series_matches_cycle COMMAND ${PISTONOPT_SCRIPT_PYTHON} ${vtk_test})
    endif()
  endif()
  if(TEST vtk_series_matches_cycle)
    set_tests_properties(vtk_series_matches_cycle PROPERTIES LABELS unit TIMEOUT 120)
  endif()
endif()

if(PISTONOPT_BUILD_BENCHMARKS)
  find_package(benchmark 1.7 REQUIRED)
  file(GLOB PISTONOPT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_benchmark.cc)
  foreach(source ${PISTONOPT_BENCH_SOURCES})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE pistonopt::app benchmark::benchmark)
    target_compile_definitions(${name} PRIVATE PISTONOPT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    pistonopt_warnings(${name})
  endforeach()
  # SuiteSparse (CHOLMOD, UMFPACK, KLU) for the linear-solver comparison only;
  # Debian ships no CMake config or pkg-config file for SuiteSparse 5, so the
  # headers and libraries are looked up directly. Without them those solvers are
  # skipped at run time.
  if(TARGET reynolds_linear_solver_benchmark)
    find_path(PISTONOPT_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
    find_library(PISTONOPT_CHOLMOD_LIBRARY cholmod)
    find_library(PISTONOPT_UMFPACK_LIBRARY umfpack)
    find_library(PISTONOPT_KLU_LIBRARY klu)
    if(PISTONOPT_CHOLMOD_INCLUDE_DIR AND PISTONOPT_CHOLMOD_LIBRARY AND PISTONOPT_UMFPACK_LIBRARY
       AND PISTONOPT_KLU_LIBRARY)
      target_include_directories(reynolds_linear_solver_benchmark SYSTEM PRIVATE
                                 ${PISTONOPT_CHOLMOD_INCLUDE_DIR})
      target_link_libraries(reynolds_linear_solver_benchmark PRIVATE ${PISTONOPT_CHOLMOD_LIBRARY}
                            ${PISTONOPT_UMFPACK_LIBRARY} ${PISTONOPT_KLU_LIBRARY})
      target_compile_definitions(reynolds_linear_solver_benchmark PRIVATE
                                 PISTONOPT_HAVE_SUITESPARSE=1)
    else()
      message(STATUS "SuiteSparse not found: the CHOLMOD/UMFPACK/KLU benchmarks are skipped")
    endif()
    # LAPACK's banded Cholesky (dpbtrf/dpbtrs, Fortran symbols declared in the
    # benchmark) for the same comparison; without it that solver is skipped.
    find_package(LAPACK)
    if(LAPACK_FOUND)
      target_link_libraries(reynolds_linear_solver_benchmark PRIVATE LAPACK::LAPACK)
      target_compile_definitions(reynolds_linear_solver_benchmark PRIVATE PISTONOPT_HAVE_LAPACK=1)
    else()
      message(STATUS "LAPACK not found: the dpbtrf/dpbtrs benchmarks are skipped")
    endif()
  endif()
endif()

# --- Fuzz targets. In every build with the unit tests, <name>_replay runs a target once
# on each seed and regression input (ctest fuzz_<name>_regressions, label unit);
# with PISTONOPT_FUZZ the libFuzzer executable <name> too (make test runs it for
# a bounded time, see the Makefile). ---
if(PISTONOPT_BUILD_TESTS AND (PISTONOPT_UNIT_TESTS OR PISTONOPT_FUZZ))
  file(GLOB PISTONOPT_FUZZ_SOURCES CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/*_fuzzer.cc)
  foreach(source ${PISTONOPT_FUZZ_SOURCES})
    get_filename_component(name ${source} NAME_WE)
    string(REGEX REPLACE "_fuzzer$" "" input_kind ${name})
    set(fuzz_targets ${name}_replay)
    add_executable(${name}_replay ${source} tests/fuzz/replay_main.cc)
    if(PISTONOPT_FUZZ)
      add_executable(${name} ${source})
      target_link_options(${name} PRIVATE -fsanitize=fuzzer)
      list(APPEND fuzz_targets ${name})
    endif()
    foreach(target ${fuzz_targets})
      target_link_libraries(${target} PRIVATE pistonopt::app)
      target_compile_definitions(${target} PRIVATE
        PISTONOPT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
      pistonopt_warnings(${target})
      pistonopt_fuzz_coverage(${target})
    endforeach()
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/configs)
    foreach(dir seeds regressions)
      if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/${dir}/${input_kind})
        list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/${dir}/${input_kind})
      endif()
    endforeach()
    add_test(NAME fuzz_${name}_regressions COMMAND ${name}_replay ${inputs})
    set_tests_properties(fuzz_${name}_regressions PROPERTIES LABELS unit)
  endforeach()
endif()
# --- end fuzz targets ---

if(PISTONOPT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# The examples run as tests: the sweep's first design is the base case (its
# total power on the default grid, docs/verification.md golden figures).
if(PISTONOPT_BUILD_TESTS AND PISTONOPT_BUILD_EXAMPLES)
  add_test(NAME example_groove_sweep
           COMMAND example_groove_sweep ${CMAKE_CURRENT_SOURCE_DIR}/configs/base.toml
                   groove.width_mm 2.82 3.82 2)
  set_tests_properties(example_groove_sweep PROPERTIES LABELS unit
                       PASS_REGULAR_EXPRESSION "\n2\\.82 +2\\.68231 +2\\.29187")
endif()
# Installs into build/install-test/prefix and builds and runs examples/cpp
# against it (cmake/install_test.cmake); not under the sanitizers, whose flags
# the installed libraries would need in every program linking them.
if(PISTONOPT_BUILD_TESTS AND NOT PISTONOPT_SANITIZE)
  add_test(NAME install_example
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}
                   -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
                   -DCXX=${CMAKE_CXX_COMPILER} -DPLOTS_DIR=${PISTONOPT_INSTALL_PLOTSDIR}
                   -DPLUGIN_DIR=${PISTONOPT_INSTALL_PLUGINDIR} -DREADELF=${CMAKE_READELF}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/install_test.cmake)
  set_tests_properties(install_example PROPERTIES LABELS install TIMEOUT 300)
endif()
