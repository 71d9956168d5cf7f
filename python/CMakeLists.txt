# The Python module `pistonopt` (pybind11) over pistonopt::app, written to
# <build>/python/ (PYTHONPATH=build/python python3 -c "import pistonopt") and
# installed into the interpreter's site-packages. Its tests (tests/python,
# pytest) run under ctest with the labels "python" and, for the whole
# optimisations, "slow".

# The interpreter: Python3_EXECUTABLE if given, otherwise the first python3 on
# the PATH that imports NumPy (a pyenv or virtualenv python without it is passed
# over for the system's).
function(pistonopt_python_has_numpy result candidate)
  pistonopt_require_python_module(${result} ${candidate} numpy)
endfunction()
if(NOT Python3_EXECUTABLE)
  find_program(PISTONOPT_PYTHON3 NAMES python3 VALIDATOR pistonopt_python_has_numpy)
  if(PISTONOPT_PYTHON3)
    set(Python3_EXECUTABLE ${PISTONOPT_PYTHON3})
  endif()
endif()

find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module not built: needs Python 3 with its headers and pybind11 "
                 "(Debian: python3-dev pybind11-dev python3-numpy); -DPISTONOPT_BUILD_PYTHON=OFF "
                 "silences this")
  return()
endif()
message(STATUS "Python module: built for ${Python3_EXECUTABLE} (${Python3_VERSION})")

pybind11_add_module(pistonopt_python MODULE NO_EXTRAS module.cc conversions.cc config_object.cc
                    simulation.cc problem.cc)
set_target_properties(pistonopt_python PROPERTIES OUTPUT_NAME pistonopt
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(pistonopt_python PRIVATE pistonopt::app)
pistonopt_warnings(pistonopt_python)
# pybind11 parsed once for the module's files (most of each file's compile time).
pistonopt_precompile(pistonopt_python <pybind11/pybind11.h>)

# Where cmake --install puts the module, relative to the install prefix (which
# --prefix may change): the directory of the prefix on the interpreter's
# sys.path (Debian: lib/python3.X/dist-packages of /usr/local); for a prefix it
# does not search, lib/python3.X/site-packages (then on PYTHONPATH).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import os, sys; v = 'python%d.%d' % sys.version_info[:2]; print(next((os.path.join('lib', v, d) for d in ('dist-packages', 'site-packages') if os.path.join(sys.argv[1], 'lib', v, d) in sys.path), ''))"
          ${CMAKE_INSTALL_PREFIX}
  OUTPUT_VARIABLE prefix_site OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT prefix_site)
  set(prefix_site lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()
set(PISTONOPT_INSTALL_PYTHONDIR "${prefix_site}" CACHE STRING
    "Directory cmake --install puts the Python module into (a relative one: in the prefix)")
install(TARGETS pistonopt_python LIBRARY DESTINATION ${PISTONOPT_INSTALL_PYTHONDIR})

if(PISTONOPT_BUILD_TESTS)
  # PYTHONDONTWRITEBYTECODE and no pytest cache: nothing is written into the
  # source tree.
  set(environment
      PYTHONPATH=${PROJECT_BINARY_DIR}/python
      PYTHONDONTWRITEBYTECODE=1
      PISTONOPT_BINARY=$<TARGET_FILE:pistonopt>
      PISTONOPT_SOURCE_DIR=${PROJECT_SOURCE_DIR})
  set(pytest ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
             ${PROJECT_SOURCE_DIR}/tests/python)
  add_test(NAME python_tests COMMAND ${pytest} -m "not slow")
  add_test(NAME python_tests_slow COMMAND ${pytest} -m slow)
  set_tests_properties(python_tests PROPERTIES LABELS python ENVIRONMENT "${environment}")
  set_tests_properties(python_tests_slow PROPERTIES LABELS "python;slow"
                       ENVIRONMENT "${environment}")
endif()
