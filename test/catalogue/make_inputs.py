#!/usr/bin/python3
# Writes the malformed-input catalogue's files into test/catalogue/inputs/ (rerun after editing;
# cases.json says what radmesh must do with each). Deterministic: the same bytes every run.
import os
import random

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "inputs")

# Two opposed unit squares; the top one emits. Line numbers matter to cases.json:
# 1 mtllib, 2-9 v, 10 usemtl white, 11 f 1 2 3 4, 12 usemtl light, 13 f 5 6 7 8.
V = ["v 0 0 0", "v 0 0 1", "v 1 0 1", "v 1 0 0", "v 0 1 0", "v 1 1 0", "v 1 1 1", "v 0 1 1"]
MTL = "newmtl white\nKd 0.5 0.5 0.5\nnewmtl light\nKd 0 0 0\nKe 1 1 1\n"


def squares(mtl="squares.mtl", verts=None, lines_after=(), white_face="f 1 2 3 4", light_face="f 5 6 7 8",
            white="white", light="light"):
    verts = V if verts is None else verts
    lines = ["mtllib " + mtl] + list(verts) + ["usemtl " + white, white_face, "usemtl " + light, light_face]
    return "\n".join(lines + list(lines_after)) + "\n"


def sub_vertex(index, text):
    v = list(V)
    v[index] = text
    return v


files = {}
files["squares.mtl"] = MTL
files["valid.obj"] = squares()

# --- truncated files
files["truncated_vertex.obj"] = squares().rstrip("\n")[: squares().index("v 1 0 1") + len("v 1 0")]
files["truncated_face.obj"] = squares().rstrip("\n")[:-len(" 7 8")]  # "f 5 6" without newline
files["truncated_mtl.mtl"] = MTL[: MTL.index("Kd 0.5 0.5 0.5") + len("Kd 0.5 0.5")]
files["truncated_mtl.obj"] = squares("truncated_mtl.mtl")
files["truncated_mid_token.obj"] = squares()[: squares().index("v 0 1 0") + len("v 0 1 0")] + "e"  # "v 0 1 0e"

# --- binary junk
rng = random.Random(20240601)
files["junk.obj"] = bytes(rng.randrange(256) for _ in range(8192))
files["junk.mtl"] = bytes(rng.randrange(256) for _ in range(4096))
files["junk_mtl.obj"] = squares("junk.mtl")
files["utf16.obj"] = "\ufeff".encode("utf-16-le") + squares().encode("utf-16-le")
files["utf32.obj"] = squares().encode("utf-32-le")  # no byte-order mark: found by its NUL pattern
files["nul_in_keyword.obj"] = squares().replace("usemtl light", "usemtl\0light").encode()
files["gzip_header.obj"] = b"\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03" + bytes(rng.randrange(256) for _ in range(512))

# --- enormous numbers, NaN, Inf
files["overflow_coordinate.obj"] = squares(verts=sub_vertex(2, "v 1 0 1e400"))
files["huge_coordinate.obj"] = squares(verts=sub_vertex(2, "v 1 0 1e300"))
files["huge_scene.obj"] = squares(verts=[" ".join(["v"] + [str(float(c) * 1e150) for c in v.split()[1:]]) for v in V])
files["float_overflow_scene.obj"] = squares(verts=[" ".join(["v"] + [str(float(c) * 1e40) for c in v.split()[1:]]) for v in V])
files["tiny_scene.obj"] = squares(verts=[" ".join(["v"] + [str(float(c) * 1e-150) for c in v.split()[1:]]) for v in V])
files["nan_coordinate.obj"] = squares(verts=sub_vertex(2, "v 1 0 NaN"))
files["inf_coordinate.obj"] = squares(verts=sub_vertex(2, "v 1 0 -inf"))
files["infinity_coordinate.obj"] = squares(verts=sub_vertex(2, "v 1 0 infinity"))
files["hex_coordinate.obj"] = squares(verts=sub_vertex(2, "v 1 0 0x1p3"))
files["long_number.obj"] = squares(verts=sub_vertex(2, "v 1 0 1" + "0" * 20000))
files["long_line.obj"] = squares(lines_after=["# " + "x" * 200000, "g " + "y" * 100000])
files["nan_kd.mtl"] = MTL.replace("Kd 0.5 0.5 0.5", "Kd 0.5 nan 0.5")
files["nan_kd.obj"] = squares("nan_kd.mtl")
files["inf_ke.mtl"] = MTL.replace("Ke 1 1 1", "Ke inf")
files["inf_ke.obj"] = squares("inf_ke.mtl")
files["huge_ke.mtl"] = MTL.replace("Ke 1 1 1", "Ke 1e300 1e300 1e300")
files["huge_ke.obj"] = squares("huge_ke.mtl")
files["tiny_ke.mtl"] = MTL.replace("Ke 1 1 1", "Ke 1e-300 1e-300 1e-300")
files["tiny_ke.obj"] = squares("tiny_ke.mtl")
files["denormal_ke.mtl"] = MTL.replace("Ke 1 1 1", "Ke 4.9e-324")
files["denormal_ke.obj"] = squares("denormal_ke.mtl")

