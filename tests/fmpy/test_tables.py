"""Tabulated characteristics (2.9) and residual deformation (I.6)-(I.8) through the
packaged DraftGear FMUs, with parameters set by the host."""

from conftest import Fmu, collision

# A loading table with a grasp at 30 mm released to 0.7 MN (descending 30 -> 40 mm).
TABLE = [(0.0, 1e5), (0.03, 1.0e6), (0.04, 0.7e6), (0.09, 1.8e6)]


def grasping_slave(f):
    reals = {}
    for j, (x, s) in enumerate(TABLE, start=1):
        reals[f"x_{j}"] = x
        reals[f"S_{j}"] = s
    return f.slave(reals=reals, ints={"n_points": len(TABLE), "n_gears": 1})


def test_grasp_release_is_independent_of_the_step():
    f = Fmu("DraftGear_Sh2V_RunIn")
    runs = {}
    for h in (1e-3, 1e-5):
        s = grasping_slave(f)
        r = collision(f, s, 80e3, 80e3, 2.0, h)
        runs[h] = (r, s.getInteger([f.vr["n_jumps"]])[0])
    (a, ja), (b, jb) = runs[1e-3], runs[1e-5]
    print(f"peak {a['peak'] / 1e3:.1f} / {b['peak'] / 1e3:.1f} kN, releases {ja} / {jb}")
    assert ja == jb == 1
    for k in ("peak", "max_compression", "max_gear", "absorbed"):
        assert abs(a[k] - b[k]) < 0.01 * abs(b[k]), k
    f.cleanup()


def test_overload_leaves_a_residual_deformation_and_warns_once():
    f = Fmu("DraftGear_Sh2V_RunIn")
    s = f.slave(reals={"S_s": 1.5e6, "k_ks": 2e7})
    collision(f, s, 100e3, 100e3, 3.5, 1e-3)
    residual = s.getReal([f.vr["delta_s_c"]])[0]
    assert residual > 1e-3
    warnings = [m for m in s.messages if m[1] == "logStatusWarning" and "plastically" in m[2]]
    assert len(warnings) == 1 and warnings[0][0] == 1, s.messages
    # Compressing again from q = 0 (1 mm per step): no force until the residual is
    # taken up, the free play having widened by it (I.3).
    vq, vv, vs = f.vr["q"], f.vr["v"], f.vr["S"]
    h, q, first = 1e-3, 0.0, None
    time = _time(s)
    for _ in range(200):
        s.setReal([vq, vv], [q, -1.0])
        s.doStep(currentCommunicationPoint=time, communicationStepSize=h)
        time += h
        q -= 1.0 * h
        if s.getReal([vs])[0] != 0.0:
            first = -q
            break
    assert first is not None and abs(first - residual) < 1.5e-3, (first, residual)
    f.cleanup()


def _time(s):
    """The slave's current time (fmi2GetRealStatus, fmi2LastSuccessfulTime)."""
    from ctypes import byref, c_double

    t = c_double()
    s.fmi2GetRealStatus(s.component, 2, byref(t))
    return t.value
