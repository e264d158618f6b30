//! The hydraulic damper bench test (monograph 10.1.1), the drive and the measurement
//! on any packaged damper FMU with the coupling interface, through its C ABI like an
//! external bench host. The procedure that reports it is [`super::damper`].
//!
//! The fixing heads move harmonically, q = a·sin(ω t), with the velocity amplitude at
//! each control rate V (ω = V/a). After the 30 s bleed, one cycle is recorded:
//! * the working diagram P(S): force against the damper's extension, and its area (the
//!   energy of one cycle);
//! * the power characteristic P(V) by the first method: force against the current rate
//!   in both strokes, the arithmetic mean of the acceleration and deceleration zones at
//!   each rate; and by the second method, one point per control rate (the force at the
//!   greatest rate of each stroke).
//!
//! Forces follow the monograph's sign: P > 0 resists extension, P < 0 compression.

use super::Device;
use crate::coupling::{Q, S, V};

/// The control rates of Table 10.1 [m/s].
pub const CONTROL_RATES: [f64; 4] = [0.075, 0.15, 0.3, 0.6];

/// Bench settings.
#[derive(Clone, Debug)]
pub struct Bench {
    /// Drive amplitude a [m] (25 mm by default).
    pub amplitude: f64,
    /// Bleeding before recording [s].
    pub bleed: f64,
    /// Communication step [s].
    pub step: f64,
    /// Velocity bins of the continuous P(V) per control rate.
    pub bins: usize,
    /// Keep bleeding (whole cycles, up to two hours) until the oil reaches this
    /// temperature [K]: the hot test of 10.1.1 (80 °C at V2).
    pub heat_to: Option<f64>,
}

impl Default for Bench {
    fn default() -> Self {
        Bench { amplitude: 0.025, bleed: 30.0, step: 1e-3, bins: 10, heat_to: None }
    }
}

/// The recorded cycle at one control rate.
#[derive(Clone, Debug, PartialEq)]
pub struct RateResult {
    pub rate: f64,
    /// Samples of the recorded cycle: (t, extension S, rate v, force P).
    pub cycle: Vec<(f64, f64, f64, f64)>,
    /// Second method: force at the greatest rate in extension and in compression [N].
    pub p_extension: f64,
    pub p_compression: f64,
    /// Area of the working diagram P(S) [J].
    pub area: f64,
    /// First method: (|v|, mean force in extension, mean force in compression) per bin.
    pub pv: Vec<(f64, f64, f64)>,
    /// Oil temperature at the end [K], where the FMU has `T_oil`.
    pub t_oil: Option<f64>,
}

impl Bench {
    /// Runs one control rate on a fresh instance of the damper with its settings.
    pub fn run_rate(&self, dut: &Device, rate: f64) -> Result<RateResult, String> {
        let mut s = dut.instance(&format!("bench-{rate}"))?;
        let t_oil_vr = oil_temperature(dut);
        let (a, h) = (self.amplitude, self.step);
        let w = rate / a;
        let period = 2.0 * std::f64::consts::PI / w;
        // Bleed for whole cycles (until the oil is hot enough, for the hot test), then
        // record one.
        let n_cycle = (period / h).round() as usize;
        let mut n_bleed = ((self.bleed / period).ceil() * period / h).round() as usize;
        let mut cycle = Vec::with_capacity(n_cycle);
        let mut t = 0.0;
        let mut k = 0;
        while k < n_bleed + n_cycle {
            let (q, v) = (a * (w * t).sin(), a * w * (w * t).cos());
            let st = s.set_real(&[Q as u32, V as u32], &[q, v])?;
            s.check(st, "fmi2SetReal")?;
            let st = s.do_step(t, h)?;
            s.check(st, "fmi2DoStep")?;
            t += h;
            if k >= n_bleed {
                let (st, out) = s.get_real(&[S as u32])?;
                s.check(st, "fmi2GetReal")?;
                cycle.push((t, a * (w * t).sin(), a * w * (w * t).cos(), out[0]));
            }
            k += 1;
            if k == n_bleed {
                if let (Some(target), Some(vr)) = (self.heat_to, t_oil_vr) {
                    if s.get_real(&[vr])?.1[0] < target && t < 7200.0 {
                        n_bleed += n_cycle;
                    }
                }
            }
        }
        let t_oil = match t_oil_vr {
            Some(vr) => Some(s.get_real(&[vr])?.1[0]),
            None => None,
        };
        let p_extension = cycle.iter().filter(|c| c.2 > 0.0).max_by(|x, y| x.2.total_cmp(&y.2)).map_or(0.0, |c| c.3);
        let p_compression = cycle.iter().filter(|c| c.2 < 0.0).min_by(|x, y| x.2.total_cmp(&y.2)).map_or(0.0, |c| c.3);
        // Area of the closed loop P(S) over the recorded cycle.
        let mut area = 0.0;
        for w2 in cycle.windows(2) {
            area += 0.5 * (w2[0].3 + w2[1].3) * (w2[1].1 - w2[0].1);
        }
        // First method: bins of |v| in each stroke, accelerating and decelerating zones
        // averaged (both fall into the same bin).
        let mut sums = vec![(0.0, 0usize, 0.0, 0usize); self.bins];
        for c in &cycle {
            let i = ((c.2.abs() / rate) * self.bins as f64).floor().min(self.bins as f64 - 1.0) as usize;
            if c.2 >= 0.0 {
                sums[i].0 += c.3;
                sums[i].1 += 1;
            } else {
                sums[i].2 += c.3;
                sums[i].3 += 1;
            }
        }
        let pv = sums
            .iter()
            .enumerate()
            .map(|(i, s)| ((i as f64 + 0.5) / self.bins as f64 * rate, s.0 / s.1.max(1) as f64, s.2 / s.3.max(1) as f64))
            .collect();
        Ok(RateResult { rate, cycle, p_extension, p_compression, area, pv, t_oil })
    }
}

/// The hot test of 10.1.1: bleeding at V2 = 0.15 m/s until the oil has reached
/// `temperature`, then one recorded cycle.
pub fn heated(bench: &Bench, dut: &Device, temperature: f64) -> Result<RateResult, String> {
    Bench { heat_to: Some(temperature), ..bench.clone() }.run_rate(dut, CONTROL_RATES[1])
}

/// The cold test of 10.1.1 (and any other start temperature): the damper comes out of
/// the climatic chamber at `temperature` and is tested at V2 without bleeding. The FMU
/// must have the parameter `T_start`.
pub fn at_temperature(bench: &Bench, dut: &Device, temperature: f64) -> Result<RateResult, String> {
    let mut cold = dut.clone();
    cold.set("T_start", temperature)?;
    // No bleed: the damper is tested as it comes out of the oven or the climatic chamber.
    Bench { bleed: 0.0, ..bench.clone() }.run_rate(&cold, CONTROL_RATES[1])
}

/// The damper's oil temperature output: `T_oil`, else its first temperature output.
pub fn oil_temperature(dut: &Device) -> Option<u32> {
    dut.output("T_oil").or_else(|| dut.temperature().map(|t| t.0))
}
