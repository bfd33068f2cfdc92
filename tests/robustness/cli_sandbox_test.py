#!/usr/bin/python3
"""The tframe tool under limits, on hostile files and file-system situations.

    cli_sandbox_test.py TFRAME corpus DIR [DIR...]   every file of the corpus dirs
    cli_sandbox_test.py TFRAME scenarios             what the tool may touch on disk
    options: --no-as-limit (sanitizer builds reserve terabytes of address space),
             --timeout SECONDS (each run; 20 by default; a file whose info times
             out is not transformed)

corpus: for each file F (copied into a fresh scratch directory) `tframe info F`,
`tframe transform F out.ply --pos 1,2,3 --quat-wxyz 0.5,0.5,0.5,0.5 --quiet` and the same
with --ascii, each under a 1 GiB address-space limit and a timeout. Always: exit 0 or
1 (no signal, no hang, never the usage code 2). Exit 1: stderr is one line
'tframe: F: ...', no out.ply, the directory exactly as before. Exit 0: out.ply exists,
nothing else changed, `tframe info out.ply` reads it with the same element counts.
DIR/manifest.json (make_corpus.py) adds what each file must give: ok / bad / any,
the bounding box before and after, properties whose bytes must survive.

Prints every failure and exits 1 if there was one.
"""
import json
import os
import shutil
import stat
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sandbox import (binary_columns, bbox_close, diff, element_counts, message_problems, parse_bbox, run,  # noqa
                     snapshot)

MOVE = ["--pos", "1,2,3", "--quat-wxyz", "0.5,0.5,0.5,0.5"]


def moved(b):
    # q = (0.5, 0.5, 0.5, 0.5) turns 120 degrees about (1, 1, 1): (x, y, z) -> (z, x, y), then + (1, 2, 3)
    return [b[4] + 1, b[5] + 1, b[0] + 2, b[1] + 2, b[2] + 3, b[3] + 3]


class Checker:
    def __init__(self, tool, as_limit, timeout):
        self.tool, self.as_limit, self.timeout = tool, as_limit, timeout
        self.failures, self.runs, self.slowest = [], 0, (0.0, "")

    def run(self, args, cwd, **kw):
        kw.setdefault("timeout", self.timeout)
        kw.setdefault("as_limit", self.as_limit)
        r = run([self.tool] + args, cwd, **kw)
        self.runs += 1
        if r.seconds > self.slowest[0]:
            self.slowest = (r.seconds, "tframe " + " ".join(args))
        return r

    def fail(self, case, r, what):
        cmd = ("tframe " + " ".join(r.args[1:])) if r is not None else ""
        err = r.err.decode("utf-8", "replace").strip()[:300] if r is not None else ""
        self.failures.append("%s: %s\n    command: %s\n    observed: %s%s" % (
            case, what, cmd, r.describe() if r is not None else "", (", stderr: " + err) if err else ""))

    def exit_ok(self, case, r, allowed=(0, 1)):
        if r.timed_out or r.code < 0 or r.code not in allowed:
            self.fail(case, r, "expected exit %s" % " or ".join(map(str, allowed)))
            return False
        return True


def corpus(ck, dirs):
    scratch_root = tempfile.mkdtemp(prefix="tframe_sandbox_")
    try:
        for d in dirs:
            manifest = {}
            if os.path.exists(os.path.join(d, "manifest.json")):
                with open(os.path.join(d, "manifest.json")) as f:
                    manifest = json.load(f)
            for name in sorted(os.listdir(d)):
                if name == "manifest.json":
                    continue
                one_file(ck, os.path.join(d, name), name, manifest.get(name, {}), scratch_root)
    finally:
        shutil.rmtree(scratch_root, ignore_errors=True)


def fresh(scratch_root, src, name):
    d = tempfile.mkdtemp(dir=scratch_root)
    if os.path.getsize(src) > (16 << 20):
        os.link(src, os.path.join(d, name))  # large files: a link, not a copy
    else:
        shutil.copyfile(src, os.path.join(d, name))
    return d


