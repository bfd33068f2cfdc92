"""Shared machinery of the robustness tests: run the tool under limits, snapshot
directories, read PLY files back (independently of tframe's reader)."""
import hashlib
import os
import re
import resource
import signal
import stat
import struct
import subprocess
import time

AS_LIMIT = 1 << 30  # bytes of address space for every run (issue 10: "under a 1 GiB limit")


class Result:
    def __init__(self, args, code, out, err, seconds, timed_out):
        self.args, self.code, self.out, self.err = args, code, out, err
        self.seconds, self.timed_out = seconds, timed_out

    def describe(self):
        if self.timed_out:
            return "timed out after %.1f s" % self.seconds
        if self.code < 0:
            return "killed by signal %s" % signal.Signals(-self.code).name
        return "exit %d" % self.code

    def command(self):
        return " ".join(self.args)


def limits(as_limit):
    def pre():
        if as_limit:
            resource.setrlimit(resource.RLIMIT_AS, (AS_LIMIT, AS_LIMIT))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    return pre


def run(args, cwd, timeout=20.0, as_limit=True, user=None):
    """Runs args in cwd with the address-space limit and a wall-clock timeout."""
    pre = limits(as_limit)
    if user is not None:
        inner = pre

        def pre():
            inner()
            os.setgid(user[1])
            os.setgroups([])
            os.setuid(user[0])
    start = time.monotonic()
    p = subprocess.Popen(args, cwd=cwd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         preexec_fn=pre, start_new_session=True)
    timed_out = False
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        timed_out = True
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
    return Result(args, p.returncode, out, err, time.monotonic() - start, timed_out)


def file_hash(path):
    h = hashlib.blake2b(digest_size=16)
    with open(path, "rb") as f:
        while True:
            b = f.read(1 << 20)
            if not b:
                break
            h.update(b)
    return h.hexdigest()


def snapshot(root):
    """Every entry under root (symlinks not followed): type, mode, size, mtime, inode,
    links, and the contents' hash (regular files) or the link's target."""
    snap = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            path = os.path.join(dirpath, name)
            st = os.lstat(path)
            rel = os.path.relpath(path, root)
            entry = (stat.S_IFMT(st.st_mode), stat.S_IMODE(st.st_mode), st.st_size, st.st_mtime_ns, st.st_ino,
                     st.st_nlink)
            if stat.S_ISREG(st.st_mode):
                entry += (file_hash(path),)
            elif stat.S_ISLNK(st.st_mode):
                entry += (os.readlink(path),)
            snap[rel] = entry
    return snap


FIELDS = ("type", "mode", "size", "mtime", "inode", "links", "contents")


def diff(before, after, allowed=()):
    """What changed between two snapshots, names in `allowed` excepted."""
    problems = []
    for name in sorted(set(before) | set(after)):
        if name in allowed:
            continue
        if name not in after:
            problems.append("%s disappeared" % name)
        elif name not in before:
            problems.append("%s appeared" % name)
        elif before[name] != after[name]:
            changed = [FIELDS[i] for i in range(len(before[name])) if i >= len(after[name]) or
                       before[name][i] != after[name][i]]
            problems.append("%s changed (%s)" % (name, ", ".join(changed)))
    return problems


def message_problems(err, names):
    """An error must be one clear line: 'tframe: NAME: ...' for one of names."""
    problems = []
    try:
        text = err.decode("utf-8")
    except UnicodeDecodeError:
        return ["stderr is not UTF-8: %r" % err[:200]]
    if not text.endswith("\n") or text.count("\n") != 1:
        problems.append("stderr is not one line: %r" % text[:300])
    line = text.split("\n")[0]
    if not any(line.startswith("tframe: %s: " % n) for n in names):
        problems.append("stderr does not start with 'tframe: %s: ': %r" % (names[0], line[:300]))
    if re.search(r"[\x00-\x08\x0b-\x1f\x7f]", line):
        problems.append("stderr holds control characters: %r" % line[:300])
    if len(line) > 1000:
        problems.append("stderr is %d characters long" % len(line))
    if "usage:" in text:
        problems.append("a file problem prints the usage text")
    return problems


# ---- reading PLY files back, independently of the tool ----

TYPE_CODES = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h", "ushort": "H",
              "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I", "float": "f", "float32": "f",
              "double": "d", "float64": "d"}


def read_header(data):
    end = data.find(b"end_header")
    if end < 0:
        raise ValueError("no end_header")
    nl = data.index(b"\n", end)
    fmt, elements = None, []
    for line in data[:end].decode("latin-1").splitlines():
        w = line.split()
        if not w:
            continue
        if w[0] == "format":
            fmt = w[1]
        elif w[0] == "element":
            elements.append((w[1], int(w[2]), []))
        elif w[0] == "property":
            elements[-1][2].append(tuple(w[1:]))
    return fmt, elements, nl + 1


def binary_columns(path):
    """{element: {property: [raw little-endian bytes of each value]}} of a binary
    file with scalar properties only (lists are skipped when they come last)."""
    with open(path, "rb") as f:
        data = f.read()
    fmt, elements, pos = read_header(data)
    if fmt not in ("binary_little_endian", "binary_big_endian"):
        raise ValueError("%s is %s, not binary" % (path, fmt))
    big = fmt == "binary_big_endian"
    out = {}
    for name, count, props in elements:
        cols = {p[-1]: [] for p in props}
        for _ in range(count):
            for p in props:
                if p[0] == "list":
                    n = struct.unpack_from((">" if big else "<") + TYPE_CODES[p[1]], data, pos)[0]
                    pos += struct.calcsize(TYPE_CODES[p[1]]) + n * struct.calcsize(TYPE_CODES[p[2]])
                    continue
                size = struct.calcsize(TYPE_CODES[p[0]])
                raw = data[pos:pos + size]
                cols[p[-1]].append(raw[::-1] if big else raw)
                pos += size
        out[name] = cols
    return out


BBOX = re.compile(r"bounding box: x \[(\S+), (\S+)\], y \[(\S+), (\S+)\], z \[(\S+), (\S+)\]")


def parse_bbox(info_stdout):
    m = BBOX.search(info_stdout.decode("utf-8", "replace"))
    return [float(v) for v in m.groups()] if m else None


def bbox_close(got, want, rel=2e-5):
    return got is not None and all(abs(g - w) <= rel * max(1.0, abs(w)) for g, w in zip(got, want))


ELEMENT_LINE = re.compile(r"element (\S+): (\d+)")


def element_counts(info_stdout):
    return ELEMENT_LINE.findall(info_stdout.decode("utf-8", "replace"))
