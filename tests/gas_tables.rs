//! Chapter 5's tables reproduced from the gas laws of `railfmu::gas`: Tables 5.2 and 5.3
//! (GA-500 high-pressure chamber) and Table 5.4 (polytropic index from tests); Table 8.1
//! is in tests/gas_table_8_1.rs. Every printed entry is checked: each column
//! within the tolerance stated beside it, and the entries the laws cannot reproduce
//! asserted at the difference measured, each named with its reason.

use railfmu::gas::laws::{GasLaw, TabulatedNitrogen, DIETERICI_N2, VAN_DER_WAALS_N2};
use railfmu::gas::nitrogen;
use railfmu::gas::polytropic::{isothermal_force, polytropic_index, pressure_at, ClosedForm, IndexFromTest};

/// The GA-500 high-pressure chamber of lines 1486-1487: r = 8.57 1/m, the area from the
/// pretension 142 kN at 5 MPa (line 1557), filled at 0 °C (the temperature at which
/// the 9 MPa table's S_R(0) = 25.6·10⁻² MN is the filling pressure).
const R2: f64 = 8.57;
const AREA: f64 = 0.142e6 / 5e6;
const T_FILL: f64 = 273.15;
const Q: [f64; 6] = [0.0, 0.04, 0.08, 0.09, 0.095, 0.10];
const NA: f64 = f64::NAN;

/// One temperature block of Table 5.2/5.3 as printed (NaN: "-").
struct Block {
    t: f64,
    a2: f64,
    a53: f64,
    s_r: [f64; 6],
    d1: [f64; 6],
    d2: [f64; 6],
    d53: [f64; 6],
    n_u: f64,
    dn_u: [f64; 6],
    s_a: [f64; 6],
    n_a: f64,
    dn_a: [f64; 6],
}

fn table_5_2() -> [Block; 3] {
    [
        Block {
            t: 223.0,
            a2: 208.0,
            a53: 239.0,
            s_r: [11.4, 16.0, 34.0, 48.0, 63.0, 95.0],
            d1: [0.0, 8.0, 7.0, 4.0, -8.0, -16.0],
            d2: [0.0, 4.0, -4.0, 0.0, 9.0, 54.0],
            d53: [0.0, 3.0, -6.0, -9.0, -14.0, -20.0],
            n_u: 1.09,
            dn_u: [0.0, 13.0, 18.0, 19.0, 13.0, 0.0],
            s_a: [11.4, 21.0, 66.0, 116.0, 172.0, 300.0],
            n_a: 1.61,
            dn_a: [0.0, 7.0, 11.0, 6.0, 0.0, -13.0],
        },
        Block {
            t: 273.0,
            a2: 167.0,
            a53: 192.0,
            s_r: [14.0, 23.0, 47.0, 69.0, 91.0, 136.0],
            d1: [0.0, -2.0, -4.0, -10.0, -16.0, -27.0],
            d2: [0.0, -9.0, -6.0, -3.0, 5.0, 45.0],
            d53: [0.0, -9.0, -11.0, -14.0, -19.0, -23.0],
            n_u: 1.16,
            dn_u: [0.0, 0.0, 16.0, 14.0, 10.0, 0.0],
            s_a: [14.0, 26.0, 83.0, 145.0, 215.0, NA],
            n_a: 1.62,
            // printed "9 7" in one cell at q = 8 and nothing at q = 9: read 9 and 7.
            dn_a: [0.0, 8.0, 9.0, 7.0, 0.0, NA],
        },
        Block {
            t: 323.0,
            a2: 138.0,
            a53: 158.0,
            s_r: [17.2, 27.0, 58.0, 86.0, 114.0, 170.0],
            d1: [0.0, -3.0, -6.0, -13.0, -19.0, -29.0],
            d2: [0.0, -4.0, 0.0, 1.0, 11.0, 49.0],
            d53: [0.0, -5.0, -9.0, -13.0, -17.0, -20.0],
            n_u: 1.18,
            dn_u: [0.0, 5.0, 16.0, 14.0, 10.0, 0.0],
            s_a: [17.2, 32.0, 101.0, 176.0, 261.0, NA],
            n_a: 1.58,
            dn_a: [0.0, 4.0, 6.0, 0.0, -6.0, NA],
        },
    ]
}

