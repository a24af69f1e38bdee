//! The two-phase Stefan problem (Neumann's solution): the analytic λ against the reference
//! CSV, and the SPH melting front `s(t) = 2λ√(α_l t)` within 5% at 40 particles across the
//! melt zone, for the paper's temperatures (water 20 °C, ice −1 °C) and a second pair of
//! Stefan numbers from the CSV.

use approx::assert_relative_eq;
use floe_heat::analytic::neumann_lambda;
use floe_heat::cases::{StefanCase, stefan};
use floe_heat::{ImplicitParams, Integrator, MeltingSolid};

/// Rows of `tests/reference/stefan_neumann_ice_water.csv` (case, ρ, α_l, α_s, T_w, T_s0,
/// St_l, St_s, λ).
fn reference_rows() -> Vec<(String, Vec<f64>)> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/reference/stefan_neumann_ice_water.csv"
    );
    let text = std::fs::read_to_string(path).expect("reference CSV");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("case"))
        .map(|l| {
            let mut f = l.split(',');
            let case = f.next().unwrap().to_string();
            let values = f.map(|v| v.parse().unwrap_or(f64::NAN)).collect();
            (case, values)
        })
        .collect()
}

#[test]
fn neumann_lambda_matches_every_reference_row() {
    let rows = reference_rows();
    assert!(rows.len() >= 20);
    for (case, v) in rows {
        let (alpha_l, alpha_s, st_l, st_s, lambda) = (v[1], v[2], v[5], v[6], v[7]);
        let nu = if alpha_s.is_finite() {
            (alpha_l / alpha_s).sqrt()
        } else {
            1.0
        };
        let ours = neumann_lambda(st_l, if case.starts_with("one") { 0.0 } else { st_s }, nu);
        // The CSV gives λ to 5–8 significant digits.
        assert_relative_eq!(ours, lambda, max_relative = 2e-5);
    }
}

/// The paper's case with the PHYSICS.md properties: λ ≈ 0.335; explicit, 40 particles.
#[test]
fn paper_stefan_front_within_5_percent() {
    let r = stefan(&StefanCase::paper()).unwrap();
    println!(
        "paper: λ = {:.5}, fronts (t, s, s_a) {:?}, error {:.3e}, profile {:.3e}, {} steps, {:.2} s",
        r.neumann.lambda, r.fronts, r.front_error, r.profile_l2, r.cost.steps, r.cost.wall_seconds
    );
    assert!(
        (r.neumann.lambda - 0.335).abs() < 1e-3,
        "λ = {}",
        r.neumann.lambda
    );
    assert!(r.front_error <= 0.05, "front error {}", r.front_error);
    // Half-way in time (28 particles across) too.
    let (_, s, sa) = r.fronts[1];
    assert!((s - sa).abs() / sa <= 0.05, "half-way front {s} vs {sa}");
}

/// A second pair of Stefan numbers: the CSV's two-phase row ρ = 916.7, T_w = 10 °C,
/// T_s0 = −10 °C with the CSV's properties (St_l = 0.126, St_s = 0.061, λ = 0.200317);
/// implicit backward Euler, 40 particles.
#[test]
fn second_stefan_number_front_within_5_percent_implicit() {
    let row = reference_rows()
        .into_iter()
        .find(|(c, v)| c == "two-phase" && v[0] == 916.7 && v[3] == 10.0 && v[4] == -10.0)
        .expect("reference row");
    let csv =
        MeltingSolid::new("ice (CSV)", (2050.0, 2.22), (4217.0, 0.561), 0.0, 333550.0).unwrap();
    let case = StefanCase {
        t_wall: 10.0,
        t_ice: -10.0,
        material: csv,
        density: 916.7,
        integrator: Integrator::Implicit(ImplicitParams::default()),
        steps: 400,
        ..StefanCase::paper()
    };
    let r = stefan(&case).unwrap();
    println!(
        "CSV row: λ = {:.6} (CSV {}), fronts {:?}, error {:.3e}, profile {:.3e}, {} steps, {:.2} s",
        r.neumann.lambda,
        row.1[7],
        r.fronts,
        r.front_error,
        r.profile_l2,
        r.cost.steps,
        r.cost.wall_seconds
    );
    assert_relative_eq!(r.neumann.lambda, row.1[7], max_relative = 2e-5);
    assert_relative_eq!(r.neumann.alpha_l, row.1[1], max_relative = 1e-5);
    assert!(r.front_error <= 0.05, "front error {}", r.front_error);
}
