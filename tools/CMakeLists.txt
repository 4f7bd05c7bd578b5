# The radmesh command line and the scripts beside it.
add_subdirectory(radmesh)
