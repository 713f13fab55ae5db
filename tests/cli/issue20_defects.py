#!/usr/bin/python3
"""Each defect of issue 20 ("no silently wrong result"), reproduced as one named check.
Every check failed on ecgtwin 0.1.0 (crash, wrong exit code, output left behind, input
ignored, ...) and passes now. Inputs are generated here (a lattice heart-torso block, a
synthetic ECG, small surfaces); nothing is read from outside the test's folder.
Environment: ECGTWIN = the binary."""
import json
import math
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "malformed"))
import hostile  # noqa: E402  (the lattice model and surfaces of the hostile-input suite)

EXE = os.environ["ECGTWIN"]
failures, passed = [], []


def run(args, cwd, timeout=120, stdin=None):
    p = subprocess.run([EXE] + args, cwd=cwd, capture_output=True, timeout=timeout, stdin=stdin)
    return p.returncode, p.stdout.decode(errors="replace"), p.stderr.decode(errors="replace")


def check(name, ok, detail=""):
    (passed if ok else failures).append(name + ("" if ok else ": " + detail))


def one_line_naming(err, text):
    lines = [l for l in err.split("\n") if l]
    return len(lines) == 1 and text in lines[0]


def setup(work):
    pts, tets, tags = hostile.lattice_mesh(4)
    # Two layers of endocardium (14) at the bottom of the inner block, to see cv.json merge.
    tags = [14 if t == 1 and min(pts[v][2] for v in tet) == 10.0 else t for tet, t in zip(tets, tags)]
    open(os.path.join(work, "model.vtu"), "w").write(hostile.vtu_text(pts, tets, tags))
    bases = hostile.base_jsons(pts)
    for k, v in bases.items():
        json.dump(v, open(os.path.join(work, k), "w"))
    for k, v in hostile.surface_files().items():
        open(os.path.join(work, k), "wb").write(v)
    open(os.path.join(work, "torso.obj"), "wb").write(hostile.ellipsoid_obj())
    # A synthetic 3-lead ECG: R spikes every 800 ms on a slow baseline with a little noise
    # (no two samples equal by accident), 500 Hz, 10 s.
    rnd = random.Random(20)
    rows = []
    for i in range(5000):
        t = i * 2.0
        r = sum(math.exp(-((t - 400 - 800 * k) / 12.0) ** 2) for k in range(13))
        noise = [rnd.gauss(0, 0.004) for _ in range(3)]
        rows.append((t, 1.2 * r + 0.05 * math.sin(t / 300) + noise[0], 0.9 * r + 0.03 * math.sin(t / 170) + noise[1],
                     -0.3 * r + 0.02 * math.cos(t / 230) + noise[2]))
    open(os.path.join(work, "ecg.csv"), "w").write(
        "time_ms,I,II,III\n" + "".join("%g,%.5f,%.5f,%.5f\n" % row for row in rows))


def wfdb(work, gain):
    n = 3000
    dat = b"".join(struct.pack("<h", int(200 * math.exp(-(((i % 400) - 200) / 6.0) ** 2))) for i in range(n))
    open(os.path.join(work, "g.dat"), "wb").write(dat)
    open(os.path.join(work, "g.hea"), "w").write("g 1 500 %d\ng.dat 16 %s 16 0 0 0 0 II\n" % (n, gain))


def crashes(w):
    ply = hostile.surface_files()["s.ply"].decode()
    pb = bytearray(hostile.surface_files()["sb.ply"])
    at = pb.index(b"end_header\n") + 11 + 6 * 12
    for label, idx in (("out_of_range", 999999), ("negative", -5)):
        open(os.path.join(w, "bad.ply"), "w").write(ply.replace("3 0 2 4", "3 %d 1 2" % idx))
        pb[at:at + 13] = struct.pack("<B3i", 3, idx, 1, 2)
        open(os.path.join(w, "badb.ply"), "wb").write(bytes(pb))
        for f in ("bad.ply", "badb.ply"):
            for args in (["info", f], ["convert", f, "o.vtp"], ["utc", f, "-o", "u.vtp"],
                         ["electrodes", f, "-o", "e.json"],
                         ["anatomy", "--preset", "tiny", "--heart-surface", f, "-o", "a.vtu"]):
                rc, _, err = run(args + ["-q"], w)
                check("ply face index %s (%s) in %s: exit 3 naming the file" % (label, f, args[0]),
                      rc == 3 and one_line_naming(err, f), "exit %d: %s" % (rc, err.strip()[:200]))


