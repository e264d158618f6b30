"""The FrictionDraftGear FMU through fmpy: the monograph's chapter-2 characteristic,
a two-car collision, FMU states, bad input and threads."""

import math
import threading

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from conftest import Fmu, collision


def params(gear):
    p = {n: gear.start(n) for n in ["S_0l", "k_gear", "eta", "stroke", "k_b", "k_k"]}
    p["a"] = int(gear.var["n_gears"].start)
    # k_k is one car side: the coupling's element k is the a sides in series.
    p["k_k"] /= p["a"]
    return p


def s_l(p, x):
    """(2.7) loading branch."""
    return p["S_0l"] + p["k_gear"] * x


def drive(gear, s, path, speed, h):
    """Drives q along the piecewise-linear `path` at `speed`; returns arrays of
    (S, x_gear, branch) after every step."""
    vq, vv, vs, vx, vb = (gear.vr[n] for n in ["q", "v", "S", "x_gear", "branch"])
    rows, t, q = [], 0.0, path[0]
    for target in path[1:]:
        n = int(math.ceil(abs(target - q) / (speed * h)))
        v = (target - q) / (n * h)
        for _ in range(n):
            s.setReal([vq, vv], [q, v])
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            q += v * h
            t += h
            S, x = s.getReal([vs, vx])
            rows.append((S, x, s.getInteger([vb])[0]))
    return np.array(rows)


def test_quasi_static_cycle_matches_the_branches_and_eta(gear):
    p = params(gear)
    s = gear.slave()
    q_full = -(p["a"] * p["stroke"] + s_l(p, p["stroke"]) / p["k_k"])
    r = drive(gear, s, [0.0, q_full, 0.0], 0.01, 1e-3)
    S, x, b = -r[:, 0], r[:, 1], r[:, 2]
    load, unload = b == 1, b == 2
    assert load.sum() > 1000 and unload.sum() > 1000
    err_l = np.max(np.abs(S[load] - s_l(p, x[load])) / s_l(p, x[load]))
    err_u = np.max(np.abs(S[unload] - (1 - p["eta"]) * s_l(p, x[unload])) / ((1 - p["eta"]) * s_l(p, x[unload])))
    assert err_l < 1e-3 and err_u < 1e-3, (err_l, err_u)
    # Loop area in the force / gear-compression diagram against (2.3)-(2.5).
    xs, Ss = np.concatenate([[0.0], x]), np.concatenate([[0.0], S])
    area = np.sum(0.5 * (Ss[1:] + Ss[:-1]) * np.diff(xs))
    a_load = 0.5 * (s_l(p, 0) + s_l(p, p["stroke"])) * p["stroke"]
    ratio = area / a_load
    print(f"branch errors {err_l:.2e} / {err_u:.2e}; loop/A = {ratio:.4f} vs eta = {p['eta']}")
    assert abs(ratio - p["eta"]) < 0.01 * p["eta"]
    assert abs(x.max() - p["stroke"]) < 1e-6


def test_partial_cycle_follows_the_stuck_branch(gear):
    p = params(gear)
    s = gear.slave()
    q_half = -(p["a"] * 0.5 * p["stroke"] + s_l(p, 0.5 * p["stroke"]) / p["k_k"])
    r = drive(gear, s, [0.0, q_half, 0.0], 0.01, 1e-3)
    S, x, b = -r[:, 0], r[:, 1], r[:, 2]
    i = int(np.argmax(x))
    stuck = np.where(b[i + 1 :] == 3)[0] + i + 1
    # A contiguous stuck run right after the reversal...
    run = stuck[: np.argmax(np.diff(stuck) > 1) + 1] if np.any(np.diff(stuck) > 1) else stuck
    assert len(run) > 10
    slope = np.polyfit(x[run], S[run], 1)[0]
    assert abs(slope - p["k_b"]) < 1e-3 * p["k_b"], slope
    # ...that ends on the unloading branch.
    j = run[-1] + 1
    assert b[j] == 2
    assert abs(S[j] - (1 - p["eta"]) * s_l(p, x[j])) < 1e-3 * S[j]


