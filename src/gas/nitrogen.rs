//! Nitrogen data of the monograph: Table 5.1 (compressibility), the constants of the
//! Van der Waals and second Dieterici equations (5.3), the critical point of (8.40).

/// Universal gas constant [J/(mol·K)] (CODATA; the monograph rounds it to 8.31).
pub const R: f64 = 8.314_462_618;
/// Molar mass of N₂ [kg/mol].
pub const MOLAR_MASS: f64 = 0.028_013_4;
/// Molar heat capacity at constant volume of a diatomic gas, C_v = 5R/2, so that
/// k = (C_v + R)/C_v = 1.4 as the monograph takes it ((5.4), (7.8)).
pub const C_V: f64 = 2.5 * R;
/// Adiabatic index k = (C_v + R)/C_v.
pub const K_ADIABATIC: f64 = (C_V + R) / C_V;

/// Van der Waals (d = 2): a₂ = 1.35·10⁵ MPa·cm⁶·mol⁻² = 0.135 Pa·m⁶·mol⁻² (line 1448).
pub const A_2: f64 = 1.35e5 * 1e6 * 1e-12;
/// b₂ = 38.6 cm³·mol⁻¹.
pub const B_2: f64 = 38.6e-6;
/// Second Dieterici (d = 5/3): a₅/₃ = 2.1·10⁴ MPa·cm⁵·mol⁻⁵ᐟ³ = 2.1 Pa·m⁵·mol⁻⁵ᐟ³.
pub const A_53: f64 = 2.1e4 * 1e6 * 1e-10;
/// b₅/₃ = 20.6 cm³·mol⁻¹ (printed "a₅/₃ = 20.6 cm³·mol⁻¹" at line 1450, an OCR slip: the
/// unit and the repetition at line 1706 make it b).
pub const B_53: f64 = 20.6e-6;

/// Critical point of nitrogen used by (8.40): T_c = 126 K, p_c = 3.39 MPa (line 2101).
pub const T_C: f64 = 126.0;
pub const P_C: f64 = 3.39e6;

/// Table 5.1: pressures [MPa] of the rows.
pub const TABLE_5_1_P: [f64; 13] = [0.0, 0.1, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 20.0, 40.0, 60.0, 80.0, 100.0];
/// Table 5.1: temperatures [K] of the columns (−50, 0, +50 °C).
pub const TABLE_5_1_T: [f64; 3] = [223.15, 273.15, 323.15];
/// Table 5.1 as printed, one row per column temperature.
///
/// The printed "z" is not the compressibility factor itself: at p = 0 it is 0.8173,
/// 1.0005 and 1.1836 at −50, 0 and +50 °C, i.e. T/273.15 to 0.1 %. It is the product pV
/// in Amagat units, pV/(pV)₀ with (pV)₀ at 0 °C and 0.1 MPa (the source [138] tabulates
/// it so). The compressibility factor is `z = Z·273.15/(Z₀·T)` with the table's own
/// zero-pressure value Z₀ = 1.0005 at 0 °C, which gives z = 1.0004, 1, 1.0000 at p = 0.
pub const TABLE_5_1_Z: [[f64; 13]; 3] = [
    [0.8173, 0.8162, 0.8062, 0.7958, 0.7769, 0.7610, 0.7489, 0.7407, 0.7820, 1.0160, 1.2890, 1.5580, 1.8150],
    [1.0005, 1.0000, 0.9962, 0.9926, 0.9871, 0.9841, 0.9838, 0.9853, 1.0320, 1.2410, 1.4990, 1.7640, 2.0240],
    [1.1836, 1.1836, 1.1837, 1.1843, 1.1868, 1.1912, 1.1960, 1.2031, 1.2650, 1.4880, 1.7160, 1.9750, 2.2330],
];
/// The reference of the Amagat unit: 0 °C.
pub const AMAGAT_T: f64 = 273.15;
/// The table's zero-pressure entry at 0 °C, which normalizes it to z → 1 as p → 0.
pub const AMAGAT_Z0: f64 = 1.0005;