fn table_5_3() -> [Block; 3] {
    [
        Block {
            t: 223.0,
            a2: 229.0,
            a53: 319.0,
            s_r: [19.6, 29.0, 68.0, 114.0, 200.0, NA],
            d1: [0.0, 3.0, -9.0, -25.0, -47.0, NA],
            d2: [0.0, 0.0, 10.0, 65.0, 202.0, NA],
            d53: [0.0, 0.0, -12.0, -20.0, -35.0, NA],
            n_u: 1.38,
            dn_u: [0.0, 21.0, 42.0, 32.0, 0.0, NA],
            s_a: [19.6, 37.0, 136.0, 270.0, NA, NA],
            n_a: 1.72,
            dn_a: [0.0, 9.0, 5.0, -8.0, NA, NA],
        },
        Block {
            t: 273.0,
            a2: 252.0,
            a53: 244.0,
            s_r: [25.6, 37.0, 99.0, 168.0, 284.0, NA],
            d1: [0.0, 5.0, -18.0, -33.0, -51.0, NA],
            d2: [0.0, 5.0, 9.0, 54.0, NA, NA],
            d53: [0.0, 3.0, -15.0, -23.0, -25.0, NA],
            n_u: 1.32,
            dn_u: [0.0, 0.0, 19.0, 7.0, -17.0, NA],
            s_a: [25.6, 49.0, 177.0, 350.0, NA, NA],
            n_a: 1.71,
            // printed "7 5" at q = 4: the first of the two.
            dn_a: [0.0, 7.0, 5.0, -8.0, NA, NA],
        },
        Block {
            t: 323.0,
            a2: 205.0,
            a53: 200.0,
            s_r: [31.4, 49.0, 129.0, 220.0, NA, NA],
            d1: [0.0, -2.0, -22.0, -38.0, NA, NA],
            d2: [0.0, 0.0, 8.0, 49.0, NA, NA],
            d53: [0.0, -2.0, -17.0, -25.0, NA, NA],
            n_u: 1.32,
            dn_u: [0.0, 12.0, 12.0, 0.0, NA, NA],
            s_a: [31.4, 60.0, 217.0, NA, NA, NA],
            n_a: 1.67,
            dn_a: [0.0, 5.0, 0.0, NA, NA, NA],
        },
    ]
}

/// Everything a block's columns are computed from, for one filling pressure.
struct Computed {
    a2: f64,
    a53: f64,
    s_r: [f64; 6],
    d1: [f64; 6],
    d2: [f64; 6],
    d53: [f64; 6],
    s_a: [f64; 6],
    n_u: f64,
    dn_u: [f64; 6],
    n_a: f64,
    dn_a: [f64; 6],
}

fn pct(x: f64, reference: f64) -> f64 {
    100.0 * (x / reference - 1.0)
}

/// The point of (5.7): the largest stroke printed, with its δ_n (0 where the table puts
/// the crossing there, as in every block of Table 5.2).
fn crossing(dn: &[f64; 6]) -> usize {
    (1..6).rev().find(|&i| !dn[i].is_nan()).unwrap()
}

/// The moles of the text (line 1495): ν·b₂ = 318 cm³ at 5 MPa, 525 cm³ at 9 MPa.
fn text_moles(p0: f64) -> f64 {
    if p0 < 7e6 {
        318e-6 / nitrogen::B_2
    } else {
        525e-6 / nitrogen::B_2
    }
}

