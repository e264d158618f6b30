//! Gas flow through a valve or orifice between two chambers, (8.30)-(8.39): the real gas
//! taken, for the short flow process, as p·(v − b) = R·T (8.30) with b from the
//! compressibility at the mean pressure (8.31), expanding adiabatically (8.34)-(8.35)
//! from the source chamber to the outlet pressure; Bernoulli's equation with the pressure
//! function (8.32)-(8.33) gives the jet velocity, and below the critical pressure ratio
//! the flow is choked at its maximum (Figure 8.3).
//!
//! Two readings differ from the printed text:
//! * (8.37) as printed, `v = [2k/(k−1)·(p/ρ)(1 − bρ/μ)(1 − σ^((k−1)/k)) − (b·p/μ)(1 − σ)]^½`,
//!   does not follow from (8.36): solving (8.36) for v gives the second term with the
//!   factor 2 and a plus sign. The direct integral of dp/ρ along (8.35) decides
//!   (`tests/gas_flow.rs`), and [`Jet::velocity`] is the solution of (8.36).
//! * ρ in (8.38) is the density of the jet at the outlet pressure, ρ(σ) of (8.35), as in
//!   Saint-Venant and Wantzel's formula it reduces to (line 2054); with the density of
//!   the receiving chamber the flow would have no maximum in σ and never choke.
//!
//! (8.31) takes z at "the average pressure within [p_i, p_i(t)]", the pressures the jet
//! passes through: inlet and outlet while the flow is subsonic, inlet and throat once it
//! is choked (with the outlet there the choked flow would still fall, by 2 % at 20 MPa,
//! as the outlet pressure drops).
//!
//! The maximum over σ (the search of Figure 8.4) depends on the co-volume fraction
//! β = b·ρ/μ only: [`critical_ratio`] finds it where the flux's slope vanishes. For the ideal gas it is
//! (2/(k+1))^(k/(k−1)) = 0.5283 at k = 1.4; the monograph's 0.538 (line 2066) is the
//! value for k = 1.343.

use super::laws::{GasError, GasLaw};
use super::nitrogen::{K_ADIABATIC, R};
use crate::numeric;

/// The source side of a jet: pressure [Pa], mass density [kg/m³] and the co-volume b
/// [m³/mol] of (8.30)-(8.31), with the molar mass μ [kg/mol].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jet {
    pub p: f64,
    pub rho: f64,
    pub b: f64,
    pub molar_mass: f64,
}

/// Adiabatic index of the flow (8.34).
const K: f64 = K_ADIABATIC;

impl Jet {
    /// β = b·ρ/μ: the share of the source volume the molecules take (negative where the
    /// attraction dominates, z < 1).
    pub fn covolume_fraction(&self) -> f64 {
        self.b * self.rho / self.molar_mass
    }

    /// (8.35): density of the jet expanded adiabatically to σ·p.
    pub fn density(&self, sigma: f64) -> f64 {
        let s = sigma.powf(1.0 / K);
        self.rho * s / (1.0 - self.covolume_fraction() * (1.0 - s))
    }

    /// (8.36) solved for the jet velocity [m/s] at the outlet pressure σ·p, the source at rest.
    pub fn velocity(&self, sigma: f64) -> f64 {
        let beta = self.covolume_fraction();
        let e = (K - 1.0) / K;
        let head = K / (K - 1.0) * (1.0 - beta) * (1.0 - sigma.powf(e)) + beta * (1.0 - sigma);
        (2.0 * self.p / self.rho * head).max(0.0).sqrt()
    }

    /// (8.37) exactly as printed, kept to measure how far it is from (8.36).
    pub fn velocity_as_printed(&self, sigma: f64) -> f64 {
        let beta = self.covolume_fraction();
        let e = (K - 1.0) / K;
        let v2 = 2.0 * K / (K - 1.0) * self.p / self.rho * (1.0 - beta) * (1.0 - sigma.powf(e))
            - self.b * self.p / self.molar_mass * (1.0 - sigma);
        v2.max(0.0).sqrt()
    }

    /// Mass flux ρ(σ)·v(σ) [kg/(m²·s)] of the ideal channel at outlet ratio σ, not yet
    /// limited by choking.
    pub fn flux_unchoked(&self, sigma: f64) -> f64 {
        self.density(sigma) * self.velocity(sigma)
    }
}