def leftovers(w):
    def none_left(name, args, outputs, expect=3):
        for o in outputs:
            if os.path.exists(os.path.join(w, o)):
                os.remove(os.path.join(w, o))
        rc, _, err = run(args + ["-q"], w, timeout=300)
        left = [o for o in outputs if os.path.exists(os.path.join(w, o))]
        tmp = [f for f in os.listdir(w) if ".tmp." in f]
        check(name, rc == expect and not left and not tmp, "exit %d, left %s %s: %s" % (rc, left, tmp, err.strip()[:200]))

    none_left("eikonal --dat nodir/: exit 3, act.vtu not written",
              ["eikonal", "model.vtu", "--stimuli", "stimuli.json", "-o", "act.vtu", "--dat", "nodir/act.dat"],
              ["act.vtu"])
    none_left("leadfield --save-conductivity nodir/: exit 3, lf.json and lf.npy not written",
              ["leadfield", "model.vtu", "--electrodes", "electrodes.json", "-o", "lf.json",
               "--save-conductivity", "nodir/c.json"], ["lf.json", "lf.npy"])
    none_left("beats --mean nodir/: exit 3, summary not written",
              ["beats", "ecg.csv", "-o", "b.json", "--mean", "nodir/m.csv"], ["b.json"])
    none_left("utc --frame nodir/: exit 3, surface not written",
              ["utc", "torso.obj", "-o", "u.vtp", "--frame", "nodir/f.json"], ["u.vtp"])
    rc, _, err = run(["utc", "torso.obj", "-o", "skin.vtp", "-q"], w)
    check("utc of the ellipsoid torso runs", rc == 0, err.strip()[:200])
    none_left("electrodes --perturb --manifest nodir/: exit 3, no set written",
              ["electrodes", "skin.vtp", "-o", "el.json", "--perturb", "--manifest", "nodir/m.json"],
              ["el.json"] + ["el_%s.json" % k for k in ("p1", "p2", "p3", "p4", "p5", "p6")])
    before = set(os.listdir(w))
    rc, _, err = run(["electrodes", "skin.vtp", "-o", "el.json", "--perturb", "-q"], w)
    made = sorted(set(os.listdir(w)) - before)
    check("electrodes --perturb writes its sets and manifest", rc == 0 and "el.json" in made and len(made) >= 3,
          "exit %d, made %s: %s" % (rc, made, err.strip()[:200]))
    for f in made:
        os.remove(os.path.join(w, f))
    # A late failure (no up-front check can see it): sub.nod is a directory. The staging
    # refuses before renaming anything, so sub.vtu and sub.eidx are not left.
    os.makedirs(os.path.join(w, "sub.nod"), exist_ok=True)
    none_left("extract with sub.nod unwritable: exit 3, sub.vtu not written",
              ["extract", "model.vtu", "--tissues", "myocardium", "-o", "sub.vtu"], ["sub.vtu", "sub.eidx", "sub.json"])
    shutil.rmtree(os.path.join(w, "sub.nod"))
    # Older files of the same names are left as they were.
    open(os.path.join(w, "sub.vtu"), "w").write("old")
    os.makedirs(os.path.join(w, "sub.eidx"), exist_ok=True)
    rc, _, _ = run(["extract", "model.vtu", "--tissues", "myocardium", "-o", "sub.vtu", "-q"], w)
    check("a failed extract leaves the older sub.vtu untouched",
          rc == 3 and open(os.path.join(w, "sub.vtu"), "rb").read() == b"old" and not os.path.exists(os.path.join(w, "sub.nod")),
          "exit %d" % rc)
    shutil.rmtree(os.path.join(w, "sub.eidx"))
    os.remove(os.path.join(w, "sub.vtu"))
    rc, _, err = run(["extract", "model.vtu", "--tissues", "myocardium", "-o", "sub.vtu", "-q"], w)
    check("extract succeeds and writes all four outputs", rc == 0 and all(
        os.path.exists(os.path.join(w, f)) for f in ("sub.vtu", "sub.nod", "sub.eidx", "sub.json")), err)


