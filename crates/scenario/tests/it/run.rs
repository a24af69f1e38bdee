//! A tiny scene run end to end: every file it promises is written, parses, and agrees with
//! the run (row and column counts, particle counts, picture size); no temporary file is left.

use floe_scenario::scene::PlateModel;
use floe_scenario::scene::UnconvergedSpec;
use floe_scenario::{Scene, run_scene};
use std::path::Path;

/// The numbers of a `DataArray` named `name` in a VTU text.
fn data_array(vtu: &str, name: &str) -> Vec<f64> {
    let tag = format!("Name=\"{name}\"");
    let at = vtu.find(&tag).unwrap_or_else(|| panic!("no {name}"));
    let body = &vtu[at..];
    let start = body.find('>').unwrap() + 1;
    let end = body.find("</DataArray>").unwrap();
    body[start..end]
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect()
}

#[test]
fn small_scene_writes_parseable_output() {
    let mut scene = Scene::load("small_tank").unwrap();
    // Elastic, so that the snapshots carry a stress field.
    scene.plate[0].model = PlateModel::Elastic;
    scene.time.t_end = 0.1;
    scene.time.snapshot_interval = 0.05;
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("run_small_tank");
    let _ = std::fs::remove_dir_all(&out);
    let summary = run_scene(&scene, &out, &mut []).unwrap();
    assert_eq!(summary.failure, None);
    assert!((summary.time - 0.1).abs() < 1e-12);
    let n_total = summary.particles.0 + summary.particles.1 + summary.particles.2;

    // probes.csv: one row per step plus t = 0 (probe_interval 0), every value a number.
    let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for c in [
        "eta_x0.3",
        "plate0_dy",
        "paddle_x",
        "melted_mass",
        "plate0_mass",
    ] {
        assert!(header.contains(&c), "no {c}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len() as u64, summary.steps + 1);
    assert!(
        rows.iter()
            .all(|r| r.len() == header.len() && r.iter().all(|v| v.is_finite()))
    );
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]));
    // At t = 0 the water is at rest on the lattice: η = 0 at the gauges, and the
    // paddle's face at x = 0.
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    assert!(rows[0][col("eta_x0.3")].abs() < 1e-12);
    assert!(rows[0][col("paddle_x")].abs() < 1e-12);
    // The pressure probe at 0.05 m over the floor reads ρ g (d − y) to within the
    // interpolation's Δx-scale error (Shepard average of a linear field, < ρ g Δx).
    let p = rows[0][col("p_x0.3_y0.05")];
    assert!(
        (p - 1000.0 * 9.81 * 0.15).abs() < 1000.0 * 9.81 * 0.02,
        "{p}"
    );

    // summary.csv
    let summary_csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(summary_csv.contains(&format!("steps,{}", summary.steps)));

    // particles.pvd lists the snapshots at t = 0, 0.05, 0.1; each VTU holds every particle.
    let pvd = std::fs::read_to_string(out.join("particles.pvd")).unwrap();
    let files: Vec<&str> = pvd
        .split("file=\"")
        .skip(1)
        .map(|s| &s[..s.find('"').unwrap()])
        .collect();
    assert_eq!(files.len(), 3, "{pvd}");
    for f in &files {
        let vtu = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(vtu.contains(&format!("NumberOfPoints=\"{n_total}\"")));
        assert_eq!(data_array(&vtu, "position").len(), 3 * n_total);
        assert_eq!(data_array(&vtu, "temperature").len(), n_total);
        let phase = data_array(&vtu, "phase");
        assert_eq!(
            phase.iter().filter(|&&p| p == 3.0).count(),
            summary.particles.2
        );
        assert_eq!(phase.iter().filter(|&&p| p == 2.0).count(), 3 * 20);
        // The Cauchy stress: three components, zero off the elastic plate, and nonzero in it
        // once its forces have been evaluated (after the first step).
        let stress = data_array(&vtu, "stress");
        assert_eq!(stress.len(), 3 * n_total);
        let in_ice = |i: usize| phase[i / 3] == 3.0;
        assert!((0..stress.len()).all(|i| in_ice(i) || stress[i] == 0.0));
        if !f.ends_with("00000.vtu") {
            assert!(
                (0..stress.len()).any(|i| in_ice(i) && stress[i] != 0.0),
                "{f}"
            );
        }
        // Heat is on: water at 20 °C, ice at −1 °C (it warms by conduction, never above 0).
        let temp = data_array(&vtu, "temperature");
        for (t, p) in temp.iter().zip(&phase) {
            match *p as i32 {
                3 => assert!((-1.0..=0.0).contains(t), "ice at {t}"),
                0 => assert!((-1.0..=20.0).contains(t), "water at {t}"),
                _ => assert_eq!(*t, 20.0),
            }
        }
    }

    // PNG pictures decode: one frame per snapshot, 1600 pixels wide, and the curves (two
    // panels of 760 pixels side by side).
    let pngs: Vec<_> = std::fs::read_dir(out.join("png"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(pngs.len(), 4);
    for p in pngs {
        let curves = p.file_name().is_some_and(|f| f == "curves.png");
        let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(p).unwrap()));
        let reader = dec.read_info().unwrap();
        assert_eq!(reader.info().width, if curves { 1520 } else { 1600 });
    }
    // Atomic writes leave no temporary file behind.
    let tmp = walk(&out)
        .into_iter()
        .filter(|p| p.to_string_lossy().ends_with(".tmp"))
        .count();
    assert_eq!(tmp, 0);
    // The effective scene was saved and loads back to the same scene.
    assert_eq!(
        Scene::load(out.join("scene.toml").to_str().unwrap()).unwrap(),
        scene
    );
}

fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut all = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            all.extend(walk(&p));
        } else {
            all.push(p);
        }
    }
    all
}

/// Stops the run with an error after `at` steps.
struct StopAt {
    at: u64,
}

impl floe_coupling::Observer<floe_scenario::build::SceneKernel, 2> for StopAt {
    fn observe(
        &mut self,
        _sim: &floe_scenario::SceneSimulation,
        report: &floe_coupling::StepReport<2>,
    ) -> Result<(), String> {
        if report.step >= self.at {
            Err("stopped by the test".into())
        } else {
            Ok(())
        }
    }
}

/// A run that fails keeps what it recorded: probe rows up to the failure, `failure.txt`
/// naming it, and the state at the start of the failed step in `snapshots/last_good.vtu`.
#[test]
fn failed_run_keeps_its_records() {
    let mut scene = Scene::load("small_tank").unwrap();
    scene.time.snapshot_interval = 0.0;
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("run_small_tank_failure");
    let _ = std::fs::remove_dir_all(&out);
    let summary = run_scene(&scene, &out, &mut [&mut StopAt { at: 3 }]).unwrap();
    assert_eq!(summary.steps, 3);
    let failure = std::fs::read_to_string(out.join("failure.txt")).unwrap();
    assert!(
        failure.contains("stopped by the test") && failure.contains("step 3"),
        "{failure}"
    );
    assert_eq!(summary.failure.as_deref(), Some(failure.trim_end()));
    let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    // t = 0 and three steps (probe_interval 0: every step).
    assert_eq!(csv.lines().count(), 1 + 4);
    let vtu = std::fs::read_to_string(out.join("snapshots/last_good.vtu")).unwrap();
    let n = summary.particles.0 + summary.particles.2;
    assert!(
        vtu.contains(&format!("NumberOfPoints=\"{n}\"")),
        "walls are not in it"
    );
    assert_eq!(data_array(&vtu, "position").len(), 3 * n);
}

/// `[coupling] on_unconverged`: the small tank's light plate with two iterations to a
/// tolerance of 1e-12 ends every step at the cap; `"accept"` (the default) takes them and
/// the summary counts them, `"fail"` stops the run at the first step with the coupling's
/// error in `failure.txt`.
#[test]
fn unconverged_coupling_steps_are_counted_or_stop_the_run() {
    let mut scene = Scene::load("small_tank").unwrap();
    scene.coupling.iterations = 2;
    scene.coupling.tolerance = 1e-12;
    scene.time.t_end = 0.03;
    scene.time.snapshot_interval = 0.0;
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("run_small_tank_unconverged");
    let _ = std::fs::remove_dir_all(&out);
    let summary = run_scene(&scene, &out, &mut []).unwrap();
    assert_eq!(summary.failure, None);
    assert!(summary.steps > 0);
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(
        csv.contains(&format!("unconverged_coupling_steps,{}", summary.steps)),
        "{csv}"
    );
    scene.coupling.on_unconverged = UnconvergedSpec::Fail;
    let _ = std::fs::remove_dir_all(&out);
    let summary = run_scene(&scene, &out, &mut []).unwrap();
    assert_eq!(summary.steps, 0);
    let failure = std::fs::read_to_string(out.join("failure.txt")).unwrap();
    assert!(
        failure.contains("did not converge in 2 iterations") && failure.contains("step 0"),
        "{failure}"
    );
}
