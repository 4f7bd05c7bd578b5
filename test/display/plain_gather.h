// The plain point gather the display tests are written for (not the library's defaults).
#pragma once

#include "display/vertex_gather.h"

namespace radmesh::test {

/// 64 shadow + 64 bounce rays per point, no near hits, no vertex fit, no extra vertex bounce
/// rays, no irradiance caching: the gather each display test starts from, setting on top only what it measures. The
/// library's defaults (refine's: 512 rays, near hits, a 16-point fit) would make the tests
/// several times slower and mix into each one the parts it does not test.
inline VertexGatherOptions plainGather() {
  VertexGatherOptions o;
  o.lightSamples = 64;
  o.bounceRays = 64;
  o.nearHitRadius = 0;
  o.fitPointsPerFace = 0;
  o.vertexBounceFactor = 1;
  o.indirectReuse = 0;
  return o;
}

}  // namespace radmesh::test
