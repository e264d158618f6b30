"""Every packaged FMU is a valid FMI 2.0 Co-Simulation FMU that fmpy loads."""

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import FMU_DIR, Fmu, all_fmus, compression_sign

COMMON = ["q", "v", "S", "W", "E_abs", "P_diss", "E_stored"]


def test_the_package_holds_the_expected_fmus():
    names = {p.stem for p in all_fmus()}
    assert {"FrictionDraftGear", "SpringDamper"} <= names, f"found {names} in {FMU_DIR}"


@pytest.mark.parametrize("path", all_fmus(), ids=lambda p: p.stem)
def test_validate_fmu_finds_no_problem(path):
    assert validate_fmu(str(path)) == []


@pytest.mark.parametrize("path", all_fmus(), ids=lambda p: p.stem)
def test_fmu2slave_instantiates_initializes_and_steps(path):
    f = Fmu(path.stem)
    s = f.slave()
    q, v = ("q", "v") if "q" in f.vr else ("Delta", "Delta_dot")
    sign = compression_sign(f)
    s.setReal([f.vr[q], f.vr[v]], [sign * 0.001, sign * 0.1])
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    assert s.getReal([f.vr["S"]])[0] < 0, "compression gives a negative (compressive) force"
    s.terminate()
    s.freeInstance()
    f.cleanup()


def test_every_fmu_has_the_same_coupling_interface():
    ref = None
    for path in all_fmus():
        md = read_model_description(str(path))
        vs = {v.name: v for v in md.modelVariables}
        if "q" not in vs:
            continue  # a two-directional FMU (InclinedDamper) has its own interface
        sig = [(n, vs[n].valueReference, vs[n].causality, vs[n].unit) for n in COMMON]
        assert ref is None or sig == ref, f"{path.stem}: {sig} != {ref}"
        ref = sig
    assert ref[0][2] == "input" and ref[2][2] == "output"
