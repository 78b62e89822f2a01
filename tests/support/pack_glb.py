#!/usr/bin/env python3
"""Packs a .gltf with external (or data-URI) buffers and image files into one .glb whose images
live in bufferViews of the BIN chunk, as exporters (Blender, gltfpack, glTF-Transform) write them.

usage: pack_glb.py IN.gltf OUT.glb [--jpeg QUALITY]

--jpeg re-encodes every image as a JPEG (oiiotool, from openimageio-tools) before packing.
Only the layout changes: accessors, materials and nodes stay as they are.
"""
import argparse
import base64
import json
import os
import struct
import subprocess
import sys
import tempfile
import urllib.parse


def read_uri(base, uri):
    if uri.startswith("data:"):
        header, _, payload = uri.partition(",")
        if not header.endswith(";base64"):
            sys.exit("pack_glb.py: only base64 data URIs are supported: " + header)
        return base64.b64decode(payload)
    with open(os.path.join(base, urllib.parse.unquote(uri)), "rb") as f:
        return f.read()


def to_jpeg(data, quality, tmp):
    source = os.path.join(tmp, "in.png")
    target = os.path.join(tmp, "out.jpg")
    with open(source, "wb") as f:
        f.write(data)
    subprocess.run(["oiiotool", source, "--attrib", "Compression", "jpeg:%d" % quality,
                    "-o", target], check=True)
    with open(target, "rb") as f:
        return f.read()


def pack(doc, base, jpeg_quality):
    """Returns (doc, bin): every buffer concatenated into buffer 0, then every image."""
    data = bytearray()
    starts = []
    for buffer in doc.get("buffers", []):
        data += b"\0" * (-len(data) % 8)
        starts.append(len(data))
        data += read_uri(base, buffer["uri"])[:buffer["byteLength"]]
    for view in doc.get("bufferViews", []):
        view["byteOffset"] = view.get("byteOffset", 0) + starts[view["buffer"]]
        view["buffer"] = 0
    views = doc.setdefault("bufferViews", [])
    with tempfile.TemporaryDirectory() as tmp:
        for image in doc.get("images", []):
            if "uri" not in image:
                continue
            payload = read_uri(base, image.pop("uri"))
            mime = "image/jpeg" if payload[:3] == b"\xff\xd8\xff" else "image/png"
            if jpeg_quality is not None and mime == "image/png":
                payload = to_jpeg(payload, jpeg_quality, tmp)
                mime = "image/jpeg"
            data += b"\0" * (-len(data) % 4)
            views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(payload)})
            data += payload
            image["bufferView"] = len(views) - 1
            image["mimeType"] = mime
    doc["buffers"] = [{"byteLength": len(data)}]
    return doc, bytes(data)


def glb_bytes(doc, bin_data):
    """The GLB container (glTF 2.0 section 4.4)."""
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    bin_data += b"\0" * (-len(bin_data) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text
    body += struct.pack("<II", len(bin_data), 0x004E4942) + bin_data
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("input")
    parser.add_argument("output")
    parser.add_argument("--jpeg", type=int, metavar="QUALITY")
    args = parser.parse_args()
    with open(args.input) as f:
        doc = json.load(f)
    doc, data = pack(doc, os.path.dirname(os.path.abspath(args.input)), args.jpeg)
    temporary = args.output + ".tmp"
    with open(temporary, "wb") as f:
        f.write(glb_bytes(doc, data))
    os.replace(temporary, args.output)


if __name__ == "__main__":
    main()