def test_collision_energy_balance_and_step_independence(gear):
    coarse = collision(gear, gear.slave(), 100e3, 100e3, 1.5, 1e-3)
    fine = collision(gear, gear.slave(), 100e3, 100e3, 1.5, 1e-5)
    for c in (coarse, fine):
        err = abs(c["ke0"] - c["ke1"] - c["absorbed"]) / c["ke0"]
        print(f"KE0 {c['ke0']:.1f} J = KE1 {c['ke1']:.1f} + E_abs {c['absorbed']:.1f}: error {err:.2e}")
        assert err < 5e-3
    # A hysteresis state, not a velocity-sign switch: one pass through each branch,
    # no chatter at the reversal, whatever the step.
    for c in (coarse, fine):
        # (stuck at the start and the end: the elastic rest line below the initial force)
        seq = c["branches"][1:] if c["branches"][0] == 3 else c["branches"]
        assert seq == [1, 3, 2, 3], c["branches"]
    for k in ("peak", "max_compression", "max_gear"):
        rel = abs(coarse[k] - fine[k]) / fine[k]
        print(f"{k}: 1 ms {coarse[k]:.6g}, 10 us {fine[k]:.6g}, rel {rel:.2e}")
        assert rel < 0.01


def _run(gear, s, t0, n, h):
    vq, vv = gear.vr["q"], gear.vr["v"]
    outs = [v.valueReference for v in gear.md.modelVariables if v.causality == "output" and v.type == "Real"]
    rows = []
    for k in range(n):
        t = t0 + k * h
        s.setReal([vq, vv], [-0.09 * (1 - math.cos(6 * t)), -0.54 * math.sin(6 * t)])
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        rows.append(s.getReal(outs) + s.getInteger([gear.vr["branch"]]))
    return rows


