# yaml-cpp for the host from its CMake package; for a cross build, Debian's libyaml-cpp-dev cannot
# be installed beside the host's (same files, Multi-Arch: no), so the target library is the arm64
# runtime package's shared object and the headers are the host's (architecture-independent).
if(NOT CMAKE_CROSSCOMPILING)
  find_package(yaml-cpp REQUIRED)
else()
  find_library(LEGATO_YAML_CPP_LIBRARY NAMES yaml-cpp libyaml-cpp.so.0.7 REQUIRED)
  # Only the yaml-cpp folder of the host's /usr/include: the rest of it (glibc) is host-specific.
  set(yaml_inc ${CMAKE_BINARY_DIR}/cross-include)
  file(MAKE_DIRECTORY ${yaml_inc})
  file(CREATE_LINK /usr/include/yaml-cpp ${yaml_inc}/yaml-cpp SYMBOLIC)
  add_library(yaml-cpp SHARED IMPORTED)
  set_target_properties(yaml-cpp PROPERTIES IMPORTED_LOCATION ${LEGATO_YAML_CPP_LIBRARY}
                                            INTERFACE_INCLUDE_DIRECTORIES ${yaml_inc})
endif()