def ignored_inputs(w):
    for label, content, near in (("lung", {"tissues": {"lung": 0.5}}, "lungs"),
                                 ("spleen", {"tissues": {"spleen": 0.5}}, "tissues.spleen"),
                                 ("tisues", {"tisues": {"lungs": -5}}, "tissues"),
                                 ("array", [1, 2], "expected an object"),
                                 ("negative", {"tissues": {"lungs": -5}}, "tissues.lungs"),
                                 ("zero heart", {"heart": {"intra_long": 0}}, "heart.intra_long")):
        json.dump(content, open(os.path.join(w, "c.json"), "w"))
        rc, _, err = run(["leadfield", "model.vtu", "--electrodes", "electrodes.json", "--conductivity", "c.json",
                          "-o", "lf.json", "-q"], w)
        check("conductivity.json %s: exit 3 naming file and %s" % (label, near),
              rc == 3 and one_line_naming(err, "c.json") and near in err, "exit %d: %s" % (rc, err.strip()))
    json.dump({"tissues": {"myocardum": {"fibre": 0.6, "sheet": 0.4, "normal": 0.2}}}, open(os.path.join(w, "v.json"), "w"))
    rc, _, err = run(["eikonal", "model.vtu", "--stimuli", "stimuli.json", "--cv", "v.json", "-o", "a.vtu", "-q"], w)
    check("cv.json unknown tissue: exit 3 naming it and the nearest",
          rc == 3 and one_line_naming(err, "v.json") and "myocardium" in err, "exit %d: %s" % (rc, err.strip()))
    # A cv.json that leaves the endocardium out keeps its default (merge, as conductivity.json).
    json.dump({"tissues": {"myocardium": {"fibre": 0.6, "sheet": 0.4, "normal": 0.2}}}, open(os.path.join(w, "v.json"), "w"))
    json.dump({"tissues": {"myocardium": {"fibre": 0.6, "sheet": 0.4, "normal": 0.2},
                           "endocardium": {"fibre": 2.0, "sheet": 1.0, "normal": 0.5}}}, open(os.path.join(w, "full.json"), "w"))
    r1 = run(["eikonal", "model.vtu", "--stimuli", "stimuli.json", "--cv", "v.json", "-o", "a1.vtu", "--dat", "a1.dat", "-q"], w)
    r2 = run(["eikonal", "model.vtu", "--stimuli", "stimuli.json", "--cv", "full.json", "-o", "a2.vtu", "--dat", "a2.dat", "-q"], w)
    same = r1[0] == 0 and r2[0] == 0 and open(os.path.join(w, "a1.dat")).read() == open(os.path.join(w, "a2.dat")).read()
    check("cv.json without endocardium keeps its default velocities (identical activation)", same,
          "%s %s" % (r1[2].strip()[:200], r2[2].strip()[:200]))
    rc, _, err = run(["beats", "ecg.csv", "--lowpass", "-5"], w)
    check("beats --lowpass -5: exit 2 naming the option", rc == 2 and one_line_naming(err, "--lowpass"),
          "exit %d: %s" % (rc, err.strip()))
    for gain in ("nan/mV", "-1000/mV"):
        wfdb(w, gain)
        rc, _, err = run(["beats", "g.hea", "-q"], w)
        check("WFDB gain %s: exit 3 naming the header" % gain, rc == 3 and one_line_naming(err, "g.hea"),
              "exit %d: %s" % (rc, err.strip()))