def one_file(ck, src, name, want, scratch_root):
    why = want.get("why", "generated")
    case = "%s (%s)" % (name, why)
    bbox = want.get("bbox")
    # info
    d = fresh(scratch_root, src, name)
    before = snapshot(d)
    info = ck.run(["info", name], d)
    if ck.exit_ok(case, info):
        expect = want.get("info", "any")
        if expect != "any" and info.code != (0 if expect == "ok" else 1):
            ck.fail(case, info, "info: expected exit %d (%s file)" % (0 if expect == "ok" else 1, expect))
        if info.code == 1:
            for p in message_problems(info.err, [name]):
                ck.fail(case, info, p)
        if info.code == 0 and bbox is not None and not bbox_close(parse_bbox(info.out), bbox):
            ck.fail(case, info, "info: expected the bounding box %s, printed %s" % (bbox, parse_bbox(info.out)))
    for p in diff(before, snapshot(d)):
        ck.fail(case, info, "info touched the directory: " + p)
    shutil.rmtree(d, ignore_errors=True)
    if info.timed_out:
        ck.failures.append("%s: transform not run (info timed out)" % case)
        return  # the transforms would hang the same way: keep the suite short
    # transform, binary and ascii
    for extra in ([], ["--ascii"]):
        if extra and want.get("binary_only"):
            continue
        d = fresh(scratch_root, src, name)
        before = snapshot(d)
        r = ck.run(["transform", name, "out.ply"] + MOVE + ["--quiet"] + extra, d)
        after = snapshot(d)
        if not ck.exit_ok(case, r):
            for p in diff(before, after, allowed=() if r.code == 1 else ("out.ply",)):
                ck.fail(case, r, "after the failed run: " + p)
            shutil.rmtree(d, ignore_errors=True)
            continue
        expect = want.get("transform", "any")
        if expect != "any" and r.code != (0 if expect == "ok" else 1):
            ck.fail(case, r, "expected exit %d (%s file)" % (0 if expect == "ok" else 1, expect))
        if r.code == 1:
            for p in message_problems(r.err, [name]):
                ck.fail(case, r, p)
            for p in diff(before, after):
                ck.fail(case, r, "the failed run changed the directory: " + p)
        else:
            problems = diff(before, after, allowed=("out.ply",))
            for p in problems:
                ck.fail(case, r, "the run changed more than out.ply: " + p)
            if "out.ply" not in after:
                ck.fail(case, r, "exit 0 but no out.ply")
            else:
                back = ck.run(["info", "out.ply"], d)
                if back.code != 0:
                    ck.fail(case, back, "the output does not read back (%s)" % " ".join(extra or ["binary"]))
                else:
                    if info.code == 0 and element_counts(back.out) != element_counts(info.out):
                        ck.fail(case, back, "element counts differ: in %s, out %s" % (
                            element_counts(info.out), element_counts(back.out)))
                    if bbox is not None:
                        got = parse_bbox(back.out)
                        if not bbox_close(got, moved(bbox)):
                            ck.fail(case, r, "expected the output's bounding box %s, got %s (a value wrapped, "
                                    "shifted or lost?)" % (moved(bbox), got))
                if info.code != 0:
                    ck.fail(case, r, "transform accepts a file that info rejects")
                if not extra and want.get("same_bytes"):
                    same_bytes(ck, case, r, os.path.join(d, name), os.path.join(d, "out.ply"), want["same_bytes"])
        shutil.rmtree(d, ignore_errors=True)


def same_bytes(ck, case, r, src, out, props):
    try:
        a, b = binary_columns(src)["vertex"], binary_columns(out)["vertex"]
    except Exception as e:  # noqa: BLE001 - any failure to parse is the finding
        ck.fail(case, r, "cannot read the binary output back: %s" % e)
        return
    for p in props:
        if a.get(p) != b.get(p):
            ck.fail(case, r, "property '%s' changed bytes: %s -> %s" % (
                p, [x.hex() for x in a.get(p, [])], [x.hex() for x in b.get(p, [])]))


# ---- scenarios: what the tool may touch ----

def binary_cloud(n, seed=0):
    """n vertices (x, y, z float, int tag), binary little endian."""
    import struct
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
            "property float z\nproperty int tag\nend_header\n" % n).encode()
    rec = struct.Struct("<fffi")
    return head + b"".join(rec.pack(float(i % 1000), float(seed), 1.0, i) for i in range(n))


