#!/usr/bin/python3
# Writes the glTF fuzzer's hand-made seeds into test/fuzz/corpus/gltf_reader/ (rerun after
# editing). Each seed is a .gltf or .glb, optionally followed by "\n@@bin@@\n" and the bytes
# the fuzzer serves as buffer.bin beside it (gltf_reader_fuzzer.cpp). Deterministic.
import base64
import json
import os
import struct

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "gltf_reader")
SEPARATOR = b"\n@@bin@@\n"


def pad4(b, fill=b"\0"):
    return b + fill * (-len(b) % 4)


def mesh_doc(positions, index_bytes, component_type, index_count, uri=None, extra=None, primitive_extra=None):
    """One mesh of float positions (buffer bytes 0..) and indices after them; uri None = the GLB BIN chunk."""
    pos = struct.pack("<%df" % len(positions), *positions)
    data = pad4(pos + index_bytes)
    lo = [min(positions[i::3]) for i in range(3)]
    hi = [max(positions[i::3]) for i in range(3)]
    primitive = {"attributes": {"POSITION": 0}, "indices": 1}
    primitive.update(primitive_extra or {})
    doc = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"name": "m", "primitives": [primitive]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(positions) // 3, "type": "VEC3", "min": lo, "max": hi},
            {"bufferView": 1, "componentType": component_type, "count": index_count, "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)},
                        {"buffer": 0, "byteOffset": len(pos), "byteLength": len(index_bytes)}],
        "buffers": [{"byteLength": len(data)}],
    }
    if uri is not None:
        doc["buffers"][0]["uri"] = uri if uri != "data" else "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    for k, v in (extra or {}).items():
        doc[k] = v
    return doc, data


def glb(doc, bin_chunk):
    text = pad4(json.dumps(doc, separators=(",", ":")).encode(), b" ")
    chunks = struct.pack("<I", len(text)) + b"JSON" + text
    if bin_chunk is not None:
        chunks += struct.pack("<I", len(pad4(bin_chunk))) + b"BIN\0" + pad4(bin_chunk)
    return b"glTF" + struct.pack("<II", 2, 12 + len(chunks)) + chunks


def text(doc):
    return json.dumps(doc, separators=(",", ":")).encode()


SQUARE = [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0]
TRIANGLE = [0, 0, 0, 1, 0, 0, 0, 1, 0]
u16 = lambda v: struct.pack("<%dH" % len(v), *v)
u32 = lambda v: struct.pack("<%dI" % len(v), *v)
seeds = {}

# A triangle in a base64 data: uri, placed by a translation.
doc, _ = mesh_doc(TRIANGLE, u16([0, 1, 2]), 5123, 3, uri="data")
doc["nodes"][0]["translation"] = [1, 2, 3]
seeds["triangle_data_uri"] = text(doc)

# A square in buffer.bin with an emissive material and KHR_materials_emissive_strength.
doc, data = mesh_doc(SQUARE, u16([0, 1, 2, 0, 2, 3]), 5123, 6, uri="buffer.bin",
                     extra={"materials": [{"name": "lamp", "emissiveFactor": [1, 0.5, 0.25],
                                           "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.6, 1]},
                                           "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 3}}}],
                            "extensionsUsed": ["KHR_materials_emissive_strength"]},
                     primitive_extra={"material": 0})
seeds["square_external_bin"] = text(doc) + SEPARATOR + data

# A .glb: uint32 indices in the BIN chunk, a mirroring node matrix, a perspective camera.
doc, data = mesh_doc(SQUARE, u32([0, 1, 2, 0, 2, 3]), 5125, 6)
doc["nodes"][0]["matrix"] = [-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
doc["nodes"].append({"camera": 0, "translation": [0.5, 0.5, 3]})
doc["scenes"][0]["nodes"].append(1)
doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.1, "aspectRatio": 1.5}}]
seeds["square_glb_uint32_camera"] = glb(doc, data)

# Unsigned byte indices with a sparse substitution (target 5 -> value 3: the second triangle 0 2 3).
doc, data = mesh_doc(SQUARE, bytes([0, 1, 2, 0, 2, 2]), 5121, 6, uri="buffer.bin")
tail = bytes([5, 0, 0, 0]) + bytes([3, 0, 0, 0])
data = data + tail
doc["buffers"][0]["byteLength"] = len(data)
doc["bufferViews"] += [{"buffer": 0, "byteOffset": len(data) - 8, "byteLength": 1},
                       {"buffer": 0, "byteOffset": len(data) - 4, "byteLength": 1}]
doc["accessors"][1]["sparse"] = {"count": 1, "indices": {"bufferView": 2, "componentType": 5121},
                                 "values": {"bufferView": 3}}
seeds["square_sparse_uint8"] = text(doc) + SEPARATOR + data

# A triangle strip without indices (mode 5) and a second, indexed primitive with an index past the end.
doc, data = mesh_doc(SQUARE, u16([0, 1, 2, 0, 2, 4]), 5123, 6, uri="buffer.bin")
doc["meshes"][0]["primitives"].insert(0, {"attributes": {"POSITION": 0}, "mode": 5})
seeds["strip_and_index_out_of_range"] = text(doc) + SEPARATOR + data

os.makedirs(HERE, exist_ok=True)
for name, content in seeds.items():
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(content)
print("wrote %d seeds to %s" % (len(seeds), HERE))
