"""Helpers of the fmpy suite: it loads the packaged archives in target/fmu exactly as a
user's script would (fmpy.extract + FMU2Slave)."""

import itertools
import os
import pathlib
import shutil
import tempfile
from ctypes import byref

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    calloc,
    free,
)
from fmpy.logging import addLoggerProxy

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = pathlib.Path(os.environ.get("RAILFMU_FMU_DIR", ROOT / "target" / "fmu"))


def compression_sign(f):
    """-1: the coupling interface's compression; +1 where the first input says it is
    positive in compression (the spatial suspension's Delta)."""
    first = next(v for v in f.md.modelVariables if v.causality == "input")
    return 1.0 if "positive in compression" in first.description else -1.0


def fmu_path(model_identifier):
    path = FMU_DIR / f"{model_identifier}.fmu"
    if not path.exists():
        pytest.fail(f"{path} missing: run `cargo run --release -p railfmu-pack` first")
    return path


def all_fmus():
    return sorted(FMU_DIR.glob("*.fmu"))


# fmpy's native logger proxy keeps one original logger per process, so one callback
# struct serves every instance and messages are filed by instance name.
_MESSAGES = {}
_SERIAL = itertools.count(1)


def _log(env, instance, status, category, message):
    _MESSAGES.setdefault(instance.decode(), []).append((status, category.decode(), message.decode()))


_CALLBACKS = fmi2CallbackFunctions()
_CALLBACKS.logger = fmi2CallbackLoggerTYPE(_log)
_CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
_CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
addLoggerProxy(byref(_CALLBACKS))


class Fmu:
    """A packaged FMU, extracted once; `slave()` makes initialized instances that
    record their log messages in `.messages`."""

    def __init__(self, model_identifier):
        self.path = fmu_path(model_identifier)
        self.md = read_model_description(str(self.path))
        self.dir = extract(str(self.path), tempfile.mkdtemp(prefix="railfmu-fmpy-"))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.var = {v.name: v for v in self.md.modelVariables}

    def instantiate(self, name=None, logging_on=False):
        name = name or f"{self.md.coSimulation.modelIdentifier}-{next(_SERIAL)}"
        s = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        s.messages = _MESSAGES.setdefault(name, [])
        s.instantiate(callbacks=_CALLBACKS, loggingOn=logging_on)
        return s

    def slave(self, reals=None, ints=None, name=None):
        s = self.instantiate(name)
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        for k, v in (reals or {}).items():
            s.setReal([self.vr[k]], [v])
        for k, v in (ints or {}).items():
            s.setInteger([self.vr[k]], [v])
        s.exitInitializationMode()
        return s

    def start(self, name):
        v = self.var[name]
        return float(v.start)

    def cleanup(self):
        shutil.rmtree(self.dir, ignore_errors=True)


@pytest.fixture(scope="session")
def gear():
    f = Fmu("FrictionDraftGear")
    yield f
    f.cleanup()


def collision(fmu, s, m1, m2, speed, h, t_max=3.0):
    """Hammer car (body 2, m2) at `speed` into a standing car (body 1, m1), integrated
    by velocity Verlet in the host; q = x1 - x2 moves within a step exactly as the FMU
    assumes (q + v*tau). Stops when the cars are back at q = 0 or at t_max."""
    vr_q, vr_v, vr_s = fmu.vr["q"], fmu.vr["v"], fmu.vr["S"]
    vr_x = fmu.vr.get("x_gear", fmu.vr.get("x_gear_1"))  # one gear, or gear 1 of a pair
    x1 = x2 = 0.0
    v1, v2 = 0.0, speed
    ke0 = 0.5 * m1 * v1**2 + 0.5 * m2 * v2**2
    force = s.getReal([vr_s])[0]
    vr_b = fmu.vr.get("branch")
    t, peak, max_c, max_x, compressed = 0.0, 0.0, 0.0, 0.0, False
    # One gear's work (trapezoid of |S| over its compression), and its value at the
    # gear's largest compression (10.1's W_e).
    work, gear_work, x_prev = 0.0, 0.0, 0.0
    branches = []
    while t < t_max - 0.5 * h:
        v1h = v1 - force / m1 * 0.5 * h
        v2h = v2 + force / m2 * 0.5 * h
        s.setReal([vr_q, vr_v], [x1 - x2, v1h - v2h])
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        out = s.getReal([vr_s] + ([vr_x] if vr_x is not None else []))
        f_prev, force = force, out[0]
        x1 += v1h * h
        x2 += v2h * h
        v1 = v1h - force / m1 * 0.5 * h
        v2 = v2h + force / m2 * 0.5 * h
        t += h
        if vr_x is not None:
            work += 0.5 * (abs(force) + abs(f_prev)) * (out[1] - x_prev)
            x_prev = out[1]
            if out[1] > max_x:
                max_x, gear_work = out[1], work
        peak = max(peak, abs(force))
        max_c = max(max_c, x2 - x1)
        if vr_b is not None:
            b = s.getInteger([vr_b])[0]
            if not branches or branches[-1] != b:
                branches.append(b)
        compressed |= x1 - x2 < 0
        if compressed and x1 - x2 >= 0:
            break
    e_abs, e_stored = s.getReal([fmu.vr["E_abs"], fmu.vr["E_stored"]])
    return dict(
        peak=peak,
        max_compression=max_c,
        max_gear=max_x,
        ke0=ke0,
        ke1=0.5 * m1 * v1**2 + 0.5 * m2 * v2**2,
        absorbed=e_abs,
        stored=e_stored,
        duration=t,
        branches=branches,
        gear_work=gear_work,
    )
