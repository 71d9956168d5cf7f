# The install test (ctest install_example): installs the build into a fresh
# prefix (and nothing outside it), builds examples/cpp against the installed package and runs it on
# configs/base.toml, then runs the installed pistonopt with --plot, which must
# read the installed gnuplot scripts, and checks that it links neither Ceres nor
# pagmo2 and finds the installed drivers plug-in that has them.
#
#   cmake -DBUILD_DIR=build -DSOURCE_DIR=. -DWORK_DIR=build/install-test -DCXX=c++
#         -DPLOTS_DIR=share/pistonopt/plots -DPLUGIN_DIR=lib/pistonopt
#         -DREADELF=/usr/bin/readelf -P cmake/install_test.cmake
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR CXX PLOTS_DIR PLUGIN_DIR READELF)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_test.cmake: -D${var}= is required")
  endif()
endforeach()
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGN} OUTPUT_VARIABLE out ERROR_VARIABLE out RESULT_VARIABLE code)
  if(NOT code EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "${command}\nexited with ${code}:\n${out}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
# Everything goes under the prefix (install_manifest.txt: what was installed).
file(STRINGS ${BUILD_DIR}/install_manifest.txt installed)
foreach(file ${installed})
  string(FIND "${file}" "${prefix}/" at)
  if(NOT at EQUAL 0)
    message(FATAL_ERROR "${file} was installed outside the prefix ${prefix}")
  endif()
endforeach()
# A clean consumer: nothing of the source or build tree but the installed package.
# No build type: the example's own code is a few calls, the libraries are optimised.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/cpp -B ${WORK_DIR}/example
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/example)
run(${WORK_DIR}/example/friction_power ${SOURCE_DIR}/configs/base.toml)
message(STATUS "friction_power configs/base.toml: ${out}")
# The base case's total power (docs/verification.md, golden figures).
if(NOT out STREQUAL "friction power: 2.68231 W\n")
  message(FATAL_ERROR "friction_power printed\n${out}\nnot the base case's 2.68231 W")
endif()

# The installed executable draws with the installed scripts (a coarse run).
run(${prefix}/bin/pistonopt simulate ${SOURCE_DIR}/configs/base.toml --plot -o ${WORK_DIR}/out
    --set numerics.axial_nodes=9 --set numerics.circumferential_nodes=5
    --set numerics.step_deg=4 --set numerics.max_cycles=8)
file(READ ${WORK_DIR}/out/plots.gp redraw)
string(FIND "${redraw}" "load '${prefix}/${PLOTS_DIR}/cycle.gp'" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the installed pistonopt did not plot with ${prefix}/${PLOTS_DIR}:\n"
                      "${redraw}")
endif()

# Only the drivers plug-in loads Ceres and pagmo2 (optim/driver_library.h): the
# executable does not need them, and finds the installed plug-in.
run(${READELF} --dynamic ${prefix}/bin/pistonopt)
string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*" needed "${out}")
if(NOT needed)
  message(FATAL_ERROR "readelf --dynamic ${prefix}/bin/pistonopt listed no NEEDED library:\n${out}")
endif()
if(needed MATCHES "ceres|pagmo|glog|cholmod")
  message(FATAL_ERROR "the installed pistonopt links the drivers' libraries itself:\n${needed}")
endif()
# The build tree is not consulted first: the installed one is beside the executable.
run(${prefix}/bin/pistonopt --version)
if(NOT out MATCHES "drivers plug-in: ${prefix}/${PLUGIN_DIR}/libpistonopt_drivers.so\n")
  message(FATAL_ERROR "the installed pistonopt did not load ${prefix}/${PLUGIN_DIR}/"
                      "libpistonopt_drivers.so:\n${out}")
endif()
message(STATUS "installed into ${prefix}: the example and the installed pistonopt ran")
