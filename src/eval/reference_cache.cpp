// On-disk cache of path-traced references, keyed by scene content and settings.
#include "eval/reference_cache.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"

namespace radmesh {

namespace {

/// Version of the reference algorithm: bump when the estimator changes, so old caches go stale.
constexpr std::uint64_t kReferenceVersion = 2;

struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  }
  template <typename T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
};

std::string hex(std::uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

}  // namespace

std::uint64_t referenceKey(const Scene& scene, const ReferenceOptions& o) {
  Fnv1a f;
  f.value(kReferenceVersion);
  for (const Vec3& p : scene.positions) {
    f.value(p.x());
    f.value(p.y());
    f.value(p.z());
  }
  for (const Patch& p : scene.patches) {
    f.bytes(p.corners.data(), sizeof p.corners);
    f.value(p.cornerCount);
    f.value(p.material);
  }
  for (const Material& m : scene.materials) {
    f.value(m.reflectance);
    f.value(m.emission);
  }
  // Only a sky is hashed, so the keys of the references of scenes without one stay as they were.
  if (scene.sky.maxComponent() > 0) f.value(scene.sky);
  f.value(o.probes);
  f.value(o.minProbesPerPatch);
  // The floor as applied, where it is below the option's (many patches), so such a scene's
  // reference is not one traced when the option alone set it; other keys stay as they were.
  if (const int floor = effectiveMinProbesPerPatch(scene, o.probes, o.minProbesPerPatch); floor != o.minProbesPerPatch)
    f.value(floor);
  // The paths as traced: an automatic count (0) is keyed by what it resolves to, so a change
  // of the budget cannot return a reference traced under the old one.
  f.value(o.pathsPerProbe > 0 ? o.pathsPerProbe
                              : automaticPathsPerProbe(stratifiedProbes(scene, o.probes, o.minProbesPerPatch, o.seed).size()));
  f.value(o.rouletteAfter);
  f.value(o.seed);
  return f.h;
}

std::filesystem::path defaultCacheDirectory() {
  if (const char* dir = std::getenv("RADMESH_CACHE_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "radmesh";
  if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".cache" / "radmesh";
  return ".radmesh-cache";
}

void saveReference(const std::filesystem::path& path, const Reference& r, std::uint64_t key) {
  nlohmann::json j;
  j["key"] = hex(key);
  j["rays"] = r.rays;
  j["seconds"] = r.seconds;
  j["paths_per_probe"] = r.pathsPerProbe;
  auto& probes = j["probes"] = nlohmann::json::array();
  for (std::size_t k = 0; k < r.probes.size(); ++k) {
    const Probe& p = r.probes[k];
    probes.push_back({p.patch, p.point.x(), p.point.y(), p.point.z(), p.area, r.radiosity[k].r, r.radiosity[k].g,
                      r.radiosity[k].b, r.standardError[k].r, r.standardError[k].g, r.standardError[k].b});
  }
  std::filesystem::create_directories(path.parent_path());
  AtomicFile file(path, false);
  file.stream() << j.dump() << '\n';
  file.commit();
}

std::optional<Reference> loadReference(const std::filesystem::path& path, std::uint64_t key) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("key").get<std::string>() != hex(key)) return std::nullopt;
    Reference r;
    r.rays = j.at("rays").get<std::uint64_t>();
    r.seconds = j.at("seconds").get<double>();
    r.pathsPerProbe = j.value("paths_per_probe", 0);  // 0: an entry written before it was stored
    for (const auto& p : j.at("probes")) {
      r.probes.push_back({p.at(0).get<std::uint32_t>(), Vec3(p.at(1).get<double>(), p.at(2).get<double>(), p.at(3).get<double>()),
                          p.at(4).get<double>()});
      r.radiosity.emplace_back(p.at(5).get<double>(), p.at(6).get<double>(), p.at(7).get<double>());
      r.standardError.emplace_back(p.at(8).get<double>(), p.at(9).get<double>(), p.at(10).get<double>());
    }
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // damaged entry: recompute
  }
}

std::optional<Reference> cachedReferenceIfPresent(const Scene& scene, const ReferenceOptions& options,
                                                  const std::filesystem::path& cacheDirectory) {
  const std::uint64_t key = referenceKey(scene, options);
  return loadReference(cacheDirectory / ("reference-" + hex(key) + ".json"), key);
}

Reference cachedReference(const Scene& scene, const Visibility& visibility, const ReferenceOptions& options,
                          const std::filesystem::path& cacheDirectory, bool& cached) {
  const std::uint64_t key = referenceKey(scene, options);
  const std::filesystem::path path = cacheDirectory / ("reference-" + hex(key) + ".json");
  if (auto hit = loadReference(path, key)) {
    cached = true;
    return std::move(*hit);
  }
  cached = false;
  Reference r = computeReference(scene, visibility, options);
  saveReference(path, r, key);
  return r;
}

}  // namespace radmesh
