#!/usr/bin/env python3
"""Seed corpora for the fuzz harnesses (doc/fuzzing.md), written into OUT/<harness>/.

From the real files at run time (never committed): the shared clouds (first points of each
PCD, and the same points as PointCloud2 layouts), the package's model folders (the SVM's model.svm
cut to a few support vectors, the first trees of model.trees), its grippers and robots; plus the hand-written seeds in
fuzz/seeds/. Inputs stay small (a few KB) so that the fuzzer mutates them fast.
usage: make_corpus.py --root REPO --shared SHARED_DIR --out OUT
"""
import argparse
import glob
import os
import sys
import shutil
import struct

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "scripts"))
from lzf import lzf_decompress  # noqa: E402

MARKER = b"\n%%%%\n"  # fuzz_util.hpp kPartMarker
POINTS = 24  # points kept from each real cloud


def pcd_header(raw):
    """(header lines, data offset) of a PCD file's bytes."""
    lines, pos = [], 0
    while pos < len(raw):
        end = raw.index(b"\n", pos)
        line = raw[pos:end].decode("ascii", "replace").strip()
        pos = end + 1
        lines.append(line)
        if line.startswith("DATA"):
            return lines, pos
    raise ValueError("no DATA line")


def lzf_literal(data):
    """Valid LZF of `data` made of literal runs only (no back references)."""
    out = bytearray()
    for i in range(0, len(data), 32):
        chunk = data[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def cut_pcd(raw, n):
    """(PCD files with only the first n points, their x/y/z if float) of a PCD file's bytes."""
    lines, pos = pcd_header(raw)
    h = {l.split()[0]: l.split()[1:] for l in lines if l and not l.startswith("#")}
    kind = h["DATA"][0]
    fields, types = h["FIELDS"], h["TYPE"]
    sizes = [int(s) for s in h["SIZE"]]
    counts = [int(c) for c in h.get("COUNT", ["1"] * len(sizes))]
    step = sum(s * c for s, c in zip(sizes, counts))
    total = int(h.get("POINTS", [h["WIDTH"][0]])[0])
    n = min(n, total)
    out = []
    for l in lines:
        key = l.split()[0] if l else ""
        out.append({"WIDTH": "WIDTH %d" % n, "HEIGHT": "HEIGHT 1", "POINTS": "POINTS %d" % n}.get(key, l))
    head = ("\n".join(out) + "\n").encode()
    if kind == "ascii":
        rows = [r for r in raw[pos:].split(b"\n") if r.strip()][:n]
        xyz = [tuple(float(r.split()[fields.index(f)]) for f in "xyz") for r in rows] if counts == [1] * len(fields) else []
        return [head + b"\n".join(rows) + b"\n"], xyz
    if kind == "binary":
        aos = raw[pos:pos + n * step]
    else:  # binary_compressed: field-major (all x, then all y, ...) after the LZF
        csize, usize = struct.unpack_from("<II", raw, pos)
        soa = lzf_decompress(raw[pos + 8:pos + 8 + csize], usize)
        widths = [s * c for s, c in zip(sizes, counts)]
        starts = [total * sum(widths[:i]) for i in range(len(widths))]
        aos = b"".join(soa[starts[f] + i * widths[f]:starts[f] + (i + 1) * widths[f]]
                       for i in range(n) for f in range(len(widths)))
    off = {f: sum(s * c for s, c in zip(sizes[:i], counts[:i])) for i, f in enumerate(fields)}
    xyz = []
    if all(f in off and types[fields.index(f)] == "F" and sizes[fields.index(f)] == 4 for f in "xyz"):
        xyz = [tuple(struct.unpack_from("<f", aos, i * step + off[f])[0] for f in "xyz") for i in range(n)]
    binary = head.replace(b"DATA " + kind.encode(), b"DATA binary") + aos
    files = [binary]
    if kind == "binary_compressed":
        soa = b"".join(aos[i * step + off[f]:i * step + off[f] + s * c] for f, s, c in zip(fields, sizes, counts) for i in range(n))
        lzf = lzf_literal(soa)
        files.append(head + struct.pack("<II", len(lzf), len(soa)) + lzf)
    return files, xyz


def cloud2(width, height, step, fields, points):
    """A pointcloud2 harness input (layout in fuzz_pointcloud2.cpp)."""
    b = struct.pack("<IIIIBB", width, height, step, width * step, 0, len(fields))
    for name, off, dt, cnt in fields:
        b += struct.pack("<BIBI", name, off, dt, cnt)
    return b + points


def write(out, harness, name, data):
    d = os.path.join(out, harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def clouds(args):
    for path in sorted(glob.glob(os.path.join(args.shared, "data", "**", "*.pcd"), recursive=True)):
        raw = open(path, "rb").read()
        name = os.path.basename(path)
        try:
            files, xyz = cut_pcd(raw, POINTS)
        except (ValueError, KeyError, IndexError, struct.error):
            continue
        for k, data in enumerate(files):
            write(args.out, "pcd", "%s.%d" % (name, k), data)
        if xyz:
            f32 = b"".join(struct.pack("<4f", x, y, z, 0.0) for x, y, z in xyz)
            write(args.out, "pointcloud2", name + ".xyz16", cloud2(len(xyz), 1, 16, [(0, 0, 7, 1), (1, 4, 7, 1), (2, 8, 7, 1)], f32))
            half = len(xyz) // 2
            f64 = b"".join(struct.pack("<3d", x, y, z) for x, y, z in xyz[:2 * half])
            write(args.out, "pointcloud2", name + ".xyz64", cloud2(half, 2, 24, [(0, 0, 8, 1), (1, 8, 8, 1), (2, 16, 8, 1)], f64))


def cut_svm(text, keep):
    """model.svm with only its first `keep` support vectors of each class."""
    head, sv = text.split("SV\n", 1)
    rows = sv.splitlines()
    lines = head.splitlines()
    nr = [int(v) for v in next(l for l in lines if l.startswith("nr_sv")).split()[1:]]
    starts = [sum(nr[:i]) for i in range(len(nr))]
    kept_nr = [min(keep, n) for n in nr]
    kept = [r for s, n in zip(starts, kept_nr) for r in rows[s:s + n]]
    fixed = []
    for l in lines:
        if l.startswith("total_sv"):
            l = "total_sv %d" % sum(kept_nr)
        elif l.startswith("nr_sv"):
            l = "nr_sv " + " ".join(str(n) for n in kept_nr)
        fixed.append(l)
    return "\n".join(fixed) + "\nSV\n" + "\n".join(kept) + "\n"


def cut_trees(text, keep):
    """model.trees with only its first `keep` trees."""
    lines = text.splitlines()
    out, trees, i = [], 0, 0
    while i < len(lines):
        l = lines[i]
        if l.startswith("trees "):
            out.append("trees %d" % min(keep, int(l.split()[1])))
        elif l.startswith("tree "):
            if trees == keep:
                break
            trees += 1
            n = int(l.split()[1])
            out.extend(lines[i:i + 1 + n])
            i += n
        else:
            out.append(l)
        i += 1
    return "\n".join(out) + "\n"


def model(args):
    """The SVM folder (data/model/svm) with and without its first stage; the shipped trees (data/model)."""
    def reader(d):
        return lambda n: open(os.path.join(d, n), "rb").read() if os.path.exists(os.path.join(d, n)) else b""
    read = reader(os.path.join(args.root, "data", "model", "svm"))
    svm = cut_svm(read("model.svm").decode(), 2).encode()
    files = [read("features.txt"), read("range.txt"), svm]
    write(args.out, "model", "package_model", MARKER.join(files + [read("prefilter.svm"), b""]))
    write(args.out, "model", "package_model_no_prefilter", MARKER.join(files + [b"", b""]))
    read = reader(os.path.join(args.root, "data", "model"))
    trees = cut_trees(read("model.trees").decode(), 3).encode()
    write(args.out, "model", "package_trees", MARKER.join([read("features.txt"), b"", b"", b"", trees]))


def configs(args):
    for path in sorted(glob.glob(os.path.join(args.root, "config", "grippers", "*.yaml"))):
        write(args.out, "gripper_yaml", os.path.basename(path), open(path, "rb").read())
    for d in sorted(glob.glob(os.path.join(args.root, "config", "robots", "*"))):
        urdf, yaml = os.path.join(d, "robot.urdf"), os.path.join(d, "robot.yaml")
        if os.path.exists(urdf) and os.path.exists(yaml):
            write(args.out, "robot", os.path.basename(d), open(urdf, "rb").read() + MARKER + open(yaml, "rb").read())


def seeds(args):
    root = os.path.join(args.root, "fuzz", "seeds")
    for harness in sorted(os.listdir(root)):
        for path in sorted(glob.glob(os.path.join(root, harness, "*"))):
            write(args.out, harness, "seed_" + os.path.basename(path), open(path, "rb").read())


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--root", required=True)
    p.add_argument("--shared", required=True)
    p.add_argument("--out", required=True)
    args = p.parse_args()
    if not os.path.isdir(os.path.join(args.shared, "data")):
        raise SystemExit("make_corpus.py: no shared data in %s (set SHARED)" % args.shared)
    clouds(args)
    model(args)
    configs(args)
    seeds(args)
    for harness in sorted(os.listdir(args.out)):
        print("%-14s %3d seeds" % (harness, len(os.listdir(os.path.join(args.out, harness)))))


if __name__ == "__main__":
    main()
