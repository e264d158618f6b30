//! Friction draft gear coupling (monograph chapter 2 and Introduction), plain Rust.
//!
//! # The model
//! The coupling between two cars is one or more sets of identical gears (set i has
//! `a_i` gears, (I.2)), the coupler slack δ and the structure element **k** (stiffness
//! `k_k`, viscous `β_k`, (I.5)), all in series: every gear carries the same force, each
//! on its own branch. One gear is an elasto-friction element whose force `F` and
//! compression `x ∈ [0, Δ]` follow (2.1)-(2.2) (see [`super::gear`]):
//! * loading branch `S_l(x)`: (2.7) or the table (2.9), while the gear slides inwards;
//! * unloading branch `S_u(x)`: (1 − η)·S_l (2.6) or its own table (2.10);
//! * the stuck (transition) branch between them, slope `k_b` (the `S_bc` line of (2.2)):
//!   the wedges hold and only the gear's elasticity deforms. Its force stays within
//!   `[S_u(x), S_l(x)]`, the dead zone of (2.1);
//! * closure at `x = Δ`: the gear goes solid and the force rises with element **k**
//!   only (first line of (2.2) with the separate element **k**).
//!
//! The hysteresis is a state, not a velocity-sign switch: the state is the slip
//! position `y` of the wedges and the compression `x`; the gear's force is
//! `F = k_b·(x − y)`, and `y` moves only when `F` would leave the dead zone. This is
//! rate-independent and exact for any motion that is monotone within a sub-step, so
//! there is no spurious "transition stiffness" chatter and no dependence on the step.
//!
//! # Series solution (2.11), exact
//! Within a sub-step the gears, element **k** and the slack carry one force:
//! `F = K·(w − X) − c` with `w` the coupling deformation beyond the slack,
//! `X = Σ a_i·x_i` the gears' total compression, and `K = k_k + β_k/dt`,
//! `c = β_k·q_k/dt` from the backward-Euler form of (I.5). Each gear's admissible path
//! from its state is piecewise linear and monotone (stuck line, loading or unloading
//! branch, closure or rest); adding the gears' compressions at equal force gives the
//! coupling's path `X(F)`, also piecewise linear and monotone, and the series line
//! crosses it once. The crossing is found exactly, piece by piece: this solves (2.11)
//! exactly, without the step bound (2.15) of the incremental form (2.12)-(2.14).
//!
//! # Energy
//! For the bookkeeping the gear is read as a Prandtl element: the wedge elasticity
//! `k_b` (force `F`, energy `F²/2k_b`) in series with a spring `P(y)` parallel to a
//! friction slider `R(y)`, where `P ± R` are the loading/unloading thresholds in `y`:
//! `F_l(y) = (S_0l + k·y)/(1 − k/k_b)`, `F_u(y) = (1 − η)(S_0l + k·y)/(1 − (1 − η)k/k_b)`.
//! This reproduces the branches exactly in `x = y + F/k_b`, stores `∫P dy + F²/2k_b`
//! and dissipates `R·|dy|` ≥ 0, so work = dissipated + stored holds as an identity.
//!
//! # Residual deformation (I.6)-(I.8)
//! Beyond its elastic limit S_s element **k** yields with the stiffness k_ks (Prandtl's
//! model): it is read as the elastic k_k in series with a rigid-hardening element that
//! is rigid below its yield force S_s* = S_s + H·δ_s and flows above it
//! (H = k_k·k_ks/(k_k − k_ks)). Unloaded from |S|max it keeps
//! δ_s = (|S|max − S_s)(1/k_ks − 1/k_k), (I.7), and reloads elastically up to
//! S_s* = |S|max, (I.6). The residual of each side (compression, tension) stays with
//! that side and widens its free play (I.3): the next collision meets the gears only
//! after it. The plastic work counts as absorbed energy (it heats the car structure,
//! not the gear housings).
//!
//! # Readings chosen where the monograph is ambiguous
//! * Grasp release (2.9): (2.9) sets the force to S_l,j+1 and moves q by the
//!   junction gap, i.e. it moves the bodies. An FMU cannot move its input q, so the
//!   release is read as the wedges' friction falling at once from S_l,j to S_l,j+1: the
//!   gear slides on at S_l,j+1, the force drops by the table's step, and the slide ends
//!   where element k has relaxed to that force (or at x_j+1, if the structure is soft,
//!   after which the gear loads the next segment). Inside the descending segment the
//!   threshold stays S_l,j+1, so a gear that unloads there and reloads does not grasp
//!   again; it grasps again only when it slides into x_j anew.
//! * Slack: (I.2) puts the gap on the extension side only; the project's convention
//!   `S(−q) = −S(q)` needs a symmetric one, so δ is the *total* free play and the
//!   coupling is free for `|q| ≤ δ/2`. The FMUs offer (I.2) itself
//!   (`slack_one_sided = 1`): the same coupling with its input moved by δ/2, free for
//!   `0 ≤ q ≤ δ`.
//! * At `x = 0` with `y = 0` the gear rests on its stop; below the initial force it
//!   deforms only elastically (slope `k_b`), so the loading branch is met at
//!   `x = S_0l/(k_b − k)` (0.05 mm for the defaults), not exactly at 0.
//! * `β_k` acts in element **k** in every state ((I.5)), not only at closure as written
//!   in (2.2); inside the free play no force is transmitted at all.

