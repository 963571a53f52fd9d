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

# Installing: the package into the folder Debian's python3 reads for the prefix, decided at
# install time (cpack installs with prefix /usr): /usr -> lib/python3/dist-packages, any
# other prefix (/usr/local, a scratch folder) -> lib/python3.X/dist-packages. Or set
# COPO_PYTHON_INSTALL_DIR (relative to the prefix, or absolute).
set(COPO_PYTHON_INSTALL_DIR "" CACHE STRING "Where `cmake --install` puts the copo package")
set(COPO_PY_VERSIONED lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
math(EXPR COPO_PY_NEXT_MINOR "${Python3_VERSION_MINOR} + 1")
set(COPO_PY_NEXT_MINOR ${COPO_PY_NEXT_MINOR} PARENT_SCOPE)
set(Python3_VERSION_MAJOR ${Python3_VERSION_MAJOR} PARENT_SCOPE)
set(Python3_VERSION_MINOR ${Python3_VERSION_MINOR} PARENT_SCOPE)
install(CODE "
  set(_dir \"${COPO_PYTHON_INSTALL_DIR}\")
  if(_dir STREQUAL \"\")
    if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
      set(_dir lib/python3/dist-packages)
    else()
      set(_dir ${COPO_PY_VERSIONED})
    endif()
  endif()
  if(NOT IS_ABSOLUTE \"\${_dir}\")
    set(_dir \"\${CMAKE_INSTALL_PREFIX}/\${_dir}\")
  endif()
  file(INSTALL DESTINATION \"\${_dir}/copo\" TYPE FILE FILES ${COPO_PY_SRCS})
  file(INSTALL DESTINATION \"\${_dir}/copo\" TYPE SHARED_LIBRARY FILES \"$<TARGET_FILE:_copo>\")
")

# The install test: a temporary prefix, the folders python3 reads, the .deb (cpack, dpkg).
add_test(NAME install_package
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/install/install_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(install_package PROPERTIES TIMEOUT 600 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