def scenarios(ck):
    root = tempfile.mkdtemp(prefix="tframe_scenarios_")
    os.chmod(root, 0o755)
    good = binary_cloud(1000)
    bad = good[:-7]  # truncated
    try:
        # The expected output of the good input, written alone.
        ref_dir = os.path.join(root, "ref")
        os.mkdir(ref_dir)
        write(ref_dir, "in.ply", good)
        r = ck.run(["transform", "in.ply", "out.ply"] + MOVE + ["--quiet"], ref_dir)
        if r.code != 0:
            ck.fail("reference run", r, "the plain transform fails")
            return
        ref = read(ref_dir, "out.ply")
        n = [0]

        def case_dir(files):
            n[0] += 1
            d = os.path.join(root, "s%02d" % n[0])
            os.mkdir(d)
            os.chmod(d, 0o755)
            for name, data in files.items():
                write(d, name, data)
            return d

        def transform(d, inp, out, extra=(), **kw):
            return ck.run(["transform", inp, out] + MOVE + ["--quiet"] + list(extra), d, **kw)

        # An existing output: kept byte for byte on error, replaced on success keeping its mode.
        d = case_dir({"in.ply": good, "bad.ply": bad, "out.ply": b"precious old output"})
        os.chmod(os.path.join(d, "out.ply"), 0o640)
        before = snapshot(d)
        r = transform(d, "bad.ply", "out.ply")
        expect_error(ck, "existing OUT, malformed input", r, d, before, ["bad.ply"])
        r = transform(d, "in.ply", "out.ply")
        if ck.exit_ok("existing OUT (mode 0640), good input", r, (0,)):
            expect_replaced(ck, "existing OUT (mode 0640), good input", r, d, before, "out.ply", ref, mode=0o640)

        # OUT.tmp (and out.ply.tmp-like names) already there: never written, never removed.
        for kind in ("file", "symlink", "hardlink"):
            for inp in ("in.ply", "bad.ply"):
                d = case_dir({"in.ply": good, "bad.ply": bad, "other.txt": b"another file, not ours"})
                tmp = os.path.join(d, "out.ply.tmp")
                if kind == "file":
                    write(d, "out.ply.tmp", b"someone's file called out.ply.tmp")
                elif kind == "symlink":
                    os.symlink("other.txt", tmp)
                else:
                    os.link(os.path.join(d, "other.txt"), tmp)
                before = snapshot(d)
                r = transform(d, inp, "out.ply")
                case = "OUT.tmp exists as a %s (to other.txt), %s input" % (kind, "good" if inp == "in.ply" else
                                                                             "malformed")
                if inp == "bad.ply":
                    expect_error(ck, case, r, d, before, ["bad.ply"])
                elif ck.exit_ok(case, r, (0,)):
                    expect_replaced(ck, case, r, d, before, "out.ply", ref)

        # The input is the output: either an error with nothing changed, or the file replaced.
        d = case_dir({"in.ply": good})
        before = snapshot(d)
        r = transform(d, "in.ply", "in.ply")
        if ck.exit_ok("input and output the same path", r):
            if r.code == 1:
                expect_error(ck, "input and output the same path", r, d, before, ["in.ply"])
            else:
                expect_replaced(ck, "input and output the same path", r, d, before, "in.ply", ref)
        d = case_dir({"in.ply": good})
        os.link(os.path.join(d, "in.ply"), os.path.join(d, "alias.ply"))
        before = snapshot(d)
        r = transform(d, "in.ply", "alias.ply")
        if ck.exit_ok("output a hard link to the input", r) and r.code == 0:
            if read(d, "in.ply") != good:
                ck.fail("output a hard link to the input", r, "the input changed")
        elif r.code == 1:
            expect_error(ck, "output a hard link to the input", r, d, before, ["in.ply", "alias.ply"])
        # Item 3: the input named as the output's temporary.
        d = case_dir({"out.ply.tmp": good})
        before = snapshot(d)
        r = transform(d, "out.ply.tmp", "out.ply")
        if ck.exit_ok("input named OUT.tmp", r):
            if r.code == 1:
                expect_error(ck, "input named OUT.tmp", r, d, before, ["out.ply.tmp", "out.ply"])
            else:
                expect_replaced(ck, "input named OUT.tmp", r, d, before, "out.ply", ref)

        # The output cannot be written: read-only directory, a directory, a missing directory.
        d = case_dir({"in.ply": good})
        ro = os.path.join(d, "ro")
        os.mkdir(ro)
        write(ro, "out.ply", b"old")
        os.chmod(ro, 0o555)
        before = snapshot(d)
        user = (65534, 65534) if os.geteuid() == 0 else None  # root ignores the mode: run as nobody
        r = transform(d, "in.ply", "ro/out.ply", user=user)
        expect_error(ck, "output in a read-only directory", r, d, before, ["ro/out.ply"])
        r = transform(d, "in.ply", "ro/new.ply", user=user)
        expect_error(ck, "new output in a read-only directory", r, d, before, ["ro/new.ply"])
        os.chmod(ro, 0o755)
        d = case_dir({"in.ply": good})
        os.mkdir(os.path.join(d, "outdir"))
        write(os.path.join(d, "outdir"), "inside.txt", b"x")
        before = snapshot(d)
        r = transform(d, "in.ply", "outdir")
        expect_error(ck, "output path is a directory", r, d, before, ["outdir"])
        before = snapshot(d)
        r = transform(d, "in.ply", "missing/out.ply")
        expect_error(ck, "output in a directory that does not exist", r, d, before, ["missing/out.ply"])
        # The output a symlink, the input malformed: neither the link nor its target change.
        d = case_dir({"bad.ply": bad, "target.ply": b"the link's target"})
        os.symlink("target.ply", os.path.join(d, "out.ply"))
        before = snapshot(d)
        r = transform(d, "bad.ply", "out.ply")
        expect_error(ck, "OUT a symlink, malformed input", r, d, before, ["bad.ply"])

        # Inputs that are not regular files, or not there.
        d = case_dir({"out.ply": b"precious"})
        os.mkdir(os.path.join(d, "indir"))
        os.mkfifo(os.path.join(d, "fifo.ply"))
        before = snapshot(d)
        for inp, label in (("indir", "a directory"), ("fifo.ply", "a FIFO without a writer"),
                           ("/dev/null", "/dev/null"), ("nosuch.ply", "a file that does not exist")):
            for cmd in (["info", inp], ["transform", inp, "out.ply"] + MOVE + ["--quiet"]):
                r = ck.run(cmd, d, timeout=5)
                case = "input is %s (%s)" % (label, cmd[0])
                expect_error(ck, case, r, d, before, [inp])
                if r.code == 1 and label in ("a directory", "a FIFO without a writer") and b"empty file" in r.err:
                    ck.fail(case, r, "item 16: %s is not an empty file" % label)

        # Item 10: a finite result a float cannot hold (an error, or the output widens).
        d = case_dir({"in.ply": good, "out.ply": b"old"})
        before = snapshot(d)
        r = ck.run(["transform", "in.ply", "out.ply", "--pos", "1e39,0,0", "--quiet"], d)
        if ck.exit_ok("--pos 1e39 on float x", r):
            if r.code == 1:
                expect_error(ck, "--pos 1e39 on float x", r, d, before, ["in.ply", "out.ply"])
            else:
                back = ck.run(["info", "out.ply"], d)
                got = parse_bbox(back.out)
                if not bbox_close(got, [1e39, 1e39 + 999, 0, 0, 1, 1]):
                    ck.fail("--pos 1e39 on float x", r, "exit 0, but the output's bounding box is %s "
                            "(expected about x [1e39, 1e39], y [0, 0], z [1, 1]: float overflowed?)" % got)
    finally:
        for dirpath, dirnames, _ in os.walk(root):
            for name in dirnames:
                try:
                    os.chmod(os.path.join(dirpath, name), 0o755)
                except OSError:
                    pass
        shutil.rmtree(root, ignore_errors=True)


