radmesh_add_library(core SOURCES core.cpp DEPS Eigen3::Eigen)