use super::gear::{End, GearLaw, Piece};
use crate::thermal::{ThermalNode, ThermalParams};

/// Branch of the characteristic, as reported in the `branch` output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Branch {
    /// Inside the slack or unloaded at rest: no force.
    Gap = 0,
    /// Sliding inwards on S_l.
    Loading = 1,
    /// Sliding outwards on S_u.
    Unloading = 2,
    /// Wedges stuck: the dead zone between the branches (slope k_b).
    Stuck = 3,
    /// Full closure: stroke used up, force through element k.
    Closed = 4,
}

/// The `branch` outputs' enumeration type, item i being the branch of code i.
pub const BRANCH_TYPE: crate::fmi::meta::Enumeration = crate::fmi::meta::Enumeration {
    name: "railfmu.FrictionGearBranch",
    items: &[
        ("gap", "Inside the slack or unloaded at rest: no force"),
        ("loading", "Sliding inwards on the loading branch S_l"),
        ("unloading", "Sliding outwards on the unloading branch S_u"),
        ("stuck", "Wedges stuck: the dead zone between the branches (slope k_b)"),
        ("closed", "Full closure: stroke used up, force through element k"),
    ],
};

impl Branch {
    pub fn from_code(c: f64) -> Option<Branch> {
        [Branch::Gap, Branch::Loading, Branch::Unloading, Branch::Stuck, Branch::Closed].into_iter().find(|b| *b as i32 as f64 == c)
    }
}

/// A set of identical gears in the coupling, with the housing of one of them.
#[derive(Clone, Debug, PartialEq)]
pub struct GearSet {
    pub law: GearLaw,
    /// Number a_i of these gears in series.
    pub count: f64,
    pub thermal: ThermalParams,
    /// How the law runs in as friction work accumulates (None: it stays as it is).
    pub running_in: Option<RunningIn>,
    /// A hydraulic booster inside each gear of the set (None: a plain friction gear).
    /// Only the first set's acts (the series solution takes that set's compression as
    /// its unknown while it does); the layouts put it there.
    pub booster: Option<Booster>,
}

/// The hydraulic booster of a hydro-friction gear (PGF, H-60/H-100 of chapter 1, lines
/// 496-545): in parallel with the friction unit inside each gear, it resists the gear's
/// compression rate ẋ with the port's β_h·ẋ² (4.35) until the pressure reaches what the
/// differential valve is set for, beyond which the valve's slot opens and holds the
/// force at S_v; on release its liquid returns through the valve freely (no force).
/// Quasi-static loading meets almost no resistance, an impact a large one, as the
/// chapter describes. A part p₂·S_f·ẋ² proportional to the friction unit's force S_f is
/// (9.9)'s law S_R·(1 + p₂ẋ²), for a throttled elastomer whose static characteristic is
/// the gear's loading line (the elastomer gears of lines 641-731).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Booster {
    /// β_h [N·s²/m²].
    pub beta: f64,
    /// p₂ [s²/m²] of the part proportional to the friction unit's force.
    pub p2: f64,
    /// The force S_v at which the differential valve opens [N] (infinite: none).
    pub valve: f64,
}

