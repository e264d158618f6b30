//! The after-plunger chamber N+1 of the multi-chamber member, (4.34): the cavity behind
//! the plunger, of area F_{N+1} = r·F0, whose capacity (reduced to the plunger, (4.23))
//! is r·x at plunger position x. Its liquid content c (reduced) exerts a force only when
//! compressed: the reduced force (4.34) `σ = E_fl·F0·(c/(r·x) − 1)·σ₀(c − r·x)`, i.e. the
//! pressure times F0; on the plunger's rear face it pushes with r·σ = p_{N+1}·F_{N+1}.
//!
//! How the chamber is filled, two readings:
//! * **from chamber O** (the monograph's Figure 4.1: the liquid goes from O into the N
//!   chambers and into N+1): through a channel of resistance β_in while p_O > p_{N+1},
//!   back through β_out while p_{N+1} > p_O, rates of (4.27) form `√(|Δ|/β)`; its content
//!   is part of chamber O's volume balance. With r < 1 (a rod on the rear side) the
//!   chamber cannot take all the liquid the plunger displaces, and a compression pressurises
//!   it ((4.34) at work in compression); with r = 1 (a through rod) it takes it all
//!   without compression and acts on the return stroke.
//! * **from the reservoir through a non-return valve** (`beta_in` = None): the chamber
//!   fills freely as the plunger advances and never holds less than its capacity; on the
//!   return its liquid leaves through β_out to the reservoir, outside chamber O's balance.

/// The after-plunger chamber's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rear {
    /// Resistance β_out of the outflow (reduced to the plunger) [N·s²/m²].
    pub beta_out: f64,
    /// Resistance β_in of the channel from chamber O (reduced); `None`: refilled from
    /// the reservoir through a non-return valve.
    pub beta_in: Option<f64>,
    /// Area ratio r = F_{N+1}/F0, 0 < r ≤ 1.
    pub area_ratio: f64,
}

/// The chamber at the end of a sub-step: its content c' (reduced) and force σ (reduced,
/// (4.34)), with their slopes in the plunger position x (for the caller's Newton steps).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RearEnd {
    pub content: f64,
    pub sigma: f64,
    pub content_x: f64,
    pub sigma_x: f64,
}

