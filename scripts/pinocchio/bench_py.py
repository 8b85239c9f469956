#!/usr/bin/env python3
"""denoc's Python package beside Pinocchio's Python bindings, in one process.

For UR5 and Panda, each loaded by both libraries from the same URDF (the files of denoc's
Pinocchio fixtures), this script

1. checks that both compute the same thing on seeded random states: pin.rnea / pin.crba /
   pin.aba against arm.inverse_dynamics / arm.gim / arm.forward_dynamics (relative error
   at most 1e-9), and that denoc's batches give its one-state results;
2. times one call of each, with float64 NumPy vectors as a user passes them: ns per call
   is the median over --rounds rounds, each round a loop of a calibrated number of calls
   (about --round-ms ms). The rounds of the two libraries alternate, so that a change of
   load on the machine touches both alike;
3. times denoc's batches arm.inverse_dynamics(Q, QD, QDD), arm.gim(Q) and
   arm.forward_dynamics(Q, QD, TAU) for N states, in ns per state, beside a Python loop
   over the rows calling denoc's one-state function and one calling Pinocchio's;
4. measures the fixed cost of a call from Python: arm.gim(q) on a 1-joint arm, and per arm
   the per-call time beside the kernel's own time (arm.bench(), timed inside Rust).

It prints markdown tables on stdout (progress on stderr); --json FILE also writes the
numbers. Run it through scripts/pinocchio/bench_py.sh, which builds and installs the
release wheel into the Pinocchio venv of setup.sh.
"""

import argparse
import json
import os
import platform
import statistics
import sys
import time

import numpy as np
import pinocchio as pin

import denoc

# the names of arm.bench()'s kernels
BENCH_NAME = {"inverse_dynamics": "inverse", "gim": "gim", "forward_dynamics": "forward"}
HERE = os.path.dirname(os.path.abspath(__file__))
URDF_DIR = os.path.join(HERE, "..", "..", "crates", "denoc", "tests", "data", "pinocchio", "urdf")
ARMS = [("ur5", "ur5_robot.urdf"), ("panda", "panda_arm.urdf")]
TOLERANCE = 1e-9

# One revolute joint: a call on it costs denoc next to nothing, what is left is the binding.
ONE_JOINT_URDF = """<robot name="one">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.1 0 0"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>
"""


def log(*a):
    print(*a, file=sys.stderr, flush=True)


def calibrate(fn, round_s):
    """How many calls of fn() make one round of about round_s seconds."""
    number = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        dt = time.perf_counter() - t0
        if dt >= round_s / 10:
            return max(1, int(number * round_s / dt))
        number *= 4


def one_round(fn, number):
    """ns per call of one round of `number` calls."""
    r = range(number)
    t0 = time.perf_counter_ns()
    for _ in r:
        fn()
    return (time.perf_counter_ns() - t0) / number


def timed_side_by_side(cases, rounds, round_s):
    """cases: {key: zero-argument callable}. Median ns per call of each, the rounds interleaved."""
    numbers = {k: calibrate(f, round_s) for k, f in cases.items()}
    for k, f in cases.items():  # warm-up
        one_round(f, numbers[k])
    samples = {k: [] for k in cases}
    for _ in range(rounds):
        for k, f in cases.items():
            samples[k].append(one_round(f, numbers[k]))
    return {k: {"median": statistics.median(v), "min": min(v), "calls_per_round": numbers[k]}
            for k, v in samples.items()}


def timed_once(fn, rounds, min_s):
    """Median seconds of fn() over `rounds` runs (each run repeated to last about min_s)."""
    fn()
    t0 = time.perf_counter()
    fn()
    dt = time.perf_counter() - t0
    reps = max(1, int(min_s / max(dt, 1e-9)))
    out = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(reps):
            fn()
        out.append((time.perf_counter() - t0) / reps)
    return statistics.median(out)


def rel_err(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))


def states(model, rng, count):
    """Seeded random states: q uniform within the joint limits, q̇, q̈ in [-1, 1], τ in [-10, 10]."""
    lo, hi = np.asarray(model.lowerPositionLimit), np.asarray(model.upperPositionLimit)
    nv = model.nv
    q = rng.uniform(lo, hi, (count, nv))
    qd = rng.uniform(-1, 1, (count, nv))
    qdd = rng.uniform(-1, 1, (count, nv))
    tau = rng.uniform(-10, 10, (count, nv))
    return q, qd, qdd, tau