impl Booster {
    /// The booster over one backward-Euler sub-step of `dt` from compression `from`; in
    /// no time it holds (rigid up to its valve).
    fn over(&self, dt: f64, from: f64) -> Boost {
        let per = |c: f64| {
            if dt > 0.0 {
                c / (dt * dt)
            } else if c > 0.0 {
                f64::INFINITY
            } else {
                0.0
            }
        };
        let (beta_dt2, p2_dt2) = (per(self.beta), per(self.p2));
        // Rigid where a coefficient is infinite: in no time, or a sub-step so short that
        // c/dt² overflows.
        Boost { beta_dt2, p2_dt2, valve: self.valve, from, rigid: !beta_dt2.is_finite() || !p2_dt2.is_finite() }
    }
}

/// A gear's booster over one backward-Euler sub-step of `dt` from compression `from`:
/// its force at compression x with the friction unit at S_f, (β_h + p₂·S_f)·((x −
/// from)/dt)² up to the valve, none for x ≤ from.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Boost {
    beta_dt2: f64,
    p2_dt2: f64,
    valve: f64,
    from: f64,
    /// The sub-step takes no time (or too little for c/dt²): the booster is rigid up to
    /// its valve.
    rigid: bool,
}

impl Boost {
    fn force(&self, x: f64, friction: f64) -> f64 {
        let d = x - self.from;
        if d <= 0.0 {
            return 0.0;
        }
        let share = if self.p2_dt2 > 0.0 && friction > 0.0 { self.p2_dt2 * friction } else { 0.0 };
        ((self.beta_dt2 + share) * d * d).min(self.valve)
    }

    /// Whether the force does not depend on the friction unit's (β_h alone): then each
    /// piece of the gear's path has a closed-form crossing.
    fn additive(&self) -> bool {
        self.p2_dt2 == 0.0
    }
}

/// Plastic deformation of element k beyond its elastic limit, (I.6)-(I.8): Prandtl's
/// model, stiffness k_k up to the force S_s, then the hardening stiffness k_ks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plastic {
    /// Elastic limit S_s [N] (the force at Δ_s = S_s/k_k).
    pub s_s: f64,
    /// Stiffness in the elasto-plastic zone k_ks [N/m], below k_k.
    pub k_ks: f64,
}

/// The sub-step of a coupling with (I.4)'s viscous term, which has no closed form along
/// a piece of path, when nothing finer is asked for [s].
pub const I4_GRID: f64 = 1e-5;

/// The coupling: gear sets, slack, structure element.
#[derive(Clone, Debug, PartialEq)]
pub struct CouplingParams {
    pub gears: Vec<GearSet>,
    /// Structure stiffness k_k [N/m].
    pub k_k: f64,
    /// Structure viscous coefficient β_k [N·s/m], (I.5).
    pub beta_k: f64,
    /// Structure viscous coefficient of (I.4) [N·s/m²]: the force β_k,q·|q_k|·q̇_k,
    /// which starts from nothing at first contact. Only on the grid (no closed form).
    pub beta_k_q: f64,
    /// Total coupler slack δ [m].
    pub gap: f64,
    /// Plastic deformation of element k, if it can yield.
    pub plastic: Option<Plastic>,
    /// Acts in compression only (a spring set under a bolster, which lifts off rather
    /// than pulls): on the tension side nothing is in contact.
    pub compression_only: bool,
}

impl CouplingParams {
    /// `n` identical gears (1: car against a rigid stop; 2: two cars).
    pub fn single(gear: GearLaw, n: f64, k_k: f64, beta_k: f64, gap: f64, thermal: ThermalParams) -> Self {
        CouplingParams {
            gears: vec![GearSet { law: gear, count: n, thermal, running_in: None, booster: None }],
            k_k,
            beta_k,
            beta_k_q: 0.0,
            gap,
            plastic: None,
            compression_only: false,
        }
    }

