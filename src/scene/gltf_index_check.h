// A glTF 2.0 file's own JSON, read beside Assimp: the index data check and the material extensions Assimp 5.2 drops.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace radmesh::gltf {

/// The bytes of the file an external buffer names, `uri` exactly as the glTF file writes it
/// (relative to the glTF file); nullopt when it cannot be read.
using BufferLoader = std::function<std::optional<std::string>(const std::string& uri)>;

/// A glTF 2.0 file (.gltf JSON text, or a .glb container: 12-byte header, JSON chunk, optional
/// BIN chunk) parsed once, for what radmesh reads from it beside Assimp.
class Document {
 public:
  /// Parses the file's bytes; a .glb is told by its magic "glTF", whatever the extension. Every
  /// chunk is bounds-checked against the bytes actually there. Throws InputError naming `file`
  /// when the container is broken or the JSON does not parse. Cost O(size).
  Document(std::string bytes, std::string file);
  ~Document();
  Document(Document&&) noexcept;
  Document& operator=(Document&&) noexcept;

  /// KHR_materials_emissive_strength's emissiveStrength of every material, by material index
  /// (1 where the extension is absent or the value is not a number).
  std::vector<double> emissiveStrengths() const;

  /// Checks the index data of every mesh primitive with an `indices` accessor, which Assimp 5.2
  /// does not (it drops a triangle with a bad index and tells only its logger):
  /// - the accessor is SCALAR with componentType 5121, 5123 or 5125 (unsigned byte, short, int);
  /// - its bufferView lies inside its buffer, the accessor (byteOffset, count, the view's
  ///   byteStride when it has one) inside the view, and the buffer has the bytes its byteLength
  ///   declares: an external file beside the glTF file (`load`), a base64 `data:` uri, or the
  ///   .glb's BIN chunk (a truncated .bin is refused, never read past its end);
  /// - every index value is < the count of the primitive's POSITION accessor; a sparse accessor's
  ///   substituted values are checked in place of the ones they replace (its indices < count).
  /// Skipped, with nothing to check: primitives without POSITION (nothing to index) and those
  /// compressed with KHR_draco_mesh_compression (their indices live in the Draco stream, which
  /// Assimp decodes and radmesh then checks on Assimp's output). A buffer is loaded at most once.
  /// Throws InputError naming the file for the first problem, e.g. "mesh 0 'Mesh' primitive 0:
  /// index 255 at position 35 is out of range (the primitive has 24 vertices)". Cost O(indices +
  /// the buffers they use).
  void checkIndices(const BufferLoader& load) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace radmesh::gltf
