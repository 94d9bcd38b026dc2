#!/usr/bin/python3
"""The speed targets of issue #16, measured in one run and printed as one table.

  1. The dense floor of one sample (build/bench/floor_bench: one RK4 plant
     step, a dense 18-state Φ P Φᵀ + Q, a 9-measurement Joseph update).
  2. The cost per sample of each part of the closed loop, replayed over a
     recorded run of the paper's 8 s step (build/bench/sample_parts_bench):
     plant (bdf, adams), filter (ekf, mh-ekf), controller, sensors, metrics,
     trace, and the closed loop without a sink.
  3. The whole process (stewart-run, CPU = user + sys of the child by
     getrusage, and wall) of the 8 s step with feedforward and every sample
     in the trace (output.every 1), --repeat times, interleaved with the same
     run without a trace (output.every 10⁹ keeps sample 0 only) and with
     estimator.kind mh-ekf, and with duration 0.001 (the process's start-up:
     loading, the spec, the controller design, the file); the median and the
     spread (min–max) of each.
  4. A sweep (--sweep) on --jobs 1 and --jobs 2: the wall-time ratio, and
     whether the two traces are bit-identical (scripts/compare_traces.py).

Then the ratios against their targets: whole / floor ≤ 1.5, trace ≤ 15 % of
a traced run, mh-ekf ≤ 1.6× ekf, --jobs 2 ≥ 1.8× --jobs 1 (bit-identical).
Ratios are medians of per-repetition ratios (each pair measured back to back,
so that a load that drifts over the run cancels; whole / floor takes the
mean of the floor measured just before and just after each traced run). A
benchmark, not a test: take the numbers on an idle machine (the load average
is printed).

With --callgrind: instead of timings, the instruction counts (valgrind
--tool=callgrind, deterministic) of one traced 8 s step run, per sample: the
whole process, the groups (CVODE, dynamics, filter, controller, trace,
deflate, ...) and the top functions by inclusive instructions, and the same
count of one floor sample (floor_bench's fixed-count BM_FloorSample).

With --doc NAME, the table (with --callgrind: the groups' table and the
whole / floor ratio) is also written into doc/benchmarks.md, between its
NAME markers (scripts/doc_tables.py).

Usage: scripts/bench_speed.py [--build build] [--repeat 5] [--bench-repetitions 5]
           [--sweep experiments/sweeps/force-process-noise.yaml] [--sweep-repeat 3]
           [--skip-sweep] [--set KEY=VALUE]... [--callgrind [--top 25]] [--doc NAME]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_cli import cvode_line, timed_run  # noqa: E402  (timed_run: wall s, CPU s, RSS MiB)
import doc_tables  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The paper's 8 s step with feedforward (experiments/step.yaml, run
# with-feedforward), every sample in the trace.
STEP_SPEC = """name: one-step
duration: 8.0
force: {vector: [1, -0.5, 7], on: 2.0, off: 4.0, point: {path: fixed, position: [0.1, 0, 0]}}
controller: {feedforward: true}
output: {every: 1}
"""
STEP_SAMPLES = 8001  # t_0 … t_8000
NO_TRACE = ["--set", "output.every=1000000000"]  # keeps sample 0 only
FLOOR_FIXED = "BM_FloorSample/iterations:10000"
FLOOR_FIXED_ITERATIONS = 10000


def sets(a):
    """The --set overrides for stewart-run."""
    return [arg for kv in a.set for arg in ("--set", kv)]


def run_benchmark(binary, repetitions, extra=()):
    """Runs a Google Benchmark binary; {name: [per-repetition result dicts]}."""
    out = subprocess.run([binary, "--benchmark_format=json",
                          "--benchmark_repetitions=%d" % repetitions] + list(extra),
                         check=True, capture_output=True, text=True).stdout
    results = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("run_type", "iteration") == "iteration":
            results.setdefault(b["run_name"], []).append(b)
    return results


def median_spread(values):
    return statistics.median(values), min(values), max(values)


def fmt(value, digits=3):
    return "%.*g" % (digits, value)


class Table:
    def __init__(self):
        self.rows = []

    def add(self, quantity, values, unit, target="", ok=None):
        """A row of a number or of repetitions (a list: median and spread)."""
        med, lo, hi = median_spread(values) if isinstance(values, list) else (values,) * 3
        spread = "%s – %s" % (fmt(lo), fmt(hi)) if lo != hi else ""
        self.text(quantity, fmt(med), spread, unit, target, ok)
        return med

    def text(self, quantity, value, spread="", unit="", target="", ok=None):
        self.rows.append((quantity, value, spread, unit, target,
                          "" if ok is None else ("ok" if ok else "MISSED")))

    def markdown(self):
        return ("| quantity | median | spread (min – max) | unit | target | |\n"
                "|---|---|---|---|---|---|\n" +
                "".join("| %s |\n" % " | ".join(row) for row in self.rows))


def floor(a, table):
    """The floor's parts and the whole floor sample (µs, CPU)."""
    results = run_benchmark(os.path.join(a.build, "bench", "floor_bench"), a.bench_repetitions,
                            ["--benchmark_filter=^BM_Floor(Sample|Rk4|Predict|JosephUpdate)$"])
    us = {name: [r["cpu_time"] for r in runs] for name, runs in results.items()}
    table.add("floor: RK4 plant step (4 × χ̇)", us["BM_FloorRk4"], "µs/sample")
    table.add("floor: dense Φ P Φᵀ + Q (18)", us["BM_FloorPredict"], "µs/sample")
    table.add("floor: dense Joseph update (9 × 18)", us["BM_FloorJosephUpdate"], "µs/sample")
    return table.add("**floor: one sample**", us["BM_FloorSample"], "µs/sample")


