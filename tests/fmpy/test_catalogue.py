"""Every catalogue preset through its packaged FMU against the monograph's statements
(fmu/catalogue_claims.json, written by the calibration tool from the same specs)."""

import json
import math

import numpy as np
import pytest

from conftest import ROOT, Fmu, collision

CLAIMS = json.loads((ROOT / "fmu" / "catalogue_claims.json").read_text())


@pytest.fixture(scope="module", params=sorted(CLAIMS), ids=lambda p: p)
def preset(request):
    f = Fmu(request.param)
    yield f, CLAIMS[request.param]
    f.cleanup()


def quasi_static_loading(f, s, force_stop, speed=0.01, h=1e-3):
    """Compresses one gear (n_gears = 1) quasi-statically until the force reaches
    `force_stop` or the gear is closed; returns (x_gear, |S|) samples."""
    vq, vv, vs, vx, vb = (f.vr[n] for n in ["q", "v", "S", "x_gear", "branch"])
    xs, fs, t, q = [0.0], [0.0], 0.0, 0.0
    while True:
        s.setReal([vq, vv], [q, -speed])
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        q -= speed * h
        t += h
        S, x = s.getReal([vs, vx])
        xs.append(x)
        fs.append(-S)
        if -S >= force_stop or s.getInteger([vb])[0] == 4:
            return np.array(xs), np.array(fs)


def test_quasi_static_energy_capacity_within_5_percent(preset):
    f, claims = preset
    for c in claims:
        if c["kind"] not in ("capacity", "closure_energy"):
            continue
        s = f.slave(ints={"n_gears": 1}, reals={"beta_k": 0.0})
        force = c.get("force", math.inf)
        x, F = quasi_static_loading(f, s, force)
        # Area under the loading line up to the force (cut exactly at it) or to closure.
        if F[-1] > force:
            x[-1] = x[-2] + (x[-1] - x[-2]) * (force - F[-2]) / (F[-1] - F[-2])
            F[-1] = force
        e = float(np.sum(0.5 * (F[1:] + F[:-1]) * np.diff(x)))
        err = e / c["energy"] - 1
        print(f"{f.md.coSimulation.modelIdentifier} line {c['line']}: {e / 1e3:.2f} kJ vs {c['energy'] / 1e3:.2f} kJ ({100 * err:+.2f} %)")
        assert abs(err) < 0.05


def test_the_gear_returns_no_more_than_its_support_stores(preset):
    """A support set that stores E (PMK-110A's springs: 12 kJ, line 431) pushes the gear
    back with no more than E: compressed quasi-statically to closure and released to
    rest, the gear gives back at most E of the work it took."""
    f, claims = preset
    for c in claims:
        if c["kind"] != "returned_at_most":
            continue
        # The gear's own return: element k (the car's structure) nearly rigid, since it
        # gives its elastic energy back too.
        s = f.slave(ints={"n_gears": 1}, reals={"beta_k": 0.0, "k_k": 1e12})
        vq, vv, vw, vb = (f.vr[n] for n in ["q", "v", "W", "branch"])
        speed, h, t, q = 0.01, 1e-3, 0.0, 0.0
        w_closed = None
        for direction in (-1.0, 1.0):
            for _ in range(200_000):
                q_next = min(q + direction * speed * h, 0.0)
                s.setReal([vq, vv], [q, (q_next - q) / h])
                s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                t, q = t + h, q_next
                if direction < 0 and s.getInteger([vb])[0] == CLOSED:
                    w_closed = s.getReal([vw])[0]
                    break
                if direction > 0 and q == 0.0:
                    break
            else:
                raise AssertionError(f"no {'closure' if direction < 0 else 'return to rest'} within 200 s")
        returned = w_closed - s.getReal([vw])[0]
        print(f"{f.md.coSimulation.modelIdentifier} line {c['line']}: {returned / 1e3:.2f} kJ returned of {w_closed / 1e3:.1f} kJ, at most {c['energy'] / 1e3:.1f} kJ")
        assert 0.0 < returned <= c["energy"]


def test_collision_reaches_the_stated_force_at_the_stated_speed(preset):
    f, claims = preset
    for c in claims:
        if c["kind"] != "collision":
            continue
        r = collision(f, f.slave(), c["mass"], c["mass"], c["speed"], 1e-3)
        err = r["peak"] / c["force"] - 1
        print(f"{f.md.coSimulation.modelIdentifier} line {c['line']}: {r['peak'] / 1e6:.3f} MN at {c['speed']} m/s vs {c['force'] / 1e6:.2f} MN ({100 * err:+.2f} %)")
        assert abs(err) < 0.10


CLOSED = 4  # the branch enumeration's "closed"


