"""Hydraulic dampers through the packaged FMUs (chapter 4)."""

import math

import pytest
from fmpy.fmi1 import FMICallException

from conftest import Fmu


def harmonic(f, s, h, t_end=2.0, a=0.025, v_max=0.15, names=("q", "v")):
    w = v_max / a
    vq, vv = f.vr[names[0]], f.vr[names[1]]
    peak, t = 0.0, 0.0
    for _ in range(int(round(t_end / h))):
        s.setReal([vq, vv], [a * math.sin(w * t), a * w * math.cos(w * t)])
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
        peak = max(peak, abs(s.getReal([f.vr["S"]])[0]))
    return peak, s.getReal([f.vr["T_oil"], f.vr["E_abs"]])


def test_bench_drive_does_not_depend_on_the_step():
    f = Fmu("HydraulicDamper")
    (pa, (ta, ea)), (pb, (tb, eb)) = harmonic(f, f.slave(), 1e-3), harmonic(f, f.slave(), 1e-5)
    print(f"peak {pa:.1f} / {pb:.1f} N, T_oil {ta - 273.15:.4f} / {tb - 273.15:.4f} degC, E_abs {ea:.2f} / {eb:.2f} J")
    assert abs(pa - pb) < 0.01 * pb and abs(ea - eb) < 0.01 * eb and abs(ta - tb) < 0.01 * (tb - 293.15)
    # The force follows beta*v^2 at the peak velocity (0.15 m/s), element k's lag aside.
    assert abs(pb - 1e5 * 0.15**2) < 0.02 * 1e5 * 0.15**2
    f.cleanup()


def test_inclined_damper_steps_and_projects():
    f = Fmu("InclinedDamper")
    s = f.slave()
    harmonic(f, s, 1e-3, t_end=1.0, names=("Delta", "Delta_dot"))
    S, Sz, Sy = s.getReal([f.vr["S"], f.vr["S_z"], f.vr["S_y"]])
    assert abs(math.hypot(Sz, Sy) - abs(S)) < 1e-9 * abs(S) and Sy != 0.0
    f.cleanup()


@pytest.mark.parametrize("name,value,culprit", [("beta_c", -1.0, "beta_c = -1"), ("k_k", 0.0, "k_k = 0"), ("nu_2_T", 323.15, "nu_1_T = nu_2_T")])
def test_bad_parameters_are_named(name, value, culprit):
    check_named_error("HydraulicDamper", {name: value}, culprit)


def test_an_after_plunger_chamber_wider_than_the_plunger_is_named():
    check_named_error("HydraulicMember", {"beta_rear": 4e5, "rear_area": 0.02}, "rear_area = 0.02")


def test_a_beta_table_out_of_order_is_named():
    check_named_error("HydraulicMember", {"table_n": 3, "table_x_2": 0.0}, "table_x_2 = 0 m must be above table_x_1")


def check_named_error(model, reals, culprit):
    f = Fmu(model)
    s = f.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    ints = {n: x for n, x in reals.items() if isinstance(x, int)}
    floats = {n: x for n, x in reals.items() if n not in ints}
    s.setReal([f.vr[n] for n in floats], list(floats.values()))
    if ints:
        s.setInteger([f.vr[n] for n in ints], list(ints.values()))
    with pytest.raises(FMICallException):
        s.exitInitializationMode()
    assert culprit in s.messages[-1][2], s.messages
    f.cleanup()


def test_hydraulic_member_absorbs_a_collision_within_its_strokes():
    from conftest import collision

    f = Fmu("HydraulicMember")
    s = f.slave()
    r = collision(f, s, 20e3, 20e3, 1.0, 1e-3, t_max=2.0)
    q1, W, E, Es = s.getReal([f.vr["q_1"], f.vr["W"], f.vr["E_abs"], f.vr["E_stored"]])
    print(f"peak {r['peak'] / 1e3:.1f} kN, absorbed {E:.1f} J of W {W:.1f} J, q_1 {q1 * 1e3:.2f} mm")
    assert 0.0 <= q1 <= f.start("stroke_1")
    assert E > 0 and abs(W - E - Es) < 1e-6 * abs(W)
    assert abs(r["ke0"] - r["ke1"] - E - Es) < 0.01 * r["ke0"]
    f.cleanup()