/// Monotone cubic (Fritsch-Carlson) interpolation through one column of Table 5.1:
/// exact at the nodes, monotone between them wherever the data are, C¹. Returns the value
/// and the derivative at `x`; beyond the ends it continues along the end slope (linear).
#[derive(Clone, Debug, PartialEq)]
pub struct Monotone<const N: usize> {
    x: [f64; N],
    y: [f64; N],
    slope: [f64; N],
}

impl<const N: usize> Monotone<N> {
    pub fn new(x: [f64; N], y: [f64; N]) -> Self {
        let mut d = [0.0; N];
        let sec: Vec<f64> = (0..N - 1).map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i])).collect();
        d[0] = sec[0];
        d[N - 1] = sec[N - 2];
        for i in 1..N - 1 {
            if sec[i - 1] * sec[i] <= 0.0 {
                d[i] = 0.0;
            } else {
                // Weighted harmonic mean (Fritsch-Butland), which keeps every interval monotone.
                let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
                let (w0, w1) = (2.0 * h1 + h0, h1 + 2.0 * h0);
                d[i] = (w0 + w1) / (w0 / sec[i - 1] + w1 / sec[i]);
            }
        }
        Monotone { x, y, slope: d }
    }

    /// Value and derivative at `x`.
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let (xs, ys, ds) = (&self.x, &self.y, &self.slope);
        if x <= xs[0] {
            return (ys[0] + ds[0] * (x - xs[0]), ds[0]);
        }
        if x >= xs[N - 1] {
            return (ys[N - 1] + ds[N - 1] * (x - xs[N - 1]), ds[N - 1]);
        }
        let i = xs.partition_point(|&v| v <= x) - 1;
        let h = xs[i + 1] - xs[i];
        let t = (x - xs[i]) / h;
        let (t2, t3) = (t * t, t * t * t);
        let (h00, h10, h01, h11) = (2.0 * t3 - 3.0 * t2 + 1.0, t3 - 2.0 * t2 + t, -2.0 * t3 + 3.0 * t2, t3 - t2);
        let value = h00 * ys[i] + h10 * h * ds[i] + h01 * ys[i + 1] + h11 * h * ds[i + 1];
        let (d00, d10, d01, d11) = (6.0 * t2 - 6.0 * t, 3.0 * t2 - 4.0 * t + 1.0, -6.0 * t2 + 6.0 * t, 3.0 * t2 - 2.0 * t);
        let deriv = (d00 * ys[i] + d01 * ys[i + 1]) / h + d10 * ds[i] + d11 * ds[i + 1];
        (value, deriv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adiabatic_index_is_1_4() {
        assert!((K_ADIABATIC - 1.4).abs() < 1e-12);
    }

    #[test]
    fn interpolation_is_exact_at_nodes_and_monotone_between() {
        for col in TABLE_5_1_Z {
            let m = Monotone::new(TABLE_5_1_P, col);
            for (p, z) in TABLE_5_1_P.iter().zip(col) {
                assert!((m.eval(*p).0 - z).abs() < 1e-14);
            }
            for w in 0..TABLE_5_1_P.len() - 1 {
                let (a, b) = (TABLE_5_1_P[w], TABLE_5_1_P[w + 1]);
                let rising = col[w + 1] >= col[w];
                let mut last = col[w];
                for k in 1..=200 {
                    let v = m.eval(a + (b - a) * k as f64 / 200.0).0;
                    assert!(if rising { v >= last - 1e-15 } else { v <= last + 1e-15 }, "not monotone in [{a}, {b}]");
                    last = v;
                }
            }
        }
    }

    #[test]
    fn the_table_is_pv_in_amagat_units() {
        // At p = 0 the entries are T/273.15 within 0.1 %: the reading documented above.
        for (t, col) in TABLE_5_1_T.iter().zip(TABLE_5_1_Z) {
            assert!((col[0] / AMAGAT_Z0 - t / AMAGAT_T).abs() < 1e-3, "T = {t}");
        }
    }
}
