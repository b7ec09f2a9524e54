#!/usr/bin/env python3
"""Writes the broken meshes of tests/data/bad/ (test_bad_meshes, test_cli_meshes).

Each file is broken in one way that a mesh loader must survive: empty or
truncated files, UTF-16 text, headers that declare absurd counts, indices out
of range, NaN and infinite coordinates, points and lines only, garbage bytes,
and glTF node graphs that explode or nest too deep. Run from anywhere:
    python3 tests/data/bad/make_bad.py
"""
import base64
import json
import os
import random
import struct
import sys

here = os.path.dirname(os.path.abspath(__file__))


def write(name, data):
    with open(os.path.join(here, name), "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


TRI_OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
CUBE_OFF = ("OFF\n8 6 0\n-1 -1 1\n1 -1 1\n-1 1 1\n1 1 1\n-1 1 -1\n1 1 -1\n-1 -1 -1\n1 -1 -1\n"
            "4 0 1 3 2\n4 2 3 5 4\n4 4 5 7 6\n4 6 7 1 0\n4 1 7 5 3\n4 6 0 2 4\n")
PLY_HEAD = ("ply\nformat {fmt} 1.0\nelement vertex {v}\nproperty float x\nproperty float y\n"
            "property float z\nelement face {f}\nproperty list {ct} int vertex_indices\nend_header\n")


def ply_head(v, f, fmt="ascii", ct="uchar"):
    text = PLY_HEAD.format(v=v, f=f, fmt=fmt, ct=ct)
    return text if fmt == "ascii" else text.encode()


def stl_binary(facets, count=None):
    out = b"\0" * 80 + struct.pack("<I", len(facets) if count is None else count)
    for n, a, b, c in facets:
        out += struct.pack("<12fH", *n, *a, *b, *c, 0)
    return out


def gltf(nodes, scene_nodes=(0,)):
    buf = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    return json.dumps({
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": list(scene_nodes)}],
        "nodes": nodes, "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"byteLength": len(buf),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(buf).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(buf)}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]}]})


# Empty and truncated.
for ext in ("obj", "off", "ply", "stl", "gltf"):
    write("empty." + ext, b"")
write("truncated.obj", TRI_OBJ + "v 1 1 0\nf 2 4")  # cut inside the second face: a line, no triangle
write("truncated.off", CUBE_OFF[:70])
write("truncated.ply", ply_head(4, 2) + "0 0 0\n1 0 0\n0 1")
write("truncated_binary.ply",
      ply_head(4, 2, "binary_little_endian") + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0))
tri = ((0, 0, 1), (0, 0, 0), (1, 0, 0), (0, 1, 0))
write("truncated_binary.stl", stl_binary([tri, tri], count=12))
write("truncated_ascii.stl", "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0")

# UTF-16 text.
write("utf16_bom.obj", TRI_OBJ.encode("utf-16"))
write("utf16_nobom.obj", TRI_OBJ.encode("utf-16-le"))

# Absurd declared counts: the file holds a triangle, the header claims billions.
write("huge_vertices.off", "OFF\n4000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
write("huge_faces.off", "OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
write("huge_64bit.off", "OFF\n353535235358 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
write("huge_vertices.ply", ply_head(4000000000, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
write("huge_faces_binary.ply", ply_head(3, 300000000, "binary_little_endian") +
      struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<B3i", 3, 0, 1, 2))
write("huge_list.ply", ply_head(3, 1, ct="uint") + "0 0 0\n1 0 0\n0 1 0\n300000000 0 1 2\n")
write("huge_list_binary.ply", ply_head(3, 1, "binary_little_endian", "uint") +
      struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<I3i", 300000000, 0, 1, 2))
write("negative_list.ply", ply_head(3, 1, ct="int") + "0 0 0\n1 0 0\n0 1 0\n-1 0 1 2\n")
write("huge_count.stl", stl_binary([tri], count=0xFFFFFFFF))

# A face without indices: assimp's triangulation asserted (aborting the process) on it.
write("empty_face.ply", ply_head(3, 2) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n")
write("empty_face_binary.ply", ply_head(3, 1, "binary_little_endian") +
      struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<B", 0))

# PLY headers that make assimp loop forever: no end_header, or no newline after it;
# PLY content under a .gltf name (assimp picks the reader by content there).
write("no_end_header.ply", ply_head(3, 1).replace("end_header\n", "") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
write("end_header_at_eof.ply", ply_head(3, 1)[:-1])
write("end_header_junk.ply", ply_head(3, 1, "binary_little_endian").replace(b"end_header\n", b"end_header\x0b") +
      struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<B3i", 3, 0, 1, 2))
write("magic_case.ply", "pLy" + ply_head(4000000000, 1)[3:] + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")  # assimp ignores the case
# assimp's line reader skips a line end at the very start (\r, \n, \0 or \f, up to
# the first \n) before it reads the magic: these are PLY files to it.
write("magic_after_blank_line.ply", "\n" + ply_head(4000000000, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
# assimp reads an unknown element's count from its name's leading digits
# (found by fuzz_mesh: billions of instances), and takes an element's
# properties from the lines right after it.
write("element_name_digits.ply", ply_head(3, 1).replace("end_header\n", "element 3000000000junk 1\nproperty float q\nend_header\n")
      + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n1\n")
write("property_after_comment.ply", ply_head(3, 1).replace("element face 1\n", "element face 1\ncomment list below\n")
      + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
write("end_header_words.ply", ply_head(3, 1).replace("end_header\n", "end_header here\n") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
write("magic_after_crlf.ply", "\r\n" + ply_head(3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")  # loads
write("line_end_no_newline.ply", "\0ply format ascii 1.0 element vertex 3")
write("magic_after_nuls.ply", "\0\0\0\n" + ply_head(3, 1).replace("end_header\n", "") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
write("two_face_elements.ply", ply_head(4, 1).replace("end_header\n", "") + "element face 3\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 3 2\n3 0 1 2\n3 1 3 2\n3 0 2 3\n")
write("two_formats.ply", ply_head(3, 1).replace("format ascii 1.0\n", "format ascii 1.0\nformat binary_little_endian 1.0\n")
      + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
write("opengex_named.gltf", 'vertexarra!{"a1vertexarray (attrib')  # found by fuzz_mesh
write("ply_named.gltf", ply_head(4000000000, 1).replace("end_header\n", ""))

# Indices out of range.
write("index_range.obj", TRI_OBJ + "f 1 2 99\n")
write("index_negative.obj", TRI_OBJ + "f -1 -2 -9\n")
write("index_zero.obj", TRI_OBJ + "f 0 1 2\n")
write("index_range.ply", ply_head(3, 2) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n")
write("index_range.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n")

# NaN and infinite coordinates: the faces that use them are dropped.
write("nan.obj", TRI_OBJ + "v nan 0 0\nf 1 2 4\n")
write("inf.obj", TRI_OBJ + "v inf 0 0\nv 0 -inf 0\nv 1e39 0 0\nf 1 2 4\nf 1 5 2\nf 6 1 2\n")
write("nan.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\nnan 1 1\n3 0 1 2\n3 0 1 3\n")
write("nan_binary.ply", ply_head(4, 2, "binary_little_endian") +
      struct.pack("<12f", 0, 0, 0, 1, 0, 0, 0, 1, 0, float("nan"), float("inf"), 0) +
      struct.pack("<B3i", 3, 0, 1, 2) + struct.pack("<B3i", 3, 0, 1, 3))
write("nan_binary.stl", stl_binary([tri, ((0, 0, 1), (0, 0, 0), (float("nan"), 0, 0), (0, 1, 0))]))
write("all_nan.obj", "v nan 0 0\nv 1 nan 0\nv 0 1 inf\nf 1 2 3\n")

# Points and lines only.
write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\n")
write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\nl 3 1\n")
write("lines.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n2 1 2\n")
write("points_lines.ply", ply_head(3, 2) + "0 0 0\n1 0 0\n0 1 0\n1 0\n2 1 2\n")
write("vertices_only.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n")

# Garbage bytes under a mesh extension (fixed seed: the same bytes every run).
rng = random.Random(1337)
write("garbage.ply", bytes(rng.randrange(256) for _ in range(4096)))
write("garbage_header.ply", b"ply\n" + bytes(rng.randrange(256) for _ in range(4096)))
write("garbage.obj", bytes(rng.randrange(256) for _ in range(4096)))
write("garbage.stl", bytes(rng.randrange(256) for _ in range(4096)))
write("garbage.gltf", bytes(rng.randrange(256) for _ in range(4096)))

# glTF node graphs.
write("gltf_deep.gltf", gltf([{"children": [i + 1]} for i in range(5000)] + [{"mesh": 0}]))
write("gltf_shared.gltf", gltf([{"children": [i + 1, i + 1]} for i in range(26)] + [{"mesh": 0}]))
write("gltf_cycle.gltf", gltf([{"mesh": 0, "children": [1]}, {"children": [0]}]))
write("gltf_bad_accessor.gltf", gltf([{"mesh": 0}]).replace('"count": 3', '"count": 4000000000'))
# A buffer that names a device: assimp must not read /dev/zero for a terabyte.
write("gltf_dev_zero.gltf", json.dumps({
    "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "buffers": [{"byteLength": 1000000000000, "uri": "/dev/zero"}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0]}]}))

# A glTF's "byteOffset" holds "off": with the buffer views first, within the
# 200 bytes where assimp looks for OFF's keyword, these escaped the node
# checks (the shared one took 15 GB).
for name in ("gltf_deep", "gltf_shared"):
    with open(os.path.join(here, name + ".gltf")) as f:
        doc = json.load(f)
    write(name + "_views_first.gltf", json.dumps({"bufferViews": doc.pop("bufferViews"), **doc}))

# Binary glTF (.glb), made from tests/data/tetra.gltf as tests/data/make_glb.py
# makes tetra.glb.
sys.path.insert(0, os.path.dirname(here))
from make_glb import glb, tetra  # noqa: E402

doc, data = tetra()
good = glb(doc, data)
write("empty.glb", b"")
glb_rng = random.Random(4242)
write("garbage.glb", b"glTF" + bytes(glb_rng.randrange(256) for _ in range(4092)))
noise = bytes(glb_rng.randrange(256) for _ in range(1024))
write("garbage_json.glb", b"glTF" + struct.pack("<III", 2, 20 + len(noise), len(noise)) + b"JSON" + noise)
write("truncated.glb", good[:400])
# Declared lengths beyond the file: the JSON chunk's (assimp allocated and
# zeroed 4 GB for it), version 1's scene, the BIN chunk's, a buffer's.
write("glb_huge_json.glb", good[:12] + struct.pack("<I", 0xFFFFFF00) + good[16:])
v1_json = b'{"asset":{"version":"1.0"}}   '
write("glb_v1_huge_scene.glb", b"glTF" + struct.pack("<IIII", 1, 20 + len(v1_json), 0xFFFFFF00, 0) + v1_json)
bin_at = 20 + struct.unpack("<I", good[12:16])[0]
write("glb_huge_bin.glb", good[:bin_at] + struct.pack("<I", 0xFFFFFF00) + good[bin_at + 4:])
views = json.loads(json.dumps(doc))
views["bufferViews"][0]["byteLength"] = 4000000000
write("glb_huge_view.glb", glb(views, data))

# JSON that assimp's reader (rapidjson) and the checks could read apart: a
# node bomb behind an invalid UTF-8 byte (the checks' parser refused the
# text, so they skipped it; found by fuzz_mesh), behind text after a NUL
# (rapidjson stops there), or in the first of two "nodes" keys (nlohmann
# keeps the last, rapidjson's lookup finds the first).
with open(os.path.join(here, "gltf_shared.gltf")) as f:
    shared = f.read()
write("gltf_shared_bad_utf8.gltf", shared.replace('"2.0"', '"2.0", "generator": "\xff"').encode("latin-1"))
write("gltf_shared_nul.gltf", shared.encode() + b"\0 trailing bytes")
write("gltf_shared_duplicate_key.gltf", shared[:-1] + ', "nodes": [{"mesh": 0}]}')

# ASCII PLY data as assimp's reader reads it: a line per instance, split at
# \r, \0 and \f too, each value as far as its parser goes, and a list after a
# property that ends its line read from the bytes earlier lines left in its
# buffer (found by fuzz_mesh: 18 GB).
FLAGGED_HEAD = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                "property float z\nelement face {f}\nproperty int flags\n"
                "property list {ct} int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n")
write("ply_list_past_line.ply", FLAGGED_HEAD.format(f=1, ct="uchar") + "7\n")
write("ply_value_in_parts.ply", FLAGGED_HEAD.format(f=1, ct="int") + "1-4000000000 0 1 2\n")
write("ply_nul_splits_line.ply", ply_head(3, 2) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\0" + "4000000000 0 1 2\n")
# Any format "binary_..." is binary to assimp, big-endian after a 'b' (found
# by fuzz_mesh: "binary_little_\xf3...endian" was binary, its lists unchecked).
write("ply_format_binary_other.ply", ply_head(3, 1, "binary_lsb", "uint") +
      struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<I3i", 300000000, 0, 1, 2))
write("ply_format_binary_b.ply", ply_head(3, 1, "binary_b", "uint") +
      struct.pack(">9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack(">I3i", 300000000, 0, 1, 2))
write("ply_crlf.ply", ply_head(3, 1).replace("\n", "\r\n") + "0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n")

# A scene listing one node 600 times, a node of 2047 with its shared
# descendants: 1.2M nodes, which no node's own count shows.
write("gltf_scene_roots.gltf", gltf([{"children": [i + 1, i + 1]} for i in range(10)] + [{"mesh": 0}],
                                    scene_nodes=[0] * 600))

# glTF 1.0: nodes in an object, children by key. Shared children exploded
# (13 GB in 40 s); a cycle and a deep chain overflowed assimp's stack.
def gltf1(nodes):
    buf = struct.pack("<9f3H2x", 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 2)
    return json.dumps({
        "asset": {"version": "1.0"}, "scene": "s0", "scenes": {"s0": {"nodes": ["n0"]}}, "nodes": nodes,
        "meshes": {"m0": {"primitives": [{"attributes": {"POSITION": "a0"}, "indices": "a1", "mode": 4}]}},
        "buffers": {"b0": {"byteLength": len(buf),
                           "uri": "data:application/octet-stream;base64," + base64.b64encode(buf).decode()}},
        "bufferViews": {"v0": {"buffer": "b0", "byteOffset": 0, "byteLength": 36, "target": 34962},
                        "v1": {"buffer": "b0", "byteOffset": 36, "byteLength": 6, "target": 34963}},
        "accessors": {"a0": {"bufferView": "v0", "byteOffset": 0, "componentType": 5126, "count": 3,
                             "type": "VEC3"},
                      "a1": {"bufferView": "v1", "byteOffset": 0, "componentType": 5123, "count": 3,
                             "type": "SCALAR"}}})


def chain(levels, fanout):
    nodes = {f"n{i}": {"children": [f"n{i + 1}"] * fanout} for i in range(levels)}
    nodes[f"n{levels}"] = {"meshes": ["m0"]}
    return nodes


write("gltf1_chain.gltf", gltf1(chain(3, 1)))  # loads
write("gltf1_shared.gltf", gltf1(chain(26, 2)))
write("gltf1_deep.gltf", gltf1(chain(2000, 1)))
write("gltf1_cycle.gltf", gltf1({"n0": {"children": ["n1"], "meshes": ["m0"]}, "n1": {"children": ["n0"]}}))
shared1 = gltf1(chain(26, 2)).encode()
shared1 += b" " * (-len(shared1) % 4)
write("glb1_shared.glb", b"glTF" + struct.pack("<IIII", 1, 20 + len(shared1), len(shared1), 0) + shared1)

# Formats vkshade does not read: assimp's other importers crashed on test
# models with a few bytes changed (FBX, ASE, COB, 3MF, Collada .zae). A valid
# JSON .gltf that neither glTF importer takes went to any importer whose
# keywords it holds (here MD5's and ASE's).
write("unsupported_format.3ds", b"MM\x10\x00\x00\x00\x02\x00\x0a\x00\x00\x00\x03\x00\x00\x00")
write("no_extension", TRI_OBJ)
write("gltf_md5_keywords.gltf", json.dumps({"asset": "MD5Version 10 commandline \"x\" numJoints 0 numMeshes 0"}))
write("gltf_ase_keywords.gltf", json.dumps({"asset": "*3DSMAX_ASCIIEXPORT 200 *SCENE { }"}))

# OFF as assimp's reader tokenizes it: a '#' comment ends at a \r too (the
# fuzz_mesh finding: 74 bytes, 2.2 GB), a UTF-8 byte-order mark is dropped,
# and a face line of 0 or over 9 vertices counts the faces down without
# counting as read (more of them than faces wrap the count).
write("off_comment_cr.off", "OFF\n# a comment that ends at a carriage return\r4000000000 1 0\n0 0 0\n")
write("off_utf8_bom.off", b"\xef\xbb\xbfOFF\n4000000000 1 0\n0 0 0\n")
write("off_dropped_faces.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n0\n0\n0\n3 0 1 2\n")

# OBJ `l` statements of one vertex: assimp 5.2 copies a vertex it did not
# count, and then fails ("bad vertex index") or, with a longer line after,
# writes past its vertex array (the fuzz_mesh finding, minimised). Also one
# found only after a line continuation and one in a file of CR line ends,
# and one whose index after a normal's slot sends the parser on into bytes
# its line buffer holds from earlier statements.
TRI3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
write("obj_line_one_vertex.obj", "l 2\nv 1 0 0\nv 1 1 0\nv 0 1 0\nl 2\nl 2 3 4\n")
write("obj_line_one_vertex_continued.obj", TRI3 + "l \\\n1\nl 1 2 3\n")
write("obj_line_one_vertex_cr.obj", TRI3.replace("\n", "\r") + "l 1\rl 1 2 3\r")
write("obj_line_one_vertex_after_continuation.obj", "\\\n" + "l 2\nv 1 0 0\nv 1 1 0\nv 0 1 0\nl 2\nl 2 3 4\n")
write("obj_line_fourth_slot.obj", TRI3 + "vt 0 0\nvn 0 0 1\nl 1/1/1/1 2\nf 1 2 3\n")
