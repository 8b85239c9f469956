#!/usr/bin/env python3
"""Regenerates the Pinocchio fixtures crates/denoc/tests/data/pinocchio/<robot>.json.

For every robot listed in robots.txt there (name and URDF file under urdf/), Pinocchio's model
of the URDF and its dynamics at 20 seeded random states, which the tests urdf.rs and
coriolis_forward.rs compare denoc against. Run in the venv of setup.sh:

    scripts/pinocchio/setup.sh
    target/pinocchio/venv/bin/python scripts/pinocchio/gen_fixtures.py [OUT_DIR]

OUT_DIR defaults to the fixture folder itself; the URDFs are always read from there. The
output is deterministic (robot k is seeded with 1000 + k, both for Pinocchio's own generator,
which draws q, and for numpy's, which draws v, a and tau_aba), so a rerun with the same
Pinocchio version reproduces the committed files up to rounding. CI never runs this script.
"""
import json
import math
import os
import sys

import numpy as np
import pinocchio as pin

FIXTURES = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                         "crates", "denoc", "tests", "data", "pinocchio"))
SAMPLES = 20
FIRST_SEED = 1000
AXES = {"X": [1.0, 0.0, 0.0], "Y": [0.0, 1.0, 0.0], "Z": [0.0, 0.0, 1.0]}


def listed_robots():
    """(name, urdf file) pairs of robots.txt, in file order; '#' starts a comment."""
    pairs = []
    with open(os.path.join(FIXTURES, "robots.txt")) as f:
        for line in f:
            words = line.split("#")[0].split()
            if words:
                pairs.append((words[0], words[1]))
    return pairs


def to_json(value, depth=0):
    """JSON text with one matrix row per line and every float printed by repr, which is the
    shortest decimal that reads back as the same double (a fixture is exact, not rounded)."""
    pad = " " * depth
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, dict):
        fields = ["%s \"%s\": %s" % (pad, key, to_json(v, depth + 1).lstrip()) for key, v in value.items()]
        return "%s{\n%s\n%s}" % (pad, ",\n".join(fields), pad)
    if isinstance(value, (list, tuple)):
        nested = bool(value) and isinstance(value[0], (list, tuple, dict, np.ndarray))
        if nested:
            return "%s[\n%s\n%s]" % (pad, ",\n".join(to_json(v, depth + 1) for v in value), pad)
        return pad + "[" + ", ".join(to_json(v).strip() for v in value) + "]"
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError("a fixture value is not finite")
        return pad + repr(value)
    return pad + json.dumps(value)


def axis_of(joint):
    """Unit axis of a revolute or prismatic joint in its own frame, or None for other kinds."""
    kind = joint.shortname()
    for prefix in ("JointModelR", "JointModelP"):
        if kind.startswith(prefix) and kind[len(prefix):] in AXES:
            return AXES[kind[len(prefix):]]
    return [float(c) for c in joint.axis] if hasattr(joint, "axis") else None


def describe_model(model):
    """Each joint with its placement and the body Pinocchio attached to it (children on fixed
    joints already merged in)."""
    joints = []
    for i in range(1, model.njoints):
        joint, body, placement = model.joints[i], model.inertias[i], model.jointPlacements[i]
        joints.append({
            "name": model.names[i],
            "pinocchio_type": joint.shortname(),
            "parent": int(model.parents[i]),
            "idx_q": int(joint.idx_q),
            "idx_v": int(joint.idx_v),
            "axis_in_joint_frame": axis_of(joint),
            "placement_rotation": placement.rotation,
            "placement_translation": placement.translation,
            "body_mass": float(body.mass),
            "body_com_in_joint_frame": body.lever,
            "body_inertia_about_com_in_joint_frame": body.inertia,
            "lower_limit": float(model.lowerPositionLimit[joint.idx_q]),
            "upper_limit": float(model.upperPositionLimit[joint.idx_q]),
        })
    return {"njoints_excluding_universe": model.njoints - 1, "joints": joints}


def full_gim(model, data, q):
    """crba's matrix with both triangles filled from the upper one (the C++ crba writes only the
    upper triangle; whatever the binding returns, this is symmetric)."""
    m = pin.crba(model, data, q).copy()
    return np.triu(m) + np.triu(m, 1).T


class Worst:
    """The largest value of each self-consistency check over the samples (the smallest, for the
    GIM's smallest eigenvalue)."""

    def __init__(self):
        self.values = {}

    def most(self, key, value):
        self.values[key] = max(self.values.get(key, 0.0), float(value))

    def least(self, key, value):
        self.values[key] = min(self.values.get(key, float(value)), float(value))


