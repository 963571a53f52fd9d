# The Python package `copo`: the extension copo/_copo*.so and the package's .py files, laid
# out in <build>/python so that `PYTHONPATH=<build>/python python3 -c 'import copo'` works.
# Optional: skipped (with a message) when pybind11 or the Python headers are missing.

# Sanitizer runtimes must come first in a process, which a Python interpreter is not.
if(COPO_SANITIZE)
  message(STATUS "python/: skipped in a sanitizer build")
  return()
endif()

# Debian's interpreter, not whichever python3 comes first on PATH (its numpy and pytest).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "python/: pybind11 or the Python 3 headers not found, the copo module is skipped "
                 "(apt-get install pybind11-dev)")
  return()
endif()

set(COPO_PY_DIR ${CMAKE_BINARY_DIR}/python)

pybind11_add_module(_copo src/module.cc src/frame.cc)
target_link_libraries(_copo PRIVATE copo_worker copo_render PkgConfig::CAIRO)
target_compile_definitions(_copo PRIVATE COPO_VERSION="${copo_VERSION}")
set_target_properties(_copo PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${COPO_PY_DIR}/copo)

# The pure-Python part, copied at build time so that edits reach the build folder.
file(GLOB COPO_PY_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/copo/*.py)
set(COPO_PY_OUTS)
foreach(src ${COPO_PY_SRCS})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${COPO_PY_DIR}/copo/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${COPO_PY_DIR}/copo/${name}
                     DEPENDS ${src})
  list(APPEND COPO_PY_OUTS ${COPO_PY_DIR}/copo/${name})
endforeach()
add_custom_target(copo_python ALL DEPENDS ${COPO_PY_OUTS} _copo)

# The pytest suite: the package from this build, the CLI for the tiny training run.
add_test(NAME python_pytest
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                 ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python_pytest PROPERTIES
  ENVIRONMENT "PYTHONPATH=${COPO_PY_DIR};COPO_BIN=$<TARGET_FILE:copo>;COPO_TEST_DATA=${CMAKE_SOURCE_DIR}/tests/data;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 600)

# PettingZoo's and Gymnasium's own checks (vendored under tests/third_party), one test per
# scenario so that ctest -j spreads them.
set(COPO_CONFORMANCE_ENV "PYTHONPATH=${COPO_PY_DIR};PYTHONDONTWRITEBYTECODE=1")
foreach(scenario intersection roundabout tollgate bottleneck parkinglot)
  add_test(NAME python_conformance_${scenario}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -k ${scenario}
                   ${CMAKE_SOURCE_DIR}/tests/conformance)
  set_tests_properties(python_conformance_${scenario} PROPERTIES
    ENVIRONMENT "${COPO_CONFORMANCE_ENV}" TIMEOUT 600)
endforeach()
add_test(NAME python_conformance_spaces
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -k gymnasiums
                 ${CMAKE_SOURCE_DIR}/tests/conformance)
set_tests_properties(python_conformance_spaces PROPERTIES
  ENVIRONMENT "${COPO_CONFORMANCE_ENV}" TIMEOUT 120)
