"""The certification bench (`railfmu bench`, monograph 10.1) run as a user would, its
results folders, its FMI Cross-Check files replayed by fmpy, and the fmpy replay of a
car-collision test."""

import json
import os
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import ROOT, fmu_path
from replay_collision import TOLERANCE, replay

BINARY = os.path.join(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"), "release", "railfmu")
PNG = b"\x89PNG\r\n\x1a\n"


def bench(*args, timeout=300):
    if not os.path.exists(BINARY):
        pytest.fail(f"{BINARY} missing: run `cargo build --release -p railfmu-bench` first")
    return subprocess.run([BINARY, "bench", *map(str, args), "--quiet"], capture_output=True, text=True, timeout=timeout)


def test_collision_replayed_through_fmpy_agrees_to_1e9(tmp_path):
    out = tmp_path / "collision"
    r = bench("collision", fmu_path("DraftGear_Sh2V_RunIn"), "-o", out, "--v-start", 1.0, "--v-step", 0.5, "--p-stop", 2.2e6)
    assert r.returncode == 0, r.stderr
    worst, rows = replay(out)
    print(f"{len(rows)} impacts replayed, largest relative difference {worst:.1e}")
    assert len(rows) >= 5 and worst <= TOLERANCE


def test_a_gear_run_in_before_the_collisions_is_replayed_from_its_saved_state(tmp_path):
    """Line 2785: the bench runs an as-delivered gear in (0.5 MJ of drops) and starts every
    impact from that specimen, whose FMU state it writes; fmpy deserializes it into its
    own instance and replays the impacts to 1e-9."""
    out = tmp_path / "collision"
    r = bench("collision", fmu_path("DraftGear_Sh2V_AsDelivered"), "-o", out, "--v-start", 1.0, "--v-step", 0.5, "--p-stop", 2.2e6)
    assert r.returncode == 0, r.stderr
    results = json.loads((out / "results.json").read_text())
    assert results["config"]["test_state"] == "test_gear_state.fmustate" and (out / "test_gear_state.fmustate").stat().st_size > 0
    worst, rows = replay(out)
    print(f"{len(rows)} impacts of the run-in specimen replayed, largest relative difference {worst:.1e}")
    assert len(rows) >= 3 and worst <= TOLERANCE


@pytest.mark.parametrize("procedure,model,extra,plots", [
    ("static", "DraftGear_Sh2V_RunIn", ["--hold", 20], ["force_stroke.png"]),
    ("drop-hammer", "DraftGear_Sh2V_AsDelivered", [], ["force_stroke.png", "energy_force.png"]),
    ("collision", "DraftGear_PMK110A_RunIn", ["--v-step", 0.55], ["force_stroke.png", "energy_force.png", "force_speed.png"]),
    ("damper", "HydraulicDamper", ["--bleed", 2], ["pv.png", "ps.png"]),
    ("endurance", "DraftGear_Sh2V_RunIn", ["--scale", 0.005], ["temperature.png", "energy.png", "force_stroke.png"]),
])
def test_each_procedure_writes_its_results_folder(tmp_path, procedure, model, extra, plots):
    out = tmp_path / procedure
    r = bench(procedure, fmu_path(model), "-o", out, *extra)
    assert r.returncode == 0, r.stderr
    results = json.loads((out / "results.json").read_text())
    assert results["procedure"] == procedure and results["model"] == model
    assert results["figures"] and all(f["unit"] is not None for f in results["figures"].values())
    assert (out / "report.md").read_text().startswith("# ")
    for p in plots:
        assert (out / p).read_bytes()[:8] == PNG, p
    for f in results["files"]:
        assert (out / f).exists(), f
    for suffix in ("_in.csv", "_ref.csv", "_ref.opt"):
        assert (out / "crosscheck" / f"{model}{suffix}").exists()


@pytest.mark.parametrize("procedure,model,extra", [
    ("static", "DraftGear_Sh2V_RunIn", ["--hold", 10]),
    ("drop-hammer", "DraftGear_Sh2V_AsDelivered", []),
    ("collision", "DraftGear_PMK110A_RunIn", ["--v-step", 0.55]),
    ("damper", "HydraulicDamper", ["--bleed", 2]),
    ("endurance", "DraftGear_Sh2V_RunIn", ["--scale", 0.005]),
])
def test_crosscheck_files_replay_in_fmpy(tmp_path, procedure, model, extra):
    """Another tool replaying <Model>_in.csv from StartTime with the .opt step size and the
    ReadMe's parameters reproduces <Model>_ref.csv, point for point (the Cross-Check
    rules: both files on the same time points, from StartTime to StopTime)."""
    out = tmp_path / procedure
    r = bench(procedure, fmu_path(model), "-o", out, *extra)
    assert r.returncode == 0, r.stderr
    xc = out / "crosscheck"
    opt = dict(line.split(",") for line in (xc / f"{model}_ref.opt").read_text().split())
    inputs = np.genfromtxt(xc / f"{model}_in.csv", delimiter=",", names=True, deletechars="")
    ref = np.genfromtxt(xc / f"{model}_ref.csv", delimiter=",", names=True, deletechars="")
    assert np.array_equal(inputs["time"], ref["time"]), "the same time points in _in.csv and _ref.csv"
    start, stop, step = float(opt["StartTime"]), float(opt["StopTime"]), float(opt["StepSize"])
    assert ref["time"][0] == start and abs(ref["time"][-1] - stop) <= 1e-9 * max(1.0, stop)
    params = json.loads((out / "results.json").read_text())["parameters"]
    for k in params:
        assert f"`{k}` = " in (xc / "ReadMe.md").read_text()
    md = read_model_description(str(fmu_path(model)))
    ints = {v.name for v in md.modelVariables if v.type in ("Integer", "Enumeration")}
    res = simulate_fmu(str(fmu_path(model)), start_time=start, stop_time=stop, step_size=step, output_interval=step,
                       start_values={k: (int(v) if k in ints else v) for k, v in params.items()}, input=inputs, output=["S"])
    assert len(res) == len(ref), f"fmpy gave {len(res)} points, the reference has {len(ref)}"
    scale = np.max(np.abs(ref["S"]))
    err = np.max(np.abs(res["S"] - ref["S"])) / scale
    print(f"{procedure}: {len(ref)} points, largest difference {err:.1e} of the peak force {scale / 1e3:.1f} kN")
    assert err < 1e-4


def test_rejects_an_fmu_without_the_coupling_interface(tmp_path):
    r = bench("static", fmu_path("InclinedDamper"), "-o", tmp_path / "x", timeout=60)
    assert r.returncode == 1
    assert "does not follow the coupling interface" in r.stderr and "input `q`" in r.stderr and "input `v`" in r.stderr, r.stderr


@pytest.mark.parametrize("args,message", [
    (["--set", "eta=1.5"], "eta = 1.5"),
    (["--set", "no_such=1"], "no variable `no_such`"),
    (["--set", "S=1"], "`S` is an output, not a parameter"),
    (["--rate", 0.2], "rate = 0.2"),
])
def test_bad_settings_are_named(tmp_path, args, message):
    r = bench("static", fmu_path("DraftGear_Sh2V_RunIn"), "-o", tmp_path / "x", *args, timeout=60)
    assert r.returncode == 1 and message in r.stderr, r.stderr


def test_never_hangs_on_a_device_that_never_closes(tmp_path):
    # A stroke the gear cannot reach (its own is 90 mm): the press stops after three
    # times the given stroke and says so.
    r = bench("static", fmu_path("DraftGear_Sh2V_RunIn"), "-o", tmp_path / "x", "--stroke", 0.5, timeout=120)
    assert r.returncode == 1 and "did not reach its structural stroke" in r.stderr, r.stderr


def test_train_replayed_through_fmpy_agrees_to_1e9(tmp_path):
    # A locomotive and three cars on their own gears (coupler heads between), pulling,
    # then braked by a wave from the front: every part of the master in 2 s.
    from replay_train import replay as replay_train
    train = tmp_path / "train.toml"
    train.write_text(f"""
step = 1e-3
duration = 2.0
couplings = "own_gears"
[gear]
fmu = "{fmu_path('DraftGear_Sh2V_RunIn')}"
[[vehicles]]
name = "locomotive"
mass = 120e3
traction = 1.0
brake = 80e3
length = 20.0
gear = {{ fmu = "{fmu_path('DraftGear_PMK110A_RunIn')}" }}
[[vehicles]]
name = "car"
count = 3
mass = 90e3
brake = 60e3
speed = 0.5
[traction]
points = [[0.0, 0.0], [0.5, 500e3], [1.0, 0.0]]
[braking]
start = 1.0
wave_speed = 100.0
rise = 0.3
""")
    out = tmp_path / "out"
    r = subprocess.run([BINARY, "train", str(train), "-o", str(out), "--quiet"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    worst = replay_train(out)
    print(f"train replayed, largest relative difference {worst:.1e}")
    assert worst <= TOLERANCE


def compare(*args, timeout=300):
    return subprocess.run([BINARY, "compare", *map(str, args), "--quiet"], capture_output=True, text=True, timeout=timeout)


def test_compare_our_fmu_against_a_cross_check_result_made_by_fmpy(tmp_path):
    """`railfmu compare crosscheck`: fmpy, as another tool, replays the bench's Cross-Check
    inputs and writes its own <Model>_ref.csv; our FMU compared with it passes."""
    model = "DraftGear_Sh2V_RunIn"
    out = tmp_path / "static"
    r = bench("static", fmu_path(model), "-o", out, "--hold", 10)
    assert r.returncode == 0, r.stderr
    xc = out / "crosscheck"
    opt = dict(line.split(",") for line in (xc / f"{model}_ref.opt").read_text().split())
    inputs = np.genfromtxt(xc / f"{model}_in.csv", delimiter=",", names=True, deletechars="")
    params = json.loads((out / "results.json").read_text())["parameters"]
    md = read_model_description(str(fmu_path(model)))
    ints = {v.name for v in md.modelVariables if v.type in ("Integer", "Enumeration")}
    start, stop, step = float(opt["StartTime"]), float(opt["StopTime"]), float(opt["StepSize"])
    res = simulate_fmu(str(fmu_path(model)), start_time=start, stop_time=stop, step_size=step, output_interval=step,
                       start_values={k: (int(v) if k in ints else v) for k, v in params.items()}, input=inputs,
                       output=["S", "E_abs", "E_stored"])
    theirs = tmp_path / "fmpy"
    theirs.mkdir()
    (theirs / f"{model}_in.csv").write_text((xc / f"{model}_in.csv").read_text())
    rows = "\n".join(",".join(repr(float(x)) for x in row) for row in res)
    (theirs / f"{model}_ref.csv").write_text('"time","S","E_abs","E_stored"\n' + rows + "\n")
    sets = [a for k, v in params.items() for a in ("--set", f"{k}={v}")]
    r = compare("crosscheck", fmu_path(model), theirs, "-o", tmp_path / "cmp", *sets)
    assert r.returncode == 0, r.stdout + r.stderr
    result = json.loads((tmp_path / "cmp" / "results.json").read_text())
    print(f"our FMU against fmpy's Cross-Check result: largest relative difference {result['worst_relative_difference']:.1e}")
    assert result["passed"] and result["worst_relative_difference"] < 1e-3 and len(result["series"]) == 3
    assert (tmp_path / "cmp" / "report.md").read_text().count("| yes |") == 3
    # Without the fixture's settings the same replay is another gear: a FAIL, exit code 2.
    r = compare("crosscheck", fmu_path(model), theirs, "-o", tmp_path / "cmp-unset")
    assert r.returncode == 2, r.stdout + r.stderr
    assert "Verdict: FAIL" in (tmp_path / "cmp-unset" / "report.md").read_text()


def test_compare_two_presets_and_one_against_itself(tmp_path):
    a, b = fmu_path("DraftGear_Sh2V_RunIn"), fmu_path("DraftGear_PMK110A_RunIn")
    r = compare("static", a, a, "--hold", 10, "-o", tmp_path / "same")
    assert r.returncode == 0, r.stdout + r.stderr
    same = json.loads((tmp_path / "same" / "results.json").read_text())
    assert same["passed"] and same["worst_relative_difference"] == 0.0
    r = compare("static", a, b, "--hold", 10, "-o", tmp_path / "two")
    assert r.returncode == 2, r.stdout + r.stderr
    two = json.loads((tmp_path / "two" / "results.json").read_text())
    assert not two["passed"] and two["figures"]["W_st"]["a"] == pytest.approx(79.05, abs=0.01)
    assert (tmp_path / "two" / "compare_force_stroke.png").read_bytes()[:8] == PNG
    for f in two["files"]:
        assert (tmp_path / "two" / f).exists(), f
    r = compare("static", a, b, "--tolerance", 2, "-o", tmp_path / "bad")
    assert r.returncode == 1 and "--tolerance = 2" in r.stderr, r.stderr


def test_verdicts_on_the_monographs_criteria_and_on_a_limits_file(tmp_path):
    r = bench("drop-hammer", fmu_path("DraftGear_Sh2V_AsDelivered"), "-o", tmp_path / "d")
    assert r.returncode == 0 and "(verdict: FAIL)" in r.stdout, r.stdout + r.stderr
    v = json.loads((tmp_path / "d" / "results.json").read_text())["verdict"]
    assert v["passed"] is False and v["criteria"][0]["key"] == "E0" and v["criteria"][0]["min"] == 30e3
    limits = tmp_path / "limits.toml"
    limits.write_text('[[criterion]]\nkey = "E0"\nmin = 20e3\nsource = "a standard"\n')
    r = bench("drop-hammer", fmu_path("DraftGear_Sh2V_AsDelivered"), "-o", tmp_path / "e", "--limits", limits)
    assert r.returncode == 0 and "(verdict: PASS)" in r.stdout, r.stdout + r.stderr
    assert "a standard" in (tmp_path / "e" / "report.md").read_text()
    limits.write_text('[[criterion]]\nkey = "E0"\nmin = 5e4\nmax = 1e4\n')
    r = bench("drop-hammer", fmu_path("DraftGear_Sh2V_AsDelivered"), "-o", tmp_path / "f", "--limits", limits)
    assert r.returncode == 1 and "min <= max" in r.stderr and not (tmp_path / "f").exists(), r.stderr
