# Refinement oracles: power, kernel smoothness and mutual information, plus the split rule.
radmesh_add_library(oracle SOURCES oracle.cpp DEPS radmesh::core)
