#!/usr/bin/python3
"""Renumber a model's stimuli.json onto a heart submesh (e.g. the halo's heart.vtu): every
site's node ids are mapped to the submesh nodes at the same position (exact match, the
submesh's points are copies of the model's); centre/radius are kept. A site none of whose
nodes is on the submesh is an error. Usage:
  heart_stimuli.py MODEL.vtu stimuli.json HEART.vtu -o heart_stimuli.json"""
import argparse
import json
import os
import sys

import meshio
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("model")
    ap.add_argument("stimuli")
    ap.add_argument("heart")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    P = meshio.read(a.model).points
    H = meshio.read(a.heart).points
    index = {tuple(p): i for i, p in enumerate(np.asarray(H, dtype=float))}
    st = json.load(open(a.stimuli))
    for site in st["sites"]:
        if "nodes" not in site:
            continue
        mapped = [index[tuple(P[n])] for n in site["nodes"] if tuple(P[n]) in index]
        if not mapped:
            sys.exit(f"heart_stimuli: {a.stimuli}: site {site.get('name', '?')} has no node on {a.heart}")
        site["nodes"] = mapped
    st["nodes_refer_to"] = os.path.basename(a.heart)
    tmp = a.output + ".tmp"
    with open(tmp, "w") as f:
        json.dump(st, f, indent=1)
    os.replace(tmp, a.output)


if __name__ == "__main__":
    main()
