#!/usr/bin/env python3
"""Checks `wrinkle info --json FILE` against FILE read independently: the glTF JSON (from the GLB
JSON chunk for a .glb) for counts, types and references, and oiiotool --info for image sizes.

usage: check_info.py FILE INFO.json    exits 1 with the differences listed, 0 when all agree
"""
import base64
import json
import os
import re
import struct
import subprocess
import sys
import tempfile
import urllib.parse

TYPES = {5120: "byte", 5121: "unsigned byte", 5122: "short", 5123: "unsigned short",
         5125: "unsigned int", 5126: "float"}
MODES = {0: "points", 1: "lines", 2: "line loop", 3: "line strip", 4: "triangles",
         5: "triangle strip", 6: "triangle fan"}


def load(path):
    data = open(path, "rb").read()
    if data[:4] != b"glTF":
        return json.loads(data), None
    json_length, = struct.unpack_from("<I", data, 12)
    doc = json.loads(data[20:20 + json_length])
    at = 20 + json_length
    at += -at % 4
    bin_chunk = None
    if at + 8 <= len(data):
        length, kind = struct.unpack_from("<II", data, at)
        if kind == 0x004E4942:
            bin_chunk = data[at + 8:at + 8 + length]
    return doc, bin_chunk


def buffer_bytes(doc, index, base, bin_chunk):
    uri = doc["buffers"][index].get("uri")
    if uri is None:
        return bin_chunk
    if uri.startswith("data:"):
        return base64.b64decode(uri.partition(",")[2])
    return open(os.path.join(base, urllib.parse.unquote(uri)), "rb").read()


def image_bytes(doc, image, base, bin_chunk):
    if "bufferView" in image:
        view = doc["bufferViews"][image["bufferView"]]
        data = buffer_bytes(doc, view["buffer"], base, bin_chunk)
        start = view.get("byteOffset", 0)
        return data[start:start + view["byteLength"]]
    uri = image["uri"]
    if uri.startswith("data:"):
        return base64.b64decode(uri.partition(",")[2])
    return open(os.path.join(base, urllib.parse.unquote(uri)), "rb").read()


def oiio_shape(payload):
    """(width, height, channels, bits) as oiiotool reads the bytes."""
    suffix = ".jpg" if payload[:3] == b"\xff\xd8\xff" else ".png"
    with tempfile.NamedTemporaryFile(suffix=suffix) as f:
        f.write(payload)
        f.flush()
        text = subprocess.run(["oiiotool", "--info", f.name], check=True, capture_output=True,
                              text=True).stdout
    m = re.search(r"(\d+)\s*x\s*(\d+), (\d+) channel, uint(\d+)", text)
    return tuple(int(g) for g in m.groups())


def expected_summary(path):
    doc, bin_chunk = load(path)
    base = os.path.dirname(os.path.abspath(path))
    accessors = doc.get("accessors", [])
    materials = doc.get("materials", [])
    textures = doc.get("textures", [])
    out = {"meshes": [], "images": [], "extensions": sorted(doc.get("extensionsUsed", [])),
           "cameras": len(doc.get("cameras", [])), "materials": len(materials),
           "container": "glb" if bin_chunk is not None or open(path, "rb").read(4) == b"glTF"
           else "gltf"}
    drawn_images = set()
    for mesh in doc.get("meshes", []):
        prims = []
        for p in mesh["primitives"]:
            attrs = {name: (accessors[i]["type"], TYPES[accessors[i]["componentType"]])
                     for name, i in p["attributes"].items()}
            material = materials[p["material"]] if "material" in p else {}
            normal = material.get("normalTexture")
            if normal is None:
                tangents = "none"
            elif "TEXCOORD_%d" % normal.get("texCoord", 0) not in p["attributes"]:
                tangents = "none (the normal map's TEXCOORD is missing)"
            else:
                tangents = "supplied" if "TANGENT" in p["attributes"] else "generated"
            for slot in (normal, material.get("pbrMetallicRoughness", {}).get("baseColorTexture")):
                if slot is not None:
                    drawn_images.add(textures[slot["index"]]["source"])
            prims.append({"vertices": accessors[p["attributes"]["POSITION"]]["count"],
                          "indices": accessors[p["indices"]]["count"] if "indices" in p else 0,
                          "mode": MODES[p.get("mode", 4)], "material": p.get("material", -1),
                          "tangents": tangents, "attributes": attrs})
        out["meshes"].append(prims)
    for i, image in enumerate(doc.get("images", [])):
        payload = image_bytes(doc, image, base, bin_chunk)
        out["images"].append({"bytes": len(payload), "shape": oiio_shape(payload),
                              "decoded": i in drawn_images})
    return out


def actual_summary(info):
    out = {"meshes": [], "images": [], "extensions": sorted(e["name"] for e in info["extensions"]),
           "cameras": len(info["cameras"]), "materials": len(info["materials"]),
           "container": info["container"]}
    for mesh in info["meshes"]:
        out["meshes"].append([{"vertices": p["vertices"], "indices": p["indices"], "mode": p["mode"],
                               "material": p["material"], "tangents": p["tangents"],
                               "attributes": {n: (a["type"], a["componentType"])
                                              for n, a in p["attributes"].items()}}
                              for p in mesh["primitives"]])
    for im in info["images"]:
        out["images"].append({"bytes": im["bytes"],
                              "shape": (im["width"], im["height"], im["channels"], im["bits"]),
                              "decoded": im["decodedByRender"]})
    return out


def main():
    path, info_path = sys.argv[1], sys.argv[2]
    expected = expected_summary(path)
    actual = actual_summary(json.load(open(info_path)))
    if expected != actual:
        for key in expected:
            if expected[key] != actual.get(key):
                print("%s: %s differs:\n  file: %s\n  info: %s" % (path, key, expected[key],
                                                                  actual.get(key)))
        return 1
    vertices = sum(p["vertices"] for m in expected["meshes"] for p in m)
    print("%s: info agrees (%d primitives, %d vertices, %d images)" %
          (os.path.basename(path), sum(len(m) for m in expected["meshes"]), vertices,
           len(expected["images"])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
