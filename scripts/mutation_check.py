#!/usr/bin/env python3
"""Mutation check of deepcap's file readers (issue 15).

Builds a set of valid inputs (the DDC character beside the project in ../shared/data/ddc, the
assimp-testmodels BVH and BCN character, a tiny synthetic sequence and the files made from it),
mutates one file at a time (copies under a temporary folder; the shared data is never written)
and runs the deepcap command that reads it. Every run is classified:

  crash     killed by a signal, exit code >= 128, or a sanitizer / std::terminate report
  hang      still running after the reader's timeout
  refused   non-zero exit with one error line on stderr that names the mutated file
            (import: the file reported as not used, naming it)
  refused-other / refused-unclear
            a refusal whose message names another input, or no input / several lines
  accepted  exit 0

Mutation classes (a mutation is "invalid by construction" or "ambiguous"):
  truncate   cut at a random byte                                          ambiguous
  byteflip   1-4 random bytes changed                                      ambiguous
  duplicate  a line or a JSON key repeated                                 ambiguous
  huge       1e309 / 99999999999 / 2^32+v in an integer or ranged field    invalid
             1e308 in a float field without a documented range             ambiguous
  nan        nan / inf in a numeric field the reader parses                invalid
  negative   a negative count, index, size or other non-negative field     invalid
  count      a count changed, or a fixed-size record one value short       invalid
  jsontype   a required JSON (or YAML) value of another type               invalid
  deep       100 000 nested brackets in a field                            invalid
  nonutf8    invalid UTF-8 / binary bytes in a structured field            invalid
  empty      an empty file                                                 invalid

An invalid mutation that is accepted is a "silently accepted invalid file"; an ambiguous one
that is accepted must produce finite outputs (stdout and the output files are scanned for
nan/inf, and JSON number arrays for null), else it is a failure too. The fields targeted by
the invalid classes are the ones each reader parses and uses (see the READERS table and the
*_targets functions: e.g. the colour columns of the DDC OBJ's 'v' lines, its 'vn' lines, the
skeleton's trailer after the DOFs, OpenPose's face/hand arrays and extri.yml's R_ when Rot_ is
present are left alone).

Prints a table per reader x class and the totals, saves each failing input (and each unclear
refusal) under --out, and exits 1 when there is a crash, a hang or a silently accepted invalid
file. Standard library only.

  scripts/mutation_check.py --quick --seed=15         # CI: about 2 minutes on 2 busy cores
  scripts/mutation_check.py --per_reader=50 --seed=7  # the full check: about 25 minutes
"""

import argparse
import concurrent.futures
import json
import os
import random
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

CLASSES = ["truncate", "byteflip", "duplicate", "huge", "nan", "negative", "count", "jsontype",
           "deep", "nonutf8", "empty"]
AMBIGUOUS_CLASSES = {"truncate", "byteflip", "duplicate"}
OUTCOMES = ["crash", "hang", "silent", "nonfinite", "refused", "refused-other", "refused-unclear",
            "accepted-valid", "skipped"]
FAILING = {"crash", "hang", "silent", "nonfinite"}
DEEP = 100000
QUICK_CLASSES = 3  # per reader in --quick
BAD_UTF8 = [b"\xff", b"\xfe\xff", b"\xc3\x28", b"\x80", b"\xed\xa0\x80", b"\xf8\x88\x80\x80\x80",
            b"\xc0\xaf", b"\xe2\x82"]
BINARY_BYTES = [b"\x00", b"\x01\x02\x03", b"\x1b[31m", b"\x00\xff\x00\xfe"]


class Mutation:
    def __init__(self, data, desc, invalid, field=""):
        self.data = data
        self.desc = desc
        self.invalid = invalid
        self.field = field


class NoTarget(Exception):
    """The mutation class has nothing to act on in this file."""


# ---------------------------------------------------------------------------------------------
# Text files: tokens with attributes.

class Tok:
    """A token of a text file that mutations may replace.

    kind: 'float' | 'int' | 'word'. nonneg: a negative value is invalid. exact: any other value is
    invalid (counts, indices that must match, pinhole zeros). maxabs: documented range. suffix:
    text glued after the value (the DDC skin's vertex indices). neg_values: negative replacements
    that are invalid here (OBJ's relative indices make '-1' valid).
    """

    def __init__(self, start, end, kind, what, nonneg=False, exact=False, maxabs=None,
                 suffix=b"", neg_values=None, count=False):
        self.start, self.end, self.kind, self.what = start, end, kind, what
        self.nonneg, self.exact, self.maxabs, self.suffix = nonneg, exact, maxabs, suffix
        self.neg_values = neg_values
        self.count = count


class TextSpec:
    """What a text reader parses: tokens, count edits and record edits."""

    def __init__(self):
        self.toks = []
        self.edits = []  # (start, end, replacement bytes, description): invalid 'count' edits

    def add(self, *args, **kwargs):
        self.toks.append(Tok(*args, **kwargs))


NUM_RE = re.compile(rb"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")
INT_RE = re.compile(rb"^[-+]?\d+$")


def lines_of(data):
    """(line index, line start offset, [(start, end, bytes)]) for non-empty lines."""
    out = []
    pos = 0
    for index, line in enumerate(data.split(b"\n")):
        tokens = [(pos + m.start(), pos + m.end(), m.group()) for m in re.finditer(rb"\S+", line)]
        if tokens:
            out.append((index, pos, tokens, line))
        pos += len(line) + 1
    return out


def num_kind(text):
    if INT_RE.match(text):
        return "int"
    if NUM_RE.match(text):
        return "float"
    return None


def add_numbers(spec, tokens, what, first=0, last=None, **kwargs):
    for start, end, text in tokens[first:last]:
        kind = num_kind(text)
        if kind:
            spec.add(start, end, "float" if kind == "int" and not kwargs.get("as_int") else kind,
                     what, **{k: v for k, v in kwargs.items() if k != "as_int"})


def add_count(spec, token, what):
    start, end, text = token
    spec.add(start, end, "int", what, nonneg=True, exact=True, count=True)
    value = int(text)
    for delta in (1, 2, -1, -2):
        if value + delta >= 0:
            spec.edits.append((start, end, str(value + delta).encode(),
                               "%s %d -> %d" % (what, value, value + delta)))


def remove_token_edit(spec, tokens, index, what):
    start, end, text = tokens[index]
    # Remove the token and the space before it.
    spec.edits.append((start - 1 if start > 0 else start, end, b"",
                       "%s: value %d removed" % (what, index)))


def words(spec, tokens, what):
    for start, end, text in tokens:
        spec.add(start, end, "word", what)


def header_words(spec, tokens):
    words(spec, tokens, "header")


def skeleton_targets(data):
    spec = TextSpec()
    lines = lines_of(data)
    it = iter(lines)

    def nxt():
        return next(it)

    _, _, tokens, _ = nxt()
    header_words(spec, tokens)

    def section(keyword_words):
        _, _, tokens, _ = nxt()
        words(spec, tokens[:-1], "keyword '%s'" % keyword_words)
        add_count(spec, tokens[-1], "'%s' count" % keyword_words)
        return int(tokens[-1][2])

    n = section("joints:")
    for _ in range(n):
        _, _, tokens, _ = nxt()
        words(spec, tokens[:3], "joint name/type/parent")
        add_numbers(spec, tokens, "joint offset/axis/scale", 3, 10)
        remove_token_edit(spec, tokens, 5, "joint line")
    m = section("markers:")
    for _ in range(m):
        _, _, tokens, _ = nxt()
        words(spec, tokens[:3], "marker name/joint/type")
        add_numbers(spec, tokens, "marker offset/size/colour", 3)
        if len(tokens) in (6, 10):
            remove_token_edit(spec, tokens, 4, "marker line")
    s = section("scaling joints:")
    for _ in range(s):
        _, _, tokens, _ = nxt()
        words(spec, tokens[:1], "scaling group name")
        add_count(spec, tokens[1], "scaling group size")
        for _ in range(int(tokens[1][2])):
            _, _, tokens, _ = nxt()
            words(spec, tokens, "scaling group member")
    d = section("dofs:")
    for _ in range(d):
        _, _, tokens, _ = nxt()
        words(spec, tokens[:1], "DOF name")
        add_count(spec, tokens[1], "DOF joint count")
        k = int(tokens[1][2])
        _, _, tokens, _ = nxt()
        words(spec, tokens[:1], "DOF limits keyword")
        add_numbers(spec, tokens, "DOF limit", 1)
        for _ in range(k):
            _, _, tokens, _ = nxt()
            words(spec, tokens[:1], "DOF joint name")
            add_numbers(spec, tokens, "DOF weight", 1)
    # The trailer after the DOFs is not read (skeletool_skeleton.cc): no targets there.
    return spec


def skin_targets(data):
    spec = TextSpec()
    lines = lines_of(data)
    header_words(spec, lines[0][2])
    words(spec, lines[1][2], "keyword 'bones:'")
    words(spec, lines[2][2], "bone name")
    words(spec, lines[3][2], "keyword 'vertex weights:'")
    for li, (_, _, tokens, _) in enumerate(lines[4:]):
        index_text = tokens[0][2]
        spec.add(tokens[0][0], tokens[0][1], "int", "vertex index", nonneg=True, exact=True)
        pairs = (len(tokens) - 1) // 2
        for p in range(pairs):
            bone = tokens[1 + 2 * p]
            weight = tokens[2 + 2 * p]
            spec.add(bone[0], bone[1], "int", "bone index", nonneg=True)
            glued = p + 1 < pairs and weight[2].endswith(index_text) and len(weight[2]) > len(
                index_text)
            if glued:  # the sample's writer glued the vertex index onto all but the last weight
                spec.add(weight[0], weight[1] - len(index_text), "float", "skin weight",
                         suffix=b"")
            else:
                spec.add(weight[0], weight[1], "float", "skin weight")
        if len(tokens) >= 3 and li % 50 == 0:
            remove_token_edit(spec, tokens, len(tokens) - 1, "vertex weight line")
    # A vertex line removed: the vertex indices no longer count up / the count is short.
    for li in range(4, len(lines), 400):
        _, start, _, line = lines[li]
        spec.edits.append((start, start + len(line) + 1, b"", "vertex weight line %d removed" % li))
    return spec


def motion_targets(data):
    """Skeletool motion and meshes: 'frame v0 v1 ...' per line after the header."""
    spec = TextSpec()
    lines = lines_of(data)
    header_words(spec, lines[0][2])
    for _, start, tokens, line in lines[1:]:
        spec.add(tokens[0][0], tokens[0][1], "int", "frame index", nonneg=True)
        add_numbers(spec, tokens, "value", 1)
        remove_token_edit(spec, tokens, len(tokens) - 1, "frame line")
    return spec


def segmentation_targets(data):
    spec = TextSpec()
    lines = lines_of(data)
    for li, (_, start, tokens, line) in enumerate(lines):
        spec.add(tokens[0][0], tokens[0][1], "int", "segmentation label", nonneg=True,
                 maxabs=20)
        if li % 500 == 0:
            spec.edits.append((start, start + len(line) + 1, b"", "label line %d removed" % li))
            spec.edits.append((tokens[0][1], tokens[0][1], b" 0", "a second label on line %d" % li))
    return spec


def character_targets(data):
    # Only the header's first word ("skeletool") is checked (character_io.cc); the keywords and
    # the paths after them are read.
    spec = TextSpec()
    lines = lines_of(data)
    words(spec, lines[0][2][:1], "header word 'skeletool'")
    for _, _, tokens, _ in lines[1:]:
        words(spec, tokens, "keyword or path")
    return spec