def exit_codes(w):
    os.makedirs(os.path.join(w, "dir.vtu"), exist_ok=True)
    os.makedirs(os.path.join(w, "DIR"), exist_ok=True)
    os.makedirs(os.path.join(w, "DIR.hea"), exist_ok=True)
    for args, named in ((["info", "dir.vtu"], "dir.vtu"), (["tags", "--tags", "DIR"], "DIR"),
                        (["leadfield", "model.vtu", "--electrodes", "DIR", "-o", "lf.json"], "DIR"),
                        (["beats", "DIR.hea"], "DIR.hea")):
        rc, _, err = run(args + ["-q"], w)
        check("directory as input (%s): exit 3 naming it" % args[0], rc == 3 and one_line_naming(err, named),
              "exit %d: %s" % (rc, err.strip()))
    for fname, key in (("conductivity.json", "tissues.lungs"), ("cv.json", "tissues.myocardium.fibre"),
                       ("tags.json", "torso"), ("electrodes.json", "electrodes.xyz")):
        text = json.dumps(json.load(open(os.path.join(w, fname))))
        if fname == "conductivity.json":
            bad = text.replace("0.06", "1e999")
        elif fname == "cv.json":
            bad = text.replace("0.6", "1e999")
        elif fname == "tags.json":
            bad = text.replace("[12]", "[1e999]")
        else:
            bad = text.replace("[0.0,", "[1e999,", 1)
        open(os.path.join(w, "o_" + fname), "w").write(bad)
        cmd = {"conductivity.json": ["leadfield", "model.vtu", "--electrodes", "electrodes.json", "--conductivity", "F", "-o", "lf.json"],
               "cv.json": ["eikonal", "model.vtu", "--stimuli", "stimuli.json", "--cv", "F", "-o", "a.vtu"],
               "tags.json": ["tags", "--tags", "F"],
               "electrodes.json": ["leadfield", "model.vtu", "--electrodes", "F", "-o", "lf.json"]}[fname]
        rc, _, err = run([("o_" + fname) if a == "F" else a for a in cmd] + ["-q"], w)
        check("1e999 in %s: exit 3 naming the file and key" % fname,
              rc == 3 and one_line_naming(err, "o_" + fname) and key.split(".")[0] in err and "internal" not in err,
              "exit %d: %s" % (rc, err.strip()))
    rc, _, err = run(["eikonal", "model.vtu", "--stimuli", "missing.json", "-o", "a.vtu"], w)
    check("missing file named by an option: exit 3, one line naming option and file",
          rc == 3 and one_line_naming(err, "missing.json") and "--stimuli" in err, "exit %d: %s" % (rc, err.strip()))
    rc, _, err = run(["info", "missing.vtu"], w)
    check("missing positional input: exit 3", rc == 3 and one_line_naming(err, "missing.vtu"), "exit %d" % rc)
    rc, _, err = run(["convrt", "a.vtu", "b.vtu"], w)
    check("unknown verb: exit 2, names it and suggests convert",
          rc == 2 and one_line_naming(err, "convrt") and "convert" in err, "exit %d: %s" % (rc, err.strip()))
    rc, _, err = run(["convert", "model.vtu", "out.vtu", "--acsii"], w)
    check("unknown option: exit 2, suggests --ascii", rc == 2 and one_line_naming(err, "--ascii"),
          "exit %d: %s" % (rc, err.strip()))
    open(os.path.join(w, "noext"), "w").write("x")
    rc, _, err = run(["convert", "noext", "out.vtu"], w)
    check("no extension: says so (not \"format '.'\")", rc == 2 and "'.'" not in err and "extension" in err,
          "exit %d: %s" % (rc, err.strip()))
    # A zero fibre: the same exit code (3, naming the mesh) in leadfield and eikonal.
    text = open(os.path.join(w, "model.vtu")).read()
    head, tail = text.split('Name="fibre" NumberOfComponents="3" format="ascii">\n', 1)
    values, rest = tail.split("\n", 1)  # every fibre zero, so that the heart tets have one
    zero = head + 'Name="fibre" NumberOfComponents="3" format="ascii">\n' + \
        " ".join("0" for _ in values.split()) + "\n" + rest
    open(os.path.join(w, "zf.vtu"), "w").write(zero)
    r1 = run(["leadfield", "zf.vtu", "--electrodes", "electrodes.json", "-o", "lf.json", "-q"], w)
    r2 = run(["eikonal", "zf.vtu", "--stimuli", "stimuli.json", "-o", "a.vtu", "-q"], w)
    check("zero fibre: leadfield and eikonal both exit 3 naming the mesh",
          r1[0] == 3 and r2[0] == 3 and one_line_naming(r1[2], "zf.vtu") and one_line_naming(r2[2], "zf.vtu"),
          "leadfield %d %s / eikonal %d %s" % (r1[0], r1[2].strip()[:150], r2[0], r2[2].strip()[:150]))
    # A FIFO input is refused unopened: a one-shot writer would otherwise hang.
    fifo = os.path.join(w, "pipe.vtu")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    start = time.time()
    try:
        rc, _, err = run(["info", "pipe.vtu"], w, timeout=30)
    except subprocess.TimeoutExpired:
        rc, err = -1, "timed out"
    check("FIFO input: exit 3 at once, naming it", rc == 3 and one_line_naming(err, "pipe.vtu") and time.time() - start < 20,
          "exit %d: %s" % (rc, err.strip()))


