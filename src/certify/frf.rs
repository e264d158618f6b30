//! Frequency characteristics of a transient and the identification of natural
//! frequencies and damping from them (monograph 10.3, (10.8)-(10.12)), plain numerics.
//!
//! A record x(t) that starts at 0 with a non-zero rate and dies out is read as a
//! transfer function's impulse response; its Fourier transform Z(f) is computed by the
//! FFT of the record padded with zeros to N = 2ⁿ points, `Z(f_k) = Δt·Σ xₙ·e^(−2πikn/N)`
//! (the trapezoid rule of the Fourier integral, since x(0) = 0). The amplitude A(f) = |Z|
//! and imaginary I(f) = Im Z characteristics are searched for resonances by (10.12), and
//! at each the system is identified as one degree of freedom,
//! `Z ∝ 1/(ω₀² − ω² + 2i·h·ω)`, so that with F = f₀²
//!
//! `1/A² ∝ (F − f²)² + (h/π)²·f²` and `f/I ∝ −[(F − f²)² + (h/π)²·f²]`.
//!
//! Three neighbouring points of A give f_a, k_a (10.8)-(10.9), three of I give f_im,
//! k_im (10.10)-(10.11); both k are the damping coefficient h [1/s] of
//! `ẍ + 2h·ẋ + ω₀²x = 0` (h = ζ·ω₀), the f the undamped natural frequency [Hz].
//!
//! # Readings of the printed formulas (OCR damage and one misprint)
//! The formulas were derived anew from the one-degree-of-freedom characteristic above
//! and compared with the print:
//! * (10.8): the numerator is `((f_a² − f₂²)·α)² − (f_a² − f₁²)²`; the print lost the
//!   square of the second term.
//! * (10.9): the ratio of the two differences is f_a⁴ (the elimination is linear in
//!   F² once the f⁴ terms are collected), so f_a is its fourth root; the print's nested
//!   root is that. β = A(f₂)/A(f₃) (printed A(f₂)/A(f₂)).
//! * (10.11): the numerator is `(φf₂⁴ − f₃⁴)·θ − (ψf₂⁴ − f₁⁴)·τ`; the print has φ in the
//!   second bracket, which does not give f_im = f₀ for an exact one-degree-of-freedom
//!   characteristic (the test in this module shows that the corrected one does).
//! * (10.10) as printed.
//! * The 0.7 level: h = π·(f_a − f_b) between the crossings of 0.7·A(f_r) nearest the
//!   resonance on either side (linear interpolation between bins); for a lone resonance
//!   these are the monograph's max and min f. The level is the half-power level 1/√2
//!   rounded, so h is exact only for light damping: the tests state its bias.

use rustfft::num_complex::Complex64;

/// The monograph's preferred transform length for identifying damping (10.3).
pub const PREFERRED_POINTS: usize = 16_384;

/// The level of the amplitude at which a record counts as ended, and below which a
/// frequency no longer counts as carrying the response (10.3: 0.05 of the maximum).
pub const FIVE_PERCENT: f64 = 0.05;

/// The amplitude level of the bandwidth estimate h = π(f_a − f_b).
pub const BANDWIDTH_LEVEL: f64 = 0.7;

/// The Fourier transform of a record at f_k = k·df, k = 0 … N/2.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    pub df: f64,
    pub z: Vec<Complex64>,
}

impl Spectrum {
    /// The transform of `x` sampled every `dt` seconds, padded with zeros to the power
    /// of two at least `max(x.len(), n_min)`.
    pub fn of(x: &[f64], dt: f64, n_min: usize) -> Spectrum {
        let n = x.len().max(n_min).max(2).next_power_of_two();
        let mut buf: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
        buf.resize(n, Complex64::new(0.0, 0.0));
        rustfft::FftPlanner::new().plan_fft_forward(n).process(&mut buf);
        buf.truncate(n / 2 + 1);
        for z in &mut buf {
            *z *= dt;
        }
        Spectrum { df: 1.0 / (n as f64 * dt), z: buf }
    }

    pub fn frequency(&self, k: usize) -> f64 {
        k as f64 * self.df
    }
    /// A(f_k) = |Z(f_k)|.
    pub fn amplitude(&self, k: usize) -> f64 {
        self.z[k].norm()
    }
    /// I(f_k) = Im Z(f_k).
    pub fn imaginary(&self, k: usize) -> f64 {
        self.z[k].im
    }
}

