"""FMU states across processes: a state serialized by fmpy in one Python process and
deserialized in another continues bit for bit; a state of another FMU or another
build is refused with a named error."""

import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from conftest import ROOT, Fmu

# One FMU of each binary (model family).
FAMILIES = ["FrictionDraftGear", "DraftGear_Sh2V_RunIn", "DraftGearPair_PMK110A_RunIn", "HydraulicDamper",
            "InclinedDamper", "HydraulicMember", "SpringDamper"]

STEPS, H = 150, 1e-3


def drive(f, s, k0, n):
    """n steps of a compression pulse from step k0 on; every Real output after each."""
    names = [v.name for v in f.md.modelVariables]
    q, v = ("q", "v") if "q" in names else ("Delta", "Delta_dot")
    outs = [f.vr[v_.name] for v_ in f.md.modelVariables if v_.causality == "output" and v_.type == "Real"]
    rows = []
    for k in range(k0, k0 + n):
        t = k * H
        s.setReal([f.vr[q], f.vr[v]], [-0.05 * (1 - np.cos(20 * t)), -1.0 * np.sin(20 * t)])
        s.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        rows.append(s.getReal(outs))
    return rows


# The first process: runs STEPS steps, serializes, writes the bytes and then what the
# instance computes for the next STEPS steps.
CHILD = textwrap.dedent("""
    import json, sys
    sys.path.insert(0, {tests!r})
    from conftest import Fmu
    from test_states import drive, STEPS
    f = Fmu({model!r})
    s = f.slave()
    drive(f, s, 0, STEPS)
    state = s.getFMUstate()
    data = s.serializeFMUstate(state)
    open({state_file!r}, "wb").write(bytes(data))
    rows = drive(f, s, STEPS, STEPS)
    json.dump([[x.hex() for x in r] for r in rows], open({rows_file!r}, "w"))
""")


@pytest.mark.parametrize("model", FAMILIES)
def test_a_state_continues_bit_for_bit_in_another_process(tmp_path, model):
    state_file, rows_file = tmp_path / "state.bin", tmp_path / "rows.json"
    code = CHILD.format(tests=str(ROOT / "tests" / "fmpy"), model=model, state_file=str(state_file), rows_file=str(rows_file))
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    expected = [[float.fromhex(x) for x in row] for row in json.loads(rows_file.read_text())]
    f = Fmu(model)
    s = f.slave()
    state = s.deSerializeFMUstate(state_file.read_bytes())
    s.setFMUstate(state)
    got = drive(f, s, STEPS, STEPS)
    assert got == expected, "outputs after the deserialized state differ"
    s.freeFMUstate(state)
    s.terminate()
    s.freeInstance()
    f.cleanup()


@pytest.mark.parametrize("source,target,message", [
    ("SpringDamper", "FrictionDraftGear", "belongs to another model"),             # another FMU, another binary
    ("DraftGear_Sh2V_RunIn", "DraftGear_Sh1TM_RunIn", "belongs to another model"),  # another FMU, the same binary
])
def test_a_foreign_state_is_refused_with_a_named_error(source, target, message):
    a, b = Fmu(source), Fmu(target)
    sa, sb = a.slave(), b.slave()
    data = sa.serializeFMUstate(sa.getFMUstate())
    with pytest.raises(FMICallException):
        sb.deSerializeFMUstate(data)
    logged = [m for _, _, m in sb.messages]
    assert any(message in m and "fmi2DeSerializeFMUstate" in m for m in logged), logged
    assert any(a.md.guid in m and b.md.guid in m for m in logged), "the error names both GUIDs"
    for s in (sa, sb):
        s.freeInstance()
    a.cleanup()
    b.cleanup()


def test_a_state_of_another_build_is_refused():
    # Another build of the same model has another GUID (it hashes the generator version
    # and every variable): a state carrying a different GUID of the same length is
    # refused, and so is a state whose checksum no longer matches.
    f = Fmu("FrictionDraftGear")
    s = f.slave()
    data = bytearray(s.serializeFMUstate(s.getFMUstate()))
    guid = f.md.guid.encode()
    at = bytes(data).index(guid)
    data[at + 1] = ord("0") if data[at + 1] != ord("0") else ord("1")
    with pytest.raises(FMICallException):
        s.deSerializeFMUstate(bytes(data))
    assert any("another model" in m or "checksum" in m for _, _, m in s.messages), s.messages
    s.freeInstance()
    f.cleanup()
