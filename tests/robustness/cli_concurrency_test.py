#!/usr/bin/python3
"""Several tframe runs on one output, and signals mid-write.

    cli_concurrency_test.py TFRAME [--no-as-limit]

concurrent: 4 runs write one out.ply at the same time from 4 inputs of different
sizes (2e5 vertices and more, binary); every run exits 0 and the survivor is exactly
one run's output as it writes it alone; no temporary is left. Three rounds, the
first without an old out.ply, the others over one.
signals: SIGINT and SIGTERM to a run writing a large file (5e6 vertices, binary and
ascii output), sent as soon as a new file appears in the output's directory (or after
0.2 s); the run ends with the signal's status (killed by it, or exit 128 + signal),
no temporary is left and the old out.ply is intact byte for byte.

Prints every failure and exits 1 if there was one.
"""
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sandbox import diff, limits, run, snapshot  # noqa: E402

MOVE = ["--pos", "1,2,3", "--quat-wxyz", "0.5,0.5,0.5,0.5", "--quiet"]


def cloud(n, seed):
    """n vertices (x, y, z float), binary little endian; y = seed tells the files apart."""
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
            "property float z\nend_header\n" % n).encode()
    block = b"".join(struct.pack("<fff", float(i), float(seed), 1.0) for i in range(1000))
    return head + block * (n // 1000) + block[:12 * (n % 1000)]


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def concurrent(tool, as_limit, root, failures):
    sizes = [200_000, 230_000, 260_000, 290_000]
    d = os.path.join(root, "concurrent")
    os.mkdir(d)
    for k, n in enumerate(sizes):
        write(os.path.join(d, "in%d.ply" % k), cloud(n, k))
    refs = []
    for k in range(len(sizes)):
        r = run([tool, "transform", "in%d.ply" % k, "ref%d.ply" % k] + MOVE, d, as_limit=as_limit)
        if r.code != 0:
            failures.append("concurrent: the run alone fails: %s: %s %s" % (r.command(), r.describe(), r.err[:300]))
            return
        refs.append(read(os.path.join(d, "ref%d.ply" % k)))
        os.remove(os.path.join(d, "ref%d.ply" % k))
    for round_ in range(3):
        out = os.path.join(d, "out.ply")
        if round_ > 0 and not os.path.exists(out):
            write(out, b"old output")
        before = snapshot(d)
        procs = [subprocess.Popen([tool, "transform", "in%d.ply" % k, "out.ply"] + MOVE, cwd=d,
                                  stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  preexec_fn=limits(as_limit)) for k in range(len(sizes))]
        results = []
        for p in procs:
            try:
                _, err = p.communicate(timeout=60)
            except subprocess.TimeoutExpired:
                p.kill()
                _, err = p.communicate()
            results.append((p.returncode, err.decode("utf-8", "replace").strip()))
        where = "concurrent round %d (4 runs of 'tframe transform inK.ply out.ply %s')" % (round_ + 1, " ".join(MOVE))
        for k, (code, err) in enumerate(results):
            if code != 0:
                failures.append("%s: run %d: expected exit 0, observed %s%s" % (
                    where, k, "signal %d" % -code if code < 0 else "exit %d" % code, (", stderr: " + err[:300])))
        for p in diff(before, snapshot(d), allowed=("out.ply",)):
            failures.append("%s: %s" % (where, p))
        if not os.path.exists(out):
            failures.append("%s: no out.ply survives" % where)
            continue
        got = read(out)
        if got not in refs:
            failures.append("%s: out.ply (%d bytes) is none of the 4 outputs written alone (%s bytes): runs mixed" % (
                where, len(got), ", ".join(str(len(x)) for x in refs)))


def signals(tool, as_limit, root, failures):
    d = os.path.join(root, "signals")
    os.mkdir(d)
    write(os.path.join(d, "big.ply"), cloud(5_000_000, 7))
    for sig in (signal.SIGINT, signal.SIGTERM):
        for extra in ([], ["--ascii"]):
            where = "%s mid-write (tframe transform big.ply out.ply %s)" % (sig.name, " ".join(MOVE + extra))
            write(os.path.join(d, "out.ply"), b"the old output, precious")
            before = snapshot(d)
            p = subprocess.Popen([tool, "transform", "big.ply", "out.ply"] + MOVE + extra, cwd=d,
                                 stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                 preexec_fn=limits(as_limit), start_new_session=True)
            start = time.monotonic()
            seen_tmp = False
            while time.monotonic() - start < 0.2 and p.poll() is None:
                if set(os.listdir(d)) - set(before):
                    # Sent at once: a binary output of this size is written in about 30 ms
                    # on an idle machine (measured 2026-12-23), so waiting "to let it write
                    # a little" raced the rename.
                    seen_tmp = True
                    break
                time.sleep(0.002)
            if p.poll() is not None:
                failures.append("%s: the run ended (%s) before the signal could be sent: the input is too small "
                                "for this machine" % (where, p.returncode))
                continue
            p.send_signal(sig)
            try:
                _, err = p.communicate(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                _, err = p.communicate()
                failures.append("%s: the run did not end within 20 s of the signal" % where)
            code = p.returncode
            if code not in (-sig, 128 + sig):
                failures.append("%s: expected the signal's status (killed by %s, or exit %d), observed %s%s" % (
                    where, sig.name, 128 + sig, "signal %d" % -code if code < 0 else "exit %d" % code,
                    ", stderr: " + err.decode("utf-8", "replace").strip()[:200] if err else ""))
            for problem in diff(before, snapshot(d)):
                failures.append("%s: %s%s" % (where, problem, "" if seen_tmp else " (sent after 0.2 s)"))
            for name in set(os.listdir(d)) - set(before):
                os.remove(os.path.join(d, name))


def main():
    argv = sys.argv[1:]
    as_limit = "--no-as-limit" not in argv
    argv = [a for a in argv if a != "--no-as-limit"]
    if len(argv) != 1:
        sys.exit(__doc__)
    tool = os.path.abspath(argv[0])
    root = tempfile.mkdtemp(prefix="tframe_concurrency_")
    failures = []
    start = time.monotonic()
    try:
        concurrent(tool, as_limit, root, failures)
        signals(tool, as_limit, root, failures)
    finally:
        shutil.rmtree(root, ignore_errors=True)
    for f in failures:
        print("FAIL " + f)
    print("%.1f s, %d failure(s)" % (time.monotonic() - start, len(failures)))
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
