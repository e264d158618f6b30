"""Replays a train of `railfmu train` through fmpy with the same master, and compares
the largest tension and compression of every coupling and the final kinetic energy.

    .venv/bin/python tests/fmpy/replay_train.py RESULTS_DIR

RESULTS_DIR is the command's results folder: its results.json names the FMUs and their
settings, the vehicles, the links, the scenario and the step. The master (see
src/certify/consist.rs): velocity Verlet; half kick by the couplings, traction and
brakes at mid-step, the couplings given q at the step start (carried on as q + v·h)
and the half-step velocity; the step's kick by a coupling is its impulse, its mean
force ΔW/Δq (W = E_abs + E_stored) over the step. Prints the largest relative
difference; exits 1 if it exceeds 1e-9.
"""

import json
import sys

from replay_collision import TOLERANCE, Gear

EPSILON = sys.float_info.epsilon


class Coupling(Gear):
    """A coupling FMU whose work W = E_abs + E_stored is read after every step."""

    def __init__(self, path, sets, name):
        super().__init__(path, sets, name)
        by_name = {v.name: v for v in self.md.modelVariables}
        self.ve = [by_name[n].valueReference for n in ("E_abs", "E_stored") if n in by_name]
        self.work = self.read_work()

    def read_work(self):
        if len(self.ve) < 2:
            return float("nan")
        e = self.s.getReal(self.ve)
        return e[0] + e[1]

    def step_mean(self, q, v, h):
        """One step; (end force, mean force over the step) as consist::mean_force."""
        s0, w0 = self.force, self.work
        s1 = self.step(q, v, h)
        self.work = w1 = self.read_work()
        dq = v * h
        rounding = 4.0 * EPSILON * (abs(w0) + abs(w1))
        tolerance = 1e-6 * max(abs(s0), abs(s1), 1.0)
        finite = w0 == w0 and w1 == w1 and abs(w0) != float("inf") and abs(w1) != float("inf")
        if finite and dq != 0.0 and rounding <= tolerance * abs(dq):
            return s1, (w1 - w0) / dq
        return s1, 0.5 * (s0 + s1)

BRAKE_CREEP = 0.01


def traction_at(points, t):
    if not points:
        return 0.0
    if t <= points[0][0]:
        return points[0][1]
    for (t0, f0), (t1, f1) in zip(points, points[1:]):
        if t0 <= t <= t1:
            return f0 if t1 == t0 else f0 + (f1 - f0) * (t - t0) / (t1 - t0)
    return points[-1][1]


def run(cfg):
    """The master of consist::run: (max tension, max compression) per coupling, kinetic end."""
    veh = cfg["vehicles"]
    mass = [v["mass"] for v in veh]
    v = [w["speed"] for w in veh]
    elements, first = [], []
    for k, link in enumerate(cfg["links"]):
        first.append(len(elements))
        if "device" in link:
            d = cfg["devices"][link["device"]]
            elements.append([Coupling(d["fmu"], d["set"], f"coupling-{k}"), k, k + 1, 0.0])
        else:
            head = len(mass)
            mass.append(link["head_mass"])
            v.append(0.5 * (v[k] + v[k + 1]))
            a, b = cfg["devices"][link["rear_of_front"]], cfg["devices"][link["front_of_rear"]]
            elements.append([Coupling(a["fmu"], a["set"], f"coupling-{k}-a"), k, head, 0.0])
            elements.append([Coupling(b["fmu"], b["set"], f"coupling-{k}-b"), head, k + 1, 0.0])
    n_body, n_veh = len(mass), len(veh)
    shares = 0.0
    for w in veh:
        shares += w["traction"]
    mids, at = [], 0.0
    for w in veh:
        mids.append(at + 0.5 * w["length"])
        at += w["length"]
    h = cfg["step"]
    steps = max(round(cfg["duration"] / h), 1)
    s = [e[0].force for e in elements]

    def forces(s):
        f = [0.0] * n_body
        for (g, a, b, _), si in zip(elements, s):
            f[a] -= si
            f[b] += si
        return f

    fc = forces(s)
    fe = [0.0] * n_body
    n_links = len(cfg["links"])
    tmax, cmax = [0.0] * n_links, [0.0] * n_links
    braking = cfg["braking"]
    for step in range(steps):
        t = step * h
        v_star = [v[i] + 0.5 * h * fc[i] / mass[i] for i in range(n_body)]
        traction = traction_at(cfg["traction"], t + 0.5 * h)
        for i, w in enumerate(veh):
            f = traction * w["traction"] / shares if shares > 0.0 else 0.0
            if braking is not None:
                since = t + 0.5 * h - braking["start"] - mids[i] / braking["wave_speed"]
                if since <= 0.0:
                    factor = 0.0
                elif braking["rise"] > 0.0:
                    factor = min(since / braking["rise"], 1.0)
                else:
                    factor = 1.0
                f -= w["brake"] * factor * min(max(v_star[i] / BRAKE_CREEP, -1.0), 1.0)
            fe[i] = f
        half = [v_star[i] + 0.5 * h * fe[i] / mass[i] for i in range(n_body)]
        s_mean = [0.0] * len(elements)
        for j, e in enumerate(elements):
            g, a, b, q = e
            rate = half[a] - half[b]
            s[j], s_mean[j] = g.step_mean(q, rate, h)
            e[3] = q + rate * h
        fc_mean = forces(s_mean)
        for i in range(n_body):
            v[i] = half[i] + 0.5 * h * fe[i] / mass[i] + h * (fc_mean[i] - 0.5 * fc[i]) / mass[i]
        fc = forces(s)
        for k, c in enumerate(first):
            tmax[k] = max(tmax[k], s[c])
            cmax[k] = max(cmax[k], -s[c])
    kinetic = 0.0
    for vi, m in zip(v, mass):
        kinetic += 0.5 * m * vi * vi
    for e in elements:
        e[0].close()
    return tmax, cmax, kinetic


def replay(results_dir):
    """Replays the train; returns the largest relative difference."""
    with open(f"{results_dir}/results.json") as f:
        results = json.load(f)
    tmax, cmax, kinetic = run(results["config"])
    table = results["tables"]["largest_forces"]
    cols = table["columns"]
    it, ic = cols.index("max tension [N]"), cols.index("max compression [N]")
    worst = 0.0
    for k, row in enumerate(table["rows"]):
        for mine, theirs in ((tmax[k], row[it]), (cmax[k], row[ic])):
            worst = max(worst, abs(mine - theirs) / max(abs(theirs), 1.0))
    ke = results["figures"]["kinetic_end"]["value"]
    worst = max(worst, abs(kinetic - ke) / max(abs(ke), 1.0))
    return worst


if __name__ == "__main__":
    worst = replay(sys.argv[1])
    print(f"largest relative difference {worst:.2e} (tolerance {TOLERANCE:.0e})")
    sys.exit(0 if worst <= TOLERANCE else 1)
