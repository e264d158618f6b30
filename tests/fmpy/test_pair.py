"""Two gears in one coupling through the packaged DraftGearPair FMUs."""

import numpy as np

from conftest import Fmu, collision


def test_identical_pair_reproduces_two_gears_in_series():
    single, pair = Fmu("DraftGear_Sh2V_RunIn"), Fmu("DraftGearPair_Sh2V_RunIn")
    a = collision(single, single.slave(), 100e3, 100e3, 2.0, 1e-3)
    b = collision(pair, pair.slave(), 100e3, 100e3, 2.0, 1e-3)
    for k in ("peak", "max_compression", "absorbed", "ke1"):
        assert abs(a[k] - b[k]) <= 1e-9 * abs(a[k]), (k, a[k], b[k])
    single.cleanup()
    pair.cleanup()


def test_a_hammer_car_with_sh2v_against_a_rubber_gear():
    f = Fmu("DraftGearPair_R2P_Dynamic")
    s = f.slave()
    vq, vv, vs = f.vr["q"], f.vr["v"], f.vr["S"]
    x1, x2, b1, b2 = (f.vr[n] for n in ["x_gear_1", "x_gear_2", "branch_1", "branch_2"])
    m, h, v = 100e3, 1e-3, 1.5
    pos1 = pos2 = vel1 = 0.0
    vel2, force, rows = v, 0.0, []
    for k in range(600):
        v1h, v2h = vel1 - force / m * h / 2, vel2 + force / m * h / 2
        s.setReal([vq, vv], [pos1 - pos2, v1h - v2h])
        s.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        force, g1, g2 = s.getReal([vs, x1, x2])
        br = s.getInteger([b1, b2])
        pos1, pos2 = pos1 + v1h * h, pos2 + v2h * h
        vel1, vel2 = v1h - force / m * h / 2, v2h + force / m * h / 2
        rows.append((force, g1, g2, br[0], br[1]))
        if pos1 - pos2 >= 0 and k > 0:
            break
    r = np.array(rows)
    # Both gears compress; the softer rubber gear takes more stroke at equal force.
    assert r[:, 1].max() > 0.01 and r[:, 2].max() > 0.005
    assert r[:, 1].max() > r[:, 2].max()
    # Each gear goes its own way through the branches: their sequences differ.
    seq = lambda col: [int(b) for i, b in enumerate(col) if i == 0 or b != col[i - 1]]
    s1, s2 = seq(r[:, 3]), seq(r[:, 4])
    print("gear 1 branches", s1, "gear 2 branches", s2)
    assert 1 in s1 and 1 in s2 and s1 != s2
    f.cleanup()