def test_fmu_state_get_set_and_serialize_are_bit_for_bit(gear):
    s = gear.slave()
    _run(gear, s, 0.0, 500, 1e-3)
    state = s.getFMUstate()
    first = _run(gear, s, 0.5, 500, 1e-3)
    s.setFMUstate(state)
    assert _run(gear, s, 0.5, 500, 1e-3) == first
    data = s.serializeFMUstate(state)
    other = gear.slave()
    restored = other.deSerializeFMUstate(data)
    other.setFMUstate(restored)
    assert _run(gear, other, 0.5, 500, 1e-3) == first
    # Truncated, corrupted, foreign: fmi2Error, and the instance goes on.
    bad = [data[: len(data) // 2], bytes(b ^ 0x01 if i == 40 else b for i, b in enumerate(data)), b"FMUSTATE" + bytes(100)]
    for buf in bad:
        with pytest.raises(FMICallException):
            s.deSerializeFMUstate(buf)
        assert "fmi2DeSerializeFMUstate" in s.messages[-1][2]
    assert all(math.isfinite(v) for v in _run(gear, s, 1.0, 10, 1e-3)[-1])


def test_bad_input_is_rejected_by_name_and_reset_recovers(gear):
    s = gear.instantiate()
    cases = [
        (lambda: s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3), "fmi2DoStep"),
    ]
    for call, culprit in cases:
        with pytest.raises(FMICallException):
            call()
        assert culprit in s.messages[-1][2], s.messages
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([gear.vr["eta"]], [1.5])
    with pytest.raises(FMICallException):
        s.exitInitializationMode()
    assert "eta = 1.5" in s.messages[-1][2] and "[0, 0.999]" in s.messages[-1][2], s.messages[-1]
    s.setReal([gear.vr["eta"]], [0.8])
    s.exitInitializationMode()
    for vr, value, culprit in [(gear.vr["q"], float("nan"), "q = NaN"), (gear.vr["v"], float("-inf"), "v = -inf"), (9999, 0.0, "9999")]:
        with pytest.raises(FMICallException):
            s.setReal([vr], [value])
        assert culprit in s.messages[-1][2], s.messages[-1]
    for h in (-1e-3, 0.0):
        with pytest.raises(FMICallException):
            s.doStep(currentCommunicationPoint=0.0, communicationStepSize=h)
        assert "communicationStepSize" in s.messages[-1][2]
    assert all(m[1] == "logStatusError" and m[0] == 3 for m in s.messages)
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    after = collision(gear, s, 100e3, 100e3, 1.5, 1e-3)
    assert after == collision(gear, gear.slave(), 100e3, 100e3, 1.5, 1e-3)


def test_eight_threads_match_sequential_runs(gear):
    speeds = [0.5 + 0.3 * i for i in range(8)]
    seq = [collision(gear, gear.slave(), 80e3, 100e3, v, 1e-4) for v in speeds]
    slaves = [gear.slave() for _ in speeds]
    par = [None] * 8

    def work(i):
        par[i] = collision(gear, slaves[i], 80e3, 100e3, speeds[i], 1e-4)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert par == seq


def test_friction_heat_warms_the_housings(gear):
    # With beta_k = 0 all absorbed energy is friction heat of the gears' housings:
    # n_gears * C * dT + heat lost to ambient = E_abs.
    s = gear.slave(reals={"beta_k": 0.0})
    c = collision(gear, s, 100e3, 100e3, 2.0, 1e-3)
    t, lost = s.getReal([gear.vr["T_housing"], gear.vr["Q_ambient"]])
    a, cap, t0 = gear.var["n_gears"].start, gear.start("C_housing"), gear.start("T_start")
    heat = int(a) * cap * (t - t0) + lost
    print(f"E_abs {c['absorbed']:.1f} J, housings {heat:.1f} J, dT {t - t0:.4f} K")
    assert abs(heat - c["absorbed"]) < 1e-9 * c["absorbed"]
    assert t > t0


def test_a_booster_in_a_catalogue_gear_absorbs_at_impact_rates_and_balances():
    """A hydraulic booster (booster_beta, booster_valve) in the run-in PF-4, the gear PGF
    is built on: two 100 t cars at 2.5 m/s take less stroke and a lower peak than the
    plain gear, the energies balance, the host's step does not matter; beside a plastic
    element k or a spring part it balances too, and a negative one is refused by name."""
    from test_hydraulic import check_named_error

    f = Fmu("DraftGear_PF4_RunIn")
    boost = {"booster_beta": 4e5, "booster_valve": 6e5}
    plain = collision(f, f.slave(), 100e3, 100e3, 2.5, 1e-3)
    runs = [collision(f, f.slave(reals=boost), 100e3, 100e3, 2.5, h) for h in (1e-3, 1e-4)]
    for c in [plain] + runs:
        err = abs(c["ke0"] - c["ke1"] - c["absorbed"]) / c["ke0"]
        assert err < 5e-3, err
    a, b = runs
    print(f"peak {plain['peak'] / 1e6:.3f} MN plain, {a['peak'] / 1e6:.4f} / {b['peak'] / 1e6:.4f} MN with boosters; "
          f"gear {plain['max_gear'] * 1e3:.2f} / {a['max_gear'] * 1e3:.2f} mm")
    assert a["max_gear"] < plain["max_gear"] and a["peak"] < plain["peak"]
    assert abs(a["peak"] - b["peak"]) < 0.005 * b["peak"] and abs(a["max_gear"] - b["max_gear"]) < 0.005 * b["max_gear"]
    for name, extra in [("DraftGear_PF4_RunIn", {"S_s": 1.5e6}), ("DraftGear_TsNIIN6", {})]:
        g = Fmu(name)
        c = collision(g, g.slave(reals=dict(boost, **extra)), 100e3, 100e3, 2.5, 1e-4)
        err = abs(c["ke0"] - c["ke1"] - c["absorbed"]) / c["ke0"]
        print(f"{name} {extra}: peak {c['peak'] / 1e6:.3f} MN, balance {err:.1e}")
        assert err < 5e-3
        g.cleanup()
    check_named_error("DraftGear_PF4_RunIn", dict(boost, booster_beta=-1.0), "booster_beta = -1")
    f.cleanup()
