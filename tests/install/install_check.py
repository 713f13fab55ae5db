"""`cmake --install` of this build into a fresh prefix, then what a user and another
project see there: the binary prints the project version; `man ecgtwin-remesh` finds the
installed page and it documents remesh's options; the bash completion offers the verbs
and a verb's options; the docs are there; a consumer project (tests/install/consumer)
finds the libraries with find_package(ecgtwin), builds, and its program gives the known
answers (tet count and volume of a 3×4×5 block written and read back, 12 leads)."""
import os
import re
import shutil
import subprocess
import sys

build = os.environ["ECGTWIN_BUILD_DIR"]
src = os.environ["ECGTWIN_SOURCE_DIR"]
version = os.environ["ECGTWIN_VERSION"]
prefix = os.path.abspath("prefix")
shutil.rmtree(prefix, ignore_errors=True)
shutil.rmtree("consumer-build", ignore_errors=True)


def run(argv, env=None, **kw):
    p = subprocess.run(argv, capture_output=True, text=True, env=env, **kw)
    if p.returncode != 0:
        sys.exit(f"{' '.join(argv)}: exit {p.returncode}\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
    return p.stdout


run(["cmake", "--install", build, "--prefix", prefix])
exe = os.path.join(prefix, "bin", "ecgtwin")
out = run([exe, "--version"]).strip()
assert out == f"ecgtwin {version}", out

# Man pages: one per verb, as the binary lists them.
verbs = re.findall(r"^  ([a-z][a-z0-9-]*) ", run([exe, "--help"]).split("Subcommands:")[1], re.M)
assert len(verbs) >= 15 and "remesh" in verbs, verbs
man1 = os.path.join(prefix, "share", "man", "man1")
pages = sorted(os.listdir(man1))
assert pages == sorted(["ecgtwin.1"] + [f"ecgtwin-{v}.1" for v in verbs]), pages
if shutil.which("man"):
    env = dict(os.environ, MANPATH=os.path.join(prefix, "share", "man"), MANWIDTH="100")
    where = run(["man", "-w", "ecgtwin-remesh"], env=env).strip()
    assert where == os.path.join(man1, "ecgtwin-remesh.1"), where
    text = run(["man", "-P", "cat", "ecgtwin-remesh"], env=env)
    for option in ("--halo", "--heart", "--min-dihedral", "--initial"):
        assert option in text, f"man ecgtwin-remesh lacks {option}"
    assert version in text, "man ecgtwin-remesh does not state the version"

# Bash completion: verbs for the first word, the verb's options after it.
completion = os.path.join(prefix, "share", "bash-completion", "completions", "ecgtwin")
script = f'''source "{completion}"
COMP_WORDS=(ecgtwin rem); COMP_CWORD=1; _ecgtwin; echo "verbs: ${{COMPREPLY[*]}}"
COMP_WORDS=(ecgtwin remesh --min-d); COMP_CWORD=2; _ecgtwin; echo "options: ${{COMPREPLY[*]}}"
COMP_WORDS=(ecgtwin -q); COMP_CWORD=1; _ecgtwin; echo "top: ${{COMPREPLY[*]}}"
'''
env = dict(os.environ, PATH=os.path.join(prefix, "bin") + os.pathsep + os.environ["PATH"])
lines = [line.strip() for line in run(["bash", "-c", script], env=env).splitlines()]
assert lines[0] == "verbs: remesh", lines
assert sorted(lines[1].split()[1:]) == ["--min-dihedral", "--min-dihedral-goal"], lines
assert lines[2] == "top:", lines

for doc in ("README.md", "docs/remesh.md", "docs/howto-own-model.md", "docs/architecture.md"):
    assert os.path.isfile(os.path.join(prefix, "share", "doc", "ecgtwin", doc)), doc
assert os.path.isfile(os.path.join(prefix, "share", "ecgtwin", "meshes", "tiny.vtu"))

# Another project: find_package(ecgtwin) from the installed prefix only.
run(["cmake", "-S", os.path.join(src, "tests", "install", "consumer"), "-B", "consumer-build",
     "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release", f"-DCMAKE_PREFIX_PATH={prefix}"])
run(["cmake", "--build", "consumer-build"])
out = run([os.path.join("consumer-build", "consumer"), "block.vtu"]).split()
assert out[0] == "tets" and int(out[1]) == 6 * 3 * 4 * 5, out
assert abs(float(out[3]) - 30 * 40 * 50) < 1e-6, out
assert out[5] == "12", out
print(f"install: {len(pages)} man pages, completion, docs; consumer of ecgtwin::geometry/analysis built and ran: {' '.join(out)}")
