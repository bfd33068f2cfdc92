#!/usr/bin/python3
"""The figures of a tframe performance study, drawn from the benchmark's JSON alone.

    python3 bench/plot.py bench/results/<date>-<cpu>.json [--out DIR]
    tframe-plot study.json --out figures/          (the installed copy)

Reads the JSON that `tframe-bench --benchmark_out=FILE` (bench/bench_main.cpp) writes and
draws, without running anything:

  throughput.png  items per second against N, log axes, one panel per operation: tframe
                  on the best path (1 thread, float), the same-binary probe with the
                  operation's access pattern as the reference line, and the N at which
                  the operation's arrays fill the measuring machine's L1d, L2 and L3
                  (cache sizes from the JSON context, bytes per item from the rows)
  isa.png         one panel per ISA path, every operation (1 thread, float)
  threads.png     1 against 2 threads, per operation (best path, float), with the probes
  precision.png   float against double, per operation (best path, 1 thread)
  peers.png       tframe against every peer in the paired rows (pair/*_vs_*, KDL): both
                  sides' rates and the paired ratio
  roofline.png    FLOP/byte against FLOP/s for every operation in L1 and beyond the
                  caches, under the measured FMA ceiling and the probes' bandwidths

The figures are byte-for-byte reproducible from the same JSON (fixed metadata, Agg).
The default DIR is docs/figures in a source tree (the script's ../docs), else ./figures.
Exit status 1 with a message naming the file on a file that is not such JSON.
"""
import argparse
import json
import math
import os
import re
import statistics
import sys

PNG_METADATA = {"Software": None}  # no software tag (Agg writes no date)
plt = None


def pyplot():
    """matplotlib.pyplot on the Agg backend, set up for reproducible output (imported
    only to draw: a malformed file is refused without it)."""
    global plt
    if plt is None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot

        plt = matplotlib.pyplot
        plt.rcParams.update({"svg.hashsalt": "tframe", "path.simplify": False, "figure.dpi": 100,
                             "font.size": 8, "axes.titlesize": 8, "legend.fontsize": 6})
    return plt

ROW = re.compile(r"^(?P<op>[a-z0-9_]+)/(?P<variant>[a-z0-9_]+)/(?P<type>float|double)/N:(?P<n>\d+)$")
PAIR = re.compile(r"^pair/(?P<family>.+)/(?P<size>[NM]):(?P<n>\d+)$")
CACHES = [("cache_L1d", "L1d"), ("cache_L2", "L2"), ("cache_L3", "L3")]
ISA_ORDER = ["scalar", "sse2", "avx2", "avx512"]


class StudyError(Exception):
    """A file that cannot be read as a benchmark study."""


def clean_name(name):
    """A row's name without Google Benchmark's option suffixes (min_time, real_time)."""
    return re.sub(r"(/min_time:[0-9.]+|/real_time|/iterations:\d+|/repeats:\d+)+$", "", name)


