# The malformed-input catalogue (cases.json + inputs/) and the assimp-testmodels OBJ corpus: run
# the built radmesh on each case.
radmesh_add_test(catalogue
  SOURCES catalogue_test.cpp assimp_corpus_test.cpp
  DEPS nlohmann_json::nlohmann_json
  LABELS e2e)
target_compile_definitions(test_catalogue PRIVATE RADMESH_EXE="$<TARGET_FILE:radmesh>")
add_dependencies(test_catalogue radmesh)