def floor_sample_us(a):
    """One short measurement of the floor sample (µs, CPU): the median of three
    0.1 s repetitions, for the ratio of the whole-process run beside it (a host
    whose speed drifts over the minutes of the script then moves both)."""
    results = run_benchmark(os.path.join(a.build, "bench", "floor_bench"), 3,
                            ["--benchmark_filter=^BM_FloorSample$", "--benchmark_min_time=0.1"])
    return statistics.median(r["cpu_time"] for r in results["BM_FloorSample"])


def parts(a, table):
    """The per-sample costs of the closed loop's parts (µs, process CPU)."""
    results = run_benchmark(os.path.join(a.build, "bench", "sample_parts_bench"),
                            a.bench_repetitions)
    us = {name.split("/process_time")[0]: [r["us_per_sample"] for r in runs]
          for name, runs in results.items()}
    labels = [("BM_Plant/bdf", "part: plant, CVODE BDF"),
              ("BM_Plant/adams", "part: plant, CVODE Adams"),
              ("BM_Filter/ekf", "part: filter, ekf predict + update"),
              ("BM_Filter/mh_ekf", "part: filter, mh-ekf predict + update"),
              ("BM_Controller", "part: controller (feedforward on)"),
              ("BM_Sensors", "part: sensors"),
              ("BM_Metrics", "part: metrics"),
              ("BM_Trace", "part: trace (every sample, HDF5 + deflate)"),
              ("BM_ClosedLoop", "part: closed loop, no sink (bdf, ekf)")]
    med = {key: table.add(label, us[key], "µs/sample") for key, label in labels}
    rest = med["BM_ClosedLoop"] - sum(med[k] for k in ["BM_Plant/bdf", "BM_Filter/ekf",
                                                       "BM_Controller", "BM_Sensors"])
    table.add("part: rest of the loop (closed loop − plant − filter − controller − sensors)",
              rest, "µs/sample")
    table.add("part: filter mh-ekf / ekf", med["BM_Filter/mh_ekf"] / med["BM_Filter/ekf"], "×")
    table.add("part: plant bdf / adams", med["BM_Plant/bdf"] / med["BM_Plant/adams"], "×")
    return med


