#!/usr/bin/python3
"""fk, trajectory and deskew under limits, on hostile inputs.

    commands_sandbox_test.py TFRAME [--no-as-limit] [--timeout SECONDS]

Every case runs in a fresh scratch directory under a 1 GiB address-space limit and a
timeout, writing its output to out.csv / out.ply next to a file 'precious' that must
survive. Always: exit 0 or 1 (no signal, no hang, not the usage code 2). Exit 1: stderr
is one line 'tframe: FILE: ...' naming the input at fault, and the directory is exactly
as before (no output, no temporary). Exit 0: the output exists and nothing else changed.
Some cases must fail (their reason in `want`); the rest may do either.

Prints every failure and exits 1 if there was one.
"""
import os
import re
import shutil
import struct
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sandbox import diff, message_problems, run, snapshot  # noqa

UR5 = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "robots", "ur5.urdf")
JOINTS = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
GOOD_TUM = "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0.7071067811865476 0.7071067811865476\n2 2 1 0 0 0 1 0\n"
GOOD_TIMES = "t\n0.5\n1.5\n"
GOOD_JOINTS = ",".join(JOINTS) + "\n" + ",".join(["0.1"] * 6) + "\n"


def ply(times, kind="double"):
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
            "property float z\nproperty %s t\nend_header\n" % (len(times), kind)).encode()
    fmt = "<fff" + ("d" if kind == "double" else "f")
    return head + b"".join(struct.pack(fmt, 1.0, 2.0, 3.0, t) for t in times)