def calibration_targets(data):
    spec = TextSpec()
    lines = lines_of(data)
    header_words(spec, lines[0][2])
    for _, start, tokens, line in lines[1:]:
        key = tokens[0][2]
        words(spec, tokens[:1], "keyword")
        if key == b"name":
            words(spec, tokens[1:], "camera name")
        elif key == b"sensor":
            add_numbers(spec, tokens, "sensor size (mm)", 1)
        elif key == b"size":
            for t in tokens[1:]:
                spec.add(t[0], t[1], "int", "image size", nonneg=True, maxabs=1e9)
        elif key == b"intrinsic":
            for i, t in enumerate(tokens[1:17]):
                # fx s cx 0 / 0 fy cy 0 / 0 0 1 0 / 0 0 0 1: the constants must be exact.
                exact = i not in (0, 1, 2, 5, 6)
                spec.add(t[0], t[1], "float", "intrinsic[%d]" % i, exact=exact,
                         nonneg=i in (0, 5))
            remove_token_edit(spec, tokens, 7, "intrinsic line")
        elif key == b"extrinsic":
            for i, t in enumerate(tokens[1:17]):
                rotation = i in (0, 1, 2, 4, 5, 6, 8, 9, 10)
                spec.add(t[0], t[1], "float", "extrinsic[%d]" % i, exact=i >= 12,
                         maxabs=1.0 + 1e-3 if rotation else None)
            remove_token_edit(spec, tokens, 7, "extrinsic line")
        elif key in (b"radial", b"distortion"):
            add_numbers(spec, tokens, "distortion", 1, maxabs=1e6)
        elif key == b"animated":
            spec.add(tokens[1][0], tokens[1][1], "int", "animated flag", exact=True, nonneg=True)
    return spec


def bvh_targets(data):
    spec = TextSpec()
    in_motion = False
    for _, start, tokens, line in lines_of(data):
        key = tokens[0][2]
        if in_motion:
            if key == b"Frames:":
                words(spec, tokens[:1], "keyword 'Frames:'")
                s, e, text = tokens[1]
                value = int(text)
                spec.add(s, e, "int", "frame count", nonneg=True, exact=True, count=True)
                for delta in (1, 2, -2, -3):  # one extra line is documented as tolerated
                    if value + delta >= 0:
                        spec.edits.append((s, e, str(value + delta).encode(),
                                           "Frames: %d -> %d" % (value, value + delta)))
            elif key == b"Frame" and len(tokens) > 2:
                words(spec, tokens[:2], "keyword 'Frame Time:'")
                spec.add(tokens[2][0], tokens[2][1], "float", "frame time", nonneg=True)
            else:
                add_numbers(spec, tokens, "channel value")
                remove_token_edit(spec, tokens, len(tokens) - 1, "frame line")
            continue
        if key == b"MOTION":
            in_motion = True
            words(spec, tokens, "keyword")
        elif key == b"OFFSET":
            words(spec, tokens[:1], "keyword")
            add_numbers(spec, tokens, "OFFSET", 1)
            remove_token_edit(spec, tokens, 3, "OFFSET line")
        elif key == b"CHANNELS":
            words(spec, tokens[:1], "keyword")
            add_count(spec, tokens[1], "CHANNELS count")
            words(spec, tokens[2:], "channel name")
        elif key in (b"ROOT", b"JOINT"):
            words(spec, tokens, "joint keyword/name")
        else:
            words(spec, tokens, "keyword")
    return spec


def obj_targets(data):
    """OBJ: v x y z (colours after them are ignored), vt u v, f corners; vn, comments, mtllib and
    usemtl (a missing material only means no texture) are no targets."""
    spec = TextSpec()
    vertices = 0
    for _, start, tokens, line in lines_of(data):
        key = tokens[0][2]
        if key == b"v":
            vertices += 1  # (keywords are no targets: unknown statements are ignored)
            add_numbers(spec, tokens, "vertex position", 1, 4)
            if vertices % 300 == 1:
                spec.edits.append((tokens[2][1], tokens[-1][1], b"",
                                   "'v' line cut to one coordinate"))
        elif key == b"vt":
            add_numbers(spec, tokens, "texture coordinate", 1, 3)
        elif key == b"f":
            for s, e, text in tokens[1:]:
                v = text.split(b"/")[0]
                spec.add(s, s + len(v), "int", "face vertex index", nonneg=True,
                         neg_values=[b"0", b"-%d" % (vertices + 1), b"-99999999"])
            if len(spec.edits) < 400 and vertices and len(tokens) == 4:
                spec.edits.append((tokens[2][1], tokens[3][1], b"", "a face with 2 corners"))
                s, e, text = tokens[1]
                v = text.split(b"/")[0]
                spec.edits.append((s, s + len(v), str(vertices + 1).encode(),
                                   "a face index one past the %d vertices" % vertices))
    return spec


def ply_ascii_targets(data):
    spec = TextSpec()
    lines = lines_of(data)
    counts = {}
    body = None
    for n, (_, start, tokens, line) in enumerate(lines):
        key = tokens[0][2]
        if key == b"end_header":
            words(spec, tokens, "keyword")
            body = n + 1
            break
        if key == b"element":
            # (an element renamed is merely an unknown element: its name is no target)
            words(spec, tokens[:1], "element keyword")
            add_count(spec, tokens[2], "element %s count" % tokens[1][2].decode())
            counts[tokens[1][2]] = int(tokens[2][2])
        elif key != b"comment":
            words(spec, tokens, "header word")
    nv = counts.get(b"vertex", 0)
    for n, (_, start, tokens, line) in enumerate(lines[body:]):
        if n < nv:
            add_numbers(spec, tokens, "vertex value")
            if n % 500 == 0:
                remove_token_edit(spec, tokens, 1, "vertex line")
        else:
            s, e, text = tokens[0]
            spec.add(s, e, "int", "face corner count", nonneg=True, exact=True)
            if n % 500 == 0:
                spec.edits.append((s, e, b"4", "face corner count 3 -> 4"))
                spec.edits.append((tokens[1][0], tokens[1][1], str(nv).encode(),
                                   "face index = vertex count %d" % nv))
            for s, e, text in tokens[1:]:
                spec.add(s, e, "int", "face vertex index", nonneg=True)
    return spec


def off_targets(data):
    spec = TextSpec()
    lines = lines_of(data)
    words(spec, lines[0][2], "header")
    counts = lines[1][2]
    add_count(spec, counts[0], "OFF vertex count")
    add_count(spec, counts[1], "OFF face count")
    nv = int(counts[0][2])
    for n, (_, start, tokens, line) in enumerate(lines[2:]):
        if n < nv:
            add_numbers(spec, tokens, "vertex position")
            if n % 300 == 0:
                remove_token_edit(spec, tokens, 2, "vertex line")
        else:
            spec.add(tokens[0][0], tokens[0][1], "int", "face corner count", nonneg=True,
                     exact=True)
            for s, e, text in tokens[1:]:
                spec.add(s, e, "int", "face vertex index", nonneg=True)
            if n % 300 == 0:
                spec.edits.append((tokens[1][0], tokens[1][1], str(nv).encode(),
                                   "face index = vertex count %d" % nv))
    return spec


X_USED = {b"Mesh", b"SkinWeights", b"AnimationKey", b"FrameTransformMatrix",
          b"AnimTicksPerSecond"}