def whole_process(a, out_dir, table, floor_us):
    """The CLI runs, interleaved; returns nothing, fills the table."""
    spec = os.path.join(out_dir, "one-step.yaml")
    with open(spec, "w") as f:
        f.write(STEP_SPEC)
    binary = os.path.join(a.build, "app", "stewart-run")
    variants = {"traced": [], "untraced": NO_TRACE, "mh": ["--set", "estimator.kind=mh-ekf"],
                "start": ["--set", "duration=0.001"]}  # start-up: samples t_0 and t_1 only
    cpu = {v: [] for v in variants}
    wall = {v: [] for v in variants}
    floor_paired = []  # µs: the mean of the floors measured around each traced run
    for i in range(a.repeat):
        for v, extra in variants.items():
            if v == "traced":
                before = floor_sample_us(a)
            out = os.path.join(out_dir, "one-step-%s.h5" % v)
            w, c, _ = timed_run(binary, [spec, "-o", out, "--force", "--quiet"] + extra +
                                sets(a))
            wall[v].append(w)
            cpu[v].append(c)
            if v == "traced":
                floor_paired.append(0.5 * (before + floor_sample_us(a)))
    per_sample = lambda v: [1e6 * c / STEP_SAMPLES for c in cpu[v]]  # noqa: E731
    table.add("whole process, 8 s step FF, output.every 1: CPU", cpu["traced"], "s")
    table.add("whole process, the same: wall", wall["traced"], "s")
    table.add("**whole process per sample (CPU)**", per_sample("traced"), "µs/sample")
    table.add("whole process without the trace (output.every 10⁹)", per_sample("untraced"),
              "µs/sample")
    table.add("whole process with mh-ekf (traced)", per_sample("mh"), "µs/sample")
    table.add("whole process start-up (the same spec, duration 0.001)",
              [1e3 * c for c in cpu["start"]], "ms")
    loop = [1e6 * (t - s0) / (STEP_SAMPLES - 2) for t, s0 in zip(cpu["traced"], cpu["start"])]
    table.add("loop per sample (traced − start-up)", loop, "µs/sample")
    table.add("loop / floor (start-up left out; no target)", [v / floor_us for v in loop], "×")
    table.add("floor: one sample, re-measured around each traced run", floor_paired, "µs/sample")
    ratio = [c / STEP_SAMPLES * 1e6 / f for c, f in zip(cpu["traced"], floor_paired)]
    med = statistics.median(ratio)
    table.add("**whole / floor** (each traced run against the floor measured just before and "
              "after it)", ratio, "×", "≤ 1.5", med <= 1.5)
    table.add("whole / floor, against the first floor measurement (no target)",
              [c / STEP_SAMPLES * 1e6 / floor_us for c in cpu["traced"]], "×")
    share = [(t - u) / t for t, u in zip(cpu["traced"], cpu["untraced"])]
    table.add("**trace share of a traced run** (1 − untraced / traced)",
              [100 * s for s in share], "%", "≤ 15 %", statistics.median(share) <= 0.15)
    mh = [m / e for m, e in zip(cpu["mh"], cpu["traced"])]
    table.add("**mh-ekf / ekf** (whole process, traced)", mh, "×", "≤ 1.6",
              statistics.median(mh) <= 1.6)


def sweep_scaling(a, out_dir, table):
    """--jobs 1 against --jobs 2 on a sweep, wall time; the traces compared."""
    binary = os.path.join(a.build, "app", "stewart-run")
    walls = {1: [], 2: []}
    outs = {}
    for _ in range(a.sweep_repeat):
        for jobs in (1, 2):
            outs[jobs] = os.path.join(out_dir, "sweep-j%d.h5" % jobs)
            walls[jobs].append(timed_run(binary, [a.sweep, "-o", outs[jobs], "--force", "--quiet",
                                                  "--jobs", str(jobs)])[0])
    same = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "compare_traces.py"),
                           outs[1], outs[2]], capture_output=True, text=True)
    name = os.path.basename(a.sweep)
    table.add("sweep %s, --jobs 1: wall" % name, walls[1], "s")
    table.add("sweep %s, --jobs 2: wall" % name, walls[2], "s")
    speedup = [w1 / w2 for w1, w2 in zip(walls[1], walls[2])]
    table.add("**--jobs 2 / --jobs 1 throughput**", speedup, "×", "≥ 1.8",
              statistics.median(speedup) >= 1.8)
    verdict = (same.stdout.strip() or same.stderr.strip()).splitlines()[-1:]
    table.text("--jobs 2 trace against --jobs 1 (compare_traces.py)", "; ".join(verdict),
               target="bit-identical", ok=same.returncode == 0)


