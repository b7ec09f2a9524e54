#!/usr/bin/env python3
"""Writes tests/data/tetra.glb: tetra.gltf as binary glTF (one JSON chunk, one
BIN chunk holding the buffer that tetra.gltf carries as a data URI), so that
the two formats are tested on the same mesh (test_geometry). Run from anywhere:
    python3 tests/data/make_glb.py
"""
import base64
import json
import os
import struct

here = os.path.dirname(os.path.abspath(__file__))


def glb(doc, binary):
    """A binary glTF 2.0 file: the 12-byte header, then the JSON chunk (padded
    with spaces) and the BIN chunk (padded with zeros) to 4-byte boundaries."""
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + binary
    return b"glTF" + struct.pack("<II", 2, 12 + len(chunks)) + chunks


def tetra():
    """tetra.gltf's document without its buffer's URI, and that buffer's bytes."""
    with open(os.path.join(here, "tetra.gltf")) as f:
        doc = json.load(f)
    buffer = doc["buffers"][0]
    data = base64.b64decode(buffer.pop("uri").split(",", 1)[1])
    assert len(data) == buffer["byteLength"]
    return doc, data


def main():
    doc, data = tetra()
    with open(os.path.join(here, "tetra.glb"), "wb") as f:
        f.write(glb(doc, data))


if __name__ == "__main__":
    main()