X_NUM = re.compile(rb"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


def x_targets(data):
    """DirectX .X text: numbers inside Mesh (positions, faces), SkinWeights, AnimationKey,
    FrameTransformMatrix and AnimTicksPerSecond; normals, texture coordinates, templates and
    comments are no targets. A line holding only 'N;' is a count (or the key type; in SkinWeights
    only the first such line, nWeights)."""
    spec = TextSpec()
    stack = []
    pos = 0
    weight_count_seen = False
    for line in data.split(b"\n"):
        stripped = line.strip()
        opened = b"{" in line
        if opened:
            stack.append(stripped.split()[0] if stripped.split() else b"")
            weight_count_seen = False
        top = stack[-1] if stack else b""
        # In SkinWeights only the first 'N;' line is the count (nWeights); a later one is the
        # last vertex index of the list, any other index in range keeps the file valid.
        is_count = bool(re.match(rb"^\s*\d+;\s*$", line)) and not (
            top == b"SkinWeights" and weight_count_seen)
        if top == b"SkinWeights" and is_count:
            weight_count_seen = True
        if top in X_USED and not opened and not stripped.startswith(b"\""):
            if is_count:
                m = re.search(rb"\d+", line)
                add_count(spec, (pos + m.start(), pos + m.end(), m.group()), "%s count" %
                          top.decode())
            else:
                integers = top in (b"Mesh", b"SkinWeights", b"AnimationKey")
                for m in X_NUM.finditer(line):
                    kind = "int" if integers and INT_RE.match(m.group()) else "float"
                    spec.add(pos + m.start(), pos + m.end(), kind, "%s value" % top.decode(),
                             nonneg=kind == "int" and top != b"AnimationKey")
        elif top in X_USED and stripped.startswith(b"\""):
            m = re.search(rb"\"([^\"]*)\"", line)
            if m:
                spec.add(pos + m.start(1), pos + m.end(1), "word", "%s name" % top.decode())
        if b"}" in line and stack:
            for _ in range(line.count(b"}")):
                if stack:
                    stack.pop()
        pos += len(line) + 1
    return spec


def yaml_targets(data, unused_prefixes=()):
    """OpenCV FileStorage YAML (io/opencv_yaml.h): numbers in data lists and H_/W_ sizes; rows
    and cols are counts; camera names are words. Keys starting with `unused_prefixes` are no
    targets (extri.yml's R_ when Rot_ is present). K's fx and fy must be positive, dist within
    +-1e6 (the camera model's documented range) and Rot_ a rotation."""
    spec = TextSpec()
    spec.blocks = []  # (start, end, key) of each top-level key's block, for jsontype/deep
    lines = data.split(b"\n")
    pos = 0
    key = None
    block_start = None
    index = 0
    for line in lines:
        m = re.match(rb"^([A-Za-z_][A-Za-z0-9_-]*):(.*)$", line)
        if m:
            if key is not None:
                spec.blocks.append((block_start, pos - 1, key))
            key = m.group(1)
            block_start = pos
        used = key is not None and not any(key.startswith(p) for p in unused_prefixes)
        if used:
            if m:
                spec.add(pos + m.start(1), pos + m.end(1), "word", "key")
                vm = re.search(rb"\d+", m.group(2))
                if key[:2] in (b"H_", b"W_") and vm:
                    spec.add(pos + m.start(2) + vm.start(), pos + m.start(2) + vm.end(), "int",
                             "image size %s" % key.decode(), nonneg=True, maxabs=1e9)
            else:
                rc = re.match(rb"^(\s+)(rows|cols): (\d+)", line)
                item = re.match(rb"^\s+-\s+\"?([^\"\s]+)", line)
                if rc:
                    add_count(spec, (pos + rc.start(3), pos + rc.end(3), rc.group(3)),
                              "%s %s" % (key.decode(), rc.group(2).decode()))
                elif item:
                    spec.add(pos + item.start(1), pos + item.end(1), "word", "camera name")
                elif b"data:" in line or (re.match(rb"^\s+[-+.\d]", line) and index > 0):
                    off = 0
                    if b"data:" in line:
                        off = line.index(b"data:") + 5
                        index = 0
                    for nm in X_NUM.finditer(line, off):
                        extra = {}
                        if key.startswith(b"dist_"):
                            extra["maxabs"] = 1e6
                        if key.startswith(b"Rot_"):
                            extra["maxabs"] = 1.0 + 1e-3
                        if key.startswith(b"K_") and index in (0, 4):
                            extra["nonneg"] = True
                        if key.startswith(b"K_") and index in (3, 6, 7, 8):
                            extra["exact"] = True  # the zeros and the one of a pinhole K
                        spec.add(pos + nm.start(), pos + nm.end(), "float",
                                 "%s data[%d]" % (key.decode(), index), **extra)
                        index += 1
        pos += len(line) + 1
    if key is not None:
        spec.blocks.append((block_start, pos - 1, key))
    spec.blocks = [b for b in spec.blocks if not any(b[2].startswith(p) for p in unused_prefixes)]
    return spec


# ---------------------------------------------------------------------------------------------
# Text mutators.

def splice(data, start, end, replacement):
    return data[:start] + replacement + data[end:]


def pick(rng, items):
    if not items:
        raise NoTarget()
    return items[rng.randrange(len(items))]


def text_mutation(cls, data, spec, rng):
    toks = spec.toks
    numeric = [t for t in toks if t.kind in ("float", "int")]
    if cls == "huge":
        t = pick(rng, numeric)
        old = data[t.start:t.end]
        variant = rng.choice([b"1e309", b"-1e309", b"99999999999", b"4294967297", b"1e308",
                              b"-1e308"])
        if variant in (b"4294967297",) and t.kind == "int":
            try:
                variant = str(int(old) + 2 ** 32).encode()
            except ValueError:
                pass
        value = float(variant)
        if abs(value) == float("inf"):
            invalid = True  # beyond the double range: "1e309" is no finite number
        elif t.kind == "int" or t.exact:
            invalid = True  # not an int / must stay what it is
        elif t.maxabs is not None:
            invalid = abs(value) > t.maxabs
        else:
            invalid = False  # a large finite float: the outputs must stay finite
        return Mutation(splice(data, t.start, t.end, variant + t.suffix),
                        "%s '%s' -> '%s'" % (t.what, old.decode(errors="replace"),
                                             variant.decode()), invalid, t.what)
    if cls == "nan":
        t = pick(rng, numeric)
        old = data[t.start:t.end]
        variant = rng.choice([b"nan", b"NaN", b"-nan", b"inf", b"-inf", b"Infinity", b"1e999"])
        return Mutation(splice(data, t.start, t.end, variant + t.suffix),
                        "%s '%s' -> '%s'" % (t.what, old.decode(errors="replace"),
                                             variant.decode()), True, t.what)
    if cls == "negative":
        t = pick(rng, [t for t in numeric if t.nonneg])
        old = data[t.start:t.end]
        if t.neg_values:
            variant = rng.choice(t.neg_values)
        else:
            stripped = old.lstrip(b"+-")
            variant = rng.choice([b"-1", b"-" + stripped if stripped.strip(b"0.") else b"-1",
                                  b"-2147483648"])
        return Mutation(splice(data, t.start, t.end, variant + t.suffix),
                        "%s '%s' -> '%s'" % (t.what, old.decode(errors="replace"),
                                             variant.decode()), True, t.what)
    if cls == "count":
        start, end, replacement, desc = pick(rng, spec.edits)
        return Mutation(splice(data, start, end, replacement), desc, True, "count")
    if cls == "deep":
        t = pick(rng, toks)
        old = data[t.start:t.end]
        opener = rng.choice([b"[", b"{", b"("])
        closer = {b"[": b"]", b"{": b"}", b"(": b")"}[opener]
        variant = opener * DEEP + closer * DEEP
        return Mutation(splice(data, t.start, t.end, variant),
                        "%s '%s' -> %d nested '%s'" % (t.what, old.decode(errors="replace")[:30],
                                                       DEEP, opener.decode()), True, t.what)
    if cls == "nonutf8":
        if rng.random() < 0.15:
            junk = bytes(rng.randrange(256) for _ in range(rng.randrange(64, 4096)))
            return Mutation(junk, "the whole file replaced by %d random bytes" % len(junk), True,
                            "file")
        t = pick(rng, toks)
        old = data[t.start:t.end]
        bad = rng.choice(BAD_UTF8 + BINARY_BYTES)
        at = rng.randrange(0, max(1, t.end - t.start) + 1)
        new = old[:at] + bad + old[at:]
        return Mutation(splice(data, t.start, t.end, new),
                        "%s '%s' -> %r" % (t.what, old.decode(errors="replace")[:30], new[:40]),
                        True, t.what)
    if cls == "duplicate":
        lines = data.split(b"\n")
        candidates = [i for i, l in enumerate(lines) if l.strip()]
        i = pick(rng, candidates)
        lines.insert(i + 1, lines[i])
        return Mutation(b"\n".join(lines), "line %d repeated: %r" % (i + 1, lines[i][:50]), False,
                        "line")
    raise NoTarget()


def generic_mutation(cls, data, rng):
    """Classes that need no knowledge of the format; None when `cls` is not one of them."""
    if cls == "empty":
        return Mutation(b"", "empty file", True, "file")
    if cls == "truncate":
        if len(data) < 2:
            raise NoTarget()
        at = rng.randrange(1, len(data))
        return Mutation(data[:at], "truncated at byte %d of %d" % (at, len(data)), False, "file")
    if cls == "byteflip":
        out = bytearray(data)
        n = rng.randrange(1, 5)
        where = []
        for _ in range(n):
            i = rng.randrange(len(out))
            out[i] ^= rng.randrange(1, 256)
            where.append(i)
        return Mutation(bytes(out), "bytes %s changed" % sorted(where), False, "file")
    return None


# ---------------------------------------------------------------------------------------------
# JSON files: a value at a path replaced through a placeholder, so the rest of the file is
# written by json.dumps.

class JField:
    """A JSON value a reader uses. types: the JSON types it accepts ('number', 'integer',
    'string', 'array', 'object', 'bool', 'null'). nonneg: negative invalid. fixed: an array whose
    length is fixed; minlen: removing below it invalid. count: an integer count (changing it is
    invalid). maxabs: documented range. intfield: must be an int (no 1e308)."""

    def __init__(self, path, value, types, nonneg=False, fixed=False, minlen=None, count=False,
                 maxabs=None, wide=False, nonfinite_ok=False):
        self.path, self.value, self.types = path, value, types
        self.nonneg, self.fixed, self.minlen, self.count, self.maxabs = (nonneg, fixed, minlen,
                                                                         count, maxabs)
        self.wide = wide                  # a 64-bit integer: 99999999999 fits
        self.nonfinite_ok = nonfinite_ok  # documented: NaN/inf/null read as a missing value


PLACEHOLDER = "@@deepcap-mutation@@"


def json_path_text(path):
    out = ""
    for p in path:
        out += "[%d]" % p if isinstance(p, int) else ("." + p if out else p)
    return out or "(top)"


def json_set(root, path, value):
    node = root
    for p in path[:-1]:
        node = node[p]
    old = node[path[-1]]
    node[path[-1]] = value
    return node, path[-1], old


def json_dump_with(root, path, raw, compact):
    """The JSON text of `root` with the value at `path` replaced by raw bytes."""
    if not path:
        return raw
    node, key, old = json_set(root, path, PLACEHOLDER)
    try:
        text = json.dumps(root, separators=(",", ":") if compact else None,
                          indent=None if compact else 1).encode()
    finally:
        node[key] = old
    return text.replace(json.dumps(PLACEHOLDER).encode(), raw, 1)


TYPE_EXAMPLES = {
    "number": [b"1.5", b"0", b"-3"],
    "string": [b"\"abc\"", b"\"1\"", b"\"\""],
    "array": [b"[]", b"[1, 2, 3]", b"[\"x\"]"],
    "object": [b"{}", b"{\"a\": 1}"],
    "null": [b"null"],
    "bool": [b"true", b"false"],
}


def json_type_of(value):
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, (int, float)):
        return "number"
    if isinstance(value, str):
        return "string"
    if isinstance(value, list):
        return "array"
    return "object"


def json_mutation(cls, data, root, fields, rng, compact):
    def dump(path, raw):
        return json_dump_with(root, path, raw, compact)

    numbers = [f for f in fields if json_type_of(f.value) == "number"]
    if cls == "huge":
        f = pick(rng, numbers)
        integer = "integer" in f.types
        variant = rng.choice([b"1e309", b"-1e309", b"99999999999", b"2^32", b"1e308", b"-1e308"])
        if variant == b"2^32":
            variant = str(int(f.value) + 2 ** 32 if integer else 2 ** 32 + 1).encode()
        value = float(variant)
        if abs(value) == float("inf"):
            invalid = True
        elif f.wide and INT_RE.match(variant) and abs(int(variant)) < 2 ** 63:
            invalid = False  # an int64 field holds it
        elif integer or f.count:
            invalid = True
        elif f.maxabs is not None:
            invalid = abs(value) > f.maxabs
        else:
            invalid = False
        return Mutation(dump(f.path, variant), "%s %r -> %s" % (
            json_path_text(f.path), f.value, variant.decode()), invalid, json_path_text(f.path))
    if cls == "nan":
        f = pick(rng, numbers or fields)
        variant = rng.choice([b"NaN", b"nan", b"Infinity", b"-Infinity", b"inf"])
        return Mutation(dump(f.path, variant), "%s %r -> %s" % (
            json_path_text(f.path), f.value, variant.decode()), not f.nonfinite_ok,
            json_path_text(f.path))
    if cls == "negative":
        f = pick(rng, [f for f in numbers if f.nonneg])
        variant = rng.choice([b"-1", ("-%s" % f.value).encode() if f.value else b"-1",
                              b"-2147483648", b"-99999999999"])
        return Mutation(dump(f.path, variant), "%s %r -> %s" % (
            json_path_text(f.path), f.value, variant.decode()), True, json_path_text(f.path))
    if cls == "count":
        candidates = [f for f in fields if f.fixed or f.minlen is not None or f.count]
        f = pick(rng, candidates)
        if f.count:
            delta = rng.choice([1, -1, 2])
            new = max(0, int(f.value) + delta) if int(f.value) + delta >= 0 else int(f.value) + 1
            return Mutation(dump(f.path, str(new).encode()), "%s %d -> %d" % (
                json_path_text(f.path), f.value, new), True, json_path_text(f.path))
        value = list(f.value)
        if f.fixed and (rng.random() < 0.5 or not value):
            value = value + [value[-1] if value else 0]
            what = "one element more (%d)" % len(value)
        else:
            value = value[:-1]
            what = "one element fewer (%d)" % len(value)
        return Mutation(dump(f.path, json.dumps(value).encode()), "%s: %s" % (
            json_path_text(f.path), what), True, json_path_text(f.path))
    if cls == "jsontype":
        f = pick(rng, fields)
        accepted = set(f.types)
        if "number" in accepted or "integer" in accepted:
            accepted.add("number")
        choices = [t for t in TYPE_EXAMPLES if t not in accepted]
        t = rng.choice(choices)
        variant = rng.choice(TYPE_EXAMPLES[t])
        return Mutation(dump(f.path, variant), "%s (%s) -> %s %s" % (
            json_path_text(f.path), json_type_of(f.value), t, variant.decode()),
            not (t == "null" and f.nonfinite_ok), json_path_text(f.path))
    if cls == "deep":
        opener = rng.choice(["[", "{\"a\":"])
        closer = "]" if opener == "[" else "}"
        inner = "1" if opener != "[" else ""
        variant = (opener * DEEP + inner + closer * DEEP).encode()
        if rng.random() < 0.25:
            return Mutation(variant, "the whole file: %d nested '%s'" % (DEEP, opener[0]), True,
                            "(top)")
        f = pick(rng, fields)
        return Mutation(dump(f.path, variant), "%s -> %d nested '%s'" % (
            json_path_text(f.path), DEEP, opener[0]), True, json_path_text(f.path))
    if cls == "nonutf8":
        if rng.random() < 0.15:
            junk = bytes(rng.randrange(256) for _ in range(rng.randrange(64, 4096)))
            return Mutation(junk, "the whole file replaced by %d random bytes" % len(junk), True,
                            "file")
        strings = [f for f in fields if isinstance(f.value, str)]
        bad = rng.choice(BAD_UTF8 + [b"\x00", b"\x01", b"\x1b"])
        if strings and rng.random() < 0.7:
            f = pick(rng, strings)
            text = json.dumps(f.value).encode()
            at = rng.randrange(1, len(text))
            variant = text[:at] + bad + text[at:]
            return Mutation(dump(f.path, variant), "%s %r -> %r" % (
                json_path_text(f.path), f.value, variant[:40]), True, json_path_text(f.path))
        # A key of an object on the path of a used value.
        f = pick(rng, [f for f in fields if f.path and isinstance(f.path[-1], str)])
        text = dump(f.path, PLACEHOLDER.encode())
        key = json.dumps(f.path[-1]).encode() + b":"
        where = text.find(PLACEHOLDER.encode())
        kpos = text.rfind(key[:-1], 0, where)
        if kpos < 0:
            raise NoTarget()
        variant_key = key[:-2] + bad + b"\""
        text = text[:kpos] + variant_key + text[kpos + len(key) - 1:]
        text = text.replace(PLACEHOLDER.encode(), json.dumps(f.value).encode(), 1)
        return Mutation(text, "key %s -> %r" % (json_path_text(f.path), variant_key), True,
                        json_path_text(f.path))
    if cls == "duplicate":
        objects = [f for f in fields if f.path and isinstance(f.path[-1], str)]
        f = pick(rng, objects)
        same = rng.random() < 0.5
        other = f.value if same else _other_value(f.value, rng)
        raw = json.dumps(f.value).encode() + b", " + json.dumps(f.path[-1]).encode() + b": " + \
            json.dumps(other).encode()
        return Mutation(dump(f.path, raw), "key %s repeated (%s value %s)" % (
            json_path_text(f.path), "same" if same else "other",
            json.dumps(other)[:30]), False, json_path_text(f.path))
    raise NoTarget()