/// A block's columns: S_R, δ₁ and δ_n^u from Table 5.1's gas, the columns of (5.5)
/// (A_d, δ₂, δ₅/₃, S_a, n_a, δ_n^a) from `n` moles.
fn compute(p0: f64, b: &Block, n: Option<f64>) -> Computed {
    let table = TabulatedNitrogen::default();
    let t = b.t + 0.15;
    let v0 = AREA / R2;
    let p0t = pressure_at(&table, p0, T_FILL, t).unwrap();
    let n = n.unwrap_or_else(|| table.moles(p0t, v0, t).unwrap());
    let vdw = ClosedForm::new(&VAN_DER_WAALS_N2, n, v0, p0t, AREA, 1.0);
    let die = ClosedForm::new(&DIETERICI_N2, n, v0, p0t, AREA, 1.0);
    let die_a = ClosedForm::new(&DIETERICI_N2, n, v0, p0t, AREA, nitrogen::K_ADIABATIC);
    let s_r = Q.map(|q| isothermal_force(&table, p0t, t, AREA, R2, q).unwrap());
    let ideal = Q.map(|q| AREA * p0t / (1.0 - R2 * q));
    let rel = |f: &ClosedForm| -> [f64; 6] {
        let mut out = [NA; 6];
        for i in 0..6 {
            out[i] = f.force(Q[i]).map_or(NA, |s| pct(s, s_r[i]));
        }
        out
    };
    let s_a = Q.map(|q| die_a.force(q).unwrap_or(NA));
    // (5.7) through the point the table's δ_n puts the approximation at (its crossing
    // where δ_n = 0), S₀m = the curve's S(0): checks n against the δ_n column.
    let (iu, ia) = (crossing(&b.dn_u), crossing(&b.dn_a));
    let n_u = polytropic_index(s_r[0], R2, Q[iu], s_r[iu] * (1.0 + b.dn_u[iu] / 100.0));
    let n_a = polytropic_index(s_a[0], R2, Q[ia], s_a[ia] * (1.0 + b.dn_a[ia] / 100.0));
    let mut d1 = [0.0; 6];
    let mut dn_u = [0.0; 6];
    let mut dn_a = [0.0; 6];
    for i in 0..6 {
        d1[i] = pct(ideal[i], s_r[i]);
        dn_u[i] = pct(s_r[0] * (1.0 - R2 * Q[i]).powf(-n_u), s_r[i]);
        dn_a[i] = pct(s_a[0] * (1.0 - R2 * Q[i]).powf(-n_a), s_a[i]);
    }
    Computed {
        a2: 1e3 * VAN_DER_WAALS_N2.a / p0t * (n / v0).powi(2),
        a53: 1e3 * DIETERICI_N2.a / p0t * (n / v0).powf(5.0 / 3.0),
        s_r: s_r.map(|s| s * 1e-4),
        d1,
        d2: rel(&vdw),
        d53: rel(&die),
        s_a: s_a.map(|s| s * 1e-4),
        n_u,
        dn_u,
        n_a,
        dn_a,
    }
}

/// An entry the laws do not reproduce within its column's tolerance: where, and the
/// difference computed − printed measured (asserted to ±0.5 so that a change shows).
struct Exception {
    t: f64,
    q: f64,
    column: &'static str,
    measured: f64,
}

/// Checks one column against its printed values: |computed − printed| ≤ `tol` (points
/// of %, or relative when `relative`), except the listed entries.
#[allow(clippy::too_many_arguments)]
fn check(
    table: &str,
    t: f64,
    column: &'static str,
    computed: &[f64; 6],
    printed: &[f64; 6],
    tol: f64,
    relative: bool,
    exceptions: &[Exception],
) {
    for i in 0..6 {
        if printed[i].is_nan() {
            continue;
        }
        let diff = if relative { computed[i] / printed[i] - 1.0 } else { computed[i] - printed[i] };
        if let Some(e) = exceptions.iter().find(|e| e.t == t && e.q == Q[i] && e.column == column) {
            assert!(
                (diff - e.measured).abs() < 0.5,
                "Table {table}, T = {t}, q = {}, {column}: difference {diff:.2}, measured {}",
                Q[i],
                e.measured
            );
        } else {
            assert!(
                diff.abs() <= tol,
                "Table {table}, T = {t}, q = {}, {column}: computed {:.3}, printed {}",
                Q[i],
                computed[i],
                printed[i]
            );
        }
    }
}

/// Tolerances of one table: S_R and S_a relative, the δ columns in points of %, n absolute.
/// Every entry is checked; the exceptions are named with their reasons at each table.
struct Tolerances {
    s_r: f64,
    d1: f64,
    d2: f64,
    d53: f64,
    dn: f64,
    dn_a: f64,
    s_a: f64,
    n: f64,
}