# --- indices
files["index_out_of_range.obj"] = squares(white_face="f 1 2 3 9")
files["index_negative_out_of_range.obj"] = squares(white_face="f -1 -2 -3 -99")
files["index_zero.obj"] = squares(white_face="f 0 1 2")
files["index_overflow.obj"] = squares(white_face="f 1 2 3 99999999999999999999999")
files["index_not_integer.obj"] = squares(white_face="f 1 2 3.5 4")
files["texcoord_out_of_range.obj"] = squares(white_face="f 1/1 2/1 3/1 4/1")
files["normal_out_of_range.obj"] = squares(lines_after=[], white_face="f 1//1 2//1 3//1 4//1").replace(
    "usemtl white", "vn 0 1 0\nusemtl white").replace("f 1//1 2//1 3//1 4//1", "f 1//1 2//1 3//1 4//2")
files["bad_corner_syntax.obj"] = squares(white_face="f 1/2/3/4 2 3 4")
files["face_before_vertex.obj"] = "mtllib squares.mtl\nusemtl white\nf 1 2 3\n" + "\n".join(V) + "\n"
files["two_corner_face.obj"] = squares(white_face="f 1 2")

# --- degenerate geometry
files["repeated_vertex.obj"] = squares(white_face="f 1 2 2 3")
files["repeated_position.obj"] = squares(verts=V + ["v 0 0 1"], white_face="f 1 2 9 3")
files["all_degenerate.obj"] = squares(white_face="f 1 1 2", light_face="f 5 5 6")
files["zero_area.obj"] = squares(verts=V + ["v 0.5 0 0.5"], white_face="f 1 9 3", lines_after=["usemtl white", "f 1 2 3 4"])
files["sliver.obj"] = squares(verts=V + ["v 0 0 1e-9", "v 1 0 1e-9"], white_face="f 1 9 10 4",
                              lines_after=["usemtl white", "f 1 2 3 4"])
files["needle.obj"] = squares(verts=V + ["v 0.5 1e-7 0.5"], lines_after=["usemtl white", "f 1 3 9"])
files["bowtie.obj"] = squares(white_face="f 1 3 2 4")
files["nonplanar_quad.obj"] = squares(verts=sub_vertex(2, "v 1 0.3 1"))
files["many_sided.obj"] = ("mtllib squares.mtl\n" +
                           "".join("v %.9f 0 %.9f\n" % (0.5 + 0.5 * __import__("math").cos(2 * 3.141592653589793 * k / 1000),
                                                        0.5 + 0.5 * __import__("math").sin(2 * 3.141592653589793 * k / 1000))
                                   for k in range(1000)) +
                           "v 0 1 0\nv 1 1 0\nv 1 1 1\nv 0 1 1\nusemtl white\nf " +
                           " ".join(str(k) for k in range(1000, 0, -1)) + "\nusemtl light\nf 1001 1002 1003 1004\n")

