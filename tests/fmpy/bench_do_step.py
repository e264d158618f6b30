"""Cost of one doStep through fmpy (FMU2Slave), for the friction draft gear and the
trivial SpringDamper FMU. Run: .venv/bin/python tests/fmpy/bench_do_step.py
(not part of the timed test suite)."""

import math
import time

from conftest import Fmu


def per_step(fmu, h, n, with_io):
    best = []
    for _ in range(5):
        s = fmu.slave()
        vq, vv, vs = fmu.vr["q"], fmu.vr["v"], fmu.vr["S"]
        t = 0.0
        t0 = time.perf_counter()
        for _ in range(n):
            if with_io:
                s.setReal([vq, vv], [-0.15 * abs(math.sin(math.pi * t)), 0.0])
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            if with_io:
                s.getReal([vs])
            t += h
        best.append((time.perf_counter() - t0) / n * 1e6)
        s.freeInstance()
    return sorted(best)[2]


if __name__ == "__main__":
    print(f"{'FMU':<20} {'h':>8} {'doStep us':>10} {'set+doStep+get us':>18}")
    for h in (1e-5, 1e-3):
        res = {}
        for name in ("FrictionDraftGear", "SpringDamper"):
            f = Fmu(name)
            res[name] = (per_step(f, h, 20000, False), per_step(f, h, 20000, True))
            print(f"{name:<20} {h:>8} {res[name][0]:>10.2f} {res[name][1]:>18.2f}")
            f.cleanup()
        print(f"{'':<20} {h:>8} ratio gear / trivial (with I/O): {res['FrictionDraftGear'][1] / res['SpringDamper'][1]:.2f}")
