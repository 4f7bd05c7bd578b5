# Modules, dependencies pointing one way:
# core <- scene <- {formfactor, oracle} <- mesh <- visibility <- solver <- io
foreach(module core scene formfactor oracle mesh visibility solver io eval lightmap render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