def _other_value(value, rng):
    if isinstance(value, bool):
        return not value
    if isinstance(value, (int, float)):
        return value + 1
    if isinstance(value, str):
        return value + "x"
    if isinstance(value, list):
        return value[:-1] if value else value
    return value


def walk_json(root, visit):
    """Calls visit(path, value) for every value; collects the JField it returns."""
    out = []
    stack = [((), root)]
    while stack:
        path, value = stack.pop()
        f = visit(path, value)
        if f is not None:
            out.append(f)
        if isinstance(value, dict):
            for k, v in value.items():
                stack.append((path + (k,), v))
        elif isinstance(value, list):
            for i, v in enumerate(value):
                stack.append((path + (i,), v))
    out.reverse()
    return out


def pattern_fields(patterns):
    """A visitor from (pattern, attributes) pairs; a pattern is a tuple of keys, '*' for any
    object key and '#' for any array index."""
    def visit(path, value):
        for pattern, attrs in patterns:
            if len(pattern) != len(path):
                continue
            ok = True
            for p, q in zip(pattern, path):
                if p == "*" and isinstance(q, str):
                    continue
                if p == "#" and isinstance(q, int):
                    continue
                if p != q:
                    ok = False
                    break
            if ok:
                return JField(path, value, **attrs)
        return None
    return visit


N = {"types": ["number"]}
INT = {"types": ["integer"]}
S = {"types": ["string"]}
A = {"types": ["array"]}
O = {"types": ["object"]}


def sequence_fields(root):
    return walk_json(root, pattern_fields([
        (("format",), S), (("character",), S), (("landmarks",), {"types": ["string", "null"]}),
        (("graph",), {"types": ["string", "null"]}),
        (("fps",), {"types": ["number"], "nonneg": True}),
        (("frames",), A), (("frames", "#"), {"types": ["integer"], "nonneg": True}),
        (("cameras",), A), (("cameras", "#"), S), (("units",), S),
        (("recipe",), {"types": ["object", "null"]}), (("seed",), {"types": ["integer", "null"], "wide": True}),
    ]))


def openpose_fields(root):
    # Keypoint magnitudes beyond 1e7 px, negative confidences and non-finite values (NaN,
    # Infinity, nan, inf, null) are documented as read as no detection (openpose.h): huge
    # coordinates, NaN and null are no invalid mutation of a keypoint, negatives none.
    return walk_json(root, pattern_fields([
        (("people",), A), (("people", "#"), O),
        (("people", "#", "pose_keypoints_2d"), {"types": ["array"], "fixed": True}),
        (("people", "#", "pose_keypoints_2d", "#"), {"types": ["number"],
                                                     "nonfinite_ok": True}),
        (("people", "#", "person_id"), {"types": ["array", "integer"]}),
        (("people", "#", "person_id", "#"), INT),
    ]))


def annots_fields(root):
    return walk_json(root, pattern_fields([
        (("annots",), A), (("annots", "#"), O),
        (("annots", "#", "personID"), INT),
        (("annots", "#", "keypoints"), {"types": ["array"], "minlen": 25}),
        (("annots", "#", "keypoints", "#"), {"types": ["array"], "fixed": True}),
        (("annots", "#", "keypoints", "#", "#"), N),
    ]))


def points_fields(root):
    return walk_json(root, pattern_fields([
        (("*",), O), (("*", "*"), {"types": ["array"], "fixed": True}),
        (("*", "*", "#"), {"types": ["number"], "maxabs": 1e7}),
    ]))


def deformation_fields(root):
    return walk_json(root, pattern_fields([
        (("format",), S), (("nodes",), {"types": ["integer"], "nonneg": True, "count": True}),
        (("frames",), O), (("frames", "*"), O),
        (("frames", "*", "A"), {"types": ["array"], "fixed": True}),
        (("frames", "*", "T"), {"types": ["array"], "fixed": True}),
        (("frames", "*", "A", "#"), N), (("frames", "*", "T", "#"), N),
    ]))


def graph_fields(root):
    nodes = len(root["nodes"])
    return walk_json(root, pattern_fields([
        (("format",), S),
        (("template_vertices",), {"types": ["integer"], "nonneg": True, "count": True}),
        (("unconnected_vertices",), {"types": ["integer"], "nonneg": True}),
        (("nodes",), A), (("nodes", "#"), O),
        (("nodes", "#", "vertex"), {"types": ["integer"], "nonneg": True}),
        (("nodes", "#", "position"), {"types": ["array"], "fixed": True}),
        (("nodes", "#", "position", "#"), N),
        (("nodes", "#", "radius"), {"types": ["integer"], "nonneg": True}),
        (("nodes", "#", "rigidity"), N),
        (("edges",), A), (("edges", "#"), {"types": ["array"], "fixed": True}),
        (("edges", "#", 0), {"types": ["integer"], "nonneg": True}),
        (("edges", "#", 1), {"types": ["integer"], "nonneg": True}),
        (("edges", "#", 2), N),
        (("vertex_nodes",), {"types": ["array"], "fixed": True}),
        (("vertex_nodes", "#"), A),
        (("vertex_nodes", "#", "#"), {"types": ["array"], "fixed": True}),
        (("vertex_nodes", "#", "#", 0), {"types": ["integer"], "nonneg": True}),
        (("vertex_nodes", "#", "#", 1), {"types": ["number"], "nonneg": True, "maxabs": 1.0}),
        (("landmark_nodes",), A),
        (("landmark_nodes", "#"), {"types": ["integer"], "nonneg": True}),
    ])), nodes


def landmarks_fields(root):
    return walk_json(root, pattern_fields([
        (("landmarks",), A), (("landmarks", "#"), O), (("landmarks", "#", "name"), S),
        (("landmarks", "#", "joint"), S), (("landmarks", "#", "marker"), S),
        (("landmarks", "#", "offset"), {"types": ["array"], "fixed": True}),
        (("landmarks", "#", "offset", "#"), N),
        (("landmarks", "#", "rest_position"), {"types": ["array"], "fixed": True}),
        (("landmarks", "#", "rest_position", "#"), N),
        (("landmarks", "#", "openpose"), {"types": ["integer", "null"], "nonneg": True,
                                          "maxabs": 24}),
        (("landmarks", "#", "eval14"), {"types": ["bool"]}),
    ]))


def retarget_fields(root):
    return walk_json(root, pattern_fields([
        (("source_root",), S), (("target_root",), S), (("convention",), S),
        (("reference",), S), (("drop_first_frame",), {"types": ["bool"]}),
        (("bones",), A), (("bones", "#"), O), (("bones", "#", "source"), S),
        (("bones", "#", "target"), S), (("bones", "#", "optional"), {"types": ["bool"]}),
    ]))


def report_fields(root):
    # mvbl's report.json: only frames.<f>.translation_mm is read (prediction_io.cc).
    return walk_json(root, pattern_fields([
        (("frames",), O), (("frames", "*"), O),
        (("frames", "*", "translation_mm"), {"types": ["array"], "fixed": True}),
        (("frames", "*", "translation_mm", "#"), N),
    ]))


# ---------------------------------------------------------------------------------------------
# Binary files.

def png_chunks(data):
    pos = 8
    out = []
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        out.append((pos, length, kind))
        pos += 12 + length
    return out


def png_chunk(kind, body):
    return struct.pack(">I", len(body)) + kind + body + struct.pack(
        ">I", zlib.crc32(kind + body) & 0xffffffff)


def make_png(width, height, gray_rows):
    raw = b"".join(b"\x00" + row for row in gray_rows)
    return (b"\x89PNG\r\n\x1a\n" +
            png_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)) +
            png_chunk(b"IDAT", zlib.compress(raw)) + png_chunk(b"IEND", b""))