def check(arm, model, data, Q, QD, QDD, TAU):
    """Largest relative difference of denoc against Pinocchio over the states, per kernel."""
    worst = {"inverse_dynamics": 0.0, "gim": 0.0, "forward_dynamics": 0.0}
    for q, qd, qdd, tau in zip(Q, QD, QDD, TAU):
        worst["inverse_dynamics"] = max(worst["inverse_dynamics"],
                                        rel_err(arm.inverse_dynamics(q, qd, qdd), pin.rnea(model, data, q, qd, qdd)))
        worst["gim"] = max(worst["gim"], rel_err(arm.gim(q), pin.crba(model, data, q)))
        worst["forward_dynamics"] = max(worst["forward_dynamics"],
                                        rel_err(arm.forward_dynamics(q, qd, tau), pin.aba(model, data, q, qd, tau)))
    for k, e in worst.items():
        if not e <= TOLERANCE:
            raise SystemExit(f"{k}: denoc and Pinocchio differ by {e:.2e} (relative) > {TOLERANCE:g}")
    # the batch gives the one-state results
    one = np.array([arm.inverse_dynamics(q, qd, qdd) for q, qd, qdd in zip(Q, QD, QDD)])
    if not np.array_equal(arm.inverse_dynamics(Q, QD, QDD), one):
        raise SystemExit("inverse_dynamics: the batch differs from the one-state calls")
    if not np.array_equal(arm.gim(Q), np.array([arm.gim(q) for q in Q])):
        raise SystemExit("gim: the batch differs from the one-state calls")
    one = np.array([arm.forward_dynamics(q, qd, tau) for q, qd, tau in zip(Q, QD, TAU)])
    if not np.array_equal(arm.forward_dynamics(Q, QD, TAU), one):
        raise SystemExit("forward_dynamics: the batch differs from the one-state calls")
    return worst


def per_call(arm, model, data, q, qd, qdd, tau, rounds, round_s):
    cases = {
        ("inverse_dynamics", "pin"): lambda: pin.rnea(model, data, q, qd, qdd),
        ("inverse_dynamics", "denoc"): lambda: arm.inverse_dynamics(q, qd, qdd),
        ("inverse_dynamics", "denoc_alias"): lambda: arm.rnea(q, qd, qdd),
        ("gim", "pin"): lambda: pin.crba(model, data, q),
        ("gim", "denoc"): lambda: arm.gim(q),
        ("gim", "denoc_alias"): lambda: arm.crba(q),
        ("forward_dynamics", "pin"): lambda: pin.aba(model, data, q, qd, tau),
        ("forward_dynamics", "denoc"): lambda: arm.forward_dynamics(q, qd, tau),
        ("forward_dynamics", "denoc_alias"): lambda: arm.aba(q, qd, tau),
    }
    t = timed_side_by_side(cases, rounds, round_s)
    out = {}
    for (kernel, side), v in t.items():
        out.setdefault(kernel, {})[side] = v
    return out


def batches(arm, model, data, Q, QD, QDD, TAU, sizes, rounds, min_s):
    out = []
    for n_states in sizes:
        q, qd, qdd, tau = Q[:n_states], QD[:n_states], QDD[:n_states], TAU[:n_states]
        cases = {
            "inverse_dynamics": (
                lambda: arm.inverse_dynamics(q, qd, qdd),
                lambda: [arm.inverse_dynamics(a, b, c) for a, b, c in zip(q, qd, qdd)],
                lambda: [pin.rnea(model, data, a, b, c) for a, b, c in zip(q, qd, qdd)],
            ),
            "gim": (
                lambda: arm.gim(q),
                lambda: [arm.gim(a) for a in q],
                lambda: [pin.crba(model, data, a) for a in q],
            ),
            "forward_dynamics": (
                lambda: arm.forward_dynamics(q, qd, tau),
                lambda: [arm.forward_dynamics(a, b, c) for a, b, c in zip(q, qd, tau)],
                lambda: [pin.aba(model, data, a, b, c) for a, b, c in zip(q, qd, tau)],
            ),
        }
        for kernel, (batch, loop_denoc, loop_pin) in cases.items():
            # interleave the three, round after round
            samples = ([], [], [])
            for _ in range(rounds):
                for k, f in enumerate((batch, loop_denoc, loop_pin)):
                    samples[k].append(timed_once(f, 1, min_s))
            b, ld, lp = (statistics.median(s) * 1e9 / n_states for s in samples)
            out.append({"kernel": kernel, "N": n_states, "batch_ns": b, "loop_denoc_ns": ld,
                        "loop_pin_ns": lp})
    return out


