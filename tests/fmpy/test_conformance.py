"""The generic conformance suite through fmpy, on every packaged archive, with no
per-model code (the Rust side is tests/conformance.rs): states round trip bit for bit,
bad state buffers are refused, reset equals a fresh instance, W = E_abs + E_stored on a
random path with E_abs never decreasing (where it keeps min = 0; the gas gears' E_abs is
net and may fall a little), 8 threads give the sequential results, and every FMU carries
its documentation."""

import threading
import zipfile

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from conftest import Fmu, all_fmus, compression_sign

H = 1e-3


def pairs(f):
    """(displacement, rate) value references of the inputs (declared in that order)."""
    names = [v.name for v in f.md.modelVariables if v.causality == "input"]
    return [(f.vr[a], f.vr[b]) for a, b in zip(names[0::2], names[1::2])]


def real_outputs(f):
    return [v.valueReference for v in f.md.modelVariables if v.causality == "output" and v.type == "Real"]


def path(f, seed, steps, start=None):
    """A random consistent path: piecewise-constant rates, |rate| <= 0.8 m/s, |q| <= 0.14 m,
    starting towards `start` (default: towards compression, where single-acting members
    resist)."""
    start = compression_sign(f) if start is None else start
    rng = np.random.default_rng(seed)
    rows, state = [], [[0.0, 0.0, 0.0] for _ in pairs(f)]
    for _ in range(steps):
        row = []
        for (vq, vv), s in zip(pairs(f), state):
            if s[2] <= 0:
                s[1], s[2] = rng.uniform(-0.8, 0.8), rng.uniform(0.005, 0.06)
                if not rows:
                    s[1] = start * abs(s[1])
            if (s[0] > 0.14 and s[1] > 0) or (s[0] < -0.14 and s[1] < 0):
                s[1] = -s[1]
            row += [(vq, s[0]), (vv, s[1])]
            s[0] += s[1] * H
            s[2] -= H
        rows.append(row)
    return rows


def drive(f, s, rows, k0=0):
    outs, got = real_outputs(f), []
    for k, row in enumerate(rows):
        s.setReal([r[0] for r in row], [r[1] for r in row])
        s.doStep(currentCommunicationPoint=(k0 + k) * H, communicationStepSize=H)
        got.append(s.getReal(outs))
    return got


FMUS = [p.stem for p in all_fmus()]


@pytest.mark.parametrize("model", FMUS)
def test_states_round_trip_and_bad_buffers_are_refused(model):
    f = Fmu(model)
    rows = path(f, 3, 200)
    s = f.slave()
    drive(f, s, rows[:100])
    state = s.getFMUstate()
    first = drive(f, s, rows[100:], 100)
    s.setFMUstate(state)
    assert drive(f, s, rows[100:], 100) == first, "fmi2SetFMUstate"
    data = s.serializeFMUstate(state)
    other = f.slave()
    other.setFMUstate(other.deSerializeFMUstate(data))
    assert drive(f, other, rows[100:], 100) == first, "a deserialized state"
    for bad in (data[: len(data) // 2], data + b"\0" * 8, bytes(8), bytes(data[:-1]) + bytes([data[-1] ^ 1])):
        with pytest.raises(FMICallException):
            other.deSerializeFMUstate(bad)
        assert "fmi2DeSerializeFMUstate" in other.messages[-1][2]
    for x in (s, other):
        x.freeInstance()
    f.cleanup()


@pytest.mark.parametrize("model", FMUS)
def test_reset_equals_a_fresh_instance(model):
    f = Fmu(model)
    rows = path(f, 5, 150)
    fresh = f.slave()
    reference = drive(f, fresh, rows)
    s = f.slave()
    drive(f, s, path(f, 6, 100))
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    assert drive(f, s, rows) == reference
    for x in (s, fresh):
        x.freeInstance()
    f.cleanup()


@pytest.mark.parametrize("model", FMUS)
def test_energy_balance_on_a_random_path(model):
    f = Fmu(model)
    s = f.slave()
    w, e_abs, e_st = f.vr["W"], f.vr["E_abs"], f.vr["E_stored"]
    # E_abs without min = 0 is net (the gas gears): heat of a warmer wall turned back
    # into work lets it fall, by little in one step.
    net = f.var["E_abs"].min is None
    # Two paths, one starting each way: whichever sign compresses the device, one of them
    # loads it.
    total = 0.0
    for seed, start in ((9, -1.0), (10, 1.0)):
        s.reset()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        last, worst, scale, drop = 0.0, 0.0, 0.0, 0.0
        for k, row in enumerate(path(f, seed, 1500, start)):
            s.setReal([r[0] for r in row], [r[1] for r in row])
            s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
            W, A, E = s.getReal([w, e_abs, e_st])
            scale = max(scale, abs(W), abs(A), abs(E))
            worst = max(worst, abs(W - A - E))
            assert net or A >= last, f"E_abs decreased at step {k}"
            drop = max(drop, last - A)
            last = A
        total = max(total, scale)
        assert worst <= 1e-9 * max(scale, 1.0), f"{worst:.2e} J of {scale:.2e} J"
        assert drop <= 1e-3 * max(scale, 1.0), f"E_abs fell by {drop:.2e} J in one step"
    assert total > 1.0, "neither path did work"
    s.freeInstance()
    f.cleanup()


@pytest.mark.parametrize("model", FMUS)
def test_eight_threads_give_the_sequential_results(model):
    f = Fmu(model)
    runs = [path(f, 20 + i, 100) for i in range(8)]
    # Instances are made in this thread: fmpy changes the working directory while it
    # loads a binary, which is not thread-safe. The threads only drive them.
    slaves = [f.slave() for _ in range(16)]
    sequential = [drive(f, slaves[i], r) for i, r in enumerate(runs)]
    parallel = [None] * 8

    def work(i):
        parallel[i] = drive(f, slaves[8 + i], runs[i])

    threads = [threading.Thread(target=work, args=(i,)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s in slaves:
        s.freeInstance()
    assert parallel == sequential
    f.cleanup()


@pytest.mark.parametrize("model", FMUS)
def test_documentation_is_packaged(model):
    f = Fmu(model)
    with zipfile.ZipFile(f.path) as z:
        html = z.read("documentation/index.html").decode()
    for v in f.md.modelVariables:
        assert f"<code>{v.name}</code>" in html, v.name
    assert f.md.guid in html
    f.cleanup()
