//! The coupling's dynamic state as plain numbers, for FMU states.

use super::*;

impl Coupling {
    /// The dynamic state as plain numbers (for FMU states).
    pub fn save(&self) -> Vec<f64> {
        let mut v = vec![
            self.sigma,
            self.q_k,
            self.rate_k,
            self.s,
            self.q,
            self.work,
            self.viscous,
            self.power,
            self.residual[0],
            self.residual[1],
            self.plastic_work,
            self.free as u8 as f64,
        ];
        for g in &self.sets {
            v.extend([g.x, g.y, g.branch as i32 as f64, g.friction, g.jumps as f64, g.housing.temperature, g.housing.heat_lost]);
        }
        v.extend(self.track.save(self.sets.len()));
        v.extend(self.sets.iter().map(|g| g.run_in));
        v
    }

    /// Restores [`Coupling::save`]'s numbers; rejects impossible states.
    pub fn load(&mut self, s: &[f64]) -> Result<(), String> {
        let n = 12 + 10 * self.sets.len() + 11;
        if s.len() != n {
            return Err(format!("expected {n} state values, got {}", s.len()));
        }
        if s.iter().any(|v| !v.is_finite()) {
            return Err("state holds a non-finite value".into());
        }
        if s[0].abs() != 1.0 || (self.p.compression_only && s[0] > 0.0) {
            return Err("state outside the model's domain (direction)".into());
        }
        let mut sets = self.sets.clone();
        if s[8] < 0.0 || s[9] < 0.0 || s[10] < 0.0 || (s[11] != 0.0 && s[11] != 1.0) {
            return Err("state outside the model's domain (residual deformation)".into());
        }
        for ((g, set), c) in sets.iter_mut().zip(&self.p.gears).zip(s[12..12 + 7 * self.sets.len()].chunks(7)) {
            let branch = Branch::from_code(c[2]).ok_or("state holds an unknown branch code")?;
            if !(0.0..=set.law.stroke()).contains(&c[0]) || c[1] < 0.0 || c[1] > c[0] + 1e-12 || c[4] < 0.0 || c[5] <= 0.0 {
                return Err("state outside the model's domain".into());
            }
            (g.x, g.y, g.branch, g.friction, g.jumps) = (c[0], c[1], branch, c[3], c[4] as u64);
            g.housing = ThermalNode::restored(c[5], c[6]);
        }
        let tail = n - self.sets.len();
        let track = super::exact::Track::load(&s[12 + 7 * self.sets.len()..tail], self.sets.len())?;
        if self.p.gears.iter().any(|g| g.running_in.is_some()) {
            // The laws at the state's running-in, all or none.
            let (params, before) = (self.p.gears.clone(), self.sets.clone());
            self.sets = sets;
            if let Err(e) = self.set_running_in(&s[tail..]) {
                (self.p.gears, self.sets) = (params, before);
                return Err(e);
            }
        } else if s[tail..].iter().any(|&a| a != 0.0) {
            return Err("state holds a running-in share for a gear that does not run in".into());
        } else {
            self.sets = sets;
        }
        self.track = track;
        (self.sigma, self.q_k, self.rate_k, self.s, self.q, self.work, self.viscous, self.power) =
            (s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]);
        (self.residual, self.plastic_work, self.free) = ([s[8], s[9]], s[10], s[11] == 1.0);
        self.stored_last = self.stored();
        Ok(())
    }
}
