#!/usr/bin/python3
"""Writes the hostile PLY corpus for cli_sandbox_test.py into a directory.

    make_corpus.py OUTDIR [--large]

Every file is deterministic. OUTDIR/manifest.json maps each file name to what the
tool must do with it:

  info, transform   "ok" (exit 0), "bad" (exit 1: a malformed file) or "any" (0 or 1:
                    a policy the rules leave open; still never a crash, a hang, a
                    vague message or a stray file)
  bbox              the input's bounding box [xlo, xhi, ylo, yhi, zlo, zhi]: `info F`
                    must print it, and on success `info OUT` must print it moved by
                    the test's transform (so a silently wrapped or shifted value shows)
  same_bytes        a property whose bytes must survive a binary transform unchanged
  binary_only       no --ascii run (a large file)
  why               the rule (issue 10's item where there is one)

--large adds the two files of item 12 (about 150 MB each) that hold more than the
1 GiB address-space limit if every value is widened to a double.
"""
import json
import math
import os
import struct
import sys

FORMATS = ["ascii", "binary_little_endian", "binary_big_endian"]
TYPES = {  # name: (struct code, is integer, lo, hi)
    "char": ("b", True, -128, 127), "uchar": ("B", True, 0, 255),
    "short": ("h", True, -32768, 32767), "ushort": ("H", True, 0, 65535),
    "int": ("i", True, -2**31, 2**31 - 1), "uint": ("I", True, 0, 2**32 - 1),
    "float": ("f", False, None, None), "double": ("d", False, None, None),
}
ALIAS = {"int8": "char", "uint8": "uchar", "int16": "short", "uint16": "ushort",
         "int32": "int", "uint32": "uint", "float32": "float", "float64": "double"}


def base(t):
    return ALIAS.get(t, t)


class Ply:
    """A PLY file built from a header description and records.

    elements: [(name, count, [prop...])], prop = (type, name) or ("list", ctype, type, name).
    records[i]: the records of element i, each a list of values (a list value is a
    Python list). Binary values are packed with struct; ascii values are str() unless
    they are already strings (written verbatim)."""

    def __init__(self, fmt, elements, records, comments=(), eol="\n"):
        self.fmt, self.elements, self.records, self.comments, self.eol = fmt, elements, records, comments, eol

    def header(self):
        e = self.eol
        h = "ply" + e + "format " + self.fmt + " 1.0" + e
        for c in self.comments:
            h += c + e
        for name, count, props in self.elements:
            h += "element %s %s%s" % (name, count, e)
            for p in props:
                h += ("property list %s %s %s" % p[1:] if p[0] == "list" else "property %s %s" % p) + e
        return (h + "end_header" + e).encode("latin-1")

    def body(self):
        out = bytearray()
        end = "<" if self.fmt == "binary_little_endian" else ">"
        for (name, count, props), recs in zip(self.elements, self.records):
            for rec in recs:
                if self.fmt == "ascii":
                    toks = []
                    for p, v in zip(props, rec):
                        if p[0] == "list":
                            toks.append(str(len(v)))
                            toks += [v_ if isinstance(v_, str) else fmt_ascii(v_) for v_ in v]
                        else:
                            toks.append(v if isinstance(v, str) else fmt_ascii(v))
                    out += (" ".join(toks) + self.eol).encode("latin-1")
                else:
                    for p, v in zip(props, rec):
                        if p[0] == "list":
                            out += struct.pack(end + TYPES[base(p[1])][0], len(v))
                            for x in v:
                                out += struct.pack(end + TYPES[base(p[2])][0], x)
                        elif isinstance(v, bytes):
                            out += v
                        else:
                            out += struct.pack(end + TYPES[base(p[0])][0], v)
        return bytes(out)

    def bytes(self):
        return self.header() + self.body()


def fmt_ascii(v):
    if isinstance(v, float):
        return repr(v)
    return str(v)


XYZ = [("float", "x"), ("float", "y"), ("float", "z")]
PTS = [(0.5, -1.25, 2.0), (3.0, 4.5, -6.0), (-7.75, 8.0, 9.5)]


def bbox(points):
    xs, ys, zs = zip(*points)
    return [min(xs), max(xs), min(ys), max(ys), min(zs), max(zs)]


