"""The fmpy bench script against the quadratic law (short bleed, stiff fixings, beta
held constant)."""

from conftest import Fmu
from damper_bench import CONTROL_RATES, run_rate


def test_bench_script_sees_beta_v_squared_and_the_cycle_energy():
    f = Fmu("HydraulicDamper")
    for v in CONTROL_RATES:
        r = run_rate(f, v, bleed=2.0, reals={"k_k": 1e9, "beta_c": 1.2e5, "beta_e": 0.8e5}, ints={"beta_follows_T": 0})
        w = v / 0.025
        assert abs(r["p_extension"] - 0.8e5 * v * v) < 0.01 * 0.8e5 * v * v
        assert abs(r["p_compression"] + 1.2e5 * v * v) < 0.01 * 1.2e5 * v * v
        area = 4 / 3 * 2.0e5 * 0.025**3 * w * w
        assert abs(r["area"] - area) < 0.01 * area
    f.cleanup()