    /// Whether the coupling has a rate-dependent part without a closed form along a
    /// piece of path ((I.4)'s viscous term, a gear's booster): it steps on a grid.
    pub fn needs_grid(&self) -> bool {
        self.beta_k_q > 0.0 || self.gears[0].booster.is_some()
    }

    /// The first gear set's characteristic.
    pub fn gear(&self) -> &GearLaw {
        &self.gears[0].law
    }

    /// Number of gears of the first set.
    pub fn n_gears(&self) -> f64 {
        self.gears[0].count
    }

    /// Element k of a coupling made of `sides` car sides in series, each with the
    /// structure stiffness `k_side` and viscous coefficient `beta_side` of one car
    /// (its frame, fixture and cargo, (I.4)-(I.5)): k_side/n and beta_side/n. A coupling
    /// FMU of two cars (n_gears = 2) and the same coupling split into one FMU per car
    /// (n_gears = 1 each, in series through the coupler heads) then have the same
    /// element k. Identical Kelvin-Voigt sides in series are exactly one with k/n, β/n.
    pub fn element_k_of_sides(k_side: f64, beta_side: f64, sides: f64) -> (f64, f64) {
        (k_side / sides, beta_side / sides)
    }

    /// (I.4)'s coefficient of `sides` identical car sides in series: each side deforms
    /// q_k/n at q̇_k/n, so β_k,q·|q_k/n|·q̇_k/n = (β_k,q/n²)·|q_k|·q̇_k.
    pub fn beta_k_q_of_sides(beta_q_side: f64, sides: f64) -> f64 {
        beta_q_side / (sides * sides)
    }

    /// (2.8) stiffness of the integrated element (one gear set + element k) under
    /// loading, for a gear of loading stiffness `k`.
    pub fn k_l_integrated(&self, k: f64) -> f64 {
        1.0 / (self.n_gears() / k + 1.0 / self.k_k)
    }
}

/// State of one gear set.
#[derive(Clone, Debug, PartialEq)]
pub struct GearState {
    /// Compression of each gear of the set [m].
    pub x: f64,
    /// Wedge slip position [m].
    pub y: f64,
    pub branch: Branch,
    /// Friction work of all gears of the set [J].
    pub friction: f64,
    /// Grasp releases (2.9) so far.
    pub jumps: u64,
    /// Housing of one gear of the set.
    pub housing: ThermalNode,
    /// The share α of the way from the as-delivered to the run-in law that the set's
    /// law has taken (0 without running-in).
    pub run_in: f64,
    /// Scratch of the current sub-step: (x, y, jumps) at its start, friction work of
    /// one gear in it.
    before: (f64, f64, u64),
    slip: f64,
    /// Scratch of exact stepping: y at the start of a segment.
    seg_y: f64,
}

/// Series line F(X) = K·(w − X) − c, and the booster the first gear set's friction unit
/// shares the force with while it loads.
struct Series {
    kk: f64,
    w: f64,
    c: f64,
    boost: Option<Boost>,
}

impl Series {
    fn force(&self, x: f64) -> f64 {
        self.kk * (self.w - x) - self.c
    }
}

/// One gear set's response from its state over all forces: the path down to rest,
/// reversed, then the path up; vertices in increasing force, and what lies beyond.
#[derive(Clone, Debug)]
struct GearPath {
    v: Vec<(f64, f64)>,
    pieces: Vec<Piece>,
    end: End,
}

