"""The report's reason when the anatomical variation did not run (issue 21 item 6): each
cause gives its own sentence, and ANATOMY=skip is not blamed on a missing remesher."""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.environ["ECGTWIN_SOURCE_DIR"], "pipelines"))
import report  # noqa: E402


def reason(A, anatomy_env=None):
    if anatomy_env is None:
        os.environ.pop("ANATOMY", None)
    else:
        os.environ["ANATOMY"] = anatomy_env
    return report.anatomy_not_run_reason(A)


with tempfile.TemporaryDirectory() as d:
    A = os.path.join(d, "anatomy")
    got = reason(A, "skip")
    assert "skipped by request" in got and "ANATOMY=skip" in got, got
    got = reason(A)
    assert "not available" in got, got
    os.makedirs(os.path.join(A, "halo"))
    got = reason(A)
    assert "`ecgtwin halo` did not finish" in got, got
    open(os.path.join(A, "halo", "halo.json"), "w").write("{}")
    open(os.path.join(A, "axes.json"), "w").write("{}")
    json.dump({"variants": [], "refused": [{"name": "tra-rl+30"}, {"name": "sca-1.2"}]},
              open(os.path.join(A, "plan_study.json"), "w"))
    got = reason(A)
    assert "every variant (2) was refused" in got, got
    json.dump({"variants": [{"name": "x"}]}, open(os.path.join(A, "plan_study.json"), "w"))
    got = reason(A)
    assert "remesh` of the unmoved heart" in got, got
    os.makedirs(os.path.join(A, "v", "ref"))
    open(os.path.join(A, "v", "ref", "model.vtu"), "w").write("")
    got = reason(A)
    assert "variants' ECGs did not finish" in got, got
    assert "skipped by request" in reason(A, "skip")
print("report reasons ok")