/// Computes every block once, prints it beside the printed one, checks each column;
/// returns the computed blocks for the table's own further checks.
fn verify(table: &str, p0: f64, blocks: &[Block; 3], tol: &Tolerances, exceptions: &[Exception]) -> Vec<Computed> {
    let mut out = vec![];
    for b in blocks {
        let (t, c) = (b.t, compute(p0, b, Some(text_moles(p0))));
        print_block(table, b, &c);
        check(table, t, "S_R", &c.s_r, &b.s_r, tol.s_r, true, exceptions);
        check(table, t, "d1", &c.d1, &b.d1, tol.d1, false, exceptions);
        check(table, t, "d2", &c.d2, &b.d2, tol.d2, false, exceptions);
        check(table, t, "d5/3", &c.d53, &b.d53, tol.d53, false, exceptions);
        check(table, t, "dn_u", &c.dn_u, &b.dn_u, tol.dn, false, exceptions);
        check(table, t, "S_a", &c.s_a, &b.s_a, tol.s_a, true, exceptions);
        check(table, t, "dn_a", &c.dn_a, &b.dn_a, tol.dn_a, false, exceptions);
        assert!((c.n_u - b.n_u).abs() <= tol.n, "Table {table}, T = {t}: n_u {:.3}, printed {}", c.n_u, b.n_u);
        assert!((c.n_a - b.n_a).abs() <= tol.n, "Table {table}, T = {t}: n_a {:.3}, printed {}", c.n_a, b.n_a);
        out.push(c);
    }
    out
}

/// One block, computed/printed, for `--nocapture`.
fn print_block(name: &str, b: &Block, c: &Computed) {
    println!(
        "{name} T = {} K: A2 {:.0} ({}), A5/3 {:.0} ({}), n_u {:.3} ({}), n_a {:.3} ({})",
        b.t, c.a2, b.a2, c.a53, b.a53, c.n_u, b.n_u, c.n_a, b.n_a
    );
    for (label, cc, pp) in [
        ("S_R", &c.s_r, &b.s_r),
        ("d1", &c.d1, &b.d1),
        ("d2", &c.d2, &b.d2),
        ("d5/3", &c.d53, &b.d53),
        ("dn_u", &c.dn_u, &b.dn_u),
        ("S_a", &c.s_a, &b.s_a),
        ("dn_a", &c.dn_a, &b.dn_a),
    ] {
        let row: Vec<String> = cc.iter().zip(pp.iter()).map(|(x, y)| format!("{x:7.1}/{y:<6}")).collect();
        println!("  {label:5} {}", row.join(" "));
    }
}

/// Table 5.2, p₀ = 5 MPa. The columns of (5.5) (A_d, δ₂, δ₅/₃, S_a and its n_a, δ_n^a)
/// take the text's own gas, ν·b₂ = 318 cm³ (line 1495: ν = 8.24 mol), where Table 5.1
/// puts 7.41 mol into V₀ = 3.31 L at 5 MPa and 0 °C (with Table 5.1's gas δ₂ at full
/// stroke came out 22-28 % against the printed 45-54 %). Every entry reproduces:
/// S_R within 7 % (two-digit entries; S_R(0) at −50 °C is 11.2 against 11.4: filled at
/// 0 °C, Table 5.1 gives 3.94 MPa at −50 °C), δ₁ within 6.5 points, δ₂ within 7.3,
/// δ₅/₃ within 6.4, δ_n^u within 7.3, S_a within 2 %, δ_n^a within 1.8, n_u within 0.013,
/// n_a within 0.004, A_d within 2 % (measured).
#[test]
fn table_5_2_restoring_force_at_5_mpa() {
    let tol = Tolerances { s_r: 0.07, d1: 6.5, d2: 7.5, d53: 6.5, dn: 7.5, dn_a: 2.0, s_a: 0.02, n: 0.015 };
    let blocks = table_5_2();
    let computed = verify("5.2", 5e6, &blocks, &tol, &[]);
    for (b, c) in blocks.iter().zip(&computed) {
        for (mine, printed) in [(c.a2, b.a2), (c.a53, b.a53)] {
            assert!((mine / printed - 1.0).abs() < 0.02, "T = {}: A printed {printed}, computed {mine:.1}", b.t);
        }
    }
}