class Corpus:
    def __init__(self, outdir):
        self.outdir, self.manifest = outdir, {}

    def add(self, name, data, info, transform, why, **extra):
        assert name not in self.manifest, name
        assert info in ("ok", "bad", "any") and transform in ("ok", "bad", "any")
        if isinstance(data, Ply):
            data = data.bytes()
        with open(os.path.join(self.outdir, name), "wb") as f:
            f.write(data)
        self.manifest[name] = dict(info=info, transform=transform, why=why, **extra)

    def write_manifest(self):
        with open(os.path.join(self.outdir, "manifest.json"), "w") as f:
            json.dump(self.manifest, f, indent=1, sort_keys=True)


def short(fmt):
    return {"ascii": "asc", "binary_little_endian": "le", "binary_big_endian": "be"}[fmt]


def valid_files(c):
    # Every scalar type and spelling as an extra vertex property, its limits as values.
    for fmt in FORMATS:
        for t in list(TYPES) + list(ALIAS):
            code, integer, lo, hi = TYPES[base(t)]
            vals = [lo, hi, 0] if integer else ([-3.5, 1e30, 0.0] if base(t) == "float" else [-1e300, 1e300, 0.0])
            p = Ply(fmt, [("vertex", 3, XYZ + [(t, "extra")])], [[list(pt) + [v] for pt, v in zip(PTS, vals)]])
            c.add("ok_type_%s_%s.ply" % (t, short(fmt)), p, "ok", "ok", "every property type and spelling is read",
                  bbox=bbox(PTS))
        # x, y, z as double, and as every integer type (small values: the transform is exact).
        p = Ply(fmt, [("vertex", 3, [("double", "x"), ("double", "y"), ("double", "z")])], [[list(q) for q in PTS]])
        c.add("ok_xyz_double_%s.ply" % short(fmt), p, "ok", "ok", "x, y, z as double", bbox=bbox(PTS))
        ipts = [(0, 1, 2), (5, 6, 7), (10, 3, 4)]
        for t in ("char", "uchar", "short", "ushort", "int", "uint", "int16", "uint8"):
            p = Ply(fmt, [("vertex", 3, [(t, "x"), (t, "y"), (t, "z")])], [[list(q) for q in ipts]])
            c.add("ok_xyz_%s_%s.ply" % (t, short(fmt)), p, "ok", "ok",
                  "integer x, y, z whose result fits the type", bbox=bbox(ipts))
        # Faces with every list count and item type.
        for ct in ("uchar", "ushort", "uint", "char", "int"):
            for it in ("int", "uint", "ushort", "float"):
                faces = [[[0, 1, 2]], [[2, 1, 0]], [[0, 1, 2]], [[]]]
                p = Ply(fmt, [("vertex", 3, XYZ), ("face", 4, [("list", ct, it, "vertex_indices")])],
                        [[list(q) for q in PTS], faces])
                c.add("ok_face_%s_%s_%s.ply" % (ct, it, short(fmt)), p, "ok", "ok",
                      "list properties of every count and item type, empty lists included", bbox=bbox(PTS))
        # Normals, colors, several elements, zero counts, zero properties, comments.
        p = Ply(fmt, [("vertex", 3, XYZ + [("float", "nx"), ("float", "ny"), ("float", "nz"), ("uchar", "red")])],
                [[list(q) + [0.0, 0.0, 1.0, 200] for q in PTS]])
        c.add("ok_normals_%s.ply" % short(fmt), p, "ok", "ok", "normals rotate, colors pass", bbox=bbox(PTS))
        p = Ply(fmt, [("material", 2, [("uchar", "red"), ("float", "shine")]), ("vertex", 3, XYZ),
                      ("edge", 1, [("int", "vertex1"), ("int", "vertex2")]),
                      ("face", 1, [("list", "uchar", "int", "vertex_indices"), ("uchar", "flags")])],
                [[[1, 0.5], [2, 1.5]], [list(q) for q in PTS], [[0, 1]], [[[0, 1, 2], 7]]])
        c.add("ok_elements_%s.ply" % short(fmt), p, "ok", "ok", "several elements, vertex not first", bbox=bbox(PTS))
        p = Ply(fmt, [("vertex", 0, XYZ), ("face", 0, [("list", "uchar", "int", "vertex_indices")])], [[], []])
        c.add("ok_zero_counts_%s.ply" % short(fmt), p, "ok", "ok", "elements with zero records")
        p = Ply(fmt, [("vertex", 3, XYZ), ("empty", 0, [])], [[list(q) for q in PTS], []])
        c.add("ok_zero_properties_%s.ply" % short(fmt), p, "ok", "ok", "an element with no properties and no records",
              bbox=bbox(PTS))
        p = Ply(fmt, [("vertex", 3, XYZ)], [[list(q) for q in PTS]],
                comments=["comment made by hand", "obj_info scanner 7", "comment", "comment end_header is not here"])
        c.add("ok_comments_%s.ply" % short(fmt), p, "ok", "ok", "comment and obj_info lines", bbox=bbox(PTS))
        p = Ply(fmt, [("vertex", 1, XYZ)], [[[1.0, 2.0, 3.0]]])
        c.add("ok_one_vertex_%s.ply" % short(fmt), p, "ok", "ok", "a count of 1", bbox=[1.0, 1.0, 2.0, 2.0, 3.0, 3.0])
        # A header of about 1 MiB (comments): within any sane bound or a clear error.
        for size, tag in ((1 << 20) - 4096, "under"), ((1 << 20) + 4096, "over"):
            p = Ply(fmt, [("vertex", 3, XYZ)], [[list(q) for q in PTS]],
                    comments=["comment " + "h" * 100] * (size // 109))
            c.add("any_header_1mib_%s_%s.ply" % (tag, short(fmt)), p, "any", "any", "a header of about 1 MiB")
        p = Ply(fmt, [("vertex", 3, XYZ)], [[list(q) for q in PTS]], comments=["comment " + "L" * (1 << 20)])
        c.add("any_header_long_line_%s.ply" % short(fmt), p, "any", "any", "one header line of 1 MiB")
        # Headers of 1 MiB and a few bytes less: they read, but the output's header is the
        # input's in another format (ascii to binary_little_endian adds 15 bytes, big to
        # little endian 3), which may not fit: an exit 1 naming the input, or an output
        # that reads back, never an output the reader refuses.
        for under in (0, 1, 2, 3, 4, 14, 15, 16):
            p = Ply(fmt, [("vertex", 3, XYZ)], [[list(q) for q in PTS]], comments=["comment "])
            p.comments = ["comment " + "w" * ((1 << 20) - under - len(p.header()))]
            assert len(p.header()) == (1 << 20) - under
            c.add("any_header_1mib_minus_%d_%s.ply" % (under, short(fmt)), p, "ok", "any",
                  "a header %d bytes under 1 MiB: the output's header in another format may not fit" % under,
                  bbox=bbox(PTS))
        # sNaN and other NaN payloads in an untouched float property (item 14).
        if fmt != "ascii":
            end = "<" if fmt == "binary_little_endian" else ">"
            nans = [0x7f800001, 0xffbfffff, 0x7fc00001]
            p = Ply(fmt, [("vertex", 3, XYZ + [("float", "intensity"), ("double", "range")])],
                    [[list(q) + [struct.pack(end + "I", n), struct.pack(end + "Q", 0x7ff0000000000001 + k)]
                      for k, (q, n) in enumerate(zip(PTS, nans))]])
            c.add("ok_nan_payloads_%s.ply" % short(fmt), p, "ok", "ok",
                  "item 14: NaN bit patterns in untouched properties are kept byte for byte",
                  bbox=bbox(PTS), same_bytes=["intensity", "range"])


def ascii_files(c):
    h = "ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
    hf = h + "element face %d\nproperty list uchar int vertex_indices\n"

    def add(name, text, info, transform, why, **kw):
        c.add(name, text.encode("latin-1"), info, transform, why, **kw)

    # Item 9: line structure.
    add("bad_asc_extra_value.ply", h % 2 + "end_header\n1 2 3 99\n4 5 6\n", "bad", "bad",
        "item 9: a value too many on a line (would shift every later vertex)")
    add("bad_asc_extra_value_last.ply", h % 2 + "end_header\n1 2 3\n4 5 6 7\n", "bad", "bad",
        "item 9: a value too many on the last line")
    add("bad_asc_split_record.ply", h % 2 + "end_header\n1 2\n3\n4 5 6\n", "bad", "bad",
        "item 9: a record split across two lines")
    add("bad_asc_two_records_one_line.ply", h % 2 + "end_header\n1 2 3 4 5 6\n", "bad", "bad",
        "item 9: two records on one line")
    add("bad_asc_face_count_long.ply", hf % (3, 2) + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 0\n3 0 1 2\n",
        "bad", "bad", "item 9: a face with more items than its count says")
    add("bad_asc_face_count_short.ply", hf % (3, 2) + "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n2 0 1 2\n",
        "bad", "bad", "item 9: a face with fewer items than its count says")
    add("bad_asc_trailing_record.ply", h % 2 + "end_header\n1 2 3\n4 5 6\n7 8 9\n", "bad", "bad",
        "item 9: a record after the last element")
    add("bad_asc_trailing_text.ply", h % 1 + "end_header\n1 2 3\nhello\n", "bad", "bad",
        "item 9: text after the last element")
    add("bad_asc_trailing_no_newline.ply", h % 1 + "end_header\n1 2 3\n4", "bad", "bad",
        "item 9: a number after the last element")
    add("ok_asc_trailing_whitespace.ply", h % 1 + "end_header\n1 2 3\n\n  \n\t\n", "ok", "ok",
        "whitespace after the last element is fine", bbox=[1, 1, 2, 2, 3, 3])
    add("ok_asc_no_final_newline.ply", h % 1 + "end_header\n1 2 3", "ok", "ok",
        "the last record without its newline", bbox=[1, 1, 2, 2, 3, 3])
    add("ok_asc_tabs_and_spaces.ply", h % 2 + "end_header\n1\t2   3\n  4 5 6  \n", "ok", "ok",
        "tabs and runs of spaces between values", bbox=[1, 4, 2, 5, 3, 6])
    add("any_asc_blank_line_between.ply", h % 2 + "end_header\n1 2 3\n\n4 5 6\n", "any", "any",
        "a blank line between records")
    add("any_asc_crlf.ply", (h % 2 + "end_header\n1 2 3\n4 5 6\n").replace("\n", "\r\n"), "any", "any",
        "\\r\\n line ends")
    add("any_asc_crlf_data_only.ply", h % 2 + "end_header\n1 2 3\r\n4 5 6\r\n", "any", "any",
        "\\r\\n line ends in the data only")
    add("any_asc_cr_only.ply", (h % 2 + "end_header\n1 2 3\n4 5 6\n").replace("\n", "\r"), "any", "any",
        "old Mac \\r line ends")
    add("bad_asc_nul_in_data.ply", h % 1 + "end_header\n1 2\x003\n", "bad", "bad", "a NUL byte in a value")
    # Number spellings (items 10 and 16).
    hd = "ply\nformat ascii 1.0\nelement vertex 1\nproperty %s x\nproperty %s y\nproperty %s z\nend_header\n"
    tokens = [
        ("plus_one", "+1", "ok", "item 16: '+1' is a number"),
        ("minus_zero", "-0", "ok", "-0 is a number"),
        ("digits70", "7" * 70, None, "item 16: a 70-digit number is a number (too big for a float)"),
        ("small70", "0." + "0" * 68 + "1", "ok", "item 16: 70 digits after the point"),
        ("exp39", "1e39", None, "item 10: 1e39 does not fit a float"),
        ("exp309", "1e309", "bad", "item 10: 1e309 does not fit a double either"),
        ("flt_max", "3.4028235e38", "ok", "the largest float"),
        ("denormal", "1e-40", "any", "a float subnormal"),
        ("underflow", "1e-50", "any", "a value below the smallest float"),
        ("nan", "nan", "any", "item 10: NaN (the policy chooses)"),
        ("inf", "inf", "any", "item 10: infinity (the policy chooses)"),
        ("minus_inf", "-inf", "any", "item 10: -infinity"),
        ("hex", "0x10", "any", "a hex number"),
        ("hexfloat", "0x1p3", "any", "a hex float"),
        ("trailing_dot", "1.", "any", "'1.'"),
        ("leading_dot", ".5", "any", "'.5'"),
        ("exp_no_digits", "1e", "bad", "'1e' is not a number"),
        ("double_minus", "--1", "bad", "'--1' is not a number"),
        ("comma", "1,5", "bad", "'1,5' is not a number"),
        ("word", "abc", "bad", "a word"),
        ("underscore", "1_0", "bad", "'1_0' is not a number"),
        ("leading_plus_minus", "+-1", "bad", "'+-1' is not a number"),
    ]
    for tag, tok, want, why in tokens:
        for t in ("float", "double"):
            w = want
            if w is None:
                w = "bad" if t == "float" else "ok"
            text = (hd % (t, t, t)) + "%s 2 3\n" % tok
            kw = {}
            if w == "ok":
                v = float(tok.replace("+", "")) if not tok.startswith("0x") else float.fromhex(tok)
                if t == "float":
                    v = struct.unpack("f", struct.pack("f", v))[0]
                if math.isfinite(v):
                    kw["bbox"] = [v, v, 2, 2, 3, 3]
            add("%s_asc_token_%s_%s.ply" % (w, tag, t), text, w, w, why, **kw)
    # Integer tokens in integer properties.
    ints = [("uchar", "256", "bad"), ("uchar", "-1", "bad"), ("char", "-129", "bad"), ("char", "+5", "ok"),
            ("int", "2147483648", "bad"), ("uint", "4294967296", "bad"), ("uint", "-0", "any"),
            ("int", "1.5", "bad"), ("int", "1e2", "any"), ("short", "99999999999999999999", "bad"),
            ("ushort", "0x10", "any"), ("int", "1" + "0" * 69, "bad")]
    for t, tok, w in ints:
        text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n" \
               "property %s tag\nend_header\n1 2 3 %s\n" % (t, tok)
        add("%s_asc_int_%s_%s.ply" % (w, t, tok.replace(".", "p").replace("+", "plus")[:12]), text, w, w,
            "an integer property holds %r" % tok)


def header_files(c):
    v = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
    cases = [
        ("bad_empty.ply", "", "bad", "an empty file"),
        ("bad_magic_only.ply", "ply\n", "bad", "only the magic line"),
        ("bad_magic_upper.ply", "PLY\nformat ascii 1.0\n" + v + "end_header\n1 2 3\n", "bad", "'PLY' is not the magic"),
        ("bad_magic_bom.ply", "\xef\xbb\xbfply\nformat ascii 1.0\n" + v + "end_header\n1 2 3\n", "bad", "a BOM first"),
        ("bad_no_format.ply", "ply\n" + v + "end_header\n1 2 3\n", "bad", "no format line"),
        ("bad_format_twice.ply", "ply\nformat ascii 1.0\nformat ascii 1.0\n" + v + "end_header\n1 2 3\n", "bad",
         "two format lines"),
        ("bad_format_middle.ply", "ply\nformat binary_middle_endian 1.0\n" + v + "end_header\n", "bad", "unknown format"),
        ("bad_version.ply", "ply\nformat ascii 2.0\n" + v + "end_header\n1 2 3\n", "bad", "version 2.0"),
        ("bad_no_end_header.ply", "ply\nformat ascii 1.0\n" + v, "bad", "the file ends in the header"),
        ("bad_no_end_header_data.ply", "ply\nformat ascii 1.0\n" + v + "1 2 3\n", "bad", "no end_header, data follows"),
        ("any_end_header_eof.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
         "property float z\nend_header", "any", "end_header without a newline, nothing after"),
        ("bad_end_header_extra.ply", "ply\nformat ascii 1.0\n" + v + "end_header extra\n1 2 3\n", "bad",
         "words after end_header"),
        ("bad_property_first.ply", "ply\nformat ascii 1.0\nproperty float x\n" + v + "end_header\n0 1 2 3\n", "bad",
         "a property before any element"),
        ("bad_type_unknown.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nproperty float y\n"
         "property float z\nend_header\n1 2 3\n", "bad", "unknown type float128"),
        ("bad_type_int64.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty int64 x\nproperty float y\n"
         "property float z\nend_header\n1 2 3\n", "bad", "int64 is not a PLY type"),
        ("bad_type_missing.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty x\nproperty float y\n"
         "property float z\nend_header\n1 2 3\n", "bad", "a property without a type"),
        ("bad_list_no_item_type.ply", "ply\nformat ascii 1.0\n" + v + "element face 1\nproperty list uchar v\n"
         "end_header\n1 2 3\n1 0\n", "bad", "a list without an item type"),
        ("bad_count_negative.ply", "ply\nformat ascii 1.0\nelement vertex -1\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n", "bad", "a negative count"),
        ("bad_count_2p64.ply", "ply\nformat ascii 1.0\nelement vertex 18446744073709551616\nproperty float x\n"
         "property float y\nproperty float z\nend_header\n1 2 3\n", "bad", "a count of 2^64"),
        ("bad_count_hex.ply", "ply\nformat ascii 1.0\nelement vertex 0x1\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n1 2 3\n", "bad", "a hex count"),
        ("bad_count_missing.ply", "ply\nformat ascii 1.0\nelement vertex\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n", "bad", "no count"),
        ("bad_duplicate_vertex.ply", "ply\nformat ascii 1.0\n" + v + v + "end_header\n1 2 3\n4 5 6\n", "bad",
         "item 9: a second 'element vertex' block (would be copied untransformed)"),
        ("any_duplicate_property.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\n"
         "property float y\nproperty float z\nend_header\n1 2 3 4\n", "any", "two properties named x"),
        ("any_duplicate_face.ply", "ply\nformat ascii 1.0\n" + v + "element face 0\nproperty list uchar int a\n"
         "element face 0\nproperty list uchar int a\nend_header\n1 2 3\n", "any", "two face elements"),
        ("any_keyword_case.ply", "ply\nFORMAT ascii 1.0\n" + v + "end_header\n1 2 3\n", "any", "FORMAT upper case"),
        ("bad_nul_in_header.ply", "ply\nformat ascii 1.0\nelement ver\x00tex 1\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n1 2 3\n", "any", "a NUL in an element name"),
        ("bad_name_control_byte.ply", "ply\nformat ascii 1.0\nelement ver\x01tex 1\nproperty float x\n"
         "property float y\nproperty float z\nend_header\n1 2 3\n", "bad", "a control byte in an element name"),
        ("bad_property_name_del.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
         "property float z\nproperty uchar re\x7fd\nend_header\n1 2 3 4\n", "bad", "a DEL byte in a property name"),
        ("bad_name_vertical_tab.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
         "property float z\nproperty uchar a\x0bb\nend_header\n1 2 3 4\n", "bad", "a vertical tab in a name"),
        ("bad_comment_cr.ply", "ply\nformat ascii 1.0\ncomment a\rb\n" + v + "end_header\n1 2 3\n", "bad",
         "a CR inside a comment (a line break to many readers)"),
        ("bad_header_binary_garbage.ply", "ply\n" + "".join(chr(i) for i in range(256)) * 8, "bad",
         "binary garbage after the magic"),
    ]
    for name, text, want, why in cases:
        c.add(name, text.encode("latin-1"), "any" if name.startswith("any_") else want,
              "any" if name.startswith("any_") else want, why)
    # No vertex element, or no z: info reads them, transform has nothing to move.
    c.add("ok_info_no_vertex.ply", b"ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int v\nend_header\n"
          b"3 0 1 2\n", "ok", "bad", "no vertex element: nothing to transform")
    c.add("ok_info_no_z.ply", b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
          b"end_header\n1 2\n", "ok", "bad", "no z: nothing to transform")


def structure_files(c):
    for fmt in FORMATS:
        s = short(fmt)
        # Item 1: x, y, z or nx, ny, nz declared as lists.
        for prop in ("x", "y", "z", "nx", "ny", "nz"):
            props = [("float", "x"), ("float", "y"), ("float", "z")]
            if prop.startswith("n"):
                props += [("float", "nx"), ("float", "ny"), ("float", "nz")]
            props = [("list", "uchar", "float", n) if n == prop else (t, n) for t, n in props]
            rec = [[1.0] if p[0] == "list" else 2.0 for p in props]
            p = Ply(fmt, [("vertex", 1, props)], [[rec]])
            c.add("list_%s_%s.ply" % (prop, s), p, "any", "bad" if not prop.startswith("n") else "any",
                  "item 1: %s declared as a list (crashed)" % prop)
        # Counts beyond the data.
        for count in (2, 2**31, 2**32 - 1, 2**32, 2**32 + 1, 2**63, 2**64 - 1):
            p = Ply(fmt, [("vertex", count, XYZ)], [[[1.0, 2.0, 3.0]]])
            c.add("bad_count_%d_%s.ply" % (count, s), p, "bad", "bad", "a count larger than the data")
        p = Ply(fmt, [("vertex", 1, XYZ), ("face", 2**32, [("list", "uchar", "int", "vertex_indices")])],
                [[[1.0, 2.0, 3.0]], [[[0, 0, 0]]]])
        c.add("bad_face_count_2p32_%s.ply" % s, p, "bad", "bad", "a face count larger than the data")
        p = Ply(fmt, [("vertex", 1, XYZ), ("empty", 2**64 - 1, [])], [[[1.0, 2.0, 3.0]], []])
        c.add("any_zero_property_huge_count_%s.ply" % s, p, "any", "any",
              "2^64-1 records of no properties (no bytes, but 2^64 iterations must not hang)")
        p = Ply(fmt, [("vertex", 3, XYZ), ("tag", 5, [])], [[list(q) for q in PTS], [[]] * 5])
        c.add("any_zero_property_records_%s.ply" % s, p, "any", "any", "five records of no properties")
        # Item 8: integer x, y, z whose result the type cannot hold (error or widened).
        for t, vals in (("uchar", (250, 255, 100)), ("char", (127, 0, 0)), ("short", (32767, 1, 1)),
                        ("ushort", (65535, 0, 0)), ("int", (2147483647, 0, 0)), ("uint", (4294967295, 0, 0))):
            pts = [vals, (0, 0, 0)]
            p = Ply(fmt, [("vertex", 2, [(t, "x"), (t, "y"), (t, "z")])], [[list(q) for q in pts]])
            c.add("overflow_int_%s_%s.ply" % (t, s), p, "ok", "any",
                  "item 8: a result the integer type cannot hold is an error or widens (never wraps)",
                  bbox=bbox(pts))
        p = Ply(fmt, [("vertex", 2, [("uchar", "x"), ("uchar", "y"), ("uchar", "z")])], [[[0, 0, 0], [1, 1, 1]]])
        c.add("ok_uchar_zero_%s.ply" % s, p, "ok", "ok", "uchar 0 + 1 fits", bbox=[0, 1, 0, 1, 0, 1])
        # Item 10: non-finite and near-overflow values.
        for tag, v in (("inf", math.inf), ("nan", math.nan), ("minus_inf", -math.inf)):
            p = Ply(fmt, [("vertex", 2, XYZ)], [[[v, 0.0, 0.0], [1.0, 2.0, 3.0]]])
            c.add("any_value_%s_%s.ply" % (tag, s), p, "any", "any", "item 10: %s in x (the policy chooses)" % tag)
        if fmt != "ascii":
            p = Ply(fmt, [("vertex", 1, XYZ)], [[[3.4028234663852886e38, 3.4028234663852886e38, 1.0]]])
            c.add("any_flt_max_%s.ply" % s, p, "ok", "any", "item 10: FLT_MAX moved by 1 stays FLT_MAX")
        # Item 9: data after the last element.
        p = Ply(fmt, [("vertex", 2, XYZ)], [[list(PTS[0]), list(PTS[1])]])
        if fmt != "ascii":
            for extra in (b"\x00", b"\x00" * 12, b"\xff" * 7):
                c.add("bad_trailing_%d_bytes_%s.ply" % (len(extra), s), p.bytes() + extra, "bad", "bad",
                      "item 9: bytes after the last element")
            # Truncated mid-value, mid-record, at a record boundary.
            full = p.bytes()
            for cut in (1, 2, 3, 4, 5, 11, 12, 13):
                c.add("bad_truncated_%d_%s.ply" % (cut, s), full[:-cut], "bad", "bad",
                      "binary truncated %d bytes before the end" % cut)
            # A list truncated inside its items; a list count beyond the file.
            q = Ply(fmt, [("vertex", 1, XYZ), ("face", 1, [("list", "uint", "int", "vertex_indices")])],
                    [[[1.0, 2.0, 3.0]], [[[0, 1, 2]]]])
            c.add("bad_list_truncated_%s.ply" % s, q.bytes()[:-2], "bad", "bad", "a list truncated mid-item")
            end = "<" if fmt == "binary_little_endian" else ">"
            head = q.header() + struct.pack(end + "fff", 1, 2, 3)
            for n in (0xFFFFFFFF, 0x7FFFFFFF, 1 << 24):
                c.add("bad_list_count_%x_%s.ply" % (n, s), head + struct.pack(end + "I", n) + b"\0" * 12, "bad", "bad",
                      "a list count far beyond the file")
            q = Ply(fmt, [("vertex", 1, XYZ), ("face", 1, [("list", "char", "int", "vertex_indices")])],
                    [[[1.0, 2.0, 3.0]], [[]]])
            c.add("bad_list_count_negative_%s.ply" % s, q.header() + struct.pack(end + "fffb", 1, 2, 3, -1) + b"\0" * 8,
                  "bad", "bad", "a negative list count")
            for ct in ("float", "double"):
                q = Ply(fmt, [("vertex", 1, XYZ), ("face", 1, [("list", ct, "int", "vertex_indices")])],
                        [[[1.0, 2.0, 3.0]], [[[0, 1, 2]]]])
                c.add("any_list_count_%s_%s.ply" % (ct, s), q, "any", "any", "a list count of type %s" % ct)
            q = Ply(fmt, [("vertex", 1, XYZ), ("face", 1, [("list", "float", "int", "vertex_indices")])], [[], []])
            c.add("bad_list_count_float_nan_%s.ply" % s, q.header() + struct.pack(end + "ffff", 1, 2, 3, math.nan),
                  "bad", "bad", "a NaN list count")
        # Item 9: a second vertex block.
        p = Ply(fmt, [("vertex", 1, XYZ), ("vertex", 1, XYZ)], [[[1.0, 2.0, 3.0]], [[4.0, 5.0, 6.0]]])
        c.add("bad_two_vertex_blocks_%s.ply" % s, p, "bad", "bad", "item 9: a second vertex element")


def large_files(c):
    # Item 12: memory must follow the file, not the values widened to double.
    n = 150_000_000
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uint uchar vertex_indices\nend_header\n").encode()
    with open(os.path.join(c.outdir, "large_one_long_list.ply"), "wb") as f:
        f.write(head + struct.pack("<fffI", 1, 2, 3, n))
        block = b"\x01" * (1 << 20)
        left = n
        while left:
            k = min(left, len(block))
            f.write(block[:k])
            left -= k
    c.manifest["large_one_long_list.ply"] = dict(
        info="any", transform="any", binary_only=True,
        why="item 12: one list of 1.5e8 uchar items (150 MB) within a 1 GiB address space (or a stated bound)")
    props = 130
    n = (1 << 20) + 5
    head = "ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n" \
           "property float z\n" % n
    head += "".join("property uchar p%d\n" % i for i in range(props)) + "end_header\n"
    rec = struct.pack("<fff", 1, 2, 3) + bytes(range(props))
    with open(os.path.join(c.outdir, "large_wide_records.ply"), "wb") as f:
        f.write(head.encode())
        block = rec * 4096
        left = n
        while left:
            k = min(left, 4096)
            f.write(block[:k * len(rec)])
            left -= k
    c.manifest["large_wide_records.ply"] = dict(
        info="ok", transform="ok", bbox=[1, 1, 2, 2, 3, 3], binary_only=True,
        why="item 12: 2^20 vertices of 133 properties (145 MB) within a 1 GiB address space")


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 1:
        sys.exit("usage: make_corpus.py OUTDIR [--large]")
    os.makedirs(args[0], exist_ok=True)
    c = Corpus(args[0])
    if "--large" in sys.argv:
        large_files(c)
    else:
        valid_files(c)
        ascii_files(c)
        header_files(c)
        structure_files(c)
    c.write_manifest()
    print("%d files in %s" % (len(c.manifest), args[0]))


if __name__ == "__main__":
    main()