# --- materials
files["missing_mtl.obj"] = squares("nothere.mtl")
files["mtl_is_directory.obj"] = squares("library.mtl")
files["unknown_material.obj"] = squares(white="chalk")
files["usemtl_before_mtllib.obj"] = "usemtl white\n" + squares()
# Line 10: a face before any usemtl (the default material), then the light.
files["no_material.obj"] = "mtllib squares.mtl\n" + "\n".join(V) + "\nf 1 2 3 4\nusemtl light\nf 5 6 7 8\n"
files["lines_only.obj"] = "mtllib squares.mtl\n" + "\n".join(V) + "\nusemtl light\nl 1 2 3\nl 5 6\np 7 8\n"
files["map_kd_before_newmtl.mtl"] = "map_Kd tex.png\n" + MTL
files["map_kd_before_newmtl.obj"] = squares("map_kd_before_newmtl.mtl")
files["mtllib_wrong_ext.mtl"] = MTL
files["mtllib_wrong_ext.obj"] = squares("mtllib_wrong_ext.mat")
files["missing_texture.mtl"] = MTL.replace("Kd 0.5 0.5 0.5", "Kd 0.5 0.5 0.5\nmap_Kd .\\textures\\nothere.png")
files["missing_texture.obj"] = squares("missing_texture.mtl")
# A 4x4 floor (y = 0, facing up) with a 2x2 hole joined by a bridge edge walked twice, as
# LightWave writes polygons with holes, under the light square.
files["keyhole.obj"] = "\n".join(["mtllib squares.mtl"] + V + [
    "v -1.5 0 -1.5", "v -1.5 0 2.5", "v 2.5 0 2.5", "v 2.5 0 -1.5",
    "v -0.5 0 -0.5", "v 1.5 0 -0.5", "v 1.5 0 1.5", "v -0.5 0 1.5",
    "usemtl white", "f 9 10 11 12 9 13 14 15 16 13", "usemtl light", "f 5 6 7 8"]) + "\n"
files["kd_one.mtl"] = MTL.replace("Kd 0.5 0.5 0.5", "Kd 1")
files["kd_one.obj"] = squares("kd_one.mtl")
files["kd_above_one.mtl"] = MTL.replace("Kd 0.5 0.5 0.5", "Kd 0.5 0.5 7")
files["kd_above_one.obj"] = squares("kd_above_one.mtl")
files["kd_negative.mtl"] = MTL.replace("Kd 0.5 0.5 0.5", "Kd -0.1 0.5 0.5")
files["kd_negative.obj"] = squares("kd_negative.mtl")
files["kd_two_numbers.mtl"] = MTL.replace("Kd 0.5 0.5 0.5", "Kd 0.5 0.5")
files["kd_two_numbers.obj"] = squares("kd_two_numbers.mtl")
files["kd_spectral.mtl"] = MTL.replace("Kd 0.5 0.5 0.5", "Kd spectral white.rfl")
files["kd_spectral.obj"] = squares("kd_spectral.mtl")
files["ke_negative.mtl"] = MTL.replace("Ke 1 1 1", "Ke 0 0 -1")
files["ke_negative.obj"] = squares("ke_negative.mtl")
files["kd_before_newmtl.mtl"] = "Kd 0.5 0.5 0.5\n" + MTL
files["kd_before_newmtl.obj"] = squares("kd_before_newmtl.mtl")
files["duplicate_newmtl.mtl"] = MTL + "newmtl white\nKd 0.1 0.1 0.1\n"
files["duplicate_newmtl.obj"] = squares("duplicate_newmtl.mtl")
files["empty.mtl"] = ""
files["empty_mtl.obj"] = squares("empty.mtl")
files["no_emitter.mtl"] = MTL.replace("Ke 1 1 1", "Ke 0 0 0")
files["no_emitter.obj"] = squares("no_emitter.mtl")
files["emitter_unused.obj"] = squares(light="white")

# --- empty and near-empty files
files["empty.obj"] = ""
files["comments_only.obj"] = "# nothing\n\n   \t\n# more nothing\n"
files["only_vertices.obj"] = "\n".join(V) + "\n"
files["newline_only.obj"] = "\n" * 20000
files["crlf.obj"] = squares().replace("\n", "\r\n")
files["crlf.mtl"] = MTL.replace("\n", "\r\n")

