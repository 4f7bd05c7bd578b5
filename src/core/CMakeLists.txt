radmesh_add_library(core SOURCES core.cpp atomic_file.cpp units.cpp DEPS Eigen3::Eigen)