def write(d, name, data):
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def read(d, name):
    with open(os.path.join(d, name), "rb") as f:
        return f.read()


def expect_error(ck, case, r, d, before, names):
    if ck.exit_ok(case, r, (1,)):
        for p in message_problems(r.err, names):
            ck.fail(case, r, p)
    for p in diff(before, snapshot(d)):
        ck.fail(case, r, "the failed run changed the directory: " + p)


def expect_replaced(ck, case, r, d, before, out, ref, mode=None):
    after = snapshot(d)
    for p in diff(before, after, allowed=(out,)):
        ck.fail(case, r, "the run changed more than %s: %s" % (out, p))
    if out not in after:
        ck.fail(case, r, "exit 0 but no %s" % out)
        return
    if read(d, out) != ref:
        ck.fail(case, r, "%s is not the output the same run writes alone" % out)
    if mode is not None and stat.S_IMODE(os.stat(os.path.join(d, out)).st_mode) != mode:
        ck.fail(case, r, "%s lost its mode %o (now %o)" % (out, mode, stat.S_IMODE(os.stat(os.path.join(d, out)).st_mode)))


def main():
    argv = sys.argv[1:]
    as_limit = "--no-as-limit" not in argv
    timeout = 20.0
    if "--timeout" in argv:
        timeout = float(argv[argv.index("--timeout") + 1])
        del argv[argv.index("--timeout"):argv.index("--timeout") + 2]
    argv = [a for a in argv if a != "--no-as-limit"]
    if len(argv) < 2 or argv[1] not in ("corpus", "scenarios"):
        sys.exit(__doc__)
    ck = Checker(os.path.abspath(argv[0]), as_limit, timeout)
    start = time.monotonic()
    if argv[1] == "corpus":
        corpus(ck, [os.path.abspath(d) for d in argv[2:]])
    else:
        scenarios(ck)
    for f in ck.failures:
        print("FAIL " + f)
    print("%d runs in %.1f s (slowest %.2f s: %s), %d failure(s)" % (
        ck.runs, time.monotonic() - start, ck.slowest[0], ck.slowest[1], len(ck.failures)))
    sys.exit(1 if ck.failures else 0)


if __name__ == "__main__":
    main()
