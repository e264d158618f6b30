//! Table 8.1 (the approximation (8.40) of nitrogen's compressibility) reproduced from
//! `railfmu::gas`: every printed row, the exceptions named with their reasons.

use railfmu::gas::laws::{TabulatedNitrogen, APPROXIMATED_N2};
use railfmu::gas::nitrogen;

/// Table 8.1, every row (T_r, p_r, z, z_appr, δ %) as printed (41 rows; NaN: a cell the
/// print lost). Read where the OCR moved cells: the block labels 3.5 and 4.0 are
/// misplaced, the p_r = 20...40 rows belong to T_r = 4.0 (only there does (8.40) give
/// their z_appr); the first block's label prints "1.0" for 1.8. In the T_r = 2.5 block
/// the cells of p_r = 4 and 6 are scrambled over two lines ("1.03 0.96" and "4 (13.56)
/// 1.03 1.04 −6.8 −2.8", p_r = 6 empty); the one reading (8.40) and the neighbours fit:
/// p_r = 4 with z = 1.03 and δ = −2.8 (its z_appr lost: 1.00 by δ), p_r = 6 with
/// z_appr = 1.04 (its z and δ lost); the cells 0.96 and −6.8 fit neither row (0.96 is the
/// block's p_r = 2 value of (8.40), 0.965).
const TABLE_8_1: [(f64, f64, f64, f64, f64); 41] = [
    (1.8, 2.0, 0.94, 0.93, -1.1),
    (1.8, 4.0, 0.92, 0.98, 6.5),
    (1.8, 6.0, 0.96, 1.02, 6.3),
    (1.8, 8.0, 1.06, 1.13, 6.6),
    (1.8, 10.0, 1.17, 1.24, 6.0),
    (1.8, 20.0, 1.73, 1.82, 5.2),
    (1.8, 30.0, 2.28, 2.39, 4.8),
    (1.8, 40.0, 2.81, 2.96, 5.3),
    (2.0, 0.0, 1.00, 1.01, 1.0),
    (2.0, 1.0, 0.98, 0.96, -2.0),
    (2.0, 2.0, 0.97, 0.94, -3.1),
    (2.0, 4.0, 0.96, 0.99, 3.1),
    (2.0, 6.0, 1.01, 1.02, 1.0),
    (2.0, 8.0, 1.08, 1.13, 4.6),
    (2.0, 10.0, 1.17, 1.23, 5.1),
    (2.0, 20.0, 1.67, 1.74, 4.2),
    (2.0, 30.0, 2.16, 2.26, 4.6),
    (2.0, 40.0, 2.63, 2.77, 5.3),
    (2.5, 1.0, 1.00, 0.97, -3.0),
    (2.5, 2.0, 1.01, 0.97, -4.0),
    (2.5, 4.0, 1.03, f64::NAN, -2.8),
    (2.5, 6.0, f64::NAN, 1.04, f64::NAN),
    (2.5, 8.0, 1.13, 1.12, -0.9),
    (2.5, 10.0, 1.17, 1.20, 2.6),
    (2.5, 20.0, 1.57, 1.59, 1.2),
    (2.5, 30.0, 1.96, 1.99, 1.5),
    (2.5, 40.0, 2.32, 2.23, -3.9),
    (3.5, 0.0, 1.00, 1.00, 0.0),
    (3.5, 1.0, 1.03, 0.99, -3.9),
    (3.5, 2.0, 1.03, 0.99, -4.0),
    (3.5, 4.0, 1.06, 1.03, -3.0),
    (3.5, 6.0, 1.11, 1.08, -2.7),
    (3.5, 8.0, 1.15, 1.13, -1.7),
    (3.5, 10.0, 1.19, 1.15, -3.4),
    (4.0, 20.0, 1.41, 1.36, -3.5),
    (4.0, 30.0, 1.64, 1.58, -3.7),
    (4.0, 40.0, 1.87, 1.80, -3.7),
    (6.0, 10.0, 1.18, 1.13, -4.2),
    (6.0, 20.0, 1.32, 1.27, -3.8),
    (6.0, 30.0, 1.48, 1.41, -4.7),
    (6.0, 40.0, 1.5, 1.64, 9.3),
];

