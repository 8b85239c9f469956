#!/usr/bin/env python3
"""PUMA 560 generalized inertia matrix (GIM) derived "the textbook way" in SymPy.

Written for SymPy 1.14.0 (Python 3.11); the version in use is printed. Not run by CI.

Method (standard DH, e.g. Spong, Hutchinson & Vidyasagar, "Robot Modeling and Control", ch. 7):
  * a, alpha, d (and the theta offsets) are read from crates/denoc/models/puma560.toml with tomllib;
    the numbers are made exact rationals, alpha = +-90 deg gives exact 0 / +-1;
  * link frames by homogeneous transforms  A_i = Rz(q_i + theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i),
    T_i = A_1 ... A_i;
  * for each link the mass-centre Jacobian Jv_i (columns z_{j-1} x (p_ci - o_{j-1}), j <= i)
    and the angular Jacobian Jw_i (columns z_{j-1}) in the base frame;
  * M = sum_i m_i Jv_i^T Jv_i + Jw_i^T R_i I_i R_i^T Jw_i,
    with ALL 60 inertial parameters symbolic: m_i, the mass centre (d_ix, d_iy, d_iz) in DH
    frame i and the 6 entries I_ixx, I_iyy, I_izz, I_ixy, I_ixz, I_iyz of the inertia tensor
    about the mass centre in DH frame i (the names denoc's make_all_inertial_symbolic uses);
  * every one of the 21 lower-triangular elements is fully expanded (sympy.expand) into a
    polynomial in the parameters and cos q_j, sin q_j -- the form of denoc's expanded
    polynomials. No trigsimp (it is not needed for the comparison and would only add time).
The timed part (time.perf_counter) is the transforms, Jacobians, the sum and the expansion.

Check: the expanded elements are evaluated at the model's default parameter values (from the
same TOML) and at random q, and compared with `denoc dynamics puma560 --q ... --json`
(`cargo run --release -q -p denoc-cli --`, or the binary named by $DENOC); they must agree
to 1e-9 relative to the largest element.

Usage: python3 scripts/sympy_puma_gim.py [--symbols all|mass-com] [--samples N]
  --symbols mass-com: only m_i and d_i symbolic (24 symbols), the inertia tensors numeric.
"""

import argparse
import json
import os
import random
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import sympy as sp

ROOT = Path(__file__).resolve().parent.parent
MODEL = ROOT / "crates" / "denoc" / "models" / "puma560.toml"
REL_TOL = 1e-9


def exact(x):
    """A TOML number as an exact rational (its decimal text)."""
    return sp.Rational(str(x))