def test_hydraulic_member_with_after_plunger_chamber_works_both_ways():
    """(4.34): with beta_rear the member resists extension too, independent of the step
    (the after-plunger chamber fed from chamber O, as the defaults have it)."""
    f = Fmu("HydraulicMember")
    a, w = 0.025, 2 * math.pi * 2.0

    def run(h):
        s = f.slave(reals={"beta_rear": 4e5})
        t, lo, hi, rear_at_hi = 0.0, 0.0, 0.0, 0.0
        for _ in range(int(round(1.0 / h))):
            s.setReal([f.vr["q"], f.vr["v"]], [-a * (1 - math.cos(w * t)), -a * w * math.sin(w * t)])
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
            S, S_rear = s.getReal([f.vr["S"], f.vr["S_rear"]])
            lo = min(lo, S)
            if S > hi:
                hi, rear_at_hi = S, S_rear
        W, E, Es = s.getReal([f.vr["W"], f.vr["E_abs"], f.vr["E_stored"]])
        return lo, hi, rear_at_hi, E, abs(W - E - Es) / W

    (lo_a, hi_a, rear_a, e_a, bal_a), (lo_b, hi_b, rear_b, e_b, bal_b) = run(1e-3), run(1e-5)
    print(f"compression {-lo_a / 1e3:.3f} / {-lo_b / 1e3:.3f} kN, extension {hi_a / 1e3:.3f} / {hi_b / 1e3:.3f} kN, "
          f"E_abs {e_a:.2f} / {e_b:.2f} J")
    assert lo_b < 0 < hi_b, "compression and extension resisted"
    # The pull is the after-plunger chamber's force with the seal friction added (4.3),
    # less chamber O's, which the return spring of chamber 1 loads as it pushes its
    # liquid back.
    assert 0 < hi_b <= rear_b * (1 + f.start("kappa_0")) * (1 + 1e-12)
    for x, y in [(lo_a, lo_b), (hi_a, hi_b), (e_a, e_b)]:
        assert abs(x - y) < 0.01 * abs(y)
    assert bal_a < 1e-9 and bal_b < 1e-9
    f.cleanup()


def test_a_chambers_values_on_its_own_piston_are_reduced_to_the_plunger():
    """(4.7), (4.23): chamber 1 given on its own piston of area F_1 = 0.4*F0 (force 8 kN,
    stiffness 0.16 MN/m, stroke 150 mm) is the default chamber given reduced (20 kN,
    1 MN/m, 60 mm); its piston travels F0/F_1 times the reduced displacement."""
    f = Fmu("HydraulicMember")
    f0 = f.start("plunger_area")
    own = {"area_1": 0.4 * f0, "S_R0_1": 0.4 * f.start("S_R0_1"), "k_R_1": 0.16 * f.start("k_R_1"), "stroke_1": f.start("stroke_1") / 0.4}

    def run(reals):
        s = f.slave(reals=reals)
        t, h, rows = 0.0, 1e-3, []
        for _ in range(400):
            q = -0.04 * math.sin(math.pi * t / 0.4) ** 2
            s.setReal([f.vr["q"], f.vr["v"]], [q, 0.0])
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
            rows.append(s.getReal([f.vr["S"], f.vr["q_1"], f.vr["q_1_piston"], f.vr["E_abs"]]))
        return rows

    reduced, given = run({}), run(own)
    for (sa, qa, pa, ea), (sb, qb, pb, eb) in zip(reduced, given):
        assert abs(sa - sb) <= 1e-9 * max(abs(sa), 1.0) and abs(ea - eb) <= 1e-9 * max(ea, 1.0)
        assert qa == pa and abs(pb - qb / 0.4) <= 1e-12 * max(pb, 1e-9)
    assert max(r[1] for r in given) > 0.01, "the chamber's piston moved"
    f.cleanup()


def test_hydraulic_member_with_the_exact_column_in_a_collision():
    """(4.21)-(4.22): a 20 t car at 1 m/s into the member with the exact liquid column
    (0.3 m): W = E_abs + E_stored, the car's energy accounted for, the host's step
    immaterial, and close to the linear column (4.25) of the same length at its mean
    pressure; a column shorter than the chambers' displacement is refused by name."""
    from conftest import collision

    f = Fmu("HydraulicMember")
    results = {}
    for form, h in [(1, 1e-3), (1, 1e-4), (0, 1e-4)]:
        s = f.slave(reals={"liquid_length": 0.3}, ints={"column_form": form})
        r = collision(f, s, 20e3, 20e3, 1.0, h, t_max=2.0)
        W, E, Es = s.getReal([f.vr["W"], f.vr["E_abs"], f.vr["E_stored"]])
        assert abs(W - E - Es) < 1e-6 * abs(W)
        assert abs(r["ke0"] - r["ke1"] - E - Es) < 0.01 * r["ke0"]
        results[(form, h)] = (r["peak"], E)
    (pa, ea), (pb, eb), (pl, el) = results[(1, 1e-3)], results[(1, 1e-4)], results[(0, 1e-4)]
    print(f"exact column: peak {pa / 1e3:.3f} / {pb / 1e3:.3f} kN, E_abs {ea:.2f} / {eb:.2f} J; linear: {pl / 1e3:.3f} kN, {el:.2f} J")
    assert abs(pa - pb) < 0.005 * pb and abs(ea - eb) < 0.005 * eb
    assert abs(pl - pb) < 0.05 * pb
    check_named_error("HydraulicMember", {"column_form": 1}, "liquid_length = 0.05 m: with column_form = 1")
