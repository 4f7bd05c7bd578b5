if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/radmesh/CMakeLists.txt)
  add_subdirectory(radmesh)
endif()