def overhead(rounds, round_s):
    arm1 = denoc.loads(ONE_JOINT_URDF, source="one-joint")
    q1 = np.array([0.3])
    qd1 = np.array([0.1])
    t = timed_side_by_side({
        "gim": lambda: arm1.gim(q1),
        "inverse_dynamics": lambda: arm1.inverse_dynamics(q1, qd1, qd1),
        "forward_dynamics": lambda: arm1.forward_dynamics(q1, qd1, qd1),
        "empty_method": lambda: arm1.dof,
        "numpy_empty": lambda: np.empty(1),
    }, rounds, round_s)
    kernel = arm1.bench()
    return {k: {"call_ns": v["median"], "kernel_ns": kernel.get(BENCH_NAME.get(k, ""))} for k, v in t.items()}


def fmt(x):
    return f"{x:,.0f}" if x >= 100 else f"{x:.1f}"


def print_tables(doc):
    rounds = doc["rounds"]
    print(f"Pinocchio {doc['pinocchio']} (PyPI `pin`), denoc {doc['denoc']}, NumPy {doc['numpy']}, "
          f"Python {doc['python']}, {doc['cpus']} CPUs; load average {doc['load_before'][0]:.2f} before, "
          f"{doc['load_after'][0]:.2f} after; median of {rounds} rounds"
          + (f", lowest of {doc['runs']} runs" if doc.get("runs", 1) > 1 else "") + ".\n")
    print("| arm | kernel | Pinocchio (ns/call) | denoc (ns/call) | denoc / Pinocchio | denoc alias (ns/call) "
          "| denoc kernel in Rust (ns) |")
    print("|---|---|---:|---:|---:|---:|---:|")
    alias = {"inverse_dynamics": "rnea", "gim": "crba", "forward_dynamics": "aba"}
    for a in doc["arms"]:
        for kname, v in a["per_call"].items():
            p, d, al = v["pin"]["median"], v["denoc"]["median"], v["denoc_alias"]["median"]
            kn = v["kernel_ns"]
            print(f"| {a['name']} | `{kname}` / `pin.{alias[kname]}` | {fmt(p)} | {fmt(d)} | **{d / p:.2f}×** "
                  f"| {fmt(al)} | {fmt(kn) if kn else '—'} |")
    print()
    print("| arm | kernel | N | denoc batch (ns/state) | loop of denoc calls (ns/state) | speed-up "
          "| loop of pin calls (ns/state) | speed-up |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for a in doc["arms"]:
        for b in a["batch"]:
            print(f"| {a['name']} | `{b['kernel']}` | {b['N']:,} | {fmt(b['batch_ns'])} | {fmt(b['loop_denoc_ns'])} "
                  f"| **{b['loop_denoc_ns'] / b['batch_ns']:.1f}×** | {fmt(b['loop_pin_ns'])} "
                  f"| {b['loop_pin_ns'] / b['batch_ns']:.1f}× |")
    print()
    print("| one-joint arm | ns/call from Python | kernel in Rust (ns) |")
    print("|---|---:|---:|")
    for kname, v in doc["overhead_one_joint"].items():
        kn = v["kernel_ns"]
        print(f"| `{kname}` | {fmt(v['call_ns'])} | {fmt(kn) if kn else '—'} |")


def best_of(docs):
    """Several runs' documents as one: each time the lowest of the runs' medians (other load
    on the machine only ever adds time), the load averages the range seen."""
    out = json.loads(json.dumps(docs[0]))
    out["runs"] = len(docs)
    out["load_before"] = [min(d["load_before"][0] for d in docs)] + list(docs[0]["load_before"][1:])
    out["load_after"] = [max(d["load_after"][0] for d in docs)] + list(docs[0]["load_after"][1:])
    for i, a in enumerate(out["arms"]):
        for kname, v in a["per_call"].items():
            for side in ("pin", "denoc", "denoc_alias"):
                v[side]["median"] = min(d["arms"][i]["per_call"][kname][side]["median"] for d in docs)
            v["kernel_ns"] = min(d["arms"][i]["per_call"][kname]["kernel_ns"] for d in docs)
        for j, b in enumerate(a["batch"]):
            for key in ("batch_ns", "loop_denoc_ns", "loop_pin_ns"):
                b[key] = min(d["arms"][i]["batch"][j][key] for d in docs)
    for k, v in out["overhead_one_joint"].items():
        v["call_ns"] = min(d["overhead_one_joint"][k]["call_ns"] for d in docs)
        if v["kernel_ns"] is not None:
            v["kernel_ns"] = min(d["overhead_one_joint"][k]["kernel_ns"] for d in docs)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=20, help="timed rounds per case (median taken)")
    ap.add_argument("--round-ms", type=float, default=10.0, help="length of one per-call round")
    ap.add_argument("--sizes", default="1000,10000", help="batch sizes N, comma-separated")
    ap.add_argument("--quick", action="store_true", help="a smoke run: 3 short rounds, N = 100")
    ap.add_argument("--json", metavar="FILE", help="also write the numbers as JSON")
    ap.add_argument("--best-of", nargs="+", metavar="JSON",
                    help="time nothing: print the tables of these runs' JSON files, the lowest median of each")
    args = ap.parse_args()
    if args.best_of:
        docs = []
        for path in args.best_of:
            with open(path) as f:
                docs.append(json.load(f))
        print_tables(best_of(docs))
        return
    rounds, round_s, sizes = args.rounds, args.round_ms * 1e-3, [int(s) for s in args.sizes.split(",") if s]
    batch_rounds, batch_min_s = max(3, args.rounds // 4), 0.05
    if args.quick:
        rounds, round_s, sizes, batch_rounds, batch_min_s = 3, 1e-3, [100], 1, 0.0
    load0 = os.getloadavg()
    doc = {"pinocchio": pin.__version__, "denoc": getattr(denoc, "__version__", "?"),
           "numpy": np.__version__, "python": platform.python_version(), "cpus": os.cpu_count(),
           "machine": platform.processor() or platform.machine(), "rounds": rounds,
           "round_ms": round_s * 1e3, "load_before": load0, "arms": []}
    for k, (name, urdf) in enumerate(ARMS):
        path = os.path.normpath(os.path.join(URDF_DIR, urdf))
        model = pin.buildModelFromUrdf(path)
        data = model.createData()
        arm = denoc.load(path)
        if arm.dof != model.nv or model.nq != model.nv:
            raise SystemExit(f"{name}: denoc has {arm.dof} joints, Pinocchio nq={model.nq} nv={model.nv}")
        rng = np.random.default_rng(20240 + k)
        Q, QD, QDD, TAU = states(model, rng, max(sizes + [20]))
        worst = check(arm, model, data, Q[:20], QD[:20], QDD[:20], TAU[:20])
        log(f"{name}: n = {arm.dof}, same results (largest relative difference "
            + ", ".join(f"{k} {e:.1e}" for k, e in worst.items()) + ")")
        q, qd, qdd, tau = Q[0].copy(), QD[0].copy(), QDD[0].copy(), TAU[0].copy()
        calls = per_call(arm, model, data, q, qd, qdd, tau, rounds, round_s)
        kernel = arm.bench(quick=args.quick)
        for kname, v in calls.items():
            v["kernel_ns"] = kernel.get(BENCH_NAME[kname])
        log(f"{name}: per call " + ", ".join(
            f"{kname} {v['denoc']['median']:.0f} / {v['pin']['median']:.0f} ns" for kname, v in calls.items()))
        batch = batches(arm, model, data, Q, QD, QDD, TAU, sizes, batch_rounds, batch_min_s)
        doc["arms"].append({"name": name, "urdf": os.path.relpath(path, os.path.join(HERE, "..", "..")),
                            "n": arm.dof, "largest_relative_difference": worst, "per_call": calls,
                            "batch": batch})
    doc["overhead_one_joint"] = overhead(rounds, round_s)
    doc["load_after"] = os.getloadavg()

    print_tables(doc)
    if args.json:
        os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
        with open(args.json, "w") as f:
            json.dump(doc, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