/// A rate's slope from implicit differentiation, numerator over denominator; 0 where the
/// rate law is flat in the rate itself (a through rod's outflow at rest, γ = 0): the
/// caller's Newton steps then bisect instead of stalling.
fn slope(num: f64, den: f64) -> f64 {
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

/// The smallest capacity [m] the strain is taken over: at x → 0 the chamber holds no
/// liquid, and any content left is squeezed out within the sub-step.
const CAPACITY_MIN: f64 = 1e-12;

impl Rear {
    /// Capacity r·x (reduced) at plunger position `x`, floored at [`CAPACITY_MIN`].
    pub fn capacity(&self, x: f64) -> f64 {
        (self.area_ratio * x).max(CAPACITY_MIN)
    }

    /// (4.34) the reduced force of content `c` at plunger position `x`, with
    /// `e_f0` = E_fl·F0.
    pub fn sigma(&self, c: f64, x: f64, e_f0: f64) -> f64 {
        e_f0 * (c / self.capacity(x) - 1.0).max(0.0)
    }

    /// Elastic energy of content `c` compressed into the capacity at `x`: the work of the
    /// force law σ = E·F0·(c/cap − 1) squeezing it from its own volume,
    /// E·F0·∫_cap^c (c/s − 1) ds = E·F0·(c·ln(c/cap) − (c − cap)) (½·σ²·cap/(E·F0) to
    /// second order in the strain).
    pub fn energy(&self, c: f64, x: f64, e_f0: f64) -> f64 {
        let cap = self.capacity(x);
        if c <= cap {
            return 0.0;
        }
        e_f0 * (c * (c / cap).ln() - (c - cap))
    }

    /// The chamber's rate (4.27) with plunger-side force `s0` and its own force `sigma`:
    /// against chamber O (fed from it) or the reservoir's zero pressure; 0 while it fills
    /// freely. `factor` scales both β (the oil temperature).
    pub fn rate(&self, s0: f64, sigma: f64, factor: f64) -> f64 {
        let delta = if self.beta_in.is_some() { s0 - sigma } else { -sigma };
        match self.beta_in {
            Some(b) if delta > 0.0 => (delta / (b * factor)).sqrt(),
            _ if delta < 0.0 => -(-delta / (self.beta_out * factor)).sqrt(),
            _ => 0.0,
        }
    }

    /// The end of a sub-step of `dt` from content `c` with the plunger at `x`, backward
    /// Euler in the content: c' = c + dt·z with the rate z of (4.27) at the end,
    /// `β·z·|z| = Δ`, where the pressure difference Δ = p_O·F0 − σ(c') is written
    /// `drive − γ·σ(c')` (from chamber O: drive the coupling's share of S_0 and γ = 1 − r,
    /// since S_0 itself holds r·σ; chamber O unloaded: drive 0, γ = 1), of slope
    /// `drive_x` in x. Δ falls as c' rises, so the rate is unique; on each branch
    /// (σ = 0 or σ linear in c') it is the root of a quadratic. `factor` scales both β
    /// (the oil temperature).
    #[allow(clippy::too_many_arguments)]
    pub fn end(&self, c: f64, x: f64, dt: f64, drive: f64, drive_x: f64, gamma: f64, e_f0: f64, factor: f64) -> RearEnd {
        let cap = self.capacity(x);
        // ∂cap/∂x; on the floor the capacity no longer follows x.
        let cap_x = if self.area_ratio * x > CAPACITY_MIN { self.area_ratio } else { 0.0 };
        let beta_out = self.beta_out * factor;
        // σ on its linear branch: σ = s_c + s_z·z, and ∂σ/∂x at fixed content.
        let (s_z, s_c) = (e_f0 * dt / cap, e_f0 * (c - cap) / cap);
        let linear = |z: f64| {
            let content = c + dt * z;
            (content, e_f0 * (content / cap - 1.0), -e_f0 * content / (cap * cap) * cap_x)
        };
        let Some(beta_in) = self.beta_in.map(|b| b * factor) else {
            // Refilled from the reservoir: free filling up to the capacity, outflow
            // against the reservoir's zero pressure, Δ = −σ.
            if c <= cap || dt == 0.0 {
                let content = c.max(cap.min(self.area_ratio * x.max(0.0)));
                return RearEnd { content, sigma: self.sigma(content, x, e_f0), content_x: cap_x, sigma_x: 0.0 };
            }
            let w = crate::numeric::stable_root(beta_out, s_z, s_c);
            let (content, sigma, sigma_xc) = linear(-w);
            // β_out·w² = σ(c − dt·w): dw/dx = σ_x/(2β_out·w + s_z).
            let w_x = slope(sigma_xc, 2.0 * beta_out * w + s_z);
            return RearEnd { content, sigma, content_x: -dt * w_x, sigma_x: 2.0 * beta_out * w * w_x };
        };
        if dt == 0.0 {
            return RearEnd { content: c, sigma: self.sigma(c, x, e_f0), content_x: 0.0, sigma_x: 0.0 };
        }
        // h(z) = β(z)·z·|z| − drive + γ·σ(c + dt·z) rises with z; its sign at z = 0
        // gives the direction of the flow.
        let at_rest = gamma * self.sigma(c, x, e_f0) - drive;
        if at_rest < 0.0 {
            // Inflow from chamber O. While the content stays within the capacity σ = 0.
            let z = (drive / beta_in).sqrt();
            if c + dt * z <= cap {
                let z_x = if z > 0.0 { drive_x / (2.0 * beta_in * z) } else { 0.0 };
                return RearEnd { content: c + dt * z, sigma: 0.0, content_x: dt * z_x, sigma_x: 0.0 };
            }
            let z = crate::numeric::stable_root(beta_in, gamma * s_z, drive - gamma * s_c);
            let (content, sigma, sigma_xc) = linear(z);
            let z_x = slope(drive_x - gamma * sigma_xc, 2.0 * beta_in * z + gamma * s_z);
            return RearEnd { content, sigma, content_x: dt * z_x, sigma_x: sigma_xc + s_z * z_x };
        }
        // Outflow to chamber O (only from a compressed chamber: σ(c) > drive/γ ≥ 0).
        let w = crate::numeric::stable_root(beta_out, gamma * s_z, gamma * s_c - drive);
        let (content, sigma, sigma_xc) = linear(-w);
        if sigma < 0.0 {
            // Only with drive < 0 (a share of S_0 under tension, which r·σ outweighs):
            // no outflow beyond the capacity.
            return RearEnd { content: cap.min(c), sigma: 0.0, content_x: if cap < c { cap_x } else { 0.0 }, sigma_x: 0.0 };
        }
        // β_out·w² = γ·σ(c − dt·w) − drive.
        let w_x = slope(gamma * sigma_xc - drive_x, 2.0 * beta_out * w + gamma * s_z);
        RearEnd { content, sigma, content_x: -dt * w_x, sigma_x: sigma_xc - s_z * w_x }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const E_F0: f64 = 1.5e9 * 0.01;

    #[test]
    fn the_end_state_satisfies_its_rate_law() {
        // Every branch: β·z·|z| = drive − γ·σ(c') at the end, c' = c + dt·z.
        for beta_in in [Some(2e5), None] {
            let rear = Rear { beta_out: 4e5, beta_in, area_ratio: 0.7 };
            for (c, x, drive, gamma) in [
                (0.01, 0.02, 5e3, 0.3),
                (0.0141, 0.02, 5e3, 0.3),
                (0.0145, 0.02, 1e2, 0.3),
                (0.0145, 0.02, 0.0, 1.0),
                (0.02, 0.02, 0.0, 1.0),
            ] {
                let dt = 1e-4;
                let e = rear.end(c, x, dt, drive, 0.0, gamma, E_F0, 1.0);
                let z = (e.content - c) / dt;
                assert!((e.sigma - rear.sigma(e.content, x, E_F0)).abs() <= 1e-9 * e.sigma.max(1.0));
                if beta_in.is_some() {
                    let beta = if z > 0.0 { 2e5 } else { 4e5 };
                    let residual = beta * z * z.abs() - (drive - gamma * e.sigma);
                    assert!(residual.abs() <= 1e-6 * drive.max(e.sigma).max(1.0), "{c} {x} {drive}: z {z}, residual {residual}");
                } else if z < 0.0 {
                    assert!((4e5 * z * z - e.sigma).abs() <= 1e-6 * e.sigma, "outflow against the reservoir");
                } else {
                    assert!((e.content - rear.area_ratio * x).abs() < 1e-15 && e.sigma == 0.0, "free filling to the capacity");
                }
            }
        }
    }

    #[test]
    fn slopes_match_finite_differences() {
        for beta_in in [Some(2e5), None] {
            let rear = Rear { beta_out: 4e5, beta_in, area_ratio: 0.7 };
            for (c, x, drive, drive_x, gamma) in
                [(0.0141, 0.02, 5e3, -1e7, 0.3), (0.0150, 0.02, 1e3, -1e7, 0.3), (0.0150, 0.02, 0.0, 0.0, 1.0)]
            {
                let dt = 1e-4;
                let at = |x: f64, d: f64| rear.end(c, x, dt, d, drive_x, gamma, E_F0, 1.0);
                let (e, h) = (at(x, drive), 1e-9);
                let (plus, minus) = (at(x + h, drive + drive_x * h), at(x - h, drive - drive_x * h));
                let (dc, ds) = ((plus.content - minus.content) / (2.0 * h), (plus.sigma - minus.sigma) / (2.0 * h));
                assert!((e.content_x - dc).abs() <= 1e-4 * dc.abs().max(1e-3), "{beta_in:?} {c}: content slope {} vs {dc}", e.content_x);
                assert!((e.sigma_x - ds).abs() <= 1e-4 * ds.abs().max(1.0), "{beta_in:?} {c}: force slope {} vs {ds}", e.sigma_x);
            }
        }
    }
}