def unreadable_writes(w):
    pts, tets, tags = hostile.lattice_mesh(2)
    tets = [list(t) for t in tets]
    tets[0][1] = tets[0][0]
    open(os.path.join(w, "rep.vtu"), "w").write(hostile.vtu_text(pts, tets, tags))
    for out in ("rep.elem", "rep.msh", "rep.mesh"):
        rc, _, err = run(["convert", "rep.vtu", out, "-q"], w)
        check("tet with a repeated node to %s: exit 3, nothing written" % out,
              rc == 3 and one_line_naming(err, out) and not os.path.exists(os.path.join(w, out)),
              "exit %d: %s" % (rc, err.strip()))
    run(["convert", "model.vtu", "bin.vtu", "-q"], w)
    data = open(os.path.join(w, "bin.vtu"), "rb").read()
    bad = []
    for cut in range(2, 31):  # 1 byte is only the final newline: the file is still whole
        open(os.path.join(w, "cut.vtu"), "wb").write(data[:-cut])
        rc, _, err = run(["info", "cut.vtu", "-q"], w)
        if rc != 3 or not one_line_naming(err, "cut.vtu"):
            bad.append(cut)
    check("VTU cut by 2..30 bytes (into its closing tags): exit 3 every time", not bad, "accepted cuts: %s" % bad)


def bounded_memory(w):
    run(["leadfield", "model.vtu", "--electrodes", "electrodes.json", "-o", "lf.json", "-q"], w)
    run(["eikonal", "model.vtu", "--stimuli", "stimuli.json", "-o", "act.vtu", "-q"], w)
    # This model has no transmural coordinate: the AP model without its transmural gradient.
    with open(os.path.join(w, "ap_flat.json"), "w") as f:
        f.write('{"units": {"transmural_ms": "ms"}, "transmural_ms": 0}')
    for d in ("1e6", "1e7"):
        start = time.time()
        rc, _, err = run(["ecg", "--weights", "lf.json", "--activation", "act.vtu", "--ap", "ap_flat.json", "--duration", d,
                          "-o", "e.csv"], w)
        check("ecg --duration %s refused up front with the estimate" % d,
              rc == 2 and one_line_naming(err, "GB") and time.time() - start < 30 and not os.path.exists(os.path.join(w, "e.csv")),
              "exit %d in %.1f s: %s" % (rc, time.time() - start, err.strip()[:200]))
    rc, _, err = run(["ecg", "--weights", "lf.json", "--activation", "act.vtu", "--ap", "ap_flat.json", "--duration", "600",
                      "-o", "e.csv", "-q"], w)
    check("ecg --duration 600 still runs", rc == 0 and os.path.exists(os.path.join(w, "e.csv")), err.strip()[:200])


