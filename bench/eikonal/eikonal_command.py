#!/usr/bin/env python3
"""The whole `ecgtwin eikonal` command on a heart (read, activation, breakthrough sites,
write), timed from outside: one JSON document on stdout with, per binary and run, the
wall and CPU seconds of the process (user + system, from the kernel's accounting of the
child), its peak memory, and the activation seconds the command prints ("N rounds, S s":
compute_activation's wall time). Huge pages as the binary chooses (on unless
GLIBC_TUNABLES says otherwise), and with --small-pages also with them off. With
--before BIN a second binary runs interleaved with the first (e.g. main's), and the
medians' ratios are printed. Outputs of each binary are compared byte for byte.

Usage (the paper heart: docs/paper_resolution.md, `anatomy --preset paper --seed 1`,
`halo`, `stimuli`):
  /usr/bin/python3 bench/eikonal/eikonal_command.py --ecgtwin build/apps/ecgtwin \\
      --heart halo/heart.vtu --stimuli heart_stimuli.json [--before OLD] [--repeat 3] \\
      [--threads 2] [--small-pages]
"""
import argparse, filecmp, json, os, re, resource, statistics, subprocess, sys, tempfile, time


def one_run(exe, heart, stimuli, threads, out, env):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    p = subprocess.run([exe, "eikonal", heart, "--stimuli", stimuli, "--threads", str(threads), "-o", out],
                       capture_output=True, text=True, env=env)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.exit(f"{exe}: exit {p.returncode}: {p.stderr.strip()}")
    m = re.search(r"(\d+) rounds, ([0-9.eE+-]+) s", p.stderr)
    return {"wall_s": wall, "cpu_s": (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
            "user_s": after.ru_utime - before.ru_utime, "system_s": after.ru_stime - before.ru_stime,
            "peak_rss_mb": after.ru_maxrss / 1024, "activation_s": float(m.group(2)) if m else None,
            "rounds": int(m.group(1)) if m else None}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ecgtwin", required=True)
    ap.add_argument("--before")
    ap.add_argument("--heart", required=True)
    ap.add_argument("--stimuli", required=True)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--small-pages", action="store_true")
    a = ap.parse_args()
    env = {k: v for k, v in os.environ.items() if k != "GLIBC_TUNABLES"}
    cases = [("now", a.ecgtwin, env)]
    if a.small_pages:
        cases.append(("now_small_pages", a.ecgtwin, dict(env, GLIBC_TUNABLES="glibc.malloc.hugetlb=0")))
    if a.before:
        cases.append(("before", a.before, env))
    runs = {name: [] for name, _, _ in cases}
    with tempfile.TemporaryDirectory() as d:
        for r in range(a.repeat):
            for name, exe, e in cases:
                runs[name].append(one_run(exe, a.heart, a.stimuli, a.threads, os.path.join(d, f"{name}.vtu"), e))
        same = {name: filecmp.cmp(os.path.join(d, "now.vtu"), os.path.join(d, f"{name}.vtu"), shallow=False)
                for name, _, _ in cases}
    med = {name: {k: statistics.median(x[k] for x in rs) for k in ("wall_s", "cpu_s", "activation_s")}
           for name, rs in runs.items()}
    doc = {"heart": a.heart, "threads": a.threads, "repeat": a.repeat, "load_average": os.getloadavg(),
           "binaries": {name: exe for name, exe, _ in cases}, "runs": runs, "median": med,
           "output_identical_to_now": same}
    if a.before:
        doc["ratio_now_over_before"] = {k: med["now"][k] / med["before"][k] for k in ("wall_s", "cpu_s", "activation_s")}
    json.dump(doc, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