def exact_angle_deg(x):
    """Degrees as an exact multiple of pi."""
    return sp.pi * exact(x) / 180


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--symbols", choices=["all", "mass-com"], default="all")
    ap.add_argument("--samples", type=int, default=5, help="random configurations compared with denoc")
    args = ap.parse_args()

    with open(MODEL, "rb") as f:
        doc = tomllib.load(f)
    assert doc["dh"]["convention"] == "standard" and doc["angles"] == "deg"
    links = doc["link"]
    n = len(links)
    print(f"SymPy {sp.__version__}, Python {sys.version.split()[0]}, model {MODEL.relative_to(ROOT)} ({n} joints)")

    q = sp.symbols(f"q1:{n + 1}", real=True)
    params = []  # symbols in use
    defaults = {}  # symbol -> model default value
    masses, coms, inertias = [], [], []
    for i, l in enumerate(links, start=1):
        inert = l["inertia"]
        vals = {
            "m": l["mass"],
            "dx": l["com"][0], "dy": l["com"][1], "dz": l["com"][2],
            "Ixx": inert.get("xx", 0), "Iyy": inert.get("yy", 0), "Izz": inert.get("zz", 0),
            "Ixy": inert.get("xy", 0), "Ixz": inert.get("xz", 0), "Iyz": inert.get("yz", 0),
        }
        sym = {}
        for key, v in vals.items():
            name = f"{key[0]}{i}{key[1:]}"  # m1, d1x, I1xx ...
            if args.symbols == "all" or key in ("m", "dx", "dy", "dz"):
                s = sp.Symbol(name, real=True)
                params.append(s)
                defaults[s] = v
                sym[key] = s
            else:
                sym[key] = exact(v)
        masses.append(sym["m"])
        coms.append(sp.Matrix([sym["dx"], sym["dy"], sym["dz"]]))
        inertias.append(sp.Matrix([
            [sym["Ixx"], sym["Ixy"], sym["Ixz"]],
            [sym["Ixy"], sym["Iyy"], sym["Iyz"]],
            [sym["Ixz"], sym["Iyz"], sym["Izz"]],
        ]))
    print(f"{len(params)} symbolic inertial parameters ({args.symbols})")

    t0 = time.perf_counter()
    # Link frames: T[i] = pose of DH frame i in the base (T[0] = identity).
    T = [sp.eye(4)]
    for i, l in enumerate(links):
        th = q[i] + exact_angle_deg(l.get("theta", 0))
        al = exact_angle_deg(l["alpha"])
        ct, st, ca, sa = sp.cos(th), sp.sin(th), sp.cos(al), sp.sin(al)
        a, d = exact(l["a"]), exact(l["d"])
        A = sp.Matrix([
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0, sa, ca, d],
            [0, 0, 0, 1],
        ])
        T.append(sp.expand(T[-1] * A))
    z = [T[j][:3, 2] for j in range(n + 1)]
    o = [T[j][:3, 3] for j in range(n + 1)]

    M = sp.zeros(n, n)
    for i in range(1, n + 1):
        R = T[i][:3, :3]
        pc = o[i] + R * coms[i - 1]
        Jv = sp.zeros(3, n)
        Jw = sp.zeros(3, n)
        for j in range(1, i + 1):  # joint j moves about z_{j-1} through o_{j-1}
            Jv[:, j - 1] = z[j - 1].cross(pc - o[j - 1])
            Jw[:, j - 1] = z[j - 1]
        I_base = R * inertias[i - 1] * R.T
        M += masses[i - 1] * (Jv.T * Jv) + Jw.T * I_base * Jw
    elements = {}
    for r in range(n):
        for c in range(r + 1):
            elements[(r, c)] = sp.expand(M[r, c])
    seconds = time.perf_counter() - t0
    terms = sum(len(sp.Add.make_args(e)) for e in elements.values() if e != 0)
    print(f"SymPy seconds (transforms + Jacobians + sum + expand of 21 elements): {seconds:.3f}")
    print(f"expanded terms over the 21 lower-triangular elements: {terms}")

    # Check against denoc at the model's default parameters and random q.
    subs_params = {s: exact(v) for s, v in defaults.items()}
    numeric = {k: sp.lambdify(q, e.subs(subs_params), "math") for k, e in elements.items()}
    denoc = os.environ.get("DENOC")
    cmd = [denoc] if denoc else ["cargo", "run", "--release", "-q", "-p", "denoc-cli", "--"]
    rng = random.Random(560)
    worst = 0.0
    for _ in range(args.samples):
        qs = [rng.uniform(-3.1, 3.1) for _ in range(n)]
        out = subprocess.run(
            cmd + ["dynamics", "puma560", "--q", ",".join(repr(x) for x in qs), "--json"],
            cwd=ROOT, check=True, capture_output=True, text=True,
        ).stdout
        gim = json.loads(out)["gim"]
        scale = max(abs(x) for row in gim for x in row)
        for (r, c), f in numeric.items():
            v = f(*qs)
            worst = max(worst, abs(v - gim[r][c]) / scale, abs(v - gim[c][r]) / scale)
    print(f"max deviation from denoc over {args.samples} random q (relative to the largest element): {worst:.3e}")
    if worst > REL_TOL:
        print(f"FAIL: deviation above {REL_TOL:g}")
        return 1
    print(f"OK: within {REL_TOL:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