# --callgrind: instruction counts.

LINE = re.compile(r"^\s*([\d,]+) \(\s*[\d.]+%\)\s+(.*?)(?: \[([^\]]*)\])?$")
# Groups of the closed loop, by the inclusive count of their entry functions
# (demangled names without arguments; several matches are added, so the
# patterns must not nest).
GROUPS = [
    ("closed loop (RunClosedLoop)", r"stewart::RunClosedLoop$"),
    ("plant: CvodePlant::Advance", r"stewart::CvodePlant::Advance$"),
    ("plant: CVode (the integrator)", r"^CVode$"),
    ("plant: χ̇ through CVODE (Impl::Rhs)", r"stewart::CvodePlant::Impl::Rhs$"),
    ("plant: linear solver setup (cvLsSetup: Jacobian + LU)", r"^cvLsSetup$"),
    ("χ̇ double, everywhere (CalcStateDerivative)", r"^stewart::CalcStateDerivative$"),
    ("filter: Estimator::Predict", r"^stewart::\w*Estimator::Predict$"),
    ("filter: Estimator::Update", r"^stewart::\w*Estimator::Update$"),
    ("filter: Joseph form", r"ExtendedKalmanFilter<.*>::JosephForm$"),
    ("controller: LinearController::Compute", r"^stewart::LinearController::Compute$"),
    ("sensors: SensorSimulator::Measure", r"^stewart::SensorSimulator::Measure$"),
    ("metrics: MetricsAccumulator::OnSample", r"^stewart::MetricsAccumulator::OnSample$"),
    ("trace: RunWriter::OnSample", r"^stewart::RunWriter::OnSample$"),
    ("trace: deflate (zlib)", r"^deflate$"),
]


def strip_arguments(function):
    """'ns::f<T>(int, x) const [clone .part.0]' -> 'ns::f<T>': drops the outermost (...)."""
    function = re.sub(r" \[clone [^\]]*\]", "", function)
    if function.startswith("("):  # "(below main)"
        return function
    depth, end = 0, len(function)
    for i in range(len(function) - 1, -1, -1):
        ch = function[i]
        if ch == ")":
            depth += 1
        elif ch == "(":
            depth -= 1
            if depth == 0:
                end = i
                break
    return function[:end].strip()


def callgrind_inclusive(command, out_file):
    """Runs `command` under callgrind; [(inclusive Ir, function without arguments, object)]."""
    subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out_file] + command,
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out_file],
                          check=True, capture_output=True, text=True).stdout
    rows = []
    for line in text.splitlines():
        m = LINE.match(line)
        if not m:
            continue
        where = m.group(2)
        function = where.split(":", 1)[1] if ":" in where and not where.startswith("PROGRAM") \
            else where
        rows.append((int(m.group(1).replace(",", "")), strip_arguments(function), m.group(3) or ""))
    return rows