impl GearPath {
    /// Where the path has force `f`: the first and last compression (different on a
    /// piece at constant force) and the piece, or `None` beyond a grasp release. Beyond
    /// a closure the compression stays at the stroke (no piece).
    fn at(&self, f: f64) -> Option<(f64, f64, Option<Piece>)> {
        let mut k = 0;
        while k < self.pieces.len() {
            let ((xa, fa), (xb, fb)) = (self.v[k], self.v[k + 1]);
            if fa <= f && f <= fb {
                let lo = if fb == fa { xa } else { xa + (f - fa) / (fb - fa) * (xb - xa) };
                let (mut hi, mut piece) = (if fb == fa { xb } else { lo }, self.pieces[k]);
                // Pieces at this very force that follow: the range of a flat.
                while k + 1 < self.pieces.len() && self.v[k + 1].1 == f && self.v[k + 2].1 == f {
                    k += 1;
                    if self.v[k + 1].0 != self.v[k].0 {
                        // A flat of some length: its kind (a sliding branch) holds inside.
                        piece = self.pieces[k];
                    }
                    hi = self.v[k + 1].0;
                }
                return Some((lo, hi, Some(piece)));
            }
            k += 1;
        }
        let last = *self.v.last()?;
        if self.pieces.is_empty() && f == last.1 {
            return Some((last.0, last.0, None));
        }
        (self.end == End::Closure && f >= last.1).then_some((last.0, last.0, None))
    }
}

/// State of the coupling.
#[derive(Clone, Debug, PartialEq)]
pub struct Coupling {
    pub p: CouplingParams,
    /// Direction of the force: +1 tension side, −1 compression side.
    sigma: f64,
    pub sets: Vec<GearState>,
    /// Deformation of element k [m] (signed like q).
    q_k: f64,
    /// Its rate over the last sub-step [m/s].
    rate_k: f64,
    /// Coupling force S [N] (positive in tension).
    s: f64,
    /// Last input q [m].
    q: f64,
    /// Work done on the coupling ∫S dq [J], summed exactly along each sub-step's path
    /// as the stored energy's change plus what was dissipated.
    work: f64,
    /// The elastic energy at the end of the last sub-step [J] (a cache of [`Coupling::stored`]).
    stored_last: f64,
    /// Viscous dissipation in element k [J].
    viscous: f64,
    /// Residual (plastic) deformation of element k on the tension [0] and compression
    /// [1] side [m], ≥ 0; and the work it absorbed [J].
    residual: [f64; 2],
    plastic_work: f64,
    /// Dissipated power over the last sub-step of positive length [W].
    power: f64,
    /// Out of contact on both sides (in the free play, or parted faster than element
    /// k springs back): no force; in exact stepping element k relaxes meanwhile.
    free: bool,
    /// Exact stepping's path between segments.
    track: exact::Track,
    /// Steps exact stepping had to finish on the grid (a diagnostic, expected 0).
    grid_fallbacks: u64,
}

impl Coupling {
    pub fn new(p: CouplingParams, q0: f64, t_start: f64) -> Self {
        let sets = p
            .gears
            .iter()
            .map(|_| GearState {
                x: 0.0,
                y: 0.0,
                branch: Branch::Gap,
                friction: 0.0,
                jumps: 0,
                housing: ThermalNode::new(t_start),
                run_in: 0.0,
                before: (0.0, 0.0, 0),
                slip: 0.0,
                seg_y: 0.0,
            })
            .collect();
        let sigma = if p.compression_only { -1.0 } else { 1.0 };
        let mut c = Coupling {
            p,
            sigma,
            sets,
            q_k: 0.0,
            rate_k: 0.0,
            s: 0.0,
            q: 0.0,
            work: 0.0,
            stored_last: 0.0,
            viscous: 0.0,
            residual: [0.0; 2],
            plastic_work: 0.0,
            power: 0.0,
            free: false,
            track: exact::Track::default(),
            grid_fallbacks: 0,
        };
        // Start from the unloaded gears at q0: the initial displacement is applied as a
        // quasi-static preload before the start: its friction is not counted, and W starts
        // at the energy it leaves behind, so that W = E_abs + E_stored from the start.
        // (A booster would hold the gear rigid in no time: a preload is quasi-static, so
        // it is applied without it.)
        let booster = c.p.gears[0].booster.take();
        c.move_to(q0, 0.0);
        c.p.gears[0].booster = booster;
        c.viscous = 0.0;
        for g in &mut c.sets {
            g.friction = 0.0;
            g.jumps = 0;
            g.housing = ThermalNode::new(t_start);
        }
        c.stored_last = c.stored();
        c.work = c.stored_last + c.plastic_work;
        c
    }

