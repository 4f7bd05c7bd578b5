// Test support: the built-in test scenes of data/scenes by name.
#pragma once

#include <string>

#include "scene/obj_reader.h"

namespace radmesh::test {

/// A built-in test scene, data/scenes/NAME.obj.
inline Scene loadScene(const std::string& name) {
  return readObj(std::string(RADMESH_DATA_DIR) + "/scenes/" + name + ".obj");
}

}  // namespace radmesh::test