/// The pressure ratio at which ρ(σ)·v(σ) is largest (the flow chokes), for the
/// co-volume fraction `beta`: the root of d ln(ρ·v)/dσ = (1 − β)/(k·σ·(1 − β + β·s)) +
/// h'(σ)/(2·h(σ)) = 0, with s = σ^(1/k) and h the head of [`Jet::velocity`] (the flux
/// rises from σ = 0, falls to 0 at σ = 1, one maximum between), by the Illinois variant
/// of regula falsi ([`numeric::illinois`]) in ln σ, to 1e-12.
pub fn critical_ratio(beta: f64) -> f64 {
    let e = (K - 1.0) / K;
    let slope = |l: f64| {
        let sigma = l.exp();
        let (s, sigma_e) = ((l / K).exp(), (e * l).exp());
        let head = K / (K - 1.0) * (1.0 - beta) * (1.0 - sigma_e) + beta * (1.0 - sigma);
        let head_slope = -(1.0 - beta) * sigma_e / sigma - beta;
        // Times σ: the same sign, and finite at both ends of the bracket.
        (1.0 - beta) / (K * (1.0 - beta + beta * s)) + sigma * head_slope / (2.0 * head)
    };
    // The ideal gas's 0.528 moves little with β: a narrow bracket first, else all of (0, 1).
    let (mut a, mut b) = (0.3f64.ln(), 0.75f64.ln());
    let (mut fa, mut fb) = (slope(a), slope(b));
    if !(fa > 0.0 && fb < 0.0) {
        (a, b) = (1e-6f64.ln(), (1.0 - 1e-9f64).ln());
        (fa, fb) = (slope(a), slope(b));
    }
    numeric::illinois((a, fa), (b, fb), None, slope, |a, b, f| (b - a).abs() <= 1e-12 || f.abs() <= 1e-15).exp()
}

/// A flow through a channel at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flow {
    /// Molar flow [mol/s], from the source to the outlet (≥ 0).
    pub moles_per_s: f64,
    /// The outlet ratio σ = p_out/p_in and the critical ratio at this state.
    pub sigma: f64,
    pub sigma_critical: f64,
}

impl Flow {
    /// Whether the flow is critical (σ below σ_cr, Figure 8.3).
    pub fn choked(&self) -> bool {
        self.sigma < self.sigma_critical
    }
}

/// (8.31): the co-volume b of (8.30) for the gas at temperature `t` from its
/// compressibility at the mean pressure `p_mean`: b = (z̄ − 1)·R·T/p̄.
pub fn effective_covolume(law: &dyn GasLaw, p_mean: f64, t: f64) -> Result<f64, GasError> {
    // z at (p̄, T) from the law: ν of 1 m³ at p̄ gives z = p̄/(ν·R·T).
    let n = law.moles(p_mean, 1.0, t)?;
    let z = p_mean / (n * R * t);
    Ok((z - 1.0) * R * t / p_mean)
}

/// The upstream chamber of a flow: pressure [Pa], temperature [K], mass density [kg/m³]
/// (8.39), molar mass [kg/mol].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Source {
    pub p: f64,
    pub t: f64,
    pub rho: f64,
    pub molar_mass: f64,
}

/// A channel: its open area f [m²] and resistance coefficient ξ (8.38).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Channel {
    pub area: f64,
    pub xi: f64,
}

/// (8.38) with choking: the molar flow from `from` to the outlet pressure `p_out` <
/// `from.p` through `channel`.
pub fn molar_flow(law: &dyn GasLaw, from: Source, p_out: f64, channel: Channel) -> Result<Flow, GasError> {
    let sigma = (p_out / from.p).clamp(0.0, 1.0);
    let jet_at = |p_mean: f64| -> Result<(Jet, f64), GasError> {
        let jet = Jet { p: from.p, rho: from.rho, b: effective_covolume(law, p_mean, from.t)?, molar_mass: from.molar_mass };
        Ok((jet, critical_ratio(jet.covolume_fraction())))
    };
    // (8.31) at the mean of the pressures the jet passes through: inlet and outlet, or,
    // once choked, inlet and throat σ_cr·p (found by fixed point from the ideal gas's
    // ratio, so that the choked flow depends on the inlet state alone, as it must).
    let (mut jet, mut sigma_critical) = jet_at(0.5 * (from.p + p_out))?;
    if sigma < sigma_critical {
        sigma_critical = critical_ratio(0.0);
        for _ in 0..4 {
            (jet, sigma_critical) = jet_at(0.5 * from.p * (1.0 + sigma_critical))?;
        }
    }
    let flux = jet.flux_unchoked(sigma.max(sigma_critical));
    Ok(Flow { moles_per_s: channel.area * flux / channel.xi.sqrt() / from.molar_mass, sigma, sigma_critical })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ideal_gas_chokes_at_the_saint_venant_wantzel_ratio() {
        let exact = (2.0 / (K + 1.0)).powf(K / (K - 1.0));
        assert!((critical_ratio(0.0) - exact).abs() < 1e-10, "{} vs {exact}", critical_ratio(0.0));
    }

    #[test]
    fn the_critical_ratio_is_the_flux_maximum() {
        // Against a plain scan of the flux for real-gas co-volume fractions.
        for beta in [-0.2, -0.05, 0.05, 0.2, 0.4] {
            let jet = Jet { p: 1.0, rho: 1.0, b: beta, molar_mass: 1.0 };
            let best =
                (1..100_000).map(|i| i as f64 * 1e-5).max_by(|x, y| jet.flux_unchoked(*x).total_cmp(&jet.flux_unchoked(*y))).unwrap();
            let found = critical_ratio(beta);
            assert!((found - best).abs() < 2e-5, "beta {beta}: {found} vs scan {best}");
            assert!(jet.flux_unchoked(found) >= jet.flux_unchoked(best) * (1.0 - 1e-12));
        }
    }
}