    pub fn force(&self) -> f64 {
        self.s
    }
    /// Compression of each gear of the first set.
    pub fn gear_compression(&self) -> f64 {
        self.sets[0].x
    }
    pub fn structure_deformation(&self) -> f64 {
        self.q_k
    }
    /// Branch of the first gear set.
    pub fn branch(&self) -> Branch {
        self.sets[0].branch
    }
    pub fn work(&self) -> f64 {
        self.work
    }
    /// Energy dissipated by friction in the gears, by β_k and by plastic deformation in
    /// element k [J].
    pub fn dissipated(&self) -> f64 {
        self.friction_work() + self.viscous + self.plastic_work
    }
    /// Residual deformation of element k on the tension and the compression side [m].
    pub fn residual(&self) -> [f64; 2] {
        self.residual
    }
    /// Index of the residual of the current force direction.
    /// Whether the coupling can carry force on side `sigma`.
    fn acts_on(&self, sigma: f64) -> bool {
        !self.p.compression_only || sigma < 0.0
    }

    fn side(&self) -> usize {
        (self.sigma < 0.0) as usize
    }

    /// The force at which element k yields on the loaded side, (I.6): S_s raised by the
    /// hardening of this side's residual and, the Bauschinger term sign(S·δ_s), lowered
    /// by the other side's (kinematic hardening: the elastic range keeps its width 2·S_s
    /// and moves with the residual). Never below zero: a range moved past the origin
    /// yields at once on that side. H = k_k·k_ks/(k_k − k_ks) is the rigid-plastic
    /// part's slope, so that the elastic and plastic parts together have k_ks.
    pub(super) fn yield_force(&self, pl: &Plastic) -> (f64, f64) {
        let h = self.p.k_k * pl.k_ks / (self.p.k_k - pl.k_ks);
        let side = self.side();
        ((pl.s_s + h * (self.residual[side] - self.residual[1 - side])).max(0.0), h)
    }
    pub fn friction_work(&self) -> f64 {
        self.sets.iter().map(|g| g.friction).sum()
    }
    pub fn power(&self) -> f64 {
        self.power
    }
    /// Grasp releases (jumps of (2.9)) of all gears so far.
    pub fn jumps(&self) -> u64 {
        self.sets.iter().map(|g| g.jumps).sum()
    }
    /// Housing of one gear of the first set.
    pub fn housing(&self) -> &ThermalNode {
        &self.sets[0].housing
    }

    /// Steps that exact stepping had to finish on the backward-Euler grid because they
    /// took more than 10 000 segments (a guard against chatter; expected to stay 0).
    pub fn grid_fallbacks(&self) -> u64 {
        self.grid_fallbacks
    }

    /// [`Coupling::stored`] as of the end of the last step (kept by every step).
    pub fn stored_now(&self) -> f64 {
        self.stored_last
    }

    /// Elastic energy still stored in the gears and element k [J].
    pub fn stored(&self) -> f64 {
        let gears: f64 =
            self.p.gears.iter().zip(&self.sets).map(|(set, g)| set.count * set.law.stored_energy(g.y, set.law.k_b * (g.x - g.y))).sum();
        gears + 0.5 * self.p.k_k * self.q_k * self.q_k
    }

