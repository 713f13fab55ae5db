#!/usr/bin/python3
"""Give the active nodes that no stimulus reached (eikonal --allow-unreached leaves them
NaN) the activation time of the nearest reached active node, so that `ecgtwin ecg` can use
the activation. Meant for the few-node endocardial islands of the generated sample
anatomies (connected to the rest of the muscle only through passive tissue); the count is
printed on stderr and stored as field data `filled_nodes`. Active = nodes of tets whose
tag is in --active-tags (default 1,14: myocardium, endocardium of the default tag table).
Usage: fill_unreached.py act_raw.vtu -o act.vtu [--active-tags 1,14] [--max-fraction 0.01]"""
import argparse
import os
import sys

import meshio
import numpy as np
from scipy.spatial import cKDTree


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("input")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--active-tags", default="1,14")
    ap.add_argument("--max-fraction", type=float, default=0.01,
                    help="refuse (exit 1) when more than this fraction of active nodes is unreached")
    a = ap.parse_args()
    m = meshio.read(a.input)
    T = np.asarray(m.point_data["activation"], dtype=float).ravel().copy()
    tags = np.concatenate([np.asarray(d).ravel() for d in m.cell_data["tag"]])
    cells = np.concatenate([c.data for c in m.cells if c.type == "tetra"])
    active_tags = [int(x) for x in a.active_tags.split(",")]
    active = np.zeros(len(T), dtype=bool)
    active[cells[np.isin(tags, active_tags)].ravel()] = True
    missing = active & ~np.isfinite(T)
    reached = active & np.isfinite(T)
    n = int(missing.sum())
    if n > a.max_fraction * max(1, int(active.sum())):
        sys.exit(f"fill_unreached: {a.input}: {n} of {int(active.sum())} active nodes unreached "
                 f"(more than {a.max_fraction:.1%}): not filling")
    if n:
        idx = np.flatnonzero(reached)
        _, k = cKDTree(m.points[idx]).query(m.points[missing])
        T[missing] = T[idx[k]]
        print(f"fill_unreached: {a.input}: {n} unreached active node(s) take the time of the "
              f"nearest reached node", file=sys.stderr)
    m.point_data["activation"] = T
    m.field_data["filled_nodes"] = np.array([n])
    tmp = a.output + ".tmp.vtu"
    meshio.write(tmp, m, binary=True)
    os.replace(tmp, a.output)


if __name__ == "__main__":
    main()
