"""The hydraulic damper bench test (monograph 10.1.1) as an fmpy script, the same
scenario as `target/release/railfmu bench damper FMU`:

    .venv/bin/python tests/fmpy/damper_bench.py [FMU] [OUT_DIR]

Harmonic drive of the fixing heads at each control rate (velocity amplitude V, 25 mm
amplitude), one recorded cycle after a 30 s bleed; writes summary.csv (force at the
greatest rate of each stroke, working-diagram area) and ps.csv (working diagrams)."""

import csv
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from conftest import ROOT, Fmu  # noqa: E402

CONTROL_RATES = (0.075, 0.15, 0.3, 0.6)


def run_rate(fmu, rate, amplitude=0.025, bleed=30.0, h=1e-3, reals=None, ints=None):
    s = fmu.slave(reals=reals, ints=ints)
    vq, vv, vs = fmu.vr["q"], fmu.vr["v"], fmu.vr["S"]
    w = rate / amplitude
    period = 2 * math.pi / w
    n_bleed = round(math.ceil(bleed / period) * period / h)
    n_cycle = round(period / h)
    t, cycle = 0.0, []
    for k in range(n_bleed + n_cycle):
        s.setReal([vq, vv], [amplitude * math.sin(w * t), amplitude * w * math.cos(w * t)])
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
        if k >= n_bleed:
            cycle.append((t, amplitude * math.sin(w * t), amplitude * w * math.cos(w * t), s.getReal([vs])[0]))
    p_ext = max((c for c in cycle if c[2] > 0), key=lambda c: c[2])[3]
    p_comp = min((c for c in cycle if c[2] < 0), key=lambda c: c[2])[3]
    area = sum(0.5 * (a[3] + b[3]) * (b[1] - a[1]) for a, b in zip(cycle, cycle[1:]))
    s.freeInstance()
    return dict(rate=rate, p_extension=p_ext, p_compression=p_comp, area=area, cycle=cycle)


def main():
    fmu_path = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "target" / "fmu" / "HydraulicDamper.fmu"
    out = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else ROOT / "target" / "bench" / (fmu_path.stem + "-fmpy")
    out.mkdir(parents=True, exist_ok=True)
    fmu = Fmu(fmu_path.stem)
    results = [run_rate(fmu, v) for v in CONTROL_RATES]
    with open(out / "summary.csv", "w", newline="") as f:
        wr = csv.writer(f, quoting=csv.QUOTE_NONNUMERIC)
        wr.writerow(["rate [m/s]", "P extension [N]", "P compression [N]", "P(S) area [J]"])
        for r in results:
            wr.writerow([r["rate"], r["p_extension"], r["p_compression"], r["area"]])
    with open(out / "ps.csv", "w", newline="") as f:
        wr = csv.writer(f, quoting=csv.QUOTE_NONNUMERIC)
        wr.writerow(["control rate [m/s]", "t [s]", "S [m]", "v [m/s]", "P [N]"])
        for r in results:
            for row in r["cycle"]:
                wr.writerow([r["rate"], *row])
    for r in results:
        print(f"V {r['rate']:>6} m/s: P {r['p_extension'] / 1e3:8.3f} / {r['p_compression'] / 1e3:8.3f} kN, area {r['area']:8.2f} J")
    print(f"written to {out}")
    fmu.cleanup()


if __name__ == "__main__":
    main()
