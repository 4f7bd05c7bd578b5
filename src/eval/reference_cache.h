// Reference cache: a computed reference is stored on disk under a key made from the scene's
// content and the reference settings, so comparisons do not recompute it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

#include "eval/reference.h"

namespace radmesh {

/// 64-bit FNV-1a fingerprint of everything a reference depends on: geometry (positions,
/// patches), materials, the sky, and the reference settings except the thread count.
std::uint64_t referenceKey(const Scene& scene, const ReferenceOptions& options);

/// Default cache directory: $RADMESH_CACHE_DIR, else $XDG_CACHE_HOME/radmesh, else
/// $HOME/.cache/radmesh, else ./.radmesh-cache.
std::filesystem::path defaultCacheDirectory();

/// Writes the reference as JSON (atomically). Throws std::runtime_error on I/O failure.
void saveReference(const std::filesystem::path& path, const Reference& reference, std::uint64_t key);

/// Reads a reference saved by saveReference if it exists and carries `key`; nullopt otherwise
/// (a missing, stale or damaged cache entry is simply recomputed).
std::optional<Reference> loadReference(const std::filesystem::path& path, std::uint64_t key);

/// The cached reference for the scene and settings if one is on disk; nullopt otherwise
/// (nothing is computed).
std::optional<Reference> cachedReferenceIfPresent(const Scene& scene, const ReferenceOptions& options,
                                                  const std::filesystem::path& cacheDirectory);

/// The cached reference for the scene, computing and saving it when absent. `cached` tells
/// which happened.
Reference cachedReference(const Scene& scene, const Visibility& visibility, const ReferenceOptions& options,
                          const std::filesystem::path& cacheDirectory, bool& cached);

}  // namespace radmesh