/// One resonance with its one-degree-of-freedom identification (Table 10.2's row).
/// `None` where a formula has no solution (the table's asterisk).
#[derive(Clone, Debug, PartialEq)]
pub struct Resonance {
    /// Resonance frequency f_r [Hz] (10.12) and the amplitude there A(f_r).
    pub f_r: f64,
    pub a_r: f64,
    /// Natural frequency [Hz] and damping coefficient [1/s] from three AFC points.
    pub f_a: Option<f64>,
    pub k_a: Option<f64>,
    /// The same from three IFC points.
    pub f_im: Option<f64>,
    pub k_im: Option<f64>,
    /// Damping coefficient [1/s] from the width at 0.7 of the peak.
    pub h: Option<f64>,
}

/// A root of a value that must be positive and finite.
fn root(x: f64, n: i32) -> Option<f64> {
    (x.is_finite() && x > 0.0).then(|| if n == 2 { x.sqrt() } else { x.sqrt().sqrt() })
}

/// (10.8)-(10.9): f_a [Hz] and k_a [1/s] from the amplitudes `a` at three frequencies `f`.
pub fn from_amplitude(f: [f64; 3], a: [f64; 3]) -> (Option<f64>, Option<f64>) {
    let [f1, f2, f3] = f.map(|x| x * x);
    let alpha = a[1] / a[0];
    let beta = a[1] / a[2];
    let (al2, be2) = (alpha * alpha, beta * beta);
    let num = (f1 * f1 - f2 * f2 * al2) / (f2 * al2 - f1) - (f3 * f3 - f2 * f2 * be2) / (f2 * be2 - f3);
    let den = (1.0 - be2) / (f2 * be2 - f3) - (1.0 - al2) / (f2 * al2 - f1);
    let Some(f_a) = root(num / den, 4) else { return (None, None) };
    let fa2 = f_a * f_a;
    let g2 = (((fa2 - f2) * alpha).powi(2) - (fa2 - f1).powi(2)) / (f1 - f2 * al2);
    (Some(f_a), root(g2, 2).map(|g| std::f64::consts::PI * g))
}

/// (10.10)-(10.11): f_im [Hz] and k_im [1/s] from the imaginary parts `i` at three
/// frequencies `f`.
pub fn from_imaginary(f: [f64; 3], i: [f64; 3]) -> (Option<f64>, Option<f64>) {
    let [f1, f2, f3] = f.map(|x| x * x);
    let psi = f[0] * i[1] / (f[1] * i[0]);
    let phi = f[2] * i[1] / (f[1] * i[2]);
    let theta = psi * f2 - f1;
    let tau = phi * f2 - f3;
    let f4 = ((phi * f2 * f2 - f3 * f3) * theta - (psi * f2 * f2 - f1 * f1) * tau) / ((psi - 1.0) * tau - (phi - 1.0) * theta);
    let Some(f_im) = root(f4, 4) else { return (None, None) };
    let fi2 = f_im * f_im;
    let g2 = (fi2 * fi2 * (psi - 1.0) - 2.0 * fi2 * (psi * f2 - f1) + (psi * f2 * f2 - f1 * f1)) / (f1 - psi * f2);
    (Some(f_im), root(g2, 2).map(|g| std::f64::consts::PI * g))
}

/// h = π(f_a − f_b) at the 0.7 level around the peak at bin `k`; None if the
/// amplitude does not fall to that level on both sides before the spectrum ends.
pub fn bandwidth(s: &Spectrum, k: usize) -> Option<f64> {
    let level = BANDWIDTH_LEVEL * s.amplitude(k);
    let crossing = |j: usize, i: usize| {
        // Between bins j (above the level) and i (at or below it).
        let (aj, ai) = (s.amplitude(j), s.amplitude(i));
        s.frequency(j) + (s.frequency(i) - s.frequency(j)) * (aj - level) / (aj - ai)
    };
    let below = (1..=k).rev().find(|&i| s.amplitude(i - 1) <= level).map(|i| crossing(i, i - 1))?;
    let above = (k..s.z.len() - 1).find(|&i| s.amplitude(i + 1) <= level).map(|i| crossing(i, i + 1))?;
    Some(std::f64::consts::PI * (above - below))
}