/// Table 5.3, p₀ = 9 MPa, with the text's ν·b₂ = 525 cm³ (ν = 13.6 mol) for the columns of
/// (5.5). Reproduced: S_R within 7 %, S_a within 1 %, δ₁ within 6.5 points, δ₂ within
/// 5.8, δ₅/₃ within 2.3, δ_n^u within 4.1, δ_n^a within 0.9, n within 0.007, A_d within
/// 0.6 %, every entry but these four:
/// * A₂ at −50 °C: printed 229, computed 329 (the trend A ∝ 1/p₀T of its neighbours
///   and of A₅/₃ gives the same): a misprint of 3 as 2;
/// * δ₅/₃ at 0 °C, 9.5 cm: printed −25 %, computed −34.4 %, where the same entry is −35 %
///   printed at −50 °C and the printed S_R and S_a of the row agree with the computed ones
///   (a misprint for −35, likely);
/// * δ₅/₃ at 0 °C, 4 cm: printed +3 %, computed −2.9 %: the printed S_R of the row is
///   6.5 % below Table 5.1's (37 against 39.4), which moves every δ of the row by about
///   6 points (δ₁ by 6.3 and δ₂ by 5.8, inside their columns' tolerances);
/// * δ_n^u at 0 °C, 4 cm: printed 0 where n_u = 1.32 through the 9.5 cm point gives 12.6 %
///   (the printed row 0, 0, 19, 7, −17 fits no single n).
#[test]
fn table_5_3_restoring_force_at_9_mpa() {
    let tol = Tolerances { s_r: 0.07, d1: 6.5, d2: 6.0, d53: 2.5, dn: 4.5, dn_a: 1.0, s_a: 0.01, n: 0.01 };
    let ex = [
        Exception { t: 273.0, q: 0.095, column: "d5/3", measured: -9.4 },
        Exception { t: 273.0, q: 0.04, column: "d5/3", measured: -5.9 },
        Exception { t: 273.0, q: 0.04, column: "dn_u", measured: 12.6 },
    ];
    let blocks = table_5_3();
    let computed = verify("5.3", 9e6, &blocks, &tol, &ex);
    for (b, c) in blocks.iter().zip(&computed) {
        assert!((c.a53 / b.a53 - 1.0).abs() < 0.008, "T = {}: A5/3 {:.1} vs {}", b.t, c.a53, b.a53);
        let printed = if b.t == 223.0 { 329.0 } else { b.a2 };
        assert!((c.a2 / printed - 1.0).abs() < 0.008, "T = {}: A2 {:.1} vs {printed} (printed {})", b.t, c.a2, b.a2);
    }
}

/// Table 5.4: (test, q_m [mm], S(q_m) [MN], printed n_a).
const TABLE_5_4: [(u32, f64, f64, f64); 12] = [
    (61, 103.0, 1.3, 1.8),
    (58, 103.0, 1.3, 1.8),
    (51, 103.0, 1.2, 1.75),
    (87, 94.0, 1.0, 1.95),
    (98, 98.0, 1.3, 2.03),
    (97, 102.0, 1.65, 2.07),
    (138, 110.0, 1.45, 1.6),
    (139, 112.0, 1.76, 1.7),
    (157, 107.0, 1.03, 1.45),
    (173, 116.0, 1.5, 1.44),
    (176, 119.0, 1.02, 1.44),
    (178, 119.0, 2.26, 1.53),
];

/// Table 5.4 by (5.8)-(5.9) with the constants of lines 1557-1577: κ = 0.1, Δ₁ = 20 mm,
/// S_R2(0) = 142 kN, r₂ = 8.57 1/m. Eleven of twelve within 0.05 of the printed index
/// (seven within 0.015). Test 176 is not: its printed q_m = 119 mm and S = 1.02 MN give
/// n = 1.05, not 1.44; n = 1.44 at that stroke needs a force of 2.0 MN, so the
/// printed force is the likely misprint (test 178 at the same stroke has 2.26 MN).
#[test]
fn table_5_4_polytropic_index_from_tests() {
    let f = IndexFromTest { kappa: 0.1, delta_1: 0.02, s20: 142e3, r2: R2 };
    let mut computed = vec![];
    for (test, q, s, printed) in TABLE_5_4 {
        let n = f.index(q * 1e-3, s * 1e6);
        println!("test {test}: n = {n:.3} (printed {printed})");
        let known = [(176, 1.052)];
        match known.iter().find(|k| k.0 == test) {
            Some(&(_, measured)) => assert!((n - measured).abs() < 0.01, "test {test}: n = {n:.3}, measured {measured}"),
            None => assert!((n - printed).abs() < 0.05, "test {test}: n = {n:.3}, printed {printed}"),
        }
        computed.push(n);
    }
    // "n₂ = 1.71 ± 0.23": the mean and spread of the printed column.
    let printed: Vec<f64> = TABLE_5_4.iter().map(|r| r.3).collect();
    let mean = printed.iter().sum::<f64>() / 12.0;
    let sd = (printed.iter().map(|n| (n - mean).powi(2)).sum::<f64>() / 11.0).sqrt();
    assert!((mean - 1.71).abs() < 0.005 && (sd - 0.23).abs() < 0.02, "mean {mean:.3} sd {sd:.3}");
}