def callgrind(a, out_dir):
    spec = os.path.join(out_dir, "one-step.yaml")
    with open(spec, "w") as f:
        f.write(STEP_SPEC)
    binary = os.path.join(a.build, "app", "stewart-run")
    rows = callgrind_inclusive([binary, spec, "-o", os.path.join(out_dir, "cg.h5"), "--force",
                                "-q", "--jobs", "1"] + sets(a),
                               os.path.join(out_dir, "cli.callgrind"))
    total = next(ir for ir, function, _ in rows if function == "PROGRAM TOTALS")
    floor_rows = callgrind_inclusive(
        [os.path.join(a.build, "bench", "floor_bench"), "--benchmark_filter=^%s$" % FLOOR_FIXED],
        os.path.join(out_dir, "floor.callgrind"))
    floor_ir = max(ir for ir, function, _ in floor_rows if function.endswith("BM_FloorSample"))
    floor_per_sample = floor_ir / FLOOR_FIXED_ITERATIONS
    per = lambda ir: ir / STEP_SAMPLES  # noqa: E731
    print("instructions (callgrind Ir) of one traced 8 s step run%s, %d samples, per sample\n"
          % ("".join(" --set " + kv for kv in a.set), STEP_SAMPLES))
    lines = ["| group | Ir/sample | share of the process |", "|---|---|---|",
             "| **whole process** | %.0f | 100 %% |" % per(total)]
    for label, pattern in GROUPS:
        ir = sum(ir for ir, function, _ in rows if re.search(pattern, function))
        lines.append("| %s | %.0f | %.1f %% |" % (label, per(ir), 100.0 * ir / total))
    lines += ["| **floor: one sample** (floor_bench, %d iterations) | %.0f | |"
              % (FLOOR_FIXED_ITERATIONS, floor_per_sample), "",
              "whole process / floor in instructions: %.2f× (the time ratio also depends on"
              " the instructions per cycle of each part)" % (per(total) / floor_per_sample)]
    groups = "\n".join(lines) + "\n"
    print(groups)
    if a.doc:
        doc_tables.write("doc/benchmarks.md", a.doc, groups)
    print("top %d functions inside RunClosedLoop by inclusive instructions, per sample:\n"
          % a.top)
    print("| Ir/sample | share | function | object |\n|---|---|---|---|")
    loop = next(ir for ir, function, _ in rows if function == "stewart::RunClosedLoop")
    seen = set()
    for ir, function, obj in rows:  # callgrind_annotate sorts them, largest first
        if ir < loop and function not in seen and len(seen) < a.top:
            seen.add(function)
            print("| %.0f | %.1f %% | %s | %s |" % (per(ir), 100.0 * ir / total, function[:110],
                                                   os.path.basename(obj)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="the build folder")
    ap.add_argument("--repeat", type=int, default=5, help="whole-process runs of each variant")
    ap.add_argument("--bench-repetitions", type=int, default=5,
                    help="--benchmark_repetitions of floor_bench and sample_parts_bench")
    ap.add_argument("--sweep", default=os.path.join(ROOT, "experiments", "sweeps",
                                                    "force-process-noise.yaml"),
                    help="the sweep of the --jobs comparison (an even number of equal points)")
    ap.add_argument("--sweep-repeat", type=int, default=3)
    ap.add_argument("--skip-sweep", action="store_true")
    ap.add_argument("--callgrind", action="store_true",
                    help="instruction counts of one traced run instead of timings")
    ap.add_argument("--top", type=int, default=25, help="--callgrind: functions listed")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="passed to every stewart-run of the 8 s step (e.g. plant.method=adams)")
    ap.add_argument("--doc", metavar="NAME",
                    help="also write the table into doc/benchmarks.md between NAME's markers")
    a = ap.parse_args()
    print(cvode_line(os.path.join(a.build, "app", "stewart-run")) + "\n")
    with tempfile.TemporaryDirectory(prefix="stewart-bench-speed-") as out_dir:
        if a.callgrind:
            callgrind(a, out_dir)
            return
        load = os.getloadavg()[0]
        table = Table()
        floor_us = floor(a, table)
        parts(a, table)
        whole_process(a, out_dir, table, floor_us)
        if not a.skip_sweep:
            sweep_scaling(a, out_dir, table)
        print("# issue #16 speed (scripts/bench_speed.py%s; %d cores; load average %.2f at the"
              " start, %.2f at the end: timings mean something only near 0)\n"
              % ("".join(" --set " + kv for kv in a.set), os.cpu_count(), load,
                 os.getloadavg()[0]))
        print(table.markdown(), end="")
        if a.doc:
            doc_tables.write("doc/benchmarks.md", a.doc, table.markdown())


if __name__ == "__main__":
    main()