def sample(model, data, q, rng, worst):
    v = rng.uniform(-1.0, 1.0, model.nv)
    a = rng.uniform(-1.0, 1.0, model.nv)
    tau_aba = rng.uniform(-10.0, 10.0, model.nv)
    tau = pin.rnea(model, data, q, v, a).copy()
    raw = pin.crba(model, data, q).copy()
    m = np.triu(raw) + np.triu(raw, 1).T
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    c = pin.computeCoriolisMatrix(model, data, q, v).copy()
    nle = pin.nonLinearEffects(model, data, q, v).copy()
    ddq = pin.aba(model, data, q, v, tau_aba).copy()
    # the stored quantities must agree with each other
    worst.most("max|M a + C v + g - tau|", np.abs(m @ a + c @ v + g - tau).max())
    worst.most("max|C v + g - nle|", np.abs(c @ v + g - nle).max())
    worst.most("max|M ddq + nle - tau_aba|", np.abs(m @ ddq + nle - tau_aba).max())
    worst.most("max|M - M^T| (pin.crba as returned)", np.abs(raw - raw.T).max())
    # dM/dt - 2C is skew-symmetric: dM/dt by a central difference along v
    h = 1e-6
    m_dot = (full_gim(model, data, pin.integrate(model, q, h * v))
             - full_gim(model, data, pin.integrate(model, q, -h * v))) / (2.0 * h)
    n = m_dot - 2.0 * c
    worst.most("max|N + N^T|, N = dM/dt - 2C (finite diff., h=1e-6)", np.abs(n + n.T).max())
    worst.least("min eig(M) (must be > 0)", np.linalg.eigvalsh(m).min())
    return {"q": q, "v": v, "a": a, "tau": tau, "M": m, "g": g, "C": c, "nle": nle,
            "tau_aba": tau_aba, "ddq": ddq}


CONVENTIONS = {
    "base": "the URDF's root link is fixed to the world (Pinocchio's 'universe' joint, index 0)",
    "q": "one value per joint (rad or m), in joint_names order, Pinocchio's depth-first joint order",
    "q_sampling": "pinocchio.randomConfiguration after pinocchio.seed(seed): uniform within the URDF limits",
    "v,a": "numpy.random.default_rng(seed): v then a uniform in [-1, 1], then tau_aba uniform in [-10, 10], per sample",
    "tau": "rnea(q, v, a) = M a + C v + g, with gravity",
    "M": "crba(q) with its lower triangle copied from the upper one (the C++ crba writes the upper one only)",
    "g": "computeGeneralizedGravity(q), the same as rnea(q, 0, 0)",
    "C": "computeCoriolisMatrix(q, v): C v holds the Coriolis and centrifugal torques, dM/dt - 2C is skew-symmetric",
    "nle": "nonLinearEffects(q, v) = C v + g",
    "ddq": "aba(q, v, tau_aba), the solution of M ddq = tau_aba - C v - g",
    "fixed_joints": "a link on a fixed joint is merged into its parent's body (model.joints[].body_*)",
}


def fixture(name, urdf, seed):
    model = pin.buildModelFromUrdf(os.path.join(FIXTURES, "urdf", urdf))
    if model.nq != model.nv:
        sys.exit("%s: nq != nv (a continuous joint?); denoc's fixtures need one coordinate per joint" % name)
    data = model.createData()
    pin.seed(seed)
    rng = np.random.default_rng(seed)
    worst = Worst()
    samples = [sample(model, data, pin.randomConfiguration(model), rng, worst) for _ in range(SAMPLES)]
    return {
        "robot": name,
        "urdf": "urdf/" + urdf,
        "generator": "scripts/pinocchio/gen_fixtures.py with pinocchio %s (Python bindings, PyPI package pin)"
                     % pin.__version__,
        "pinocchio_version": pin.__version__,
        "seed": seed,
        "nq": model.nq,
        "nv": model.nv,
        "joint_names": [model.names[i] for i in range(1, model.njoints)],
        "joint_types": [model.joints[i].shortname() for i in range(1, model.njoints)],
        "gravity": model.gravity.linear,
        "units": "SI: rad, rad/s, rad/s^2, N m, kg m^2",
        "conventions": CONVENTIONS,
        "checks_over_samples": worst.values,
        "model": describe_model(model),
        "samples": samples,
    }


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else FIXTURES
    os.makedirs(out_dir, exist_ok=True)
    for k, (name, urdf) in enumerate(listed_robots()):
        doc = fixture(name, urdf, FIRST_SEED + k)
        path = os.path.join(out_dir, name + ".json")
        with open(path, "w") as f:
            f.write(to_json(doc) + "\n")
        with open(path) as f:
            json.load(f)  # reads back as JSON
        checks = doc["checks_over_samples"]
        print("%-12s nv=%2d  %s" % (name, doc["nv"], "  ".join("%.1e" % x for x in checks.values())))


if __name__ == "__main__":
    main()
