// A glTF 2.0 file's own JSON, read before Assimp: the accessor and index data check, and the material extension Assimp 5.2 drops.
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
  /// chunk is bounds-checked against the bytes actually there. The JSON is read as Assimp 5.2
  /// reads it: up to a NUL byte, ill-formed UTF-8 tolerated (each such byte read as '?').
  /// Throws InputError naming `file` ("cannot read it as glTF 2.0: ...") when the container is
  /// broken or the JSON does not parse; the caller must then not hand the file to Assimp 5.2,
  /// which trusts a .glb chunk length for its allocation. Cost O(size).
  Document(std::string bytes, std::string file);
  ~Document();
  Document(Document&&) noexcept;
  Document& operator=(Document&&) noexcept;

  /// KHR_materials_emissive_strength's emissiveStrength of every material, by material index
  /// (1 where the extension is absent or the value is not a number).
  std::vector<double> emissiveStrengths() const;

  /// Checks what Assimp 5.2 does not check, or follows into a crash, before Assimp reads the
  /// file. First the index data of every mesh primitive with an `indices` accessor (Assimp drops
  /// a triangle with a bad index and tells only its logger):
  /// - the accessor is SCALAR with componentType 5121, 5123 or 5125 (unsigned byte, short, int);
  /// - a mode of glTF's (0-6), and a strip or fan (line loop) of 3 (2) vertices at least: Assimp
  ///   makes count - 2 triangles of one, which wraps around below that;
  /// - every index value is < the count of the primitive's POSITION accessor; a sparse accessor's
  ///   substituted values are checked in place of the ones they replace.
  /// Skipped there, with nothing to check: primitives without POSITION (nothing to index) and
  /// those compressed with KHR_draco_mesh_compression (their indices live in the Draco stream,
  /// which Assimp decodes; the Assimp reader then checks its output).
  /// Then the layout of every accessor a mesh primitive, skin or animation sampler names (the
  /// ones Assimp reads; it crashes on a sparse part without its bufferView):
  /// known componentType and type; its bufferView inside its buffer, its elements (byteOffset,
  /// count, the view's byteStride when it has one, matrix column padding) inside the view; a
  /// sparse part with both bufferViews, its ranges inside them and its indices < count; and every
  /// buffer used has the bytes its byteLength declares: an external file beside the glTF file
  /// (`load`), a base64 `data:` uri, or the .glb's BIN chunk (a truncated .bin is refused, never
  /// read past its end). A buffer is loaded at most once.
  /// Throws InputError naming the file for the first problem, e.g. "mesh 0 'Mesh' primitive 0:
  /// index 255 at position 35 is out of range (the primitive has 24 vertices)". A problem Assimp
  /// reports itself without harm — a member of the wrong JSON type, a buffer file that cannot be
  /// opened — is not thrown: what it is in goes unchecked, the rest is checked, and the first
  /// such problem is returned, so the caller can let Assimp name it and refuse the file with this
  /// message if Assimp reads it anyway. nullopt: everything was checked. Cost O(indices + sparse
  /// substitutions + the buffers they use).
  std::optional<std::string> checkAccessors(const BufferLoader& load) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace radmesh::gltf