def load(path):
    """{context, rows}: rows maps a clean name to its numbers (the median over
    repetitions: Google Benchmark's median aggregate if present, else computed)."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except OSError as e:
        raise StudyError(f"{path}: cannot read: {e.strerror}")
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise StudyError(f"{path}: not valid JSON: {e}")
    if not isinstance(data, dict) or not isinstance(data.get("benchmarks"), list):
        raise StudyError(f"{path}: not a Google Benchmark JSON file (no \"benchmarks\" list; "
                         "write one with --benchmark_out=FILE --benchmark_out_format=json)")
    context = data.get("context")
    if not isinstance(context, dict):
        raise StudyError(f"{path}: no \"context\" object")
    aggregated = any(b.get("aggregate_name") == "median" for b in data["benchmarks"] if isinstance(b, dict))
    groups = {}
    for i, b in enumerate(data["benchmarks"]):
        if not isinstance(b, dict) or not isinstance(b.get("name"), str):
            raise StudyError(f"{path}: benchmark entry {i} has no name")
        if b.get("error_occurred"):
            continue
        if aggregated:
            if b.get("aggregate_name") != "median":
                continue
            name = b.get("run_name", b["name"][: -len("_median")])
        else:
            if b.get("run_type", "iteration") != "iteration":
                continue
            name = b["name"]
        groups.setdefault(clean_name(name), []).append(b)
    rows = {}
    for name, runs in groups.items():
        keys = {k for r in runs for k, v in r.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
        rows[name] = {k: statistics.median(r[k] for r in runs if k in r) for k in sorted(keys)}
        if "label" in runs[0]:
            rows[name]["label"] = runs[0]["label"]
    if not rows:
        raise StudyError(f"{path}: no benchmark rows without errors")
    return {"context": context, "rows": rows}


class Study:
    """The rows of one run, indexed for the figures."""

    def __init__(self, data):
        self.context = data["context"]
        self.rows = data["rows"]
        self.ops = {}  # op -> {(variant, type): {n: row}}
        for name, r in self.rows.items():
            m = ROW.match(name)
            if m:
                series = self.ops.setdefault(m["op"], {}).setdefault((m["variant"], m["type"]), {})
                series[int(m["n"])] = r
        present = {v.split("_")[1] for s in self.ops.values() for v, _ in s if v.startswith("tframe_")}
        self.isas = [i for i in ISA_ORDER if i in present] + sorted(present - set(ISA_ORDER))
        best = self.context.get("best_isa")
        self.best = best if best in present else (self.isas[-1] if self.isas else None)
        self.caches = []
        for key, label in CACHES:
            try:
                self.caches.append((label, float(self.context[key])))
            except (KeyError, TypeError, ValueError):
                pass
        if not self.caches:  # Google Benchmark's own list, when it filled it
            for c in self.context.get("caches") or []:
                if isinstance(c, dict) and c.get("type") != "Instruction" and "size" in c:
                    self.caches.append((f"L{c.get('level')}" + ("d" if c.get("type") == "Data" else ""), float(c["size"])))

    def series(self, op, variant, type_="float"):
        """[(n, row)] sorted by n, or []."""
        s = self.ops.get(op, {}).get((variant, type_), {})
        return sorted(s.items())

    def probe(self, op, threads, type_="float"):
        for (variant, t), s in sorted(self.ops.get(op, {}).items()):
            if t == type_ and variant.startswith("probe_") and variant.endswith(f"_t{threads}"):
                return variant, sorted(s.items())
        return None, []

    def tframe_ops(self):
        return [op for op, s in self.ops.items() if any(v.startswith("tframe_") for v, _ in s)]

    def fma_flops(self):
        """FLOP/s of the FMA ceiling (2 per FMA), or None."""
        r = self.rows.get("fma_peak/avx512_float")
        return 2 * r["fma_per_s"] if r and "fma_per_s" in r else None


def rate(series, key="items_per_second"):
    return [n for n, r in series if key in r], [r[key] for n, r in series if key in r]


def grid(count, width=3.2, height=2.4, cols=4):
    pyplot()
    cols = max(1, min(cols, count))
    rows = max(1, math.ceil(count / cols))
    # Fixed margins (an automatic layout costs most of the drawing time)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows + 0.4), squeeze=False)
    top = 1 - 0.45 / (height * rows + 0.4)
    fig.subplots_adjust(left=0.7 / (width * cols), right=1 - 0.1 / (width * cols), bottom=0.45 / (height * rows + 0.4),
                        top=top, wspace=0.32, hspace=0.45 + 0.15 * rows / max(rows, 1))
    flat = [a for row in axes for a in row]
    for a in flat[count:]:
        a.set_visible(False)
    return fig, flat[:count]


def si(value, _pos=None):
    """5e9 -> '5G', 2e8 -> '200M'."""
    for scale, suffix in ((1e12, "T"), (1e9, "G"), (1e6, "M"), (1e3, "k")):
        if value >= scale:
            return f"{value / scale:g}{suffix}"
    return f"{value:g}"


def log_axes(ax, title, ylabel="items/s"):
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_title(title)
    ax.set_xlabel("N")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="major", linewidth=0.3)
    # Labelled ticks at 1, 2, 5 × 10^k and no minor ticks (cheap to draw, readable
    # within a decade).
    ticker = __import__("matplotlib.ticker", fromlist=["LogLocator"])
    ax.yaxis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_major_formatter(ticker.FuncFormatter(si))
    ax.minorticks_off()


def mark_caches(ax, study, bytes_per_item, ns):
    """Vertical lines where N items of bytes_per_item fill each cache; returns the
    labels drawn (the caches whose N falls inside the plotted range)."""
    drawn = []
    if not bytes_per_item or not ns:
        return drawn
    lo, hi = min(ns) / 2, max(ns) * 2
    for label, size in study.caches:
        n = size / bytes_per_item
        if lo <= n <= hi:
            ax.axvline(n, color="0.5", linewidth=0.6, linestyle=":", label=f"{label} full")
            ax.annotate(label, (n, 1), xycoords=("data", "axes fraction"), xytext=(2, -8),
                        textcoords="offset points", fontsize=6, color="0.4")
            drawn.append(label)
    return drawn


def first_bytes_per_item(series):
    for _, r in series:
        if r.get("bytes_per_item"):
            return r["bytes_per_item"]
    return None


def fig_throughput(study):
    ops = study.tframe_ops()
    fig, axes = grid(len(ops))
    marks = {}
    for ax, op in zip(axes, ops):
        s = study.series(op, f"tframe_{study.best}_t1")
        probe_name, p = study.probe(op, 1)
        x, y = rate(s)
        ax.plot(x, y, marker="o", markersize=3, label=f"tframe {study.best}, 1 thread")
        if p:
            px, py = rate(p)
            ax.plot(px, py, color="0.3", linestyle="--", linewidth=0.8, label=f"{probe_name} (same binary)")
        marks[op] = mark_caches(ax, study, first_bytes_per_item(s), x)
        log_axes(ax, f"{op} (float)")
        ax.legend(loc="lower left")
    fig.suptitle("Throughput against N, with the same-binary probe and the caches of the measuring machine")
    return fig, marks


def op_style(study, op):
    """The same colour (and line style beyond ten) for an operation in every panel."""
    i = study.tframe_ops().index(op)
    return {"color": f"C{i % 10}", "linestyle": "-" if i < 10 else "--"}


def fig_isa(study):
    fig, axes = grid(len(study.isas), cols=2, width=4.8, height=3.0)
    lo = min((y for isa in study.isas for op in study.tframe_ops() for y in rate(study.series(op, f"tframe_{isa}_t1"))[1]),
             default=1)
    hi = max((y for isa in study.isas for op in study.tframe_ops() for y in rate(study.series(op, f"tframe_{isa}_t1"))[1]),
             default=10)
    handles = {}
    for ax, isa in zip(axes, study.isas):
        for op in study.tframe_ops():
            x, y = rate(study.series(op, f"tframe_{isa}_t1"))
            if x:
                (handles[op],) = ax.plot(x, y, marker="o", markersize=2, linewidth=0.8, **op_style(study, op))
        log_axes(ax, f"ISA path {isa}, 1 thread, float")
        ax.set_ylim(lo / 1.3, hi * 1.3)
    ops = [op for op in study.tframe_ops() if op in handles]
    fig.legend([handles[op] for op in ops], ops, loc="lower center", ncol=4, fontsize=6, frameon=False)
    fig.subplots_adjust(bottom=0.2)
    fig.suptitle("One panel per ISA path (the same portable binary, the path forced), one y scale")
    return fig


def fig_threads(study):
    ops = study.tframe_ops()
    fig, axes = grid(len(ops))
    for ax, op in zip(axes, ops):
        for threads, style in ((1, "-"), (2, "--")):
            x, y = rate(study.series(op, f"tframe_{study.best}_t{threads}"))
            if x:
                ax.plot(x, y, linestyle=style, marker="o", markersize=3, color="C0", label=f"tframe, {threads} thread(s)")
            name, p = study.probe(op, threads)
            if p:
                px, py = rate(p)
                ax.plot(px, py, linestyle=style, color="0.5", linewidth=0.8, label=f"probe, {threads} thread(s)")
        log_axes(ax, f"{op} (float, {study.best})")
        ax.legend(loc="lower left")
    fig.suptitle("1 against 2 threads")
    return fig


def fig_precision(study):
    ops = study.tframe_ops()
    fig, axes = grid(len(ops))
    for ax, op in zip(axes, ops):
        for type_, color in (("float", "C0"), ("double", "C3")):
            x, y = rate(study.series(op, f"tframe_{study.best}_t1", type_))
            if x:
                ax.plot(x, y, marker="o", markersize=3, color=color, label=type_)
        log_axes(ax, f"{op} ({study.best}, 1 thread)")
        ax.legend(loc="lower left")
    fig.suptitle("float against double")
    return fig


def peer_families(study):
    """{family: [(n, row)]} of the paired rows that put tframe beside a peer."""
    fams = {}
    for name, r in study.rows.items():
        m = PAIR.match(name)
        if not m or "base_ns" not in r or "subject_ns" not in r:
            continue
        if "_vs_" not in m["family"] and "_of_kdl" not in m["family"]:
            continue
        fams.setdefault((m["family"], m["size"]), []).append((int(m["n"]), r))
    return {k: sorted(v, key=lambda t: t[0]) for k, v in sorted(fams.items())}


def fig_peers(study):
    fams = peer_families(study)
    fig, axes = grid(max(1, len(fams)), width=3.6)
    if not fams:
        axes[0].text(0.5, 0.5, "no paired peer rows in this file", ha="center", va="center")
        axes[0].set_axis_off()
    for ax, ((family, size), s) in zip(axes, fams.items()):
        ns = [n for n, _ in s]
        ax.plot(ns, [n / (r["subject_ns"] * 1e-9) for n, r in s], marker="o", markersize=3, label="tframe")
        ax.plot(ns, [n / (r["base_ns"] * 1e-9) for n, r in s], marker="s", markersize=3, color="C1", label="peer")
        for n, r in s:
            if "ratio" in r:
                ax.annotate(f"{r['ratio']:.1f}x", (n, n / (r["subject_ns"] * 1e-9)), xytext=(0, 4),
                            textcoords="offset points", fontsize=6, ha="center")
        log_axes(ax, family, "items/s")
        ax.set_xlabel(size)
        ax.legend(loc="lower left")
    fig.suptitle("tframe against each peer, paired (same binary, same data; labels: t(peer) / t(tframe))")
    return fig


def fig_roofline(study):
    fig, ax = pyplot().subplots(figsize=(7.5, 5.0))
    fig.subplots_adjust(left=0.1, right=0.97, bottom=0.1, top=0.93)
    peak = study.fma_flops()
    xs = []
    points = []
    for op in study.tframe_ops():
        s = dict(study.series(op, f"tframe_{study.best}_t1"))
        if not s:
            continue
        for n, marker, where in ((min(s), "o", "smallest N"), (max(s), "s", "largest N")):
            r = s[n]
            f, b = r.get("flop_per_item"), r.get("bytes_per_item")
            if not f or not b or "items_per_second" not in r:
                continue
            points.append((op, n, marker, where, f / b, f * r["items_per_second"]))
            xs.append(f / b)
    if not xs:
        xs = [0.1, 10]
    lo, hi = min(xs) / 4, max(xs) * 4
    grid_x = [lo * (hi / lo) ** (k / 100) for k in range(101)]
    # Bandwidth roofs: the 3-array copy probe at its smallest and largest N.
    copy = study.series("transform", "probe_copy3_t1")
    for n, r in ([copy[0], copy[-1]] if len(copy) > 1 else copy):
        bw = r.get("bytes_per_second")
        if bw:
            roof = [min(bw * x, peak) if peak else bw * x for x in grid_x]
            ax.plot(grid_x, roof, color="0.3", linewidth=0.8, linestyle="--" if n == copy[-1][0] else "-")
            ax.annotate(f"copy probe N={n:g}: {bw / 1e9:.0f} GB/s", (grid_x[0], bw * grid_x[0]), xytext=(2, 3),
                        textcoords="offset points", fontsize=6, rotation=0)
    if peak:
        ax.axhline(peak, color="k", linewidth=1.0)
        ax.annotate(f"FMA ceiling (float, avx512): {peak / 1e9:.0f} GFLOP/s", (hi, peak), xytext=(-4, 3),
                    textcoords="offset points", fontsize=7, ha="right")
        ax.axhline(peak / 2, color="k", linewidth=0.6, linestyle=":")
        ax.annotate("double: half", (hi, peak / 2), xytext=(-4, 3), textcoords="offset points", fontsize=6, ha="right")
    ops = sorted({p[0] for p in points}, key=[p[0] for p in points].index)
    for op, n, marker, where, x, y in points:
        color = f"C{ops.index(op) % 10}"
        ax.scatter([x], [y], marker=marker, color=color, s=18, facecolors=color if marker == "o" else "none",
                   label=f"{op}" if marker == "o" else None)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("arithmetic intensity (FLOP per byte moved)")
    ax.set_ylabel("FLOP/s")
    ax.grid(True, which="major", linewidth=0.3)
    ax.set_title(f"Roofline, float, {study.best}, 1 thread (filled: smallest N, in cache; hollow: largest N)")
    if points:
        ax.legend(loc="lower right", fontsize=6)
    return fig


def roofline_table(study):
    """Markdown: each operation's place under the roofline (float, best path, 1 thread),
    at the smallest and the largest N: its FLOPs and bytes per item, FLOP/s, the fraction
    of the FMA ceiling, and of the roof at that N (min of the ceiling and the copy
    probe's bandwidth × FLOP/byte at the same N)."""
    peak = study.fma_flops()
    copy = dict(study.series("transform", "probe_copy3_t1"))
    lines = ["| operation | N | FLOP/item | B/item | FLOP/B | GFLOP/s | of FMA ceiling | of roof |",
             "|---|---|---|---|---|---|---|---|"]
    for op in study.tframe_ops():
        s = dict(study.series(op, f"tframe_{study.best}_t1"))
        for n in sorted({min(s), max(s)}) if s else []:
            r = s[n]
            f, b = r.get("flop_per_item"), r.get("bytes_per_item")
            if not f or not b or "items_per_second" not in r:
                continue
            flops = f * r["items_per_second"]
            bw = copy.get(n, {}).get("bytes_per_second")
            roof = min(peak, bw * f / b) if peak and bw else None
            lines.append(f"| {op} | {n:.0e} | {f:g} | {b:g} | {f / b:.2f} | {flops / 1e9:.1f} | "
                         + (f"{100 * flops / peak:.0f} %" if peak else "–") + " | "
                         + (f"{100 * flops / roof:.0f} %" if roof else "–") + " |")
    return "\n".join(lines)


def save(fig, out, name):
    path = os.path.normpath(os.path.join(out, name))
    fig.savefig(path, format="png", metadata=PNG_METADATA)
    plt.close(fig)
    return path


def draw(study, out):
    """Writes every figure into out; returns [(path, note)]."""
    os.makedirs(out, exist_ok=True)
    written = []
    fig, marks = fig_throughput(study)
    caches = sorted({m for ms in marks.values() for m in ms})
    written.append((save(fig, out, "throughput.png"), "caches marked: " + (", ".join(caches) if caches else "none")))
    written.append((save(fig_isa(study), out, "isa.png"), "paths: " + ", ".join(study.isas)))
    written.append((save(fig_threads(study), out, "threads.png"), ""))
    written.append((save(fig_precision(study), out, "precision.png"), ""))
    written.append((save(fig_peers(study), out, "peers.png"), f"{len(peer_families(study))} peer rows"))
    written.append((save(fig_roofline(study), out, "roofline.png"), ""))
    return written


def default_out():
    here = os.path.dirname(os.path.abspath(__file__))
    docs = os.path.join(here, os.pardir, "docs")
    return os.path.join(docs, "figures") if os.path.isdir(docs) else "figures"


def main(argv=None):
    ap = argparse.ArgumentParser(prog=os.path.basename(sys.argv[0]) if argv is None else "plot.py",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("json", help="the benchmark's JSON output (--benchmark_out=FILE)")
    ap.add_argument("--out", default=None, help="directory of the figures (default: %(default)s -> docs/figures "
                    "in a source tree, else ./figures)")
    ap.add_argument("--roofline-table", action="store_true",
                    help="print the roofline as a Markdown table instead of drawing")
    args = ap.parse_args(argv)
    try:
        study = Study(load(args.json))
    except StudyError as e:
        print(f"{ap.prog}: {e}", file=sys.stderr)
        return 1
    if not study.tframe_ops():
        print(f"{ap.prog}: {args.json}: no tframe rows (<operation>/tframe_<isa>_t<k>/<type>/N:<n>) to draw",
              file=sys.stderr)
        return 1
    if args.roofline_table:
        print(roofline_table(study))
        return 0
    if not study.caches:
        print(f"{ap.prog}: {args.json}: no cache sizes in the context: the caches are not marked", file=sys.stderr)
    for path, note in draw(study, args.out or default_out()):
        print(f"{path}" + (f"  ({note})" if note else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
