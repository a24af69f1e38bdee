//! Scenes: the bundled files load and build, the paper's file is the Rust scene, TOML round
//! trips, every rule of `floe check` rejects with the key named, and the loader never panics.

use floe_scenario::scene::{BUNDLED, UnconvergedSpec};
use floe_scenario::{Error, Scene};
use proptest::prelude::*;

fn seed() -> &'static str {
    BUNDLED[0].1
}

/// The message of loading `text`, which must fail.
fn rejection(text: &str) -> String {
    match Scene::from_toml(text, "test") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bundled_scenes_load_and_the_paper_file_is_the_rust_scene() {
    for (name, text) in BUNDLED {
        let s = Scene::from_toml(text, name).unwrap();
        assert_eq!(s.name, name);
        let back = Scene::from_toml(&s.to_toml().unwrap(), name).unwrap();
        assert_eq!(back, s, "{name} does not round-trip");
    }
    let file = Scene::from_toml(seed(), "seed").unwrap();
    assert_eq!(file, Scene::seed_wave_ice(0.04));
    assert_eq!(Scene::load("seed_still_water").unwrap().piston, None);
}

#[test]
fn unknown_keys_are_rejected_with_their_name() {
    let msg = rejection(&seed().replace("[tank]\n", "[tank]\nlenght = 3.0\n"));
    assert!(msg.contains("lenght") && msg.contains("tank"), "{msg}");
    let msg = rejection(&format!("colour = \"blue\"\n{}", seed()));
    assert!(msg.contains("colour"), "{msg}");
}

#[test]
fn an_unknown_interface_update_names_the_key() {
    let msg = rejection(&seed().replace("relaxation = 0.5", "update = \"newton\""));
    assert!(msg.contains("update") && msg.contains("newton"), "{msg}");
}

/// `[coupling]` iterations reach the simulation: the small tank with up to 30 quasi-Newton
/// iterations on the step-mean velocity takes more than one iteration a step (its light
/// plate's velocity changes each step) and converges within the cap.
#[test]
fn coupling_iterations_from_the_scene_reach_the_simulation() {
    let (_, file) = BUNDLED.iter().find(|(n, _)| *n == "small_tank").unwrap();
    let text = file.replace(
        "relaxation = 0.5",
        "relaxation = 1.0\niterations = 30\nupdate = \"quasi-newton\"\nvelocity = \"mean\"",
    );
    let scene = Scene::from_toml(&text, "small_tank").unwrap();
    assert_eq!(scene.coupling.iterations, 30);
    let mut sim = scene.build().unwrap().simulation;
    for _ in 0..5 {
        let report = sim.step().unwrap();
        assert!(
            report.coupling_iterations > 1 && report.coupling_iterations < 30,
            "{} iterations",
            report.coupling_iterations
        );
        assert!(report.coupling_residual <= scene.coupling.tolerance);
    }
}

/// `[coupling] on_unconverged` parses, round-trips, is left out of the written TOML at its
/// default (so the scene hashes of checkpoints written before the key still match), and an
/// unknown policy names the key.
#[test]
fn the_unconverged_policy_parses_and_stays_out_of_default_scenes() {
    let text = seed().replace(
        "relaxation = 0.5",
        "relaxation = 0.5\non_unconverged = \"fail\"",
    );
    let scene = Scene::from_toml(&text, "seed").unwrap();
    assert_eq!(scene.coupling.on_unconverged, UnconvergedSpec::Fail);
    assert_eq!(
        scene.coupling.iterations().on_unconverged,
        floe_coupling::Unconverged::Fail
    );
    let written = scene.to_toml().unwrap();
    assert!(written.contains("on_unconverged = \"fail\""), "{written}");
    assert_eq!(Scene::from_toml(&written, "seed").unwrap(), scene);
    for (name, file) in BUNDLED {
        let written = Scene::from_toml(file, name).unwrap().to_toml().unwrap();
        assert!(!written.contains("on_unconverged"), "{name}: {written}");
    }
    let msg = rejection(&seed().replace("relaxation = 0.5", "on_unconverged = \"halve\""));
    assert!(
        msg.contains("on_unconverged") && msg.contains("halve"),
        "{msg}"
    );
}

#[test]
fn non_numeric_and_missing_values_name_the_key() {
    let msg = rejection(&seed().replace("depth = 1.2 ", "depth = \"deep\" "));
    assert!(msg.contains("water.depth"), "{msg}");
    let msg = rejection(&seed().replace("thickness = 0.5", "thickness = [0.5]"));
    assert!(
        msg.contains("plate[0].thickness") || msg.contains("plate.0.thickness"),
        "{msg}"
    );
    let msg = rejection(&seed().replace("t_end = 300.0 ", ""));
    assert!(msg.contains("t_end"), "{msg}");
}

#[test]
fn out_of_range_values_name_key_value_and_rule() {
    let cases: [(&str, &str, &str); 14] = [
        ("length = 16.0", "length = -16.0", "tank.length"),
        ("length = 16.0", "length = 0.0", "tank.length"),
        ("dx = 0.04 ", "dx = 0.0 ", "resolution.dx"),
        // Δx larger than the plate's thickness / 4.
        ("dx = 0.04 ", "dx = 0.2 ", "resolution.dx"),
        // A plate outside the tank.
        ("centre = 10.0", "centre = 17.0", "plate[0].centre"),
        // A plate so thick that its draft reaches below the floor.
        ("thickness = 0.5", "thickness = 1.5", "plate[0].thickness"),
        ("density = 917.0", "density = 1100.0", "plate[0].density"),
        ("angle_deg = 18.0", "angle_deg = 95.0", "beach.angle_deg"),
        (
            "density_blend = 0.05",
            "density_blend = 1.5",
            "water.density_blend",
        ),
        (
            "relaxation = 0.5",
            "relaxation = 1.5",
            "coupling.relaxation",
        ),
        (
            "relaxation = 0.5",
            "relaxation = 0.5\niterations = 0",
            "coupling.iterations",
        ),
        (
            "relaxation = 0.5",
            "relaxation = 0.5\ntolerance = -1e-3",
            "coupling.tolerance",
        ),
        (
            "mooring_period = 10.0",
            "mooring_period = -10.0",
            "plate[0].mooring_period",
        ),
        (
            "mooring_period = 10.0",
            "mooring_period = 10.0\nmooring_damping_ratio = -1.0",
            "plate[0].mooring_damping_ratio",
        ),
    ];
    for (from, to, key) in cases {
        let text = seed().replacen(from, to, 1);
        assert_ne!(text, seed(), "{from} not found");
        let err = Scene::from_toml(&text, "t").unwrap_err();
        match &err {
            Error::Invalid {
                key: k,
                value,
                rule,
            } => {
                assert_eq!(k, key, "{err}");
                assert!(!value.is_empty() && !rule.is_empty());
            }
            other => panic!("{to}: expected Invalid, got {other}"),
        }
        assert!(err.to_string().contains(key));
    }
    // In Rust, the same rules.
    let mut s = Scene::seed_wave_ice(0.04);
    s.probes.gauges.push(20.0);
    assert!(
        s.validate()
            .unwrap_err()
            .to_string()
            .contains("probes.gauges[7]")
    );
}

/// The small scene builds into the expected particle counts: tank walls without a left
/// wall, a paddle, water minus what the plate displaced, the plate.
#[test]
fn small_tank_builds_with_expected_counts() {
    let scene = Scene::load("small_tank").unwrap();
    let built = scene.build().unwrap();
    let sim = &built.simulation;
    let (dx, n) = (0.02, 3);
    // Tank (no left wall), then the paddle (3 layers × 0.4 m).
    assert_eq!(built.layout.walls, ["tank", "paddle"]);
    assert_eq!(built.layout.paddle, Some(1));
    assert_eq!(sim.walls()[0].particles.len(), n * (50 + 2 * n) + n * 25);
    assert_eq!(sim.walls()[1].particles.len(), n * 20);
    assert_eq!(sim.n_structures(), 1);
    assert_eq!(sim.structure(0).unwrap().len(), 10 * 5);
    assert_eq!(built.layout.bodies[0].initial.len(), 10 * 5);
    assert!(sim.heat().is_some());
    assert_eq!(
        sim.fluid().particles.len(),
        50 * 10 - built.layout.removed_fluid
    );
    // The plate displaces ρ_s/ρ_w H L = 0.05 × 0.2 m² of water: 25 particles, within a row.
    let removed = built.layout.removed_fluid as f64 * dx * dx;
    assert!(
        (removed - 0.5 * 0.1 * 0.2).abs() <= 0.2 * dx + 1e-12,
        "{removed}"
    );
    // Hydrostatic initial pressure at the bottom row.
    let f = sim.fluid();
    let i = (0..f.particles.len())
        .find(|&i| f.particles.position[i][1] < dx)
        .unwrap();
    let want = 1000.0 * 9.81 * (0.2 - f.particles.position[i][1]);
    assert!((f.pressure[i] - want).abs() < 1e-9 * want);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    /// Arbitrary text never panics the loader.
    #[test]
    fn loader_never_panics_on_arbitrary_text(text in ".{0,400}") {
        let _ = Scene::from_toml(&text, "fuzz");
    }

    /// Nor does a valid scene with a random stretch of it replaced by arbitrary text.
    #[test]
    fn loader_never_panics_on_mutated_scenes(at in 0usize..1500, len in 0usize..20, with in ".{0,12}") {
        let s = seed();
        let at = at.min(s.len());
        let (a, b) = s.split_at(s.floor_char_boundary(at));
        let cut = b.floor_char_boundary(len.min(b.len()));
        let text = format!("{a}{with}{}", &b[cut..]);
        let _ = Scene::from_toml(&text, "fuzz");
    }
}

/// The water of every bundled wave scene is `floe_isph::cases::wave_params`, the water the
/// fluid's standing-wave dispersion test (`floe-isph`, `tests/it/waves.rs`) validates.
#[test]
fn bundled_wave_scenes_use_the_validated_wave_water() {
    for name in ["piston_flume", "seed_wave_ice"] {
        let scene = Scene::load(name).unwrap();
        let reference = floe_isph::cases::wave_params(scene.water.depth);
        let built = scene.build().unwrap();
        let params = built.simulation.isph().params();
        assert_eq!(params.source, reference.source, "{name}");
        assert_eq!(
            params.artificial_viscosity, reference.artificial_viscosity,
            "{name}"
        );
        assert_eq!(params.viscosity, reference.viscosity, "{name}");
        assert_eq!(params.shifting, reference.shifting, "{name}");
    }
}
