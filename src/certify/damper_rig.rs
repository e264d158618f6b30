//! The hydraulic damper bench test (monograph 10.1.1), the drive and the measurement
//! on any packaged damper FMU with the coupling interface, through its C ABI like an
//! external bench host. The procedure that reports it is [`super::damper`].
//!
//! The fixing heads move harmonically, q = a·sin(ω t), with the velocity amplitude at
//! each control rate V (ω = V/a), in whole cycles. The bench cools the oil as 10.1.1
//! asks (at most 80 °C): where the next cycle would heat the oil past it (by the last
//! cycle's rise) the drive stops until the oil has cooled 10 K below (the damper's own
//! heat loss at rest). After the 30 s bleed, one cycle is recorded:
//! * the working diagram P(S): force against the damper's extension, and its area (the
//!   energy of one cycle);
//! * the power characteristic P(V) by the first method: force against the current rate
//!   in both strokes, the arithmetic mean of the acceleration and deceleration zones at
//!   each rate; and by the second method, one point per control rate (the force at the
//!   greatest rate of each stroke).
//!
//! Forces follow the monograph's sign: P > 0 resists extension, P < 0 compression.

use super::Device;

/// The control rates of Table 10.1 [m/s].
pub const CONTROL_RATES: [f64; 4] = [0.075, 0.15, 0.3, 0.6];

/// The hot test's oil temperature and the bench's cooling limit, 80 °C (10.1.1) [K].
pub const HOT: f64 = 353.15;

/// Longest bleed of the hot test [s]: a damper whose oil is not at 80 °C by then is
/// reported as not reaching it.
pub const HOT_BLEED_CAP: f64 = 7200.0;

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
    /// Keep bleeding (whole cycles, up to [`HOT_BLEED_CAP`]) until the oil reaches this
    /// temperature [K]: the hot test of 10.1.1 (80 °C at V2).
    pub heat_to: Option<f64>,
    /// The bench's cooling (10.1.1: the oil kept at or below 80 °C): when the oil is
    /// above this [K] at the end of a cycle the drive stops until the oil has cooled
    /// 10 K below it; None: no cooling.
    pub cool_above: Option<f64>,
    /// The control rates V1...V4 [m/s] (Table 10.1).
    pub rates: [f64; 4],
    /// The cold test's temperature [K]: the lowest of the damper's climatic version.
    pub cold: f64,
}

impl Default for Bench {
    fn default() -> Self {
        Bench {
            amplitude: 0.025,
            bleed: 30.0,
            step: 1e-3,
            bins: 10,
            heat_to: None,
            cool_above: Some(HOT),
            rates: CONTROL_RATES,
            cold: 213.15,
        }
    }
}

