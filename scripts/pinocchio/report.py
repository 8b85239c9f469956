#!/usr/bin/env python3
"""Turns the JSON files of compare.sh into the markdown ratio table of docs/benchmarks.md.

    report.py OUT_DIR ROUNDS ROBOT...

Per robot and kernel: the lowest round median of each side, in ns per call, and the ratio
denoc / Pinocchio (below 1: denoc takes less time). Both programs report the same kernel keys
(bench.cpp names which Pinocchio functions each key calls). The spread line says how much the
round medians of one side differed, as a measure of the noise of the run.
"""
import json
import os
import platform
import sys

KERNELS = ["gim", "inverse", "forward", "forward_cholesky", "gravity", "coriolis"]


def load(path):
    with open(path) as f:
        return json.load(f)


def denoc_ns(doc):
    return dict(doc["ns_per_call"])


def pinocchio_ns(doc):
    return {k["kernel"]: k["ns_per_call"] for k in doc["kernels"]}


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def main():
    out, rounds, robots = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    best = {}     # (side, robot, kernel) -> lowest round median
    spread = {}   # side -> largest (max / min - 1) of the round medians
    meta = None
    for robot in robots:
        per_round = {"denoc": [], "pinocchio": []}
        for r in range(1, rounds + 1):
            pin_doc = load(os.path.join(out, "pinocchio_%s_%d.json" % (robot, r)))
            meta = meta or pin_doc
            per_round["pinocchio"].append(pinocchio_ns(pin_doc))
            per_round["denoc"].append(denoc_ns(load(os.path.join(out, "denoc_%s_%d.json" % (robot, r)))))
        for side, runs in per_round.items():
            for k in KERNELS:
                values = [run[k] for run in runs]
                best[(side, robot, k)] = min(values)
                spread[side] = max(spread.get(side, 0.0), max(values) / min(values) - 1.0)
    print("Machine: %s, %d logical CPUs, %s. Pinocchio %s (%s). %d rounds, lowest of the round medians."
          % (cpu_name(), os.cpu_count(), platform.platform(), meta.get("pinocchio_version"),
             meta.get("compiler", "compiler not recorded"), rounds))
    print()
    print("| robot | " + " | ".join("%s ns (pin ns) ratio" % k for k in KERNELS) + " |")
    print("|---|" + "---:|" * len(KERNELS))
    largest = {k: 0.0 for k in KERNELS}
    for robot in robots:
        cells = []
        for k in KERNELS:
            ours, theirs = best[("denoc", robot, k)], best[("pinocchio", robot, k)]
            largest[k] = max(largest[k], ours / theirs)
            cells.append("%.0f (%.0f) **%.2f**" % (ours, theirs, ours / theirs))
        print("| %s | %s |" % (robot, " | ".join(cells)))
    print()
    print("Largest ratio per kernel over these robots: "
          + ", ".join("%s %.2f" % (k, v) for k, v in largest.items()))
    print()
    print("Noise: the round medians of one robot and kernel differed by up to %.0f %% (denoc) and "
          "%.0f %% (Pinocchio)." % (100 * spread["denoc"], 100 * spread["pinocchio"]))


if __name__ == "__main__":
    main()