def cases():
    """(name, the command's arguments, {file: bytes or text}, the file to blame, must_fail)."""
    tum_bad = {
        "empty": "", "garbage": b"\x00\xff\xfe" * 1000, "nan": "0 0 0 0 0 0 0 1\n1 nan 0 0 0 0 0 1\n",
        "inf": "0 0 0 0 0 0 0 1\n1 0 inf 0 0 0 0 1\n", "overflow": "0 0 0 0 0 0 0 1\n1 1e999 0 0 0 0 0 1\n",
        "decreasing": "1 0 0 0 0 0 0 1\n0 0 0 0 0 0 0 1\n", "one_pose": "0 0 0 0 0 0 0 1\n",
        "short": "0 0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n", "long": "0 0 0 0 0 0 0 1 9\n1 0 0 0 0 0 0 1\n",
        "zero_quat": "0 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 0\n", "rates_overflow": "0 0 0 0 0 0 0 1\n1e-300 1e300 0 0 0 0 0 1\n",
        "huge_line": "0 0 0 0 0 0 0 1\n1 " + "9" * (32 << 20) + " 0 0 0 0 0 1\n",
        "huge_range": "-1e308 0 0 0 0 0 0 1\n1e308 0 0 0 0 0 0 1\n",
    }
    for n, text in tum_bad.items():
        yield ("trajectory/tum_" + n, ["trajectory", "poses.tum", "--at", "times.csv", "--out", "out.csv"],
               {"poses.tum": text, "times.csv": GOOD_TIMES}, "poses.tum", True)
        yield ("deskew/tum_" + n, ["deskew", "scan.ply", "out.ply", "--trajectory", "poses.tum", "--quiet"],
               {"poses.tum": text, "scan.ply": ply([0.5, 1.5])}, "poses.tum", True)
    times_bad = {
        "empty": "", "no_header": "0.5\n", "garbage": b"t\n\x00\xff" * 100, "nan": "t\nnan\n", "inf": "t\n-inf\n",
        "late": "t\n0.5\n2.5\n", "early": "t\n-1e-300\n", "plus_minus": "t\n+-0.5\n",
        "huge_line": "t\n" + "1" * (32 << 20) + "\n",
    }
    for n, text in times_bad.items():
        yield ("trajectory/times_" + n, ["trajectory", "poses.tum", "--at", "times.csv", "--out", "out.csv"],
               {"poses.tum": GOOD_TUM, "times.csv": text}, "times.csv", True)
    yield ("trajectory/many_times", ["trajectory", "poses.tum", "--at", "times.csv", "--out", "out.csv", "--float"],
           {"poses.tum": GOOD_TUM, "times.csv": "t\n" + "1.25\n" * 300000}, "times.csv", False)
    many = "".join("%.17g %d 0 0 0 0 0 1\n" % (i * 1e-6, i % 7) for i in range(200000)) + "1000 0 0 0 0 0 0 1\n"
    yield ("trajectory/dense_and_a_gap", ["trajectory", "poses.tum", "--at", "times.csv", "--out", "out.csv"],
           {"poses.tum": many, "times.csv": "t\n" + "".join("%.17g\n" % (i * 9.99e-7) for i in range(100000))},
           "times.csv", False)
    scans_bad = {
        "nan_time": ply([0.5, float("nan")]), "late_time": ply([0.5, 3.0]), "inf_time": ply([float("inf")]),
        "truncated": ply([0.5, 1.5])[:-7], "float_time": ply([0.5, 1.5], "float")[:-1],
    }
    for n, data in scans_bad.items():
        yield ("deskew/scan_" + n, ["deskew", "scan.ply", "out.ply", "--trajectory", "poses.tum", "--quiet"],
               {"poses.tum": GOOD_TUM, "scan.ply": data}, "scan.ply", True)
    yield ("deskew/empty_scan", ["deskew", "scan.ply", "out.ply", "--trajectory", "poses.tum", "--quiet"],
           {"poses.tum": GOOD_TUM, "scan.ply": ply([])}, "scan.ply", False)
    yield ("deskew/ns_units", ["deskew", "scan.ply", "out.ply", "--trajectory", "poses.tum", "--time-unit", "ns",
                               "--time-offset", "1e308", "--quiet"],
           {"poses.tum": GOOD_TUM, "scan.ply": ply([1e308, 1.0])}, "scan.ply", True)
    joints_bad = {
        "empty": "", "header_only": ",".join(JOINTS) + "\n", "garbage": b"\x00\xff" * 1000,
        "missing": "shoulder_pan_joint\n0\n", "unknown": ",".join(JOINTS) + ",knee\n" + "0," * 6 + "0\n",
        "nan": ",".join(JOINTS) + "\n" + "nan," * 5 + "0\n", "quoted": ",".join(JOINTS) + "\n" + '"0",' * 5 + "0\n",
        "huge_line": ",".join(JOINTS) + "\n" + "1" * (32 << 20) + ",0,0,0,0,0\n",
        "overflow": ",".join(JOINTS + [j + ".vel" for j in JOINTS]) + "\n" + "0," * 6 + "1e200," * 5 + "1e200\n",
        "ragged": ",".join(JOINTS) + "\n" + "0,0\n",
    }
    for n, text in joints_bad.items():
        must = n != "header_only"
        yield ("fk/joints_" + n, ["fk", "ur5.urdf", "--joints", "joints.csv", "--frame", "tool0", "--out", "out.csv"],
               {"ur5.urdf": open(UR5, "rb").read(), "joints.csv": text}, "joints.csv", must)
    urdf_bad = {
        "empty": "", "not_xml": "robot", "garbage": b"\x00\xff" * 100,
        "deep_xml": "<robot name='r'>" + "<a>" * 100000 + "</a>" * 100000 + "</robot>",
        "cycle": "<robot name='r'><link name='a'/><link name='b'/>"
                 "<joint name='j1' type='fixed'><parent link='a'/><child link='b'/></joint>"
                 "<joint name='j2' type='fixed'><parent link='b'/><child link='a'/></joint></robot>",
        "zero_axis": "<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='continuous'>"
                     "<parent link='a'/><child link='b'/><axis xyz='0 0 0'/></joint></robot>",
        # As long as the URDF bound of 16384 '<' bytes allows (7 a joint and its link here).
        "long_chain": "<robot name='r'>" + "".join("<link name='l%d'/>" % i for i in range(2001)) + "".join(
            "<joint name='j%d' type='%s'><parent link='l%d'/><child link='l%d'/><axis xyz='0 0 1'/>"
            "<origin xyz='0 0 0.001'/></joint>" % (i, "continuous" if i == 0 else "fixed", i, i + 1)
            for i in range(2000)) + "</robot>",
        # Issue 23: a quoted '>' in a declaration, 16383 open levels, 2·10⁵ joints after a
        # form feed, a refused chain at the bound.
        "declaration_gt": "<?xml version=\">\" <!-- ?><robot name=\"r\">" + "<a>" * 100000,
        "deep_at_bound": "<robot name='r'><link name='a'/>" + "<a>" * 16382,
        "joints_form_feed": "<robot name='r'><link name='l0'/>" + "".join(
            "<joint\fname='%d' type='fixed'><parent link='l0'/><child link='%d'/></joint>" % (i, i + 1)
            for i in range(200000)) + "</robot>",
        "two_roots_at_bound": "<robot name='r'><link name='l0'/><link name='other'/>" + "".join(
            "<link name='l%d'/><joint name='j%d' type='fixed'><parent link='l%d'/><child link='l%d'/></joint>"
            % (i + 1, i, i, i + 1) for i in range(3276)) + "</robot>",
    }
    for n, text in urdf_bad.items():
        must = n != "long_chain"
        frame = "l2000" if n == "long_chain" else "b"
        joints = ("j0\n0\n" if n == "long_chain" else "j\n0\n")
        yield ("fk/urdf_" + n, ["fk", "robot.urdf", "--joints", "joints.csv", "--frame", frame, "--out", "out.csv"],
               {"robot.urdf": text, "joints.csv": joints}, "robot.urdf", must)