def png_mutation(cls, data, rng):
    (ihdr_pos, _, _) = png_chunks(data)[0]
    width, height = struct.unpack(">II", data[ihdr_pos + 8:ihdr_pos + 16])
    rest = data[ihdr_pos + 16:ihdr_pos + 8 + 13]

    def with_size(w, h):
        body = struct.pack(">II", w, h) + rest
        return data[:ihdr_pos] + png_chunk(b"IHDR", body) + data[ihdr_pos + 25:]

    if cls == "huge":
        w, h = rng.choice([(0x7fffffff, height), (width, 0x7fffffff), (100000, 100000),
                           (0xffffffff, 0xffffffff)])
        return Mutation(with_size(w, h), "IHDR size %dx%d -> %dx%d (CRC fixed)" % (
            width, height, w, h), True, "IHDR")
    if cls == "negative":
        w, h = rng.choice([(0, height), (width, 0), (0x80000000, height)])
        return Mutation(with_size(w, h), "IHDR size -> %dx%d (zero or negative as int32)" % (
            w, h), True, "IHDR")
    if cls == "count":
        # A valid PNG of another size than the camera's.
        w, h = rng.choice([(width - 1, height), (width, height + 2), (width // 2, height // 2)])
        rows = [bytes([255 if (x + y) % 7 else 0 for x in range(w)]) for y in range(h)]
        return Mutation(make_png(w, h, rows), "a valid %dx%d PNG for a %dx%d camera" % (
            w, h, width, height), True, "size")
    if cls == "nonutf8":
        junk = bytes(rng.randrange(256) for _ in range(rng.randrange(64, 4096)))
        return Mutation(junk, "the whole file replaced by %d random bytes" % len(junk), True,
                        "file")
    if cls == "duplicate":
        chunks = png_chunks(data)
        pos, length, kind = pick(rng, [c for c in chunks if c[2] == b"IDAT"])
        chunk = data[pos:pos + 12 + length]
        return Mutation(data[:pos] + chunk + data[pos:], "IDAT chunk repeated", False, "IDAT")
    raise NoTarget()


def jpeg_sof(data):
    pos = 2
    while pos + 4 < len(data):
        if data[pos] != 0xff:
            return None
        marker = data[pos + 1]
        length = struct.unpack(">H", data[pos + 2:pos + 4])[0]
        if marker in (0xc0, 0xc1, 0xc2):
            return pos
        pos += 2 + length
    return None


def jpeg_size(data):
    sof = jpeg_sof(data)
    h, w = struct.unpack(">HH", data[sof + 5:sof + 9])
    return w, h


def jpeg_mutation(cls, data, rng):
    sof = jpeg_sof(data)
    h, w = struct.unpack(">HH", data[sof + 5:sof + 9])

    def with_size(nw, nh):
        return data[:sof + 5] + struct.pack(">HH", nh, nw) + data[sof + 9:]

    if cls == "huge":
        nw, nh = rng.choice([(65500, 65500), (65535, h), (w, 65535)])
        return Mutation(with_size(nw, nh), "SOF size %dx%d -> %dx%d" % (w, h, nw, nh), True,
                        "SOF")
    if cls == "negative":
        nw, nh = rng.choice([(0, h), (w, 0)])
        return Mutation(with_size(nw, nh), "SOF size %dx%d -> %dx%d" % (w, h, nw, nh), True,
                        "SOF")
    if cls == "count":
        nw, nh = rng.choice([(w - 16, h), (w, h - 16), (w // 2, h // 2)])
        return Mutation(with_size(nw, nh), "SOF size %dx%d -> %dx%d (not the camera's)" % (
            w, h, nw, nh), True, "SOF")
    if cls == "nonutf8":
        junk = bytes(rng.randrange(256) for _ in range(rng.randrange(64, 4096)))
        return Mutation(junk, "the whole file replaced by %d random bytes" % len(junk), True,
                        "file")
    raise NoTarget()


def make_avi(frames, width, height, fps=25):
    """A Motion-JPEG AVI (RIFF, one video stream, idx1 index) of the JPEG byte strings."""
    def chunk(fourcc, body):
        return fourcc + struct.pack("<I", len(body)) + body + (b"\x00" if len(body) % 2 else b"")

    def lst(kind, body):
        return b"LIST" + struct.pack("<I", len(body) + 4) + kind + body

    biggest = max(len(f) for f in frames)
    avih = struct.pack("<14I", int(1e6 / fps), biggest * fps, 0, 0x10, len(frames), 0, 1,
                       biggest, width, height, 0, 0, 0, 0)
    strh = (b"vids" + b"MJPG" + struct.pack("<IHHIIIIIIiI", 0, 0, 0, 0, 1, fps, 0, len(frames),
                                            biggest, -1, 0) + struct.pack("<4h", 0, 0, width,
                                                                          height))
    strf = struct.pack("<IiiHH4sIiiII", 40, width, height, 1, 24, b"MJPG", width * height * 3, 0,
                       0, 0, 0)
    hdrl = lst(b"hdrl", chunk(b"avih", avih) + lst(b"strl", chunk(b"strh", strh) +
                                                   chunk(b"strf", strf)))
    movi_body = b""
    index = b""
    for f in frames:
        offset = 4 + len(movi_body)
        movi_body += chunk(b"00dc", f)
        index += b"00dc" + struct.pack("<III", 0x10, offset, len(f))
    body = b"AVI " + hdrl + lst(b"movi", movi_body) + chunk(b"idx1", index)
    return b"RIFF" + struct.pack("<I", len(body)) + body


def avi_mutation(cls, data, rng):
    if cls == "nonutf8":
        junk = bytes(rng.randrange(256) for _ in range(rng.randrange(64, 4096)))
        return Mutation(junk, "the whole file replaced by %d random bytes" % len(junk), True,
                        "file")
    if cls == "huge":
        pos = data.find(b"strf") + 8
        nw, nh = rng.choice([(0x7fffffff, 0x7fffffff), (100000, 100000)])
        out = data[:pos + 4] + struct.pack("<ii", nw, nh) + data[pos + 12:]
        apos = data.find(b"avih") + 8
        out = out[:apos + 32] + struct.pack("<II", nw, nh) + out[apos + 40:]
        # The frames still decode at their own size: ambiguous (decoders read the JPEG's size).
        return Mutation(out, "avih/strf size -> %dx%d" % (nw, nh), False, "header")
    raise NoTarget()


def ply_binary_layout(data):
    end = data.find(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    elements = []
    for line in header.split("\n"):
        parts = line.split()
        if parts[:1] == ["element"]:
            elements.append([parts[1], int(parts[2]), []])
        elif parts[:1] == ["property"]:
            elements[-1][2].append(parts[1:])
    return end, elements


PLY_TYPES = {"char": "b", "uchar": "B", "short": "h", "ushort": "H", "int": "i", "uint": "I",
             "float": "f", "double": "d", "int8": "b", "uint8": "B", "int16": "h",
             "uint16": "H", "int32": "i", "uint32": "I", "float32": "f", "float64": "d"}


def ply_binary_mutation(cls, data, rng):
    end, elements = ply_binary_layout(data)
    vertex = [e for e in elements if e[0] == "vertex"][0]
    face = [e for e in elements if e[0] == "face"][0]
    vfmt = "<" + "".join(PLY_TYPES[p[0]] for p in vertex[2])
    vsize = struct.calcsize(vfmt)
    flist = face[2][0]
    count_t, index_t = PLY_TYPES[flist[1]], PLY_TYPES[flist[2]]
    face_start = end + vsize * vertex[1]
    csize, isize = struct.calcsize(count_t), struct.calcsize(index_t)

    def face_pos(k):  # faces are triangles in deepcap's writer
        return face_start + k * (csize + 3 * isize)

    if cls in ("huge", "nan"):
        v = rng.randrange(vertex[1])
        c = rng.randrange(3)
        pos = end + v * vsize + struct.calcsize("<" + vfmt[1:1 + c])
        t = vfmt[1 + c]
        if cls == "nan":
            value = rng.choice([float("nan"), float("inf"), float("-inf")])
            return Mutation(data[:pos] + struct.pack("<" + t, value) + data[pos + struct.calcsize(
                t):], "vertex %d coordinate %d -> %r" % (v, c, value), True, "vertex")
        if rng.random() < 0.5:
            k = rng.randrange(face[1])
            pos = face_pos(k) + csize
            value = rng.choice([0x7fffffff, vertex[1], 99999999])
            return Mutation(data[:pos] + struct.pack("<" + index_t, value) + data[pos + isize:],
                            "face %d index -> %d" % (k, value), True, "face index")
        value = 1e308 if t == "d" else 3e38
        return Mutation(data[:pos] + struct.pack("<" + t, value) + data[pos + struct.calcsize(t):],
                        "vertex %d coordinate %d -> %g" % (v, c, value), False, "vertex")
    if cls == "negative":
        k = rng.randrange(face[1])
        pos = face_pos(k) + csize
        value = rng.choice([-1, -2147483648, -5])
        return Mutation(data[:pos] + struct.pack("<" + index_t, value) + data[pos + isize:],
                        "face %d index -> %d" % (k, value), True, "face index")
    if cls == "count":
        if rng.random() < 0.5:
            header = data[:end]
            which = rng.choice([vertex, face])
            delta = rng.choice([1, -1, 2])
            old = ("element %s %d\n" % (which[0], which[1])).encode()
            new = ("element %s %d\n" % (which[0], which[1] + delta)).encode()
            return Mutation(header.replace(old, new) + data[end:], "header %s -> %s" % (
                old.strip().decode(), new.strip().decode()), True, "element count")
        k = rng.randrange(face[1])
        pos = face_pos(k)
        value = rng.choice([255, 4, 0, 1])
        return Mutation(data[:pos] + struct.pack("<" + count_t, value) + data[pos + csize:],
                        "face %d corner count 3 -> %d" % (k, value), True, "face count")
    if cls in ("nonutf8", "deep", "jsontype"):
        if cls == "nonutf8" and rng.random() < 0.3:
            junk = bytes(rng.randrange(256) for _ in range(rng.randrange(64, 4096)))
            return Mutation(junk, "the whole file replaced by %d random bytes" % len(junk), True,
                            "file")
        header = data[:end]
        lines = header.split(b"\n")
        # Comments carry nothing, and an element renamed is merely an unknown element (skipped):
        # the targets are the format line, the element counts and the properties.
        choices = []
        for i, line in enumerate(lines[1:-2], 1):
            ws = line.split(b" ")
            if ws[0] == b"comment":
                continue
            for w in range(len(ws)):
                if not (ws[0] == b"element" and w == 1):
                    choices.append((i, w))
        i, w = pick(rng, choices)
        words_ = lines[i].split(b" ")
        if cls == "deep":
            words_[w] = b"[" * DEEP
        else:
            bad = rng.choice(BAD_UTF8 + BINARY_BYTES)
            words_[w] = words_[w][:1] + bad + words_[w][1:]
        lines[i] = b" ".join(words_)
        return Mutation(b"\n".join(lines) + data[end:], "header line %d -> %r" % (
            i, lines[i][:50]), True, "header")
    if cls == "duplicate":
        header = data[:end]
        lines = header.split(b"\n")
        i = rng.randrange(1, len(lines) - 2)
        lines.insert(i, lines[i])
        return Mutation(b"\n".join(lines) + data[end:], "header line %r repeated" % lines[i],
                        False, "header")
    raise NoTarget()


# ---------------------------------------------------------------------------------------------
# Readers: the file each one reads inside the case folder and the command that reads it.

class Reader:
    def __init__(self, name, io, path, fmt, cmd, classes=None, needs=(), timeout=10.0,
                 others=(), targets=None, soft=False, rename=False, compact=False):
        self.name = name          # table row
        self.io = io              # the lib/io headers it exercises
        self.path = path          # the mutated file, relative to the case folder
        self.fmt = fmt            # 'text' | 'json' | 'png' | 'jpeg' | 'avi' | 'plybin' | 'names'
        self.cmd = cmd            # function(case, out) -> argv (without the binary)
        self.classes = classes
        self.needs = needs        # base entries mirrored into the case folder
        self.timeout = timeout
        self.others = others      # other inputs an error may legitimately name
        self.targets = targets    # text: fn(bytes) -> TextSpec; json: fn(root) -> [JField]
        self.soft = soft          # import: an unreadable detection file is 'not used', exit 0
        self.rename = rename      # frame_files: mutate the file's name, not its bytes
        self.compact = compact
        self.base_seconds = None
        self.spec = None


TEXT_CLASSES = ["truncate", "byteflip", "duplicate", "huge", "nan", "negative", "count", "deep",
                "nonutf8", "empty"]
WORD_CLASSES = ["truncate", "byteflip", "duplicate", "deep", "nonutf8", "empty"]
JSON_CLASSES = CLASSES
BIN_CLASSES = ["truncate", "byteflip", "duplicate", "huge", "negative", "count", "nonutf8",
               "empty"]


def ddc_pose(case, out, character="ddc/ddc.character", extra=()):
    return ["pose", "--character=%s/%s" % (case, character), "--motion=%s/small.motion" % case,
            "--joints_out=%s/joints.json" % out, "--markers_out=%s/markers.json" % out,
            "--landmarks_out=%s/landmarks.json" % out, "--meshes_out=%s/meshes.meshes" % out] + \
        list(extra)


def mvbl(case, out, stages="pose"):
    return ["mvbl", "--dataset=%s/seq" % case, "--stages=%s" % stages, "--pose_iterations=3",
            "--deformation_iterations=1", "--threads=1", "--out=%s" % out]


def evaluate(case, out, prediction="pred"):
    return ["eval", "--dataset=%s/seq" % case, "--prediction=%s/%s" % (case, prediction),
            "--pose_every=1", "--surface_every=1", "--out=%s/eval.json" % out]


def export(case, out):
    return ["export", "--prediction=%s/pred" % case, "--character=%s" % BCN, "--format=bvh",
            "--out=%s/out.bvh" % out]


def import_(case, out, images="em/images", keypoints="em/openpose", calibration=None,
            videos=None):
    calibration = calibration or "%s/em/intri.yml,%s/em/extri.yml" % (case, case)
    argv = ["import", "--calibration=%s" % calibration, "--character=%s" % BCN,
            "--out=%s/seq" % out]
    argv.append("--videos=%s/%s" % (case, videos) if videos else "--images=%s/%s" % (case, images))
    if keypoints:
        argv.append("--keypoints=%s/%s" % (case, keypoints))
    return argv


BCN = "/usr/share/assimp/models/X/BCN_Epileptic.X"
CMU_BVH = "/usr/share/assimp/models/BVH/01_01.bvh"

READERS = [
    Reader("character (.character)", "character_io", "ddc/ddc.character", "text", ddc_pose,
           WORD_CLASSES, ("ddc", "small.motion"), targets=character_targets,
           others=("ddc.skeleton", "ddc.obj", "ddc.skin", "ddc.motion")),
    Reader("skeleton (.skeleton)", "skeletool_skeleton skeletool_text", "ddc/ddc.skeleton",
           "text", ddc_pose, TEXT_CLASSES, ("ddc", "small.motion"), targets=skeleton_targets,
           others=("ddc.motion", "small.motion", "ddc.skin", "ddc.landmarks.json")),
    Reader("skin (.skin)", "skeletool_skin", "ddc/ddc.skin", "text", ddc_pose, TEXT_CLASSES,
           ("ddc", "small.motion"), targets=skin_targets, others=("ddc.obj",)),
    Reader("template mesh (.obj)", "mesh_io (ReadObj)", "ddc/ddc.obj", "text", ddc_pose,
           TEXT_CLASSES, ("ddc", "small.motion"), targets=obj_targets,
           others=("ddc.skin", "segmentation.txt")),
    Reader("rest pose (.motion)", "skeletool_motion", "ddc/ddc.motion", "text", ddc_pose,
           TEXT_CLASSES, ("ddc", "small.motion"), targets=motion_targets),
    Reader("segmentation.txt", "character_io (ReadSegmentationRigidity)", "ddc/segmentation.txt",
           "text", lambda case, out: ["build-graph", "--character=%s/ddc/ddc.character" % case,
                                      "--graph_mesh=%s/ddc/ddc_graph.obj" % case,
                                      "--out=%s/graph.json" % out],
           TEXT_CLASSES, ("ddc",), targets=segmentation_targets, others=("ddc.obj",)),
    Reader("motion (pose --motion)", "skeletool_motion", "small.motion", "text",
           lambda case, out: ddc_pose(case, out), TEXT_CLASSES, ("ddc", "small.motion"),
           targets=motion_targets, others=("ddc.skeleton",)),
    Reader("graph mesh (.obj)", "mesh_io (ReadObj)", "ddc/ddc_graph.obj", "text",
           lambda case, out: ["build-graph", "--character=%s/ddc/ddc.character" % case,
                              "--graph_mesh=%s/ddc/ddc_graph.obj" % case,
                              "--out=%s/graph.json" % out],
           TEXT_CLASSES, ("ddc",), targets=obj_targets),
    Reader("graph mesh (.off)", "mesh_io (ReadOff)",
           "ddc_graph.off", "text",
           lambda case, out: ["build-graph", "--character=%s/ddc/ddc.character" % case,
                              "--graph_mesh=%s/ddc_graph.off" % case,
                              "--out=%s/graph.json" % out],
           TEXT_CLASSES, ("ddc", "ddc_graph.off"), targets=off_targets),
    Reader("template mesh (.ply ascii)", "mesh_io (ReadPly)", "ply_ascii/ddc.ply", "text",
           lambda case, out: ddc_pose(case, out, "ply_ascii/ddc.character"), TEXT_CLASSES,
           ("ply_ascii", "small.motion"), targets=ply_ascii_targets, others=("ddc.skin",)),
    Reader("template mesh (.ply binary)", "mesh_io (ReadPly)", "ply_binary/ddc.ply", "plybin",
           lambda case, out: ddc_pose(case, out, "ply_binary/ddc.character"),
           BIN_CLASSES + ["nan", "deep"], ("ply_binary", "small.motion"), others=("ddc.skin",)),
    Reader("embedded graph (.json)", "graph_io", "ddc.graph.json", "json",
           lambda case, out: ddc_pose(case, out, extra=[
               "--graph=%s/ddc.graph.json" % case,
               "--deformation=%s/ddc.deformation.json" % case]),
           JSON_CLASSES, ("ddc", "small.motion", "ddc.graph.json", "ddc.deformation.json"),
           targets=graph_fields, others=("ddc.deformation.json",), timeout=20),
    Reader("deformation (.json)", "deformation_io", "ddc.deformation.json", "json",
           lambda case, out: ddc_pose(case, out, extra=[
               "--graph=%s/ddc.graph.json" % case,
               "--deformation=%s/ddc.deformation.json" % case]),
           JSON_CLASSES, ("ddc", "small.motion", "ddc.graph.json", "ddc.deformation.json"),
           targets=deformation_fields, timeout=20),
    Reader("landmarks (.json)", "landmarks_io", "ddc.landmarks.json", "json",
           lambda case, out: ddc_pose(case, out, extra=[
               "--landmarks=%s/ddc.landmarks.json" % case]),
           JSON_CLASSES, ("ddc", "small.motion", "ddc.landmarks.json"), targets=landmarks_fields),
    Reader("BVH", "bvh", "small.bvh", "text",
           lambda case, out: ["pose", "--motion=%s/small.bvh" % case,
                              "--joints_out=%s/joints.json" % out],
           TEXT_CLASSES, ("small.bvh",), targets=bvh_targets),
    Reader("retarget map (.json)", "retarget", "cmu_to_bcn_epileptic.json", "json",
           lambda case, out: ["pose", "--character=%s" % BCN, "--motion=%s/small.bvh" % case,
                              "--retarget_map=%s/cmu_to_bcn_epileptic.json" % case,
                              "--landmarks_out=%s/landmarks.json" % out],
           JSON_CLASSES, ("small.bvh", "cmu_to_bcn_epileptic.json"), targets=retarget_fields,
           others=("small.bvh",), timeout=20),
    Reader("assimp character + animation (.X)",
           "x_text_check assimp_character assimp_animation assimp_scene",
           "bcn/BCN_Epileptic.X", "text",
           lambda case, out: ["pose", "--character=%s/bcn/BCN_Epileptic.X" % case,
                              "--motion=%s/bcn/BCN_Epileptic.X" % case, "--frames=0,20",
                              "--landmarks_out=%s/landmarks.json" % out,
                              "--joints_out=%s/joints.json" % out,
                              "--meshes_out=%s/meshes.meshes" % out],
           TEXT_CLASSES, ("bcn",), targets=x_targets, timeout=20,
           others=("BCN_Epileptic.landmarks.json",)),
    Reader("sequence.json", "sequence", "seq/sequence.json", "json", mvbl, JSON_CLASSES,
           ("seq",), targets=sequence_fields, timeout=30,
           others=("calibration.calibration", "BCN_Epileptic.X", "_keypoints.json")),
    Reader("calibration (.calibration)", "skeletool_calibration", "seq/calibration.calibration",
           "text", mvbl, TEXT_CLASSES, ("seq",), targets=calibration_targets, timeout=30,
           others=("sequence.json",)),
    Reader("OpenPose keypoints (.json)", "openpose", "seq/keypoints/cam00/000000_keypoints.json",
           "json", mvbl, JSON_CLASSES, ("seq",), targets=openpose_fields, timeout=30),
    Reader("mask (.png)", "sequence (ReadMask)", "seq/masks/cam00/000000.png", "png",
           lambda case, out: evaluate(case, out), BIN_CLASSES, ("seq", "pred"), timeout=30),
    Reader("image (.jpg, key)", "sequence (ReadImage)", "seq/images/cam00/000000.jpg", "jpeg",
           lambda case, out: ["key", "--dataset=%s/seq" % case, "--threads=1",
                              "--out=%s/masks" % out],
           BIN_CLASSES, ("seq",), timeout=30),
    Reader("prediction landmarks3d.json", "points_json", "pred/landmarks3d.json", "json",
           lambda case, out: evaluate(case, out), JSON_CLASSES, ("seq", "pred"),
           targets=points_fields, timeout=30),
    Reader("gt landmarks3d.json", "points_json sequence", "seq/gt/landmarks3d.json", "json",
           lambda case, out: evaluate(case, out), JSON_CLASSES, ("seq", "pred"),
           targets=points_fields, timeout=30),
    Reader("prediction meshes.meshes", "skeletool_meshes", "pred/meshes.meshes", "text",
           lambda case, out: evaluate(case, out), TEXT_CLASSES, ("seq", "pred"),
           targets=motion_targets, timeout=30),
    Reader("gt meshes.meshes", "skeletool_meshes sequence", "seq/gt/meshes.meshes", "text",
           lambda case, out: evaluate(case, out), TEXT_CLASSES, ("seq", "pred"),
           targets=motion_targets, timeout=30),
    Reader("prediction motion.motion", "prediction_io skeletool_motion", "pred/motion.motion",
           "text", export, TEXT_CLASSES, ("pred",), targets=motion_targets, timeout=20,
           others=("meshes.meshes", "report.json")),
    Reader("prediction report.json", "prediction_io", "pred/report.json", "json", export,
           JSON_CLASSES, ("pred",), targets=report_fields, timeout=20),
    Reader("intri.yml", "opencv_cameras opencv_yaml", "em/intri.yml", "text",
           lambda case, out: import_(case, out), JSON_CLASSES, ("em",),
           targets=lambda data: yaml_targets(data), timeout=20, others=("extri.yml",)),
    Reader("extri.yml", "opencv_cameras opencv_yaml", "em/extri.yml", "text",
           lambda case, out: import_(case, out), JSON_CLASSES, ("em",),
           targets=lambda data: yaml_targets(data, (b"R_",)), timeout=20,
           others=("intri.yml",)),
    Reader("EasyMocap annots (.json)", "easymocap_annots sequence_import",
           "annots/cam00/000000.json", "json",
           lambda case, out: import_(case, out, keypoints="annots"), JSON_CLASSES,
           ("em", "annots"), targets=annots_fields, soft=True, timeout=20),
    Reader("image (.jpg, import)", "sequence_import", "em/images/cam00/000000.jpg", "jpeg",
           lambda case, out: import_(case, out), BIN_CLASSES, ("em",), timeout=20),
    Reader("frame file names", "frame_files sequence_import", "em/images/cam00/000001.jpg",
           "names", lambda case, out: import_(case, out),
           ["huge", "negative", "nonutf8", "duplicate", "deep", "empty"], ("em",), timeout=20,
           rename=True),
    Reader("video (.avi)", "video_frames sequence_import", "videos/cam00.avi", "avi",
           lambda case, out: import_(case, out, keypoints=None, videos="videos"),
           ["truncate", "byteflip", "huge", "nonutf8", "empty"], ("em", "videos"), timeout=30,
           others=("cam00",)),
]


def applicable_classes(reader):
    """The reader's classes that find a target in its file (set by prepare)."""
    return getattr(reader, "usable", None) or reader.classes or CLASSES


def find_usable_classes(reader):
    usable = []
    for cls in reader.classes or CLASSES:
        for k in range(6):
            try:
                make_mutation(reader, cls, random.Random("probe:%s:%d" % (cls, k)))
                usable.append(cls)
                break
            except NoTarget:
                pass
    reader.usable = usable


# ---------------------------------------------------------------------------------------------
# Base inputs.

def run(argv, timeout=600, cwd=None, env=None):
    return subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout,
                          cwd=cwd, env=env)


def child_env():
    env = dict(os.environ)
    env["OMP_NUM_THREADS"] = "1"
    env.setdefault("ASAN_OPTIONS", "detect_leaks=0")
    return env


def must(argv, what, env):
    r = run(argv, env=env)
    if r.returncode != 0:
        sys.exit("mutation_check: setting up %s failed (%s): %s" % (
            what, " ".join(argv), r.stderr.decode(errors="replace")[-2000:]))
    return r


def obj_to_ply_ascii(obj_text):
    vertices, faces = [], []
    for line in obj_text.split("\n"):
        p = line.split()
        if p[:1] == ["v"]:
            vertices.append(p[1:4])
        elif p[:1] == ["f"]:
            faces.append([int(c.split("/")[0]) - 1 for c in p[1:]])
    out = ["ply", "format ascii 1.0", "comment made by mutation_check.py",
           "element vertex %d" % len(vertices), "property float x", "property float y",
           "property float z", "element face %d" % len(faces),
           "property list uchar int vertex_indices", "end_header"]
    out += [" ".join(v) for v in vertices]
    out += ["%d %s" % (len(f), " ".join(map(str, f))) for f in faces]
    return "\n".join(out) + "\n"


def obj_to_off(obj_text):
    vertices, faces = [], []
    for line in obj_text.split("\n"):
        p = line.split()
        if p[:1] == ["v"]:
            vertices.append(p[1:4])
        elif p[:1] == ["f"]:
            faces.append([int(c.split("/")[0]) - 1 for c in p[1:]])
    out = ["OFF", "%d %d 0" % (len(vertices), len(faces))]
    out += [" ".join(v) for v in vertices]
    out += ["%d %s" % (len(f), " ".join(map(str, f))) for f in faces]
    return "\n".join(out) + "\n"


def build_base(base, binary, shared, env, log):
    ddc = os.path.join(shared, "data", "ddc")
    os.makedirs(base)
    # The DDC character: symlinks to the shared files (never copied, never written).
    os.makedirs(os.path.join(base, "ddc"))
    for name in os.listdir(ddc):
        os.symlink(os.path.join(ddc, name), os.path.join(base, "ddc", name))
    with open(os.path.join(ddc, "skeletoolToGTPose", "poseAngles.motion"), "rb") as f:
        lines = f.read().split(b"\n")
    with open(os.path.join(base, "small.motion"), "wb") as f:
        f.write(b"\n".join(lines[:6]) + b"\n")  # header + 5 frames
    with open(os.path.join(ROOT, "datasets", "characters", "ddc.landmarks.json"), "rb") as f:
        open(os.path.join(base, "ddc.landmarks.json"), "wb").write(f.read())
    with open(os.path.join(ROOT, "datasets", "retarget", "cmu_to_bcn_epileptic.json"), "rb") as f:
        open(os.path.join(base, "cmu_to_bcn_epileptic.json"), "wb").write(f.read())
    graph_obj = open(os.path.join(ddc, "ddc_graph.obj")).read()
    open(os.path.join(base, "ddc_graph.off"), "w").write(obj_to_off(graph_obj))
    # A short BVH: the CMU file's hierarchy and first 8 frames.
    bvh = open(CMU_BVH, "rb").read().split(b"\n")
    m = [i for i, l in enumerate(bvh) if l.startswith(b"Frames:")][0]
    small = bvh[:m] + [b"Frames: 8"] + [bvh[m + 1]] + bvh[m + 2:m + 10]
    open(os.path.join(base, "small.bvh"), "wb").write(b"\n".join(small) + b"\n")
    # BCN: the .X beside its textures (symlinks), so the mutated copy finds them too.
    os.makedirs(os.path.join(base, "bcn"))
    xdir = os.path.dirname(BCN)
    for name in os.listdir(xdir):
        if not os.path.isdir(os.path.join(xdir, name)):
            os.symlink(os.path.join(xdir, name), os.path.join(base, "bcn", name))
    ch = os.path.join(base, "ddc", "ddc.character")
    log("setup: graph, deformation")
    must([binary, "build-graph", "--character=" + ch,
          "--graph_mesh=" + os.path.join(ddc, "ddc_graph.obj"),
          "--out=" + os.path.join(base, "ddc.graph.json")], "the DDC graph", env)
    graph = json.load(open(os.path.join(base, "ddc.graph.json")))
    k = len(graph["nodes"])
    frames = [int(l.split()[0]) for l in lines[1:6]]
    deformation = {"format": "deepcap deformation v1", "nodes": k, "frames": {
        str(f): {"A": [0.01 * ((i % 7) - 3) for i in range(3 * k)],
                 "T": [0.5 * ((i % 5) - 2) for i in range(3 * k)]} for f in frames}}
    json.dump(deformation, open(os.path.join(base, "ddc.deformation.json"), "w"))
    # PLY templates: ascii from the OBJ, binary as deepcap writes it (pose at the rest pose).
    for kind in ("ply_ascii", "ply_binary"):
        os.makedirs(os.path.join(base, kind))
        for name in os.listdir(ddc):
            if name not in ("ddc.character", "ddc.obj", "ddc.obj.mtl"):
                os.symlink(os.path.join(ddc, name), os.path.join(base, kind, name))
        text = open(os.path.join(ddc, "ddc.character")).read().replace("ddc.obj", "ddc.ply")
        open(os.path.join(base, kind, "ddc.character"), "w").write(text)
    open(os.path.join(base, "ply_ascii", "ddc.ply"), "w").write(
        obj_to_ply_ascii(open(os.path.join(ddc, "ddc.obj")).read()))
    tmp_mesh = os.path.join(base, "tmp_mesh")
    must([binary, "pose", "--character=" + ch, "--motion=" + os.path.join(ddc, "ddc.motion"),
          "--frames=0", "--mesh_out=" + tmp_mesh, "--mesh_format=ply"], "the binary PLY", env)
    plys = [n for n in os.listdir(tmp_mesh) if n.endswith(".ply")]
    shutil.move(os.path.join(tmp_mesh, plys[0]), os.path.join(base, "ply_binary", "ddc.ply"))
    shutil.rmtree(tmp_mesh)
    # The synthetic sequence (BCN, 2 cameras, 3 frames), an mvbl prediction, EasyMocap files.
    log("setup: synth, mvbl, to-easymocap")
    seq = os.path.join(base, "seq")
    must([binary, "synth", "--recipe=" + os.path.join(ROOT, "datasets", "cmu_bcn_studio.json"),
          "--frames=0:3", "--cameras=2", "--threads=2", "--out=" + seq], "the sequence", env)
    must([binary, "mvbl", "--dataset=" + seq, "--pose_iterations=5",
          "--deformation_iterations=1", "--out=" + os.path.join(base, "pred")],
         "the prediction", env)
    for name in os.listdir(os.path.join(base, "pred")):
        if name not in ("landmarks3d.json", "meshes.meshes", "motion.motion", "report.json",
                        "deformation.json"):
            p = os.path.join(base, "pred", name)
            shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)
    must([binary, "to-easymocap", "--dataset=" + seq, "--copy_images",
          "--out=" + os.path.join(base, "em")], "the EasyMocap folder", env)
    # EasyMocap annots from the OpenPose files.
    op = os.path.join(base, "em", "openpose")
    for cam in sorted(os.listdir(op)):
        os.makedirs(os.path.join(base, "annots", cam))
        for name in sorted(os.listdir(os.path.join(op, cam))):
            people = json.load(open(os.path.join(op, cam, name)))["people"]
            annots = []
            for i, p in enumerate(people):
                flat = p["pose_keypoints_2d"]
                rows = [flat[3 * j:3 * j + 3] for j in range(25)]
                xs = [r[0] for r in rows if r[2] > 0] or [0]
                ys = [r[1] for r in rows if r[2] > 0] or [0]
                annots.append({"personID": i, "bbox": [min(xs), min(ys), max(xs), max(ys), 1.0],
                               "keypoints": rows})
            frame = name.split("_")[0]
            json.dump({"filename": "images/%s/%s.jpg" % (cam, frame), "height": 0, "width": 0,
                       "annots": annots},
                      open(os.path.join(base, "annots", cam, frame + ".json"), "w"), indent=1)
    # One MJPEG AVI per camera from the sequence's JPEGs.
    os.makedirs(os.path.join(base, "videos"))
    images = os.path.join(base, "em", "images")
    for cam in sorted(os.listdir(images)):
        names = sorted(os.listdir(os.path.join(images, cam)))
        frames_ = [open(os.path.join(images, cam, n), "rb").read() for n in names]
        w, h = jpeg_size(frames_[0])
        open(os.path.join(base, "videos", cam + ".avi"), "wb").write(make_avi(frames_, w, h))


def mirror(base, case, needs, target):
    """Makes `case` hold symlinks to base's `needs`, with real folders down to `target`."""
    os.makedirs(case)
    target_parts = target.split("/")
    for need in needs:
        src = os.path.join(base, need)
        dst = os.path.join(case, need)
        if target_parts[0] != need:
            os.symlink(src, dst)
            continue
        _mirror_down(src, dst, target_parts[1:])


def _mirror_down(src, dst, parts):
    if not parts:
        return  # the mutated file itself: written by the caller
    os.makedirs(dst)
    for name in os.listdir(src):
        if name == parts[0]:
            if os.path.isdir(os.path.join(src, name)) and len(parts) > 1:
                _mirror_down(os.path.join(src, name), os.path.join(dst, name), parts[1:])
            continue
        os.symlink(os.path.join(src, name), os.path.join(dst, name))


# ---------------------------------------------------------------------------------------------
# Mutations of a reader's file.

def prepare(reader, base):
    path = os.path.join(base, reader.path)
    data = open(path, "rb").read()
    reader.data = data
    if reader.fmt == "text":
        reader.spec = reader.targets(data)
    elif reader.fmt == "json":
        root = json.loads(data)
        fields = reader.targets(root)
        if isinstance(fields, tuple):
            fields = fields[0]
        reader.spec = (root, fields)


def make_mutation(reader, cls, rng):
    data = reader.data
    if reader.rename:
        return rename_mutation(cls, rng)
    m = generic_mutation(cls, data, rng)
    if m is not None:
        return m
    if reader.fmt == "text":
        if cls == "jsontype":
            return yaml_type_mutation(data, reader.spec, rng)
        if cls == "deep" and getattr(reader.spec, "blocks", None) and rng.random() < 0.5:
            start, end, key = pick(rng, reader.spec.blocks)
            variant = key + b": " + b"[" * DEEP + b"]" * DEEP
            return Mutation(splice(data, start, end, variant), "%s -> %d nested '['" % (
                key.decode(), DEEP), True, key.decode())
        return text_mutation(cls, data, reader.spec, rng)
    if reader.fmt == "json":
        root, fields = reader.spec
        return json_mutation(cls, data, root, fields, rng, reader.compact)
    if reader.fmt == "png":
        return png_mutation(cls, data, rng)
    if reader.fmt == "jpeg":
        return jpeg_mutation(cls, data, rng)
    if reader.fmt == "avi":
        return avi_mutation(cls, data, rng)
    if reader.fmt == "plybin":
        return ply_binary_mutation(cls, data, rng)
    raise NoTarget()


def yaml_type_mutation(data, spec, rng):
    blocks = getattr(spec, "blocks", None)
    if not blocks:
        raise NoTarget()
    start, end, key = pick(rng, blocks)
    block = data[start:end]
    is_matrix = b"opencv-matrix" in block
    is_list = key == b"names"
    choices = [b"\"text\"", b"12", b"[ 1, 2, 3 ]", b"{ a: 1 }", b""]
    if is_list:
        choices = [b"\"cam00\"", b"12", b"{ a: 1 }", b"!!opencv-matrix\n   rows: 1\n   cols: 1\n"
                   b"   dt: d\n   data: [ 1. ]"]
    elif not is_matrix:  # H_/W_ scalars
        choices = [b"[ 1, 2 ]", b"{ a: 1 }", b"\"1080\"", b"!!opencv-matrix\n   rows: 1\n"
                   b"   cols: 1\n   dt: d\n   data: [ 1. ]"]
    variant = key + b": " + rng.choice(choices)
    return Mutation(splice(data, start, end, variant), "%s -> %r" % (
        key.decode(), variant[len(key) + 2:][:40]), True, key.decode())


def rename_mutation(cls, rng):
    """For frame_files: the new name of em/images/cam00/000001.jpg (the bytes stay)."""
    names = {
        "huge": [b"99999999999.jpg", b"000000000001.jpg", b"4294967297.jpg"],
        "negative": [b"-000001.jpg", b"cam00_-1.jpg"],
        "nonutf8": [b"\xff\xfe000001.jpg", b"0000\xc3\x2801.jpg", b"000001\x80.jpg",
                    b"\x1b[31m000001.jpg"],
        "duplicate": [b"1.jpg", b"cam00_000000.jpg", b"000000.jpeg"],
        "deep": [b"(" * 200 + b"000001.jpg"],
        "empty": [b".jpg", b"_.jpg"],
    }
    if cls not in names:
        raise NoTarget()
    new = rng.choice(names[cls])
    # A name is no file content: every such mutation may be dropped as unusable (ambiguous).
    return Mutation(new, "000001.jpg renamed %r" % new, False, "file name")


# ---------------------------------------------------------------------------------------------
# Running and classifying.

NONFINITE = re.compile(rb"(?<![A-Za-z0-9_])[-+]?(nan|inf|infinity)(?![A-Za-z0-9_])", re.I)
SANITIZER = re.compile(rb"AddressSanitizer|UndefinedBehaviorSanitizer|runtime error:|"
                       rb"terminate called|LeakSanitizer|Segmentation fault|core dumped")


def json_nulls_in_numbers(value):
    stack = [value]
    while stack:
        v = stack.pop()
        if isinstance(v, list):
            if any(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v) and any(
                    x is None for x in v):
                return True
            stack.extend(v)
        elif isinstance(v, dict):
            stack.extend(v.values())
    return False


def scan_outputs(out_dir, stdout):
    """A description of the first non-finite number in stdout or the text outputs, or None."""
    m = NONFINITE.search(stdout)
    if m:
        return "stdout has '%s'" % m.group().decode(errors="replace")
    for dirpath, _, files in os.walk(out_dir):
        for name in files:
            path = os.path.join(dirpath, name)
            if os.path.islink(path) or not name.endswith((".json", ".meshes", ".motion", ".bvh",
                                                          ".obj", ".calibration", ".yml", ".csv",
                                                          ".txt", ".jsonl")):
                continue
            if os.path.getsize(path) > 64 << 20:
                continue
            data = open(path, "rb").read()
            m = NONFINITE.search(data)
            if m:
                return "%s has '%s'" % (os.path.relpath(path, out_dir),
                                        m.group().decode(errors="replace"))
            if name.endswith(".json"):
                try:
                    if json_nulls_in_numbers(json.loads(data)):
                        return "%s has null among numbers" % os.path.relpath(path, out_dir)
                except ValueError:
                    pass
    return None


def classify(reader, mutation, returncode, stdout, stderr, timed_out, out_dir, mutated_name):
    if timed_out:
        return "hang", "no exit after %.0f s" % reader_timeout(reader)
    if returncode < 0 or returncode >= 128:
        sig = -returncode if returncode < 0 else returncode - 128
        name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else str(sig)
        return "crash", "killed by %s (exit %d)" % (name, returncode)
    if SANITIZER.search(stderr):
        return "crash", "stderr: " + SANITIZER.search(stderr).group().decode()
    names = [mutated_name.encode(errors="surrogateescape")]
    if returncode != 0:
        # deepcap's own error line ("deepcap CMD: error: ..."); libraries' warnings before it
        # (OpenCV's video backends) and progress lines are not part of it.
        lines = stderr.rstrip(b"\n").split(b"\n")
        errors = [i for i, l in enumerate(lines) if re.match(rb"^deepcap [\w-]+: error: ", l)]
        if not errors:
            return "refused-unclear", "no error line: " + (
                lines[-1].decode(errors="replace")[:200] if lines else "")
        first = errors[0]
        raw = b"\n".join(lines[first:])
        message = raw.decode(errors="replace")
        one_line = first == len(lines) - 1
        if one_line and len(raw) > 2000:
            return "refused-unclear", "a %d-byte error line: %s" % (len(raw), message[:200])
        if one_line and any(n in raw for n in names):
            return "refused", message[:300]
        if one_line and any(o.encode() in raw for o in reader.others):
            return "refused-other", message[:300]
        return "refused-unclear", ("multi-line: " if not one_line else "no file named: ") + \
            message[:300]
    if reader.soft:
        for line in stderr.split(b"\n"):
            if line.startswith(b"import: not used: ") and names[0] in line:
                return "refused", "reported not used: " + line.decode(errors="replace")[:300]
    bad = scan_outputs(out_dir, stdout)
    if mutation.invalid:
        return "silent", "exit 0" + (" and " + bad if bad else "")
    if bad:
        return "nonfinite", "exit 0 but " + bad
    return "accepted-valid", "exit 0"


def reader_timeout(reader):
    base = reader.base_seconds or 1.0
    return max(reader.timeout, 10 * base)


def run_case(args):
    (reader_index, index, cls, seed, base, work, binary) = args
    reader = READERS[reader_index]
    rng = random.Random("%d:%s:%d" % (seed, reader.name, index))
    try:
        mutation = make_mutation(reader, cls, rng)
    except NoTarget:
        return (reader_index, index, cls, "skipped", "no target for this class", None)
    case = os.path.join(work, "r%02d_%03d" % (reader_index, index))
    out = os.path.join(case, "_out")
    if reader.rename:
        mirror(base, case, reader.needs, reader.path)
        src_dir = os.path.join(base, os.path.dirname(reader.path))
        dst_dir = os.path.join(case, os.path.dirname(reader.path))
        old = os.path.basename(reader.path)
        try:
            os.symlink(os.fsencode(os.path.join(src_dir, old)),
                       os.path.join(os.fsencode(dst_dir), mutation.data))
        except OSError as e:
            shutil.rmtree(case, ignore_errors=True)
            return (reader_index, index, cls, "skipped", "cannot name a file %r: %s" % (
                mutation.data, e), None)
        mutated_name = mutation.data.decode(errors="surrogateescape")
    else:
        mirror(base, case, reader.needs, reader.path)
        with open(os.path.join(case, reader.path), "wb") as f:
            f.write(mutation.data)
        mutated_name = os.path.basename(reader.path)
    os.makedirs(out, exist_ok=True)
    argv = [binary] + reader.cmd(case, out)
    timeout = reader_timeout(reader)
    start = time.time()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True, env=child_env(), cwd=case)
    timed_out = False
    try:
        stdout, stderr = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        timed_out = True
        os.killpg(proc.pid, signal.SIGKILL)
        stdout, stderr = proc.communicate()
    seconds = time.time() - start
    outcome, detail = classify(reader, mutation, proc.returncode, stdout, stderr, timed_out, out,
                               mutated_name)
    record = {"reader": reader.name, "index": index, "class": cls, "mutation": mutation.desc,
              "field": mutation.field, "invalid_by_construction": mutation.invalid,
              "outcome": outcome, "detail": detail, "exit": proc.returncode,
              "seconds": round(seconds, 2), "command": " ".join(argv),
              "stderr_tail": stderr.decode(errors="replace")[-1500:]}
    keep = None
    if outcome in FAILING or outcome == "refused-unclear":
        keep = (mutation.data if not reader.rename else b"", stdout[-20000:], stderr[-20000:])
    shutil.rmtree(case, ignore_errors=True)
    return (reader_index, index, cls, outcome, detail, (record, keep))


def save_case(out_root, reader, record, keep):
    kind = "failures" if record["outcome"] in FAILING else "unclear_refusals"
    folder = os.path.join(out_root, kind, re.sub(r"[^A-Za-z0-9]+", "_", reader.name).strip("_"),
                          "%03d_%s" % (record["index"], record["class"]))
    os.makedirs(folder, exist_ok=True)
    data, stdout, stderr = keep
    if not reader.rename:
        open(os.path.join(folder, os.path.basename(reader.path)), "wb").write(data)
    open(os.path.join(folder, "stdout.txt"), "wb").write(stdout)
    open(os.path.join(folder, "stderr.txt"), "wb").write(stderr)
    json.dump(record, open(os.path.join(folder, "case.json"), "w"), indent=1)
    return folder


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin", "deepcap"))
    parser.add_argument("--shared", default=os.path.join(os.path.dirname(ROOT), "shared"))
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--per_reader", type=int, default=30,
                        help="mutations per reader, spread over its classes")
    parser.add_argument("--quick", action="store_true",
                        help="%d mutations per reader, of seeded classes (CI)" % QUICK_CLASSES)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--readers", default="", help="comma-separated substrings of reader names")
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "mutation_check"))
    parser.add_argument("--keep", action="store_true", help="keep the temporary folder")
    parser.add_argument("--list", action="store_true", help="list the readers and exit")
    parser.add_argument("--skip_readers", default="",
                        help="comma-separated substrings of reader names to leave out")
    args = parser.parse_args()
    args.bin, args.shared, args.out = (os.path.abspath(p) for p in (args.bin, args.shared,
                                                                    args.out))

    readers = list(range(len(READERS)))
    if args.readers:
        wanted = [w.strip().lower() for w in args.readers.split(",") if w.strip()]
        readers = [i for i in readers if any(w in READERS[i].name.lower() for w in wanted)]
    if args.skip_readers:
        unwanted = [w.strip().lower() for w in args.skip_readers.split(",") if w.strip()]
        readers = [i for i in readers
                   if not any(w in READERS[i].name.lower() for w in unwanted)]
    if args.list:
        for i in readers:
            r = READERS[i]
            print("%-36s %-46s %s" % (r.name, r.io, " ".join(applicable_classes(r))))
        return 0
    if not os.path.isfile(os.path.join(args.shared, "data", "ddc", "ddc.character")):
        print("skipped: ../shared absent")
        return 0
    for need in (args.bin, BCN, CMU_BVH):
        if not os.path.exists(need):
            sys.exit("mutation_check: %s not found" % need)

    t0 = time.time()
    work = tempfile.mkdtemp(prefix="deepcap_mutation_")
    env = child_env()
    try:
        # A private copy: others may relink build/bin/deepcap while the check runs.
        snapshot = os.path.join(work, "deepcap")
        shutil.copy2(args.bin, snapshot)
        args.bin = snapshot
        base = os.path.join(work, "base")
        build_base(base, args.bin, args.shared, env, lambda s: print(s, flush=True))
        for i in readers:
            prepare(READERS[i], base)
            find_usable_classes(READERS[i])
        print("setup: %.1f s" % (time.time() - t0), flush=True)
        # The unmutated inputs must be accepted: that is what makes a refusal meaningful.
        cases_dir = os.path.join(work, "cases")
        os.makedirs(cases_dir)
        # The unmutated inputs must be accepted with finite outputs: that is what makes a refusal
        # meaningful. Readers run by the same command share one baseline run.
        groups = {}
        for i in readers:
            key = tuple(READERS[i].cmd("CASE", "OUT"))
            groups.setdefault(key, []).append(i)

        def baseline(members):
            needs = sorted({n for i in members for n in READERS[i].needs})
            case = os.path.join(cases_dir, "base_%02d" % members[0])
            os.makedirs(case)
            for need in needs:
                os.symlink(os.path.join(base, need), os.path.join(case, need))
            out = os.path.join(case, "_out")
            os.makedirs(out)
            start = time.time()
            p = run([args.bin] + READERS[members[0]].cmd(case, out), timeout=300, cwd=case,
                    env=env)
            seconds = time.time() - start
            bad = scan_outputs(out, p.stdout)
            shutil.rmtree(case, ignore_errors=True)
            return members, seconds, p.returncode, p.stderr, bad

        broken = []
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            for members, seconds, code, stderr, bad in pool.map(baseline, list(groups.values())):
                for i in members:
                    READERS[i].base_seconds = seconds
                if code != 0 or bad:
                    broken.append("%s: the unmutated input is %s: %s" % (
                        ", ".join(READERS[i].name for i in members),
                        "refused" if code else "accepted with " + str(bad),
                        stderr.decode(errors="replace").strip()[-500:]))
        if broken:
            print("\n".join(broken))
            sys.exit("mutation_check: the base inputs do not pass; fix the setup first")
        print("baselines: %d commands, %.1f s" % (len(groups), time.time() - t0), flush=True)

        jobs = []
        for i in readers:
            classes = applicable_classes(READERS[i])
            if args.quick:
                # A seeded choice of QUICK_CLASSES classes per reader, the invalid ones first.
                rng = random.Random("%d:quick:%s" % (args.seed, READERS[i].name))
                strict = [c for c in classes if c not in AMBIGUOUS_CLASSES]
                loose = [c for c in classes if c in AMBIGUOUS_CLASSES]
                rng.shuffle(strict)
                rng.shuffle(loose)
                chosen = (strict[:QUICK_CLASSES - 1] + loose[:1])[:QUICK_CLASSES]
                for k, cls in enumerate(chosen):
                    jobs.append((i, classes.index(cls), cls, args.seed, base, cases_dir,
                                 args.bin))
                continue
            for k in range(args.per_reader):
                jobs.append((i, k, classes[k % len(classes)], args.seed, base, cases_dir,
                             args.bin))
        # Slow commands first, so the two workers finish together.
        jobs.sort(key=lambda j: -READERS[j[0]].base_seconds)
        results = []
        if os.path.isdir(args.out):
            for kind in ("failures", "unclear_refusals"):
                shutil.rmtree(os.path.join(args.out, kind), ignore_errors=True)
        os.makedirs(args.out, exist_ok=True)
        saved = []
        done = 0
        with concurrent.futures.ProcessPoolExecutor(args.jobs) as pool:
            for result in pool.map(run_case, jobs, chunksize=1):
                results.append(result)
                done += 1
                reader_index, index, cls, outcome, detail, extra = result
                if extra is not None and extra[1] is not None:
                    saved.append(save_case(args.out, READERS[reader_index], extra[0], extra[1]))
                if outcome in FAILING:
                    print("FAIL %-9s %s / %s #%d: %s -- %s" % (
                        outcome, READERS[reader_index].name, cls, index, extra[0]["mutation"],
                        detail[:200]), flush=True)
                if done % 50 == 0:
                    print("... %d/%d runs, %.0f s" % (done, len(jobs), time.time() - t0),
                          flush=True)
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
        else:
            print("kept", work)

    # Table: reader x class.
    table = {}
    for reader_index, index, cls, outcome, detail, extra in results:
        key = (reader_index, cls)
        table.setdefault(key, {o: 0 for o in OUTCOMES})[outcome] += 1
    short = {"crash": "crash", "hang": "hang", "silent": "silent", "nonfinite": "nonfin",
             "refused": "refus", "refused-other": "r-oth", "refused-unclear": "r-unc",
             "accepted-valid": "valid", "skipped": "skip"}
    header = "%-36s %-9s" % ("reader", "class") + "".join("%7s" % short[o] for o in OUTCOMES)
    print()
    print(header)
    print("-" * len(header))
    totals = {o: 0 for o in OUTCOMES}
    for i in readers:
        for cls in applicable_classes(READERS[i]):
            row = table.get((i, cls))
            if not row:
                continue
            print("%-36s %-9s" % (READERS[i].name[:36], cls) +
                  "".join("%7s" % (row[o] or ".") for o in OUTCOMES))
            for o in OUTCOMES:
                totals[o] += row[o]
    print("-" * len(header))
    print("%-46s" % "total" + "".join("%7d" % totals[o] for o in OUTCOMES))
    runs = sum(totals[o] for o in OUTCOMES if o != "skipped")
    failures = sum(totals[o] for o in FAILING)
    print("\n%d runs over %d readers in %.0f s: %d crashes, %d hangs, %d silently accepted "
          "invalid files, %d accepted with non-finite outputs; %d unclear refusals" % (
              runs, len(readers), time.time() - t0, totals["crash"], totals["hang"],
              totals["silent"], totals["nonfinite"], totals["refused-unclear"]))
    records = [r[5][0] for r in results if r[5] is not None]
    json.dump({"seed": args.seed, "quick": args.quick, "per_reader": args.per_reader,
               "totals": totals, "runs": records}, open(os.path.join(args.out, "summary.json"),
                                                        "w"), indent=1)
    if saved:
        print("inputs of failures and unclear refusals saved under %s" % args.out)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
