# The container image of deploy/Dockerfile, built on demand (`cmake --build build --target
# copo_image`) where a Docker engine runs; not part of the default build.
find_program(DOCKER docker)
if(DOCKER)
  add_custom_target(copo_image
    COMMAND ${DOCKER} build -f ${CMAKE_CURRENT_SOURCE_DIR}/Dockerfile -t copo:latest ${CMAKE_SOURCE_DIR}
    COMMENT "docker build -f deploy/Dockerfile -t copo:latest"
    VERBATIM)
else()
  add_custom_target(copo_image
    COMMAND ${CMAKE_COMMAND} -E echo "copo_image: no docker on this machine; see deploy/README.md"
    COMMAND ${CMAKE_COMMAND} -E false
    VERBATIM)
endif()
