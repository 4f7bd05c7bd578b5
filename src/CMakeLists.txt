# Modules, dependencies pointing one way:
# core <- {scene, formfactor, oracle, surface}; scene <- visibility; {scene, surface} <- mesh;
# {mesh, visibility, oracle, formfactor} <- solver; surface <- io (file formats only);
# {mesh, surface} <- lightmap; {visibility, surface} <- render; {mesh, visibility, formfactor, surface} <- eval
foreach(module core scene formfactor oracle surface mesh visibility solver io eval lightmap render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