/// The lowest working temperature of a climatic version (GOST 15150-69) [K]: U
/// (temperate) −45 °C, UHL and HL (cold) −60 °C.
pub fn climate_minimum(version: &str) -> Option<f64> {
    match version.to_ascii_uppercase().as_str() {
        "U" => Some(228.15),
        "UHL" | "HL" => Some(213.15),
        _ => None,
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
    /// Oil temperature at the end [K], where the FMU has `T_oil`, and the highest it had.
    pub t_oil: Option<f64>,
    pub t_max: Option<f64>,
    /// Cooling stops of the drive, and their time in all [s].
    pub pauses: usize,
    pub paused: f64,
    /// The greatest drive rate of the recorded cycle as sampled [m/s] (10.1.1: within
    /// ±5 % of the control rate).
    pub real_rate: f64,
}

impl Bench {
    /// Runs one control rate on a fresh instance of the damper with its settings: whole
    /// cycles of bleeding (until the oil is hot enough, for the hot test), the drive
    /// stopped at the end of a cycle while the oil is above the cooling limit, then one
    /// recorded cycle.
    pub fn run_rate(&self, dut: &Device, rate: f64) -> Result<RateResult, String> {
        let ([vq, vv, vs], _) = dut.drive_interface()?;
        let mut s = dut.instance(&format!("bench-{rate}"))?;
        let t_oil_vr = oil_temperature(dut);
        let (a, h) = (self.amplitude, self.step);
        let w = rate / a;
        let period = 2.0 * std::f64::consts::PI / w;
        let n_cycle = (period / h).round() as usize;
        let bleed_cycles = (self.bleed / period).ceil() as usize;
        let mut t = 0.0;
        let mut t_max = f64::NEG_INFINITY;
        let oil = |s: &mut crate::import::Slave| -> Result<Option<f64>, String> {
            match t_oil_vr {
                Some(vr) => Ok(Some(s.get_real(&[vr])?.1[0])),
                None => Ok(None),
            }
        };
        let mut cycle = Vec::with_capacity(n_cycle);
        let (mut done, mut driven) = (0, 0usize);
        let mut cooling = self.cool_above.map(|limit| Cooling::new(limit, [vq, vv]));
        loop {
            let heating = match (self.heat_to, oil(&mut s)?) {
                (Some(target), Some(temp)) => temp < target && t < HOT_BLEED_CAP,
                _ => false,
            };
            let record = done >= bleed_cycles && !heating;
            // The bench's cooling; never in the hot test, which heats to the limit.
            if let (Some(c), Some(vr), None) = (cooling.as_mut(), t_oil_vr, self.heat_to) {
                // Held where the drive stopped (the drive's phase goes on after it).
                let q_held = a * (w * driven as f64 * h).sin();
                c.before_cycle(&mut s, &mut t, vr, q_held).map_err(|e| format!("V = {rate} m/s: {e}"))?;
            }
            let t_start = t;
            for k in 0..n_cycle {
                // The drive's own time: continuous over cycles and pauses.
                let tau = driven as f64 * h;
                driven += 1;
                let (q, v) = (a * (w * tau).sin(), a * w * (w * tau).cos());
                let st = s.set_real(&[vq, vv], &[q, v])?;
                s.check(st, "fmi2SetReal")?;
                let st = s.do_step(t, h)?;
                s.check(st, "fmi2DoStep")?;
                t += h;
                if record {
                    let (st, out) = s.get_real(&[vs])?;
                    s.check(st, "fmi2GetReal")?;
                    let tau = tau + h;
                    cycle.push((t - t_start, a * (w * tau).sin(), a * w * (w * tau).cos(), out[0]));
                }
                if k % 64 == 0 {
                    if let Some(x) = oil(&mut s)? {
                        t_max = t_max.max(x);
                    }
                }
            }
            done += 1;
            if record {
                break;
            }
        }
        let t_oil = oil(&mut s)?;
        let t_max = t_oil.map(|x| t_max.max(x));
        let real_rate = cycle.iter().map(|c| c.2.abs()).fold(0.0, f64::max);
        let samples: Vec<(f64, f64, f64)> = cycle.iter().map(|c| (c.1, c.2, c.3)).collect();
        let (p_extension, p_compression, area) = diagram(None, &samples);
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
        let (pauses, paused) = cooling.map_or((0, 0.0), |c| (c.stops, c.time));
        Ok(RateResult { rate, cycle, p_extension, p_compression, area, pv, t_oil, t_max, pauses, paused, real_rate })
    }
}

/// A recorded cycle's figures from its samples (S, v, P), in order: the forces at the
/// greatest rate of each stroke (the second method) and the area of the closed loop
/// P(S), from `start` (S, P) where the cycle's start is known, else from the first
/// sample.
pub fn diagram(start: Option<(f64, f64)>, samples: &[(f64, f64, f64)]) -> (f64, f64, f64) {
    let p_extension = samples.iter().filter(|c| c.1 > 0.0).max_by(|x, y| x.1.total_cmp(&y.1)).map_or(0.0, |c| c.2);
    let p_compression = samples.iter().filter(|c| c.1 < 0.0).min_by(|x, y| x.1.total_cmp(&y.1)).map_or(0.0, |c| c.2);
    let points = start.into_iter().chain(samples.iter().map(|c| (c.0, c.2)));
    let (mut area, mut last) = (0.0, None::<(f64, f64)>);
    for (x, f) in points {
        if let Some((x0, f0)) = last {
            area += 0.5 * (f0 + f) * (x - x0);
        }
        last = Some((x, f));
    }
    (p_extension, p_compression, area)
}

/// The bench's cooling (10.1.1: the oil at most 80 °C): before each cycle, where the
/// cycle would heat the oil past the limit by the last cycle's rise, the drive stops
/// until the oil has cooled 10 K below it.
#[derive(Clone, Debug)]
pub struct Cooling {
    pub limit: f64,
    /// The drive's displacement and rate inputs.
    drive: [u32; 2],
    /// The oil temperature at the start of the last cycle.
    last: Option<f64>,
    /// Stops so far, and their time in all [s].
    pub stops: usize,
    pub time: f64,
}

impl Cooling {
    /// Cooling to `limit` [K] for a damper driven through the inputs `drive` (its
    /// displacement and rate).
    pub fn new(limit: f64, drive: [u32; 2]) -> Cooling {
        Cooling { limit, drive, last: None, stops: 0, time: 0.0 }
    }

    /// Before a cycle of the damper `s` (oil temperature output `vr`) at time `t`, the
    /// drive at `q_held`: a stop where needed.
    pub fn before_cycle(&mut self, s: &mut crate::import::Slave, t: &mut f64, vr: u32, q_held: f64) -> Result<(), String> {
        let now = s.get_real(&[vr])?.1[0];
        let rise = self.last.map_or(0.0, |b| (now - b).max(0.0));
        if now + rise > self.limit {
            self.stops += 1;
            self.time += cool_down(s, t, vr, self.limit, q_held, self.drive)?;
        }
        self.last = Some(s.get_real(&[vr])?.1[0]);
        Ok(())
    }
}

/// The bench's cooling stop: the damper held at `q_held` (at rest) in 1 s steps until
/// its oil (output `vr`) has cooled 10 K below `limit`; the time it took [s].
pub fn cool_down(s: &mut crate::import::Slave, t: &mut f64, vr: u32, limit: f64, q_held: f64, drive: [u32; 2]) -> Result<f64, String> {
    let t0 = *t;
    while s.get_real(&[vr])?.1[0] > limit - 10.0 {
        if *t - t0 > 36_000.0 {
            return Err(format!("the oil does not cool below {:.1} degC at rest within 10 h", limit - 10.0 - 273.15));
        }
        let st = s.set_real(&drive, &[q_held, 0.0])?;
        s.check(st, "fmi2SetReal")?;
        let st = s.do_step(*t, 1.0)?;
        s.check(st, "fmi2DoStep")?;
        *t += 1.0;
    }
    Ok(*t - t0)
}

/// The hot test of 10.1.1: bleeding at V2 = 0.15 m/s until the oil has reached
/// `temperature`, then one recorded cycle.
pub fn heated(bench: &Bench, dut: &Device, temperature: f64) -> Result<RateResult, String> {
    Bench { heat_to: Some(temperature), ..bench.clone() }.run_rate(dut, bench.rates[1])
}

/// The cold test of 10.1.1 (and any other start temperature): the damper comes out of
/// the climatic chamber at `temperature` and is tested at V2 without bleeding. The FMU
/// must have the parameter `T_start`.
pub fn at_temperature(bench: &Bench, dut: &Device, temperature: f64) -> Result<RateResult, String> {
    let mut cold = dut.clone();
    cold.set("T_start", temperature)?;
    // No bleed: the damper is tested as it comes out of the oven or the climatic chamber.
    Bench { bleed: 0.0, ..bench.clone() }.run_rate(&cold, bench.rates[1])
}

/// The damper's oil temperature output: `T_oil`, else its first temperature output.
pub fn oil_temperature(dut: &Device) -> Option<u32> {
    dut.output("T_oil").or_else(|| dut.temperature().map(|t| t.0))
}