def test_the_gear_closes_at_the_stated_collision_speed(preset):
    """Issue 13 (1): a stated closure speed is a measurement: below it (by the 5.5 %
    the car class's one structure stiffness leaves, CALIBRATION.md) the gears stay open,
    above it they close."""
    f, claims = preset
    for c in claims:
        if c["kind"] != "closes_at":
            continue
        below = collision(f, f.slave(), c["mass"], c["mass"], 0.945 * c["speed"], 1e-3)
        above = collision(f, f.slave(), c["mass"], c["mass"], 1.055 * c["speed"], 1e-3)
        print(f"{f.md.coSimulation.modelIdentifier} line {c['line']}: branches {below['branches']} / {above['branches']}")
        assert CLOSED not in below["branches"] and CLOSED in above["branches"]


def bisect(f, lo, hi, n=25, log=False):
    """The x in [lo, hi] where the rising f crosses 0 (in ln x for log)."""
    a, b = (math.log(lo), math.log(hi)) if log else (lo, hi)
    for _ in range(n):
        m = 0.5 * (a + b)
        if f(math.exp(m) if log else m) < 0:
            a = m
        else:
            b = m
    m = 0.5 * (a + b)
    return math.exp(m) if log else m


def test_a_booster_gear_takes_its_stated_energy_in_a_collision(preset):
    """PGF-4 (line 520), EPA-120 (line 678): the energy capacity under a force stated
    beside collision tests is the gear's work up to its largest compression in the
    collision that reaches the force (10.1's W_e at P_max), both cars with the gear or,
    as in 10.1's car-collision test, the hammer car with a run-in Sh-2-V (the preset's
    DraftGearPair FMU); through the packaged FMU within the stated range's 5 %."""
    f0, claims = preset
    for c in claims:
        if c["kind"] != "collision_work":
            continue
        h = 1e-4
        model = f0.md.coSimulation.modelIdentifier
        f = Fmu(model.replace("DraftGear_", "DraftGearPair_")) if c["in_pair"] else f0
        v = bisect(lambda v: collision(f, f.slave(), c["mass"], c["mass"], v, h)["peak"] - c["force"], 1.0, 6.0, n=20)
        w = collision(f, f.slave(), c["mass"], c["mass"], v, h)["gear_work"]
        err = min(0.0, w / c["lo"] - 1) + max(0.0, w / c["hi"] - 1)
        print(f"{f.md.coSimulation.modelIdentifier} line {c['line']}: {c['force'] / 1e6:.2f} MN at {v:.3f} m/s, {w / 1e3:.1f} kJ in the gear vs {c['lo'] / 1e3:.0f}...{c['hi'] / 1e3:.0f} kJ ({100 * err:+.2f} %)")
        if f is not f0:
            f.cleanup()
        assert abs(err) < 0.05


def test_a_locomotive_against_a_cut_leaves_the_stated_energy(preset):
    """PGF-4 (line 520): a 180 t locomotive at 2.35 m/s against a cut at rest reaches
    2.5 MN with the cut's mass solved for it, and each gear has then taken 170 kJ within
    5 %; element k is the locomotive's side and the car's in series (the claim's k_k)."""
    f, claims = preset
    for c in claims:
        if c["kind"] != "against_cut":
            continue
        h = 1e-4
        run = lambda m: collision(f, f.slave(reals={"k_k": c["k_k"]}), m, c["mass"], c["speed"], h)
        m = bisect(lambda m: run(m)["peak"] - c["force"], 0.1 * c["mass"], 100 * c["mass"], log=True)
        w = run(m)["gear_work"]
        err = w / c["energy"] - 1
        print(f"{f.md.coSimulation.modelIdentifier} line {c['line']}: cut of {m / 1e3:.0f} t, {w / 1e3:.1f} kJ per gear vs {c['energy'] / 1e3:.0f} kJ ({100 * err:+.2f} %)")
        assert abs(err) < 0.05


def test_an_elastomer_gear_takes_its_dynamic_capacity_at_its_nominal_rate(preset):
    """73ZW (line 709): the dynamic capacity is what the gear takes at the nominal
    collision rate, in 10.1's car-collision test against a run-in Sh-2-V (the preset's
    DraftGearPair FMU); through the packaged FMU within 5 %."""
    f0, claims = preset
    for c in claims:
        if c["kind"] != "speed_work":
            continue
        model = f0.md.coSimulation.modelIdentifier
        f = Fmu(model.replace("DraftGear_", "DraftGearPair_")) if c["in_pair"] else f0
        r = collision(f, f.slave(), c["mass"], c["mass"], c["speed"], 1e-4)
        w = r["gear_work"]
        err = min(0.0, w / c["lo"] - 1) + max(0.0, w / c["hi"] - 1)
        print(f"{f.md.coSimulation.modelIdentifier} line {c['line']}: {c['speed']} m/s, {r['peak'] / 1e6:.2f} MN, {w / 1e3:.1f} kJ in the gear vs {c['lo'] / 1e3:.0f} kJ ({100 * err:+.2f} %)")
        if f is not f0:
            f.cleanup()
        assert abs(err) < 0.05
