#!/usr/bin/env python3
"""Derives postural synergies of a hand from the grasps the solver itself finds.

Method (docs/hand-format.md, "synergies"): the template problem (free reference hand) is
solved on a family of objects (ellipsoids around the template's own: scaled, and each axis
stretched or shrunk); the reference configurations q_r of every feasible grasp, each object's grasps weighted
equally, are centred on their mean, and the principal directions of the joint-stiffness-
weighted deviations K^(1/2) (q_r - mean) are the synergy columns, most variance first, mapped
back to joint space and normalised to unit length. A column's range is the span of the
grasps' coordinates along it, widened by half on each side. The result is printed as the
sidecar's "synergies" object (JSON), with the share of the variance each column explains.

  PYTHONPATH=build/python python3 scripts/derive_synergies.py \\
      --template resources/problems/example2.json --count 3 > synergies.json
"""
import argparse
import copy
import json
import pathlib
import sys

import numpy as np

import prehensile


def objects_around(template_object):
    """Ellipsoids (ellipses for a planar template) around the template's: scaled whole, and
    each axis stretched or shrunk."""
    kind = template_object.get("type", "ellipsoid")
    if kind not in ("ellipse", "ellipsoid"):
        sys.exit(f"derive_synergies: the template's object must be an ellipse or ellipsoid, got {kind}")
    axes = np.array(template_object["semi_axes"], dtype=float)
    shapes = [axes * s for s in (0.75, 0.9, 1.0, 1.15)]
    for k in range(len(axes)):
        for s in (0.8, 1.25):
            a = axes.copy()
            a[k] *= s
            shapes.append(a)
    return [{"type": kind, "semi_axes": [round(float(x), 2) for x in a]} for a in shapes]


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--template", type=pathlib.Path, required=True)
    p.add_argument("--count", type=int, default=3, help="synergies to keep (default 3)")
    p.add_argument("--starts", type=int, default=24, help="starts per object (default 24)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=0)
    a = p.parse_args(argv)

    template = json.loads(a.template.read_text())
    template.pop("synergies", None)
    base_dir = a.template.parent
    samples, weights, names, used = [], [], None, 0
    for k, obj in enumerate(objects_around(template["object"])):
        doc = copy.deepcopy(template)
        doc["object"] = obj
        problem = prehensile.problem_from_dict(doc, base_dir)
        result = prehensile.solve(problem, starts=a.starts, seed=a.seed + k, threads=a.threads,
                                  diagnose=False)
        grasps = [s for s in result.solutions if s.feasible]
        print(f"{json.dumps(obj)}: {len(grasps)} feasible grasps", file=sys.stderr)
        used += 1 if grasps else 0
        for s in grasps:
            samples.append(np.asarray(s.q_r))
            weights.append(1.0 / len(grasps))
        names = problem.dof_names
    if len(samples) < a.count + 1:
        sys.exit(f"derive_synergies: {len(samples)} feasible grasps, too few for {a.count} synergies")
    Q = np.array(samples)
    w = np.array(weights) / sum(weights)
    mean = w @ Q
    ks = template.get("joint_stiffness", 1.0)  # a map by joint, a list in dof order, or a number
    stiffness = np.array([ks[n] for n in names] if isinstance(ks, dict)
                         else ks if isinstance(ks, list) else [ks] * len(names), dtype=float)
    root_k = np.sqrt(stiffness / stiffness.mean())
    D = (Q - mean) * root_k * np.sqrt(w)[:, None]
    _, sv, vt = np.linalg.svd(D, full_matrices=False)
    variance = sv**2 / np.sum(sv**2)
    columns = []
    for j in range(a.count):
        col = vt[j] / root_k
        col /= np.linalg.norm(col)
        # A sign that closes the hand: most of the column's weight flexes (positive angles).
        if col.sum() < 0:
            col = -col
        z = (Q - mean) @ col
        lo, hi = z.min(), z.max()
        pad = 0.5 * (hi - lo)
        columns.append({
            "name": f"synergy {j + 1}",
            "joints": {n: round(float(c), 6) for n, c in zip(names, col) if abs(c) > 1e-6},
            "range": [round(float(lo - pad), 4), round(float(hi + pad), 4)],
        })
        print(f"synergy {j + 1}: {100 * variance[j]:.1f} % of the variance", file=sys.stderr)
    out = {
        "method": (f"principal components of the reference configurations of {len(samples)} "
                   f"feasible grasps found by the solver (scripts/derive_synergies.py, "
                   f"{a.starts} starts, seed {a.seed}) on {used} {template['object']['type']}s around "
                   f"{a.template.name}'s object (scaled, and each axis stretched or shrunk), "
                   f"each object weighted equally, deviations weighted by the joint "
                   f"stiffness; explained variance "
                   + ", ".join(f"{100 * v:.0f} %" for v in variance[:a.count])),
        "mean": {n: round(float(v), 6) for n, v in zip(names, mean)},
        "columns": columns,
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main(sys.argv[1:])
