"""Replays a car-collision test of the Rust bench (`railfmu bench collision`) through
fmpy, with the same master algorithm, and compares every impact.

    .venv/bin/python tests/fmpy/replay_collision.py RESULTS_DIR

RESULTS_DIR is the bench's results folder: its results.json names both FMUs, their
parameter settings, the masses, the step and the impact speeds. The master (see
src/certify/collision.rs): hammer car h, coupler heads c and test car t on a line,
the reference gear between c (body 1) and h (body 2), the test gear between t (body 1)
and c (body 2), velocity Verlet with the half-step velocities given to the FMUs.
Prints the largest relative difference of P_max (the model's own force, and the record
in the band 0...125 Hz of 10.1.2 by the same zero-phase Butterworth filter), both strokes
and W_a; exits 1 if it exceeds 1e-9.
"""

import json
import math
import shutil
import sys
import tempfile

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

TOLERANCE = 1e-9
# The bench's constants (src/certify/collision.rs): within RETURNED [m] a gear is back at
# rest; the parted cars are brought together over REJOIN [s], then rest as long.
RETURNED = 1e-3
REJOIN = 0.05


class Gear:
    """One FMU instance with the coupling interface, initialized with `sets`."""

    def __init__(self, path, sets, name):
        self.md = read_model_description(path)
        self.dir = extract(path, unzipdir=tempfile.mkdtemp(prefix="railfmu-replay-"))
        self.s = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                           modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        by_name = {v.name: v for v in self.md.modelVariables}
        self.vq, self.vv, self.vs = (by_name[n].valueReference for n in ("q", "v", "S"))
        stroke = [n for n in ("x_gear", "x_gear_1") if n in by_name and by_name[n].causality == "output"]
        self.vx = by_name[stroke[0]].valueReference if stroke else None
        self.s.instantiate()
        self.s.setupExperiment(startTime=0.0)
        self.s.enterInitializationMode()
        for n, value in sets.items():
            v = by_name[n]
            if v.type == "Real":
                self.s.setReal([v.valueReference], [value])
            else:
                self.s.setInteger([v.valueReference], [int(value)])
        self.s.exitInitializationMode()
        self.t = 0.0
        self.force, self.x = self.read()

    def start_from(self, path, t):
        """Puts the instance into a serialized FMU state taken at time `t` (the specimen
        after the bench's preliminary running-in)."""
        with open(path, "rb") as f:
            state = self.s.deSerializeFMUstate(f.read())
        self.s.setFMUstate(state)
        self.s.freeFMUstate(state)
        self.t = t
        self.force, self.x = self.read()

    def read(self):
        vrs = [self.vs] + ([self.vx] if self.vx is not None else [])
        out = self.s.getReal(vrs)
        return out[0], (out[1] if self.vx is not None else math.nan)

    def step(self, q, v, h):
        self.s.setReal([self.vq, self.vv], [q, v])
        self.s.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h
        self.force, self.x = self.read()
        return self.force

    def stroke(self, q):
        """The gear's own stroke output, else the coupling compression -q."""
        return -q if math.isnan(self.x) else self.x

    def close(self):
        self.s.terminate()
        self.s.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def record_band(force, h, band=125.0):
    """The force record low-passed to 0...`band` Hz as the bench does it: a second-order
    Butterworth (bilinear, prewarped, cut-off band/(sqrt(2) - 1)**0.25) forward and
    backward, each pass from steady state at its first sample."""
    fc = band / (math.sqrt(2.0) - 1.0) ** 0.25
    if len(force) < 3 or 0.5 / h <= fc:
        return list(force)
    k = math.tan(math.pi * fc * h)
    norm = 1.0 / (1.0 + math.sqrt(2.0) * k + k * k)
    b0 = k * k * norm
    b1, b2 = 2.0 * b0, b0
    a1, a2 = 2.0 * (k * k - 1.0) * norm, (1.0 - math.sqrt(2.0) * k + k * k) * norm

    def run(xs):
        x1 = x2 = y1 = y2 = xs[0]
        out = []
        for x0 in xs:
            y0 = b0 * x0 + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2
            x2, x1, y2, y1 = x1, x0, y1, y0
            out.append(y0)
        return out

    return run(run(force)[::-1])[::-1]