# --- camera comment
files["camera_short.obj"] = "# radmesh camera 0 0 0 0 0 1\n" + squares()
files["camera_fov.obj"] = "# radmesh camera 0 0 -3 0 0 1 0 1 0 180\n" + squares()
files["camera_parallel_up.obj"] = "# radmesh camera 0 0 -3 0 0 1 0 0 2 40\n" + squares()

# --- names: the error message must quote paths with spaces and non-ASCII characters intact
files["spaces_error.obj"] = squares("squares.mtl", verts=sub_vertex(2, "v 1 0 x"))
files["unicode_error.obj"] = squares("matériaux☀.mtl", white="blanc cassé")

# --- glTF 2.0 through Assimp: broken buffers, indices and positions must be refused, never crash
import base64, struct, json as _json


def gltf(positions, indices, uri=None, byte_length=None):
    data = struct.pack("<%df" % len(positions), *positions) + struct.pack("<%dH" % len(indices), *indices)
    data += b"\0" * (-len(data) % 4)
    pos_len = 4 * len(positions)
    doc = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(positions) // 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5123, "count": len(indices), "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": pos_len},
                        {"buffer": 0, "byteOffset": pos_len, "byteLength": 2 * len(indices)}],
        "buffers": [{"byteLength": byte_length or len(data),
                     "uri": uri or "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
    }
    return _json.dumps(doc, indent=1) + "\n"


TRIANGLE = [0, 0, 0, 1, 0, 0, 0, 1, 0]
files["gltf_missing_bin.gltf"] = gltf(TRIANGLE, [0, 1, 2], uri="missing.bin", byte_length=44)
files["gltf_nan_position.gltf"] = gltf([0, 0, 0, float("nan"), 0, 0, 0, 1, 0], [0, 1, 2])
files["gltf_truncated.glb"] = b"glTF\x02\x00\x00\x00\xff\x00\x00\x00"
files["gltf_not_json.gltf"] = '{"asset": {"version": "2.0"}, "scenes": [\n'
files["gltf_points_only.gltf"] = gltf(TRIANGLE, [0, 1, 2]).replace('"indices": 1', '"indices": 1, "mode": 0')
# Two triangles, the second naming vertex 4 of 4: Assimp alone would drop it and read one.
files["gltf_index_out_of_range.gltf"] = gltf(TRIANGLE + [1, 1, 0], [0, 1, 2, 1, 3, 4])
# Found by fuzz_gltf_reader: Assimp 5.2 follows a sparse part without its values' bufferView into
# a null pointer, and allocates what a .glb chunk length says (here 2 GB): refused before Assimp.
_doc = _json.loads(gltf(TRIANGLE, [0, 1, 2]))
_doc["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": 1, "componentType": 5123}, "values": {}}
files["gltf_sparse_no_values_view.gltf"] = _json.dumps(_doc, indent=1) + "\n"
_text = gltf(TRIANGLE, [0, 1, 2]).encode()
_text += b" " * (-len(_text) % 4)
files["gltf_huge_json_chunk.glb"] = (b"glTF" + struct.pack("<III", 2, 20 + len(_text), 0x80000000 + len(_text)) + b"JSON" + _text)

os.makedirs(HERE, exist_ok=True)

# --- batch manifests (radmesh batch): bad JSON, unknown keys, wrong types, unsafe names
files["manifest_unknown_key.json"] = '{"defaults": {"raays": 1}, "scenes": ["furnace-cube"]}\n'
files["manifest_not_json.json"] = '{not json\n'
files["manifest_number_overflow.json"] = '{"defaults": {"eps": 8e888}, "scenes": ["furnace-cube"]}\n'
files["manifest_wrong_type.json"] = '{"scenes": [{"scene": "furnace-cube", "rays": "many"}]}\n'
files["manifest_bad_name.json"] = '{"scenes": [{"scene": "furnace-cube", "name": "../up"}]}\n'
files["manifest_missing_scene.json"] = '{"scenes": [{"name": "a"}]}\n'
files["manifest_junk.json"] = bytes(rng.randrange(256) for _ in range(3000))

for name, content in files.items():
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(content if isinstance(content, bytes) else content.encode("utf-8"))
print("wrote %d files to %s" % (len(files), HERE))