/// (8.40) against Table 8.1's z_appr, every row (where the print lost z_appr, the one its
/// z and δ give): within 0.0085 (two printed decimals) except these four, whose
/// differences are asserted:
/// * T_r = 3.5 at p_r = 6 and 8: the printed 1.08 and 1.13 are 0.025 above (8.40)'s 1.055
///   and 1.106 (their neighbours agree within 0.004);
/// * T_r = 2.5 at p_r = 40: (8.40) gives 2.391, the print 2.23, and its δ = −3.9 is that
///   2.23 against z = 2.32: the printed z_appr is not (8.40)'s (+3.0 % against z);
/// * T_r = 6.0 at p_r = 40: (8.40) gives 1.559, the print z = 1.5, z_appr = 1.64, δ = +9.3:
///   the z and z_appr cells read as swapped with a digit lost (z = 1.64 continues the
///   column's steps 0.14, 0.16, 0.16; z_appr = 1.5[6] is (8.40)'s), δ = −4.9 then.
///
/// The printed δ is (z_appr − z)/z of the printed columns within 0.7 points wherever both
/// are printed.
#[test]
fn table_8_1_approximation_8_40() {
    let known: [(f64, f64, f64); 4] = [(3.5, 6.0, -0.0253), (3.5, 8.0, -0.0236), (2.5, 40.0, 0.1606), (6.0, 40.0, -0.0814)];
    for (tr, pr, z, z_appr, delta) in TABLE_8_1 {
        let z_appr = if z_appr.is_nan() { z * (1.0 + delta / 100.0) } else { z_appr };
        let c = APPROXIMATED_N2.reduced(pr, tr);
        println!("T_r {tr} p_r {pr}: (8.40) {c:.4}, printed {z_appr}");
        match known.iter().find(|k| k.0 == tr && k.1 == pr) {
            Some(k) => assert!((c - z_appr - k.2).abs() < 0.001, "T_r {tr}, p_r {pr}: {c:.4} vs {z_appr}"),
            None => assert!((c - z_appr).abs() <= 0.0085, "T_r {tr}, p_r {pr}: (8.40) = {c:.4}, printed {z_appr}"),
        }
        if !z.is_nan() && !delta.is_nan() {
            assert!((100.0 * (z_appr / z - 1.0) - delta).abs() < 0.7, "T_r {tr}, p_r {pr}: printed delta {delta}");
        }
    }
    assert_eq!(TABLE_8_1.len(), 41, "every printed row");
}

/// Table 8.1's chart values of z at T_r = 1.8 and 2.0 (227 K and 252 K) lie inside
/// Table 5.1: with the Amagat reading of Table 5.1 the two sources agree within 2.5 %
/// up to p_r = 20 (68 MPa), the chart's own accuracy; without it (the printed entry taken
/// as z) they would differ by the factor T/273.15, 17 % at 227 K.
#[test]
fn table_8_1_chart_agrees_with_table_5_1() {
    let table = TabulatedNitrogen::default();
    use railfmu::gas::laws::Compressibility;
    for (tr, pr, z, _, _) in TABLE_8_1.iter().copied().filter(|r| r.0 <= 2.0 && r.1 <= 20.0) {
        let (p, t) = (pr * nitrogen::P_C, tr * nitrogen::T_C);
        let mine = table.z(p, t).0;
        println!("T_r {tr} p_r {pr}: Table 5.1 z = {mine:.3}, Table 8.1 z = {z}");
        assert!((mine / z - 1.0).abs() < 0.025, "T_r {tr}, p_r {pr}: {mine:.3} vs {z}");
    }
}