    /// Moves the coupling to input `q` over `dt` seconds (0: instantaneously).
    pub fn move_to(&mut self, q: f64, dt: f64) {
        if dt == 0.0 && q == self.q {
            return; // nothing moves in no time
        }
        self.track = exact::Track::default();
        let half_gap = 0.5 * self.p.gap;
        let (s_old, q_old, q_k_old, rate_old) = (self.s, self.q, self.q_k, self.rate_k);
        // Element k's viscous coefficient over the sub-step: β_k of (I.5), and (I.4)'s
        // β_k,q·|q_k| taken at the sub-step's start (semi-implicit: the force stays
        // linear in the end state, so the series solve is unchanged).
        let beta = self.p.beta_k + self.p.beta_k_q * q_k_old.abs();
        for g in &mut self.sets {
            g.before = (g.x, g.y, g.jumps);
            g.slip = 0.0;
        }
        let mut balance = false;
        // Where the first set's booster starts the sub-step (from rest on the other side
        // after a sign change): the solve and the booster's heat take the same.
        let mut boost_from = self.sets[0].x;
        let mut free = false;
        let residual_old = self.residual;
        if q.abs() <= half_gap {
            // Free play: nothing is in contact, the massless gears spring back to rest.
            balance = self.s != 0.0 || self.q_k != 0.0;
            for g in &mut self.sets {
                (g.x, g.y, g.branch) = (0.0, 0.0, Branch::Gap);
            }
            self.q_k = 0.0;
            self.rate_k = 0.0;
            self.s = 0.0;
            free = true;
        } else {
            let u = q - half_gap * q.signum();
            // (I.5) by backward Euler: F = k_k·q_k' + β_k·(q_k' − q_k)/dt. In no time
            // (dt = 0) the structure keeps its rate, and its viscous force with it.
            let (kk, c) = if dt > 0.0 { (self.p.k_k + beta / dt, beta / dt * q_k_old) } else { (self.p.k_k, -beta * rate_old) };
            // The first gear set's booster, from where that set starts the sub-step.
            let booster = self.p.gears[0].booster;
            let boost = |from: f64| booster.map(|b| b.over(dt, from));
            let line = |sigma: f64, from: f64| Series { kk, w: sigma * u, c: sigma * c, boost: boost(from) };
            if !self.solve(&line(self.sigma, boost_from)) {
                // The force passes through zero: each side unloads to rest, the other
                // side loads from rest.
                for (set, g) in self.p.gears.iter().zip(self.sets.iter_mut()) {
                    g.slip = set.law.friction_work(g.before.1, 0.0);
                    (g.x, g.y, g.before.1) = (0.0, 0.0, 0.0);
                }
                self.sigma = -self.sigma;
                self.s = 0.0;
                // Across a slack the other side is in contact only once the input is on
                // it: element k springing back cannot bridge the free play (without this
                // check the backward-Euler rate of the relaxing element made a spurious
                // spike of the other sign as the cars parted).
                // The other side's gears load from rest: their booster from 0.
                boost_from = 0.0;
                if (half_gap > 0.0 && self.sigma * u <= 0.0) || !self.acts_on(self.sigma) || !self.solve(&line(self.sigma, boost_from)) {
                    // In contact on neither side: the free play widened by the residual
                    // deformations of element k (I.3), or a one-sided coupling in tension.
                    for g in &mut self.sets {
                        (g.x, g.y, g.branch) = (0.0, 0.0, Branch::Gap);
                    }
                    if !self.acts_on(self.sigma) {
                        self.sigma = -self.sigma;
                    }
                    free = true;
                }
            }
            if free {
                self.q_k = 0.0;
                self.rate_k = 0.0;
                self.s = 0.0;
            } else {
                let x_total: f64 = self.p.gears.iter().zip(&self.sets).map(|(s, g)| s.count * g.x).sum::<f64>()
                    + if self.p.plastic.is_some() { self.residual[self.side()] } else { 0.0 };
                self.q_k = self.sigma * (self.sigma * u - x_total);
                self.rate_k = if dt > 0.0 { (self.q_k - q_k_old) / dt } else { rate_old };
                self.s = self.p.k_k * self.q_k + beta * self.rate_k;
            }
        }
        self.free = free;
        // Plastic work of element k: the force times the growth of the residual.
        let plastic: f64 = (0..2).map(|i| 0.5 * (s_old.abs() + self.s.abs()) * (self.residual[i] - residual_old[i])).sum();
        // Viscous work of element k: in backward Euler q_k moves at rate_k through the
        // sub-step, so the dashpot takes β_k·rate_k²·dt ≥ 0. In no time it keeps its
        // force β_k·rate_old over the jump of q_k.
        let viscous = if dt > 0.0 { beta * self.rate_k * self.rate_k * dt } else { beta * rate_old * (self.q_k - q_k_old) };
        // The trapezoid estimate of the work, for the balance of a snap (below) only.
        let work = 0.5 * (s_old + self.s) * (q - q_old);
        let any_jump = self.sets.iter().any(|g| g.jumps != g.before.2);
        // Friction heat of one gear of each set: the slip formula along its path.
        for (set, g) in self.p.gears.iter().zip(self.sets.iter_mut()) {
            g.slip += set.law.friction_work(g.before.1, g.y);
        }
        // The booster's heat in one gear: its force at the sub-step's end over the gear's
        // travel (backward Euler, as it was solved); it goes to the gear's housing. Its
        // force is what its law gives, but no more than the part of the coupling's force
        // that the friction unit does not carry: none where the solve left it idle (a
        // rounding-sized inward step of an unloading gear), and not the solid gear's
        // reaction on the sub-step that closes it. In no time it is rigid up to its
        // valve: it takes heat only if the valve opened.
        let boost_heat = self.p.gears[0].booster.filter(|_| !free).map_or(0.0, |b| {
            let g = &self.sets[0];
            let (from, to) = (boost_from, g.x);
            if to > from {
                let friction = self.p.gears[0].law.k_b * (g.x - g.y);
                let share = (self.s.abs() - friction).max(0.0);
                share.min(b.over(dt, from).force(to, friction)) * (to - from)
            } else {
                0.0
            }
        });
        if balance || any_jump {
            // A grasp release or a contact that opens under load: the dissipation follows
            // from the energy balance of the sub-step (no slip formula holds through a
            // snap); it goes to the gears that let go (or to all, by number).
            let now: Vec<(f64, f64)> = self.sets.iter().map(|g| (g.x, g.y)).collect();
            let q_k_now = self.q_k;
            for g in &mut self.sets {
                (g.x, g.y) = (g.before.0, g.before.1);
            }
            self.q_k = q_k_old;
            let stored_old = self.stored();
            for (g, n) in self.sets.iter_mut().zip(&now) {
                (g.x, g.y) = *n;
            }
            self.q_k = q_k_now;
            let boosters = self.p.gears[0].count * boost_heat;
            let total = (work - (self.stored() - stored_old) - viscous - plastic - boosters).max(0.0);
            let weight = |g: &GearState, set: &GearSet| if any_jump { (g.jumps != g.before.2) as u8 as f64 } else { set.count };
            let sum: f64 = self.sets.iter().zip(&self.p.gears).map(|(g, set)| weight(g, set)).sum();
            for (g, set) in self.sets.iter_mut().zip(&self.p.gears) {
                g.slip = total * weight(g, set) / sum / set.count;
            }
        }
        self.sets[0].slip += boost_heat;
        self.q = q;
        self.finish_step(viscous, plastic, dt);
        self.run_in(false);
    }

    /// Books a step's dissipation (each gear's `slip`, element k's viscous and plastic
    /// work) into the energies and the housings.
    fn finish_step(&mut self, viscous: f64, plastic: f64, dt: f64) {
        self.viscous += viscous;
        self.plastic_work += plastic;
        let mut friction_all = 0.0;
        for (g, set) in self.sets.iter_mut().zip(&self.p.gears) {
            g.friction += set.count * g.slip;
            friction_all += set.count * g.slip;
            // All friction heat of a gear goes into its housing; the viscous part of
            // element k is dissipated in the car structure, not in the gears.
            g.housing.step(&set.thermal, g.slip, dt);
        }
        // The work along the sub-step's path: exact where the path has a kink inside the
        // sub-step (a branch change), where the trapezoid rule is not; so W = E_abs +
        // E_stored holds to rounding on every path.
        let stored = self.stored();
        self.work += (stored - self.stored_last) + friction_all + viscous + plastic;
        self.stored_last = stored;
        if dt > 0.0 {
            self.power = (friction_all + viscous + plastic) / dt;
        }
    }
}

mod collision;
mod exact;
mod running_in;
mod series;
mod state;

pub use collision::{collision, two_car_collision, Impact};
pub use running_in::RunningIn;