def main(argv):
    tool = argv[1]
    as_limit = "--no-as-limit" not in argv
    timeout = float(argv[argv.index("--timeout") + 1]) if "--timeout" in argv else 30.0
    failures, runs = [], 0
    root = tempfile.mkdtemp(prefix="tframe_commands_")
    try:
        for name, args, files, blame, must_fail in cases():
            d = tempfile.mkdtemp(dir=root)
            for f, content in files.items():
                with open(os.path.join(d, f), "wb") as out:
                    out.write(content.encode() if isinstance(content, str) else content)
            with open(os.path.join(d, "precious"), "w") as out:
                out.write("keep me\n")
            before = snapshot(d)
            r = run([tool] + args, d, timeout=timeout, as_limit=as_limit)
            runs += 1
            err = r.err.decode("utf-8", "replace").strip()[:300]
            what = "%s: tframe %s -> %s%s" % (name, " ".join(args), r.describe(), (", stderr: " + err) if err else "")
            if r.timed_out or r.code < 0 or r.code not in (0, 1):
                failures.append(what + ": expected exit 0 or 1")
            elif r.code == 1:
                # 'tframe: FILE:LINE: ...' names the place as well as 'tframe: FILE: ...'
                err_at = re.sub(rb"^(tframe: [^:\n]+):[0-9]+:", rb"\1:", r.err)
                failures += ["%s: %s" % (what, p) for p in message_problems(err_at, [blame])]
                failures += ["%s: %s" % (what, p) for p in diff(before, snapshot(d))]
            else:
                if must_fail:
                    failures.append(what + ": expected an error")
                output = "out.ply" if args[0] == "deskew" else "out.csv"
                failures += ["%s: %s" % (what, p) for p in diff(before, snapshot(d), allowed=(output,))]
                if not os.path.exists(os.path.join(d, output)):
                    failures.append(what + ": no output")
            shutil.rmtree(d, ignore_errors=True)
    finally:
        shutil.rmtree(root, ignore_errors=True)
    for f in failures:
        print("FAIL", f)
    print("%d runs, %d failures" % (runs, len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