def impact(cfg, ref, test, speed):
    """One impact of the fresh reference gear `ref` on the specimen `test` as it is, the
    cars then brought back together (REJOIN) as the bench does it: (P_max in the
    record's band, P_max of the model, stroke test, stroke reference, W_a)."""
    mh, mc, mt, h = cfg["hammer_mass"], cfg["coupler_mass"], cfg["test_mass"], cfg["step"]
    xh = xc = xt = 0.0
    vh, vc, vt = speed, 0.0, 0.0
    fr, ft = ref.force, test.force
    p_max, stroke_ref, trace, loaded = 0.0, 0.0, [], False

    def verlet():
        nonlocal xh, xc, xt, vh, vc, vt, fr, ft
        vh2 = vh + fr / mh * (0.5 * h)
        vc2 = vc + (ft - fr) / mc * (0.5 * h)
        vt2 = vt + (-ft / mt) * (0.5 * h)
        fr = ref.step(xc - xh, vc2 - vh2, h)
        ft = test.step(xt - xc, vt2 - vc2, h)
        xh += vh2 * h
        xc += vc2 * h
        xt += vt2 * h
        vh = vh2 + fr / mh * (0.5 * h)
        vc = vc2 + (ft - fr) / mc * (0.5 * h)
        vt = vt2 + (-ft / mt) * (0.5 * h)

    steps = math.ceil(cfg["t_max"] / h)
    k = 0
    for k in range(1, steps + 1):
        verlet()
        x_t, x_r = test.stroke(xt - xc), ref.stroke(xc - xh)
        trace.append((x_t, -ft))
        p_max = max(p_max, -ft)
        stroke_ref = max(stroke_ref, x_r)
        loaded = loaded or ft <= -1.0
        if loaded and ft > -1.0:
            break
    # On until the test gear is back within 1 mm (the bench's return time), as it steps.
    t = k * h
    while t < cfg["t_max"]:
        if test.stroke(xt - xc) <= RETURNED:
            break
        verlet()
        t += h
    # The cars back together, the specimen at rest for the next impact.
    q = xt - xc
    n = math.ceil(REJOIN / h)
    v = -q / (n * h)
    for j in range(n):
        test.step(q + v * j * h, v, h)
    for _ in range(n):
        test.step(0.0, 0.0, h)
    # The rest between impacts, in steps of at most 1 s.
    left = cfg.get("rest", 0.0)
    while left > 0.0:
        dt = min(left, 1.0)
        test.step(0.0, 0.0, dt)
        left -= dt
    # The loading line up to the largest stroke (the last one, if it repeats).
    top = max(range(len(trace)), key=lambda i: (trace[i][0], i))
    line = [(0.0, 0.0)] + trace[: top + 1]
    w_a = abs(sum(0.5 * (a[1] + b[1]) * (b[0] - a[0]) for a, b in zip(line, line[1:])))
    recorded = max(record_band([0.0] + [f for _, f in trace], h))
    return recorded, p_max, trace[top][0], stroke_ref, w_a


def replay(results_dir):
    """Replays every impact; returns (largest relative difference, rows)."""
    with open(f"{results_dir}/results.json") as f:
        results = json.load(f)
    cfg, table = results["config"], results["tables"]["impacts"]
    cols = table["columns"]
    idx = [cols.index(c) for c in ("P_max [N]", "P_max unfiltered [N]", "St test [m]", "St reference [m]", "W_a [J]")]
    worst, rows = 0.0, []
    # One specimen through the campaign, in the campaign's order; a fresh reference gear
    # for each impact.
    test = Gear(results["fmu"], cfg["test_sets"], "test")
    if "test_state" in cfg:
        test.start_from(f"{results_dir}/{cfg['test_state']}", cfg["test_state_time"])
    for row in table["rows"]:
        speed = row[cols.index("speed [m/s]")]
        ref = Gear(cfg["reference"], cfg["reference_sets"], "reference")
        mine = impact(cfg, ref, test, speed)
        ref.close()
        theirs = [row[i] for i in idx]
        diff = max(abs(a - b) / max(abs(b), 1e-30) for a, b in zip(mine, theirs))
        worst = max(worst, diff)
        rows.append((speed, mine, theirs, diff))
    test.close()
    return worst, rows


if __name__ == "__main__":
    worst, rows = replay(sys.argv[1] if len(sys.argv) > 1 else "target/bench/collision-DraftGear_Sh2V_RunIn")
    for speed, mine, theirs, diff in rows:
        print(f"{speed:5.2f} m/s: P_max {mine[0] / 1e3:10.3f} kN (bench {theirs[0] / 1e3:10.3f}), W_a {mine[4] / 1e3:8.3f} kJ, rel. diff {diff:.1e}")
    print(f"largest relative difference {worst:.2e} (tolerance {TOLERANCE:.0e})")
    sys.exit(0 if worst <= TOLERANCE else 1)