def smaller(w):
    rc, out, err = run(["tags"], w)
    try:
        ok = rc == 0 and json.loads(out)["myocardium"] == [1]
    except Exception:
        ok = False
    check("tags without -o prints the JSON table", ok, out[:100])
    internals = []
    _, verbs_help, _ = run(["--help"], w)
    verbs = [l.split()[0] for l in verbs_help.split("Subcommands:")[-1].split("\n") if l.strip()]
    for v in verbs:
        _, h, _ = run([v, "--help"], w)
        for bad in ("ENUM:", "value in {", "{false}", "{true}", "1.79769e+308", "1e+09", "=["):
            if bad in h:
                internals.append("%s: %s" % (v, bad))
    check("help texts show no parser internals (%d verbs)" % len(verbs), not internals and len(verbs) > 15,
          ", ".join(internals))
    rc, _, err = run(["info", "model.vtu", "--threads", "-1"], w)
    check("--threads -1: exit 2, a short plain message", rc == 2 and one_line_naming(err, "--threads") and len(err) < 200
          and "308" not in err, err.strip())
    for v in ("convert", "extract", "tags"):
        _, h, _ = run([v, "--help"], w)
        check("%s takes --json, --seed and --threads" % v, all(f in h for f in ("--json", "--seed", "--threads")), h[-300:])
    _, h, _ = run(["extract", "--help"], w)
    check("extract --help names the files it writes", "sub.nod" in h and "OUT-base" not in h, h[:400])
    # openCARP text round trip: µm text; each coordinate back within 2 ulp of the original.
    rnd = random.Random(20)
    pts, tets, tags = hostile.lattice_mesh(2)
    pts = [tuple(c + rnd.uniform(-3, 3) for c in p) for p in pts]
    open(os.path.join(w, "r.vtu"), "w").write(hostile.vtu_text([tuple(repr(c) for c in p) for p in pts], tets, tags))
    run(["convert", "r.vtu", "r.elem", "-q"], w)
    run(["convert", "r.elem", "back.vtu", "--ascii", "-q"], w)
    text = open(os.path.join(w, "back.vtu")).read()
    block = text.split('Name="Points" NumberOfComponents="3" format="ascii">')[1].split("</DataArray>")[0]
    back = [float(x) for x in block.split()]
    orig = [c for p in pts for c in p]
    worst = max(abs(a - b) / (math.ulp(b) or 1) for a, b in zip(back, orig)) if len(back) == len(orig) else 1e9
    check("openCARP text round trip within 2 ulp per coordinate (docs say so)", worst <= 2, "worst %g ulp" % worst)
    # The sheet of a legacy .vtk is seen by VTK's reader with its defaults.
    run(["convert", "model.vtu", "m.vtk", "-q"], w)
    probe = ("import vtk,sys\nr=vtk.vtkUnstructuredGridReader();r.SetFileName(sys.argv[1]);r.Update()\n"
             "cd=r.GetOutput().GetCellData();print(cd.GetArray('sheet') is not None, cd.GetArray('fibre') is not None)")
    p = subprocess.run(["/usr/bin/python3", "-c", probe, os.path.join(w, "m.vtk")], capture_output=True, text=True)
    check("legacy .vtk: VTK's reader sees fibre and sheet with its defaults", p.stdout.strip() == "True True",
          p.stdout + p.stderr[-200:])
    # beats: a constant tail at the minimum is not clipping; an implausible lead is flagged.
    rows = [l.split(",") for l in open(os.path.join(w, "ecg.csv")).read().split("\n")[1:] if l]
    lo = min(float(r[2]) for r in rows)
    for r in rows[-56:]:
        r[2] = "%.5f" % lo
    for r in rows:
        r[3] = "%.5f" % (float(r[3]) * 30)  # III swings about -9 .. +1 mV
    open(os.path.join(w, "tail.csv"), "w").write("time_ms,I,II,III\n" + "".join(",".join(r) + "\n" for r in rows))
    rc, out, err = run(["beats", "tail.csv", "--json"], w)
    check("beats: a constant 56-sample tail at the minimum does not exclude lead II",
          rc == 0 and "lead II saturated" not in err and "lead II " not in err.replace("lead II I", ""), err.strip()[:300])
    check("beats: a lead with > 5 mV peak to peak is flagged by name", rc == 0 and "lead III implausible amplitude" in err,
          err.strip()[:300])


def main():
    work = tempfile.mkdtemp(prefix="ecgtwin_issue20_")
    setup(work)
    for part in (crashes, leftovers, ignored_inputs, exit_codes, unreadable_writes, bounded_memory, smaller):
        try:
            part(work)
        except Exception as e:  # a part that cannot run is a failure, not a skip
            failures.append("%s: raised %r" % (part.__name__, e))
    shutil.rmtree(work, ignore_errors=True)
    for p in passed:
        print("ok   " + p)
    for f in failures:
        print("FAIL " + f)
    print("%d of %d checks passed" % (len(passed), len(passed) + len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
