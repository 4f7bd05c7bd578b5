# One static library per module (radmesh::<module>), listed explicitly: a missing module is a
# configure error. The dependency chain (each module uses only those above it) is documented
# in README "Layout".
add_subdirectory(core)
add_subdirectory(scene)
add_subdirectory(formfactor)
add_subdirectory(oracle)
add_subdirectory(surface)
add_subdirectory(mesh)
add_subdirectory(visibility)
add_subdirectory(solver)
add_subdirectory(io)
add_subdirectory(eval)
add_subdirectory(lightmap)
add_subdirectory(render)
add_subdirectory(app)