/// The resonances (10.12) with an amplitude of at least `min_level` of the largest,
/// each identified by (10.8)-(10.11) and the 0.7 level.
pub fn resonances(s: &Spectrum, min_level: f64) -> Vec<Resonance> {
    let n = s.z.len();
    let a_max = (1..n).map(|k| s.amplitude(k)).fold(0.0, f64::max);
    let mut out = vec![];
    for k in 2..n.saturating_sub(1) {
        let (a1, a2, a3) = (s.amplitude(k - 1), s.amplitude(k), s.amplitude(k + 1));
        let peak = (a1 <= a2 && a2 > a3) || (a1 < a2 && a2 >= a3);
        if !peak || a2 < min_level * a_max || a2 == 0.0 {
            continue;
        }
        let f = [s.frequency(k - 1), s.frequency(k), s.frequency(k + 1)];
        let (f_a, k_a) = from_amplitude(f, [a1, a2, a3]);
        let (f_im, k_im) = from_imaginary(f, [s.imaginary(k - 1), s.imaginary(k), s.imaginary(k + 1)]);
        out.push(Resonance { f_r: f[1], a_r: a2, f_a, k_a, f_im, k_im, h: bandwidth(s, k) });
    }
    out
}

/// The length of the record up to T, the moment after which it stays within
/// `level` of its largest magnitude (10.3: the recorder is switched off at T).
pub fn record_end(x: &[f64], level: f64) -> usize {
    let max = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    x.iter().rposition(|v| v.abs() > level * max).map_or(0, |i| i + 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The exact one-degree-of-freedom characteristic Z = 1/(ω₀² − ω² + 2ihω).
    fn exact(f0: f64, h: f64, f: f64) -> Complex64 {
        let (w0, w) = (2.0 * PI * f0, 2.0 * PI * f);
        1.0 / Complex64::new(w0 * w0 - w * w, 2.0 * h * w)
    }

    #[test]
    fn the_three_point_formulas_are_exact_on_one_degree_of_freedom() {
        for (f0, zeta) in [(0.8, 0.02), (2.0, 0.1), (5.0, 0.3)] {
            let h = zeta * 2.0 * PI * f0;
            for f in [[0.9 * f0, 0.97 * f0, 1.02 * f0], [0.5 * f0, 1.1 * f0, 1.3 * f0]] {
                let z = f.map(|x| exact(f0, h, x));
                let (fa, ka) = from_amplitude(f, z.map(|z| z.norm()));
                let (fi, ki) = from_imaginary(f, z.map(|z| z.im));
                for (got, want) in [(fa, f0), (ka, h), (fi, f0), (ki, h)] {
                    let got = got.expect("solvable");
                    assert!((got - want).abs() < 1e-9 * want, "{got} against {want} (f0 {f0}, zeta {zeta}, {f:?})");
                }
            }
        }
    }

    #[test]
    fn the_printed_imaginary_formula_misses_the_natural_frequency() {
        // (10.11) as printed, with φ in the second bracket: not f₀.
        let (f0, h) = (2.0, 0.1 * 2.0 * PI * 2.0);
        let f = [1.9, 2.0, 2.1];
        let i = f.map(|x| exact(f0, h, x).im);
        let [f1, f2, f3] = f.map(|x| x * x);
        let psi = f[0] * i[1] / (f[1] * i[0]);
        let phi = f[2] * i[1] / (f[1] * i[2]);
        let (theta, tau) = (psi * f2 - f1, phi * f2 - f3);
        let printed = ((phi * f2 * f2 - f3 * f3) * theta - (phi * f2 * f2 - f1 * f1) * tau) / ((psi - 1.0) * tau - (phi - 1.0) * theta);
        let corrected = from_imaginary(f, i).0.unwrap();
        assert!((corrected - f0).abs() < 1e-9);
        let printed_f = if printed > 0.0 { printed.sqrt().sqrt() } else { f64::NAN };
        println!("printed (10.11): f_im = {printed_f} Hz for f0 = {f0} Hz");
        assert!(printed_f.is_nan() || (printed_f - f0).abs() > 0.05, "printed (10.11) gives {printed_f}");
    }

    #[test]
    fn record_end_follows_the_five_percent_rule() {
        let x: Vec<f64> = (0..1000).map(|n| (-(n as f64) / 100.0).exp() * if n % 2 == 0 { 1.0 } else { -1.0 }).collect();
        let t = record_end(&x, 0.05);
        // e^(−n/100) = 0.05 at n = 299.6: the last sample above the level is 299.
        assert_eq!(t, 300);
        assert!(x[t..].iter().all(|v| v.abs() <= 0.05));
    }
}
