//! Working-liquid properties against temperature.
//!
//! AMG-10 (the monograph's damper and shock-absorber oil) by default, from the limit
//! values of its specification GOST 6794-75: kinematic viscosity 10 mm²/s at 50 °C and
//! 1250 mm²/s at −50 °C, density 850 kg/m³ at 20 °C. Between and beyond them the
//! viscosity follows Walther's relation (ASTM D341),
//! `log10 log10(ν[mm²/s] + 0.7) = A − B·log10 T`, through those two points; the density
//! falls with the volumetric expansion coefficient 8.5·10⁻⁴ 1/K typical of mineral oils
//! (our choice: the specification gives none). Other oils: set the same four figures.

/// A working liquid given by two viscosity points, a density and its expansion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oil {
    /// (T [K], ν [m²/s]) at two temperatures.
    pub nu_1: (f64, f64),
    pub nu_2: (f64, f64),
    /// Density ρ_ref [kg/m³] at T_ref [K].
    pub rho_ref: f64,
    pub t_ref: f64,
    /// Volumetric thermal expansion coefficient [1/K].
    pub expansion: f64,
}

/// AMG-10 by GOST 6794-75 (see the module documentation).
pub const AMG10: Oil = Oil { nu_1: (323.15, 10e-6), nu_2: (223.15, 1250e-6), rho_ref: 850.0, t_ref: 293.15, expansion: 8.5e-4 };

impl Oil {
    fn walther(nu: f64) -> f64 {
        (nu * 1e6 + 0.7).log10().log10()
    }

    /// Kinematic viscosity ν(T) [m²/s] (Walther's relation through the two points).
    pub fn viscosity(&self, t: f64) -> f64 {
        let (t1, n1) = self.nu_1;
        let (t2, n2) = self.nu_2;
        let b = (Self::walther(n2) - Self::walther(n1)) / (t1.log10() - t2.log10());
        let a = Self::walther(n1) + b * t1.log10();
        let w = a - b * t.log10();
        (10f64.powf(10f64.powf(w)) - 0.7) * 1e-6
    }

    /// Density ρ(T) [kg/m³].
    pub fn density(&self, t: f64) -> f64 {
        self.rho_ref / (1.0 + self.expansion * (t - self.t_ref))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amg10_passes_through_its_specification_points() {
        assert!((AMG10.viscosity(323.15) / 10e-6 - 1.0).abs() < 1e-9);
        assert!((AMG10.viscosity(223.15) / 1250e-6 - 1.0).abs() < 1e-9);
        assert_eq!(AMG10.density(293.15), 850.0);
        // Monotone: thinner and lighter when hot.
        assert!(AMG10.viscosity(353.15) < AMG10.viscosity(323.15));
        assert!(AMG10.density(353.15) < 850.0);
    }
}
