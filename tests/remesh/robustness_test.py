"""Robustness on the synthetic heart-in-torso model (synthetic.py; the committed sample has
no room for a halo, see pipeline_test.py): 20 random combined transformations (translation,
rotations about the three cardiac axes, scaling) within the halo's bounds, seeded; each
variant must be valid and conforming (remesh_check) or refused with exit 1 naming the
clearance. Prints the counts."""
import json, os, sys
import numpy as np
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from remesh_check import run, check_variant, random_move_args, SRC

import synthetic
synthetic.make_model("model.vtu", n=(22, 22, 22), half=(170.0, 170.0, 170.0))
model = "model.vtu"
T, ROT, S = 10.0, 10.0, 1.1
run("halo", model, "--max-translation", T, "--max-rotation", ROT, "--max-scale", S, "--margin", "0",
    "--clearance", "5", "-o", "h", "-q")
run("axes", "h/heart.vtu", "-o", "axes.json", "-q")
rng = np.random.default_rng(5)
ok = refused = 0
worst = 180.0
for i in range(20):
    args = random_move_args(rng, T, ROT, S)
    run("transform", "h/heart.vtu", "--axes", "axes.json", *args, "-o", f"hv{i}.vtu", "-q")
    p = run("remesh", "--halo", "h/halo.json", "--heart", f"hv{i}.vtu", "-o", f"v{i}.vtu", "--json", f"q{i}.json", expect=None)
    if p.returncode == 1:
        assert "clearance" in p.stderr and p.stderr.count("\n") == 1, p.stderr
        refused += 1
        continue
    assert p.returncode == 0, p.stderr
    n, dmin = check_variant("h/outer.vtu", f"hv{i}.vtu", f"v{i}.vtu")
    os.remove(f"hv{i}.vtu")
    worst = min(worst, dmin)
    ok += 1
    os.remove(f"v{i}.vtu")
print(json.dumps({"variants": 20, "valid": ok, "refused": refused, "worst_min_dihedral_deg": worst}))
assert ok + refused == 20 and ok >= 10
