radmesh_add_library(core SOURCES core.cpp atomic_file.cpp DEPS Eigen3::Eigen)
