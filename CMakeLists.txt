cmake_minimum_required(VERSION 3.25)
project(copo VERSION 0.3.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(COPO_WERROR "Treat warnings as errors" OFF)
set(COPO_SANITIZE "" CACHE STRING "Sanitizer build: '', 'address' (ASan+UBSan) or 'thread'")

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(COPO_WERROR)
  add_compile_options(-Werror)
endif()
if(COPO_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(COPO_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread)
  add_link_options(-fsanitize=thread)
endif()


find_package(Protobuf REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(CLI11 CONFIG QUIET)

include_directories(${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
# The static libraries also go into the Python extension (python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Every executable in one folder, so that `copo` finds the role executables beside it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(evaluation)
add_subdirectory(learner)
add_subdirectory(rollout_worker)
add_subdirectory(coordinator)
add_subdirectory(deploy)
add_subdirectory(bench)

enable_testing()
add_subdirectory(tests)
add_subdirectory(python)

# ---- Installing: `cmake --install build [--prefix P]`, and a .deb (`cpack` in build/) ----
# The executables go to <prefix>/bin (copo finds copo-learner and copo-worker beside it), the
# checked-in files copo reads to <prefix>/share/copo (coordinator/experiment.cc SharedFile,
# common/config/profiles.cc), the Python package where Debian's python3 looks (python/).
include(GNUInstallDirs)
install(TARGETS copo copo-learner copo-worker RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY profiles experiments plot DESTINATION ${CMAKE_INSTALL_DATADIR}/copo)
# The published figures copo_plot.py compares with, found from the script as ../data/ here as
# in the source tree (the binary has them built in).
install(FILES data/published_success.csv data/paper_generalisation.csv data/paper_ablations.csv DESTINATION ${CMAKE_INSTALL_DATADIR}/copo/data)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME copo)
set(CPACK_PACKAGE_VERSION ${copo_VERSION})
set(CPACK_PACKAGE_CONTACT "copo developers <copo@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "CoPO multi-agent traffic simulation and learning (C++), with a Python module")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The shared libraries' packages from dpkg-shlibdeps, and what the Python module needs.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
if(Python3_VERSION_MAJOR)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
      "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${COPO_PY_NEXT_MINOR}), python3-numpy")
endif()
# copo plot (matplotlib, pandas), render's MP4s (ffmpeg), render_mode="human" (Tk).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib, python3-pandas, ffmpeg, python3-tk")
include(CPack)
