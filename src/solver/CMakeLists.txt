radmesh_add_library(solver SOURCES options.cpp interaction_sampler.cpp solve.cpp hierarchical_mc.cpp gathering.cpp face_budget.cpp sky.cpp linear_source.cpp
  DEPS radmesh::core radmesh::mesh radmesh::surface radmesh::visibility radmesh::oracle radmesh::formfactor TBB::tbb)
