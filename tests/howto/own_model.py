"""docs/howto-own-model.md, step by step: the sample model handed over as openCARP files
(.pts in µm, .elem, .lon) with its own tag numbers (every tag renumbered, two tags per
tissue for the myocardium) and a tags.json naming them; the chain eikonal → utc →
electrodes → leadfield → ecg on it must give the ECG of the same chain on the original
model with the default numbering (to the precision of the .pts text), and a tag the
table does not name must be refused by leadfield."""
import csv
import json
import os
import subprocess
import sys

exe = os.environ["ECGTWIN"]
src = os.environ["ECGTWIN_SOURCE_DIR"]
tiny = os.path.join(src, "meshes", "tiny.vtu")
stimuli = os.path.join(src, "meshes", "tiny_stimuli.json")


def run(*args, expect=0):
    p = subprocess.run([exe, *args], capture_output=True, text=True)
    if p.returncode != expect:
        sys.exit(f"ecgtwin {' '.join(args)}: exit {p.returncode} (expected {expect})\n{p.stderr}")
    return p


def chain(model, out, tags=()):
    os.makedirs(out, exist_ok=True)
    run("eikonal", model, *tags, "--stimuli", stimuli, "-o", f"{out}/act.vtu", "-q")
    run("utc", model, *tags, "-o", f"{out}/utc.vtp", "-q")
    run("electrodes", f"{out}/utc.vtp", "-o", f"{out}/el.json", "-q")
    run("leadfield", model, *tags, "--electrodes", f"{out}/el.json", "-o", f"{out}/lf.json", "-q")
    run("ecg", "--weights", f"{out}/lf.json", "--activation", f"{out}/act.vtu", "--ap", "ap_flat.json",
        "-o", f"{out}/ecg.csv", "-q")
    with open(f"{out}/ecg.csv") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(v) for v in r] for r in rows[1:]]


# The model as another tool would hand it over: openCARP files, its own numbers.
run("convert", tiny, "own.elem", "-q")
run("tags", "-o", "default_tags.json", "-q")
with open("default_tags.json") as f:
    default = {k: v for k, v in json.load(f).items() if k != "units"}
new_number = {}
for name, numbers in default.items():
    for n in numbers:
        new_number[n] = 100 + 7 * n
with open("own.elem") as f:
    lines = f.read().splitlines()
count = int(lines[0])
renumbered = [lines[0]]
for i, line in enumerate(lines[1:count + 1]):
    parts = line.split()
    tag = new_number[int(parts[5])]
    if int(parts[5]) == default["myocardium"][0] and i % 2:
        tag = 999  # the myocardium in two tags, as meshes from segmentations often are
    renumbered.append(" ".join(parts[:5] + [str(tag)]))
with open("own.elem", "w") as f:
    f.write("\n".join(renumbered) + "\n")
own_tags = {"units": "none"}
for name, numbers in default.items():
    own_tags[name] = [new_number[n] for n in numbers] + ([999] if name == "myocardium" else [])
with open("own_tags.json", "w") as f:
    json.dump(own_tags, f)

# openCARP files carry no point data, so no transmural coordinate: the AP model's
# transmural gradient is set to 0 (docs/howto-own-model.md, step 5), for both chains.
with open("ap_flat.json", "w") as f:
    json.dump({"units": {"transmural_ms": "ms"}, "transmural_ms": 0}, f)
header_ref, ref = chain(tiny, "reference")
header_own, own = chain("own.elem", "own", ("--tags", "own_tags.json"))
assert header_ref == header_own and len(ref) == len(own), (header_ref, header_own)
peak = max(abs(v) for r in ref for v in r[1:])
worst = max(abs(a - b) for ra, rb in zip(ref, own) for a, b in zip(ra[1:], rb[1:]))
assert peak > 0.05, f"the reference ECG is flat ({peak} mV)"
assert worst <= 1e-3 * peak, f"own-tag openCARP chain differs from the reference: {worst} mV of {peak} mV"

# A tag the table does not name: the lead field cannot give it a conductivity.
del own_tags["lungs"]
with open("missing_tags.json", "w") as f:
    json.dump(own_tags, f)
p = run("leadfield", "own.elem", "--tags", "missing_tags.json", "--electrodes", "own/el.json",
        "-o", "missing_lf.json", "-q", expect=1)
assert "tag 149" in p.stderr, p.stderr
assert len(p.stderr.strip().splitlines()) == 1 and not os.path.exists("missing_lf.json"), p.stderr
print(f"own model (openCARP, own tags): ECG within {worst:.2e} mV of the reference (peak {peak:.3f} mV)")

# Without the ap.json the own model's ECG is refused (no transmural coordinate), one line.
p = run("ecg", "--weights", "own/lf.json", "--activation", "own/act.vtu", "-o", "own_default.csv", "-q",
        expect=1)
assert "transmural" in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr
assert not os.path.exists("own_default.csv")
