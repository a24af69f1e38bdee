//! The `floe` program: every bundled scene runs through `floe run --t-end` (two steps) and
//! leaves its files; `floe check` accepts the bundled scenes and rejects a bad one naming the
//! key; `floe list` names every bundled scene.

use floe::scenario::scene::BUNDLED;
use std::path::Path;
use std::process::Command;

fn floe(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_floe"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn every_bundled_scene_runs_briefly() {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("floe_cli");
    for (name, _) in BUNDLED {
        let out = root.join(name);
        let _ = std::fs::remove_dir_all(&out);
        // 0.02 s: two steps of at most max_dt = 0.01 s.
        let o = floe(&[
            "run",
            name,
            "--out",
            out.to_str().unwrap(),
            "--t-end",
            "0.02",
        ]);
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success(),
            "{name}: {stdout}\n{}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            stdout.contains("simulated_s = 0.020000"),
            "{name}: {stdout}"
        );
        for f in [
            "probes.csv",
            "summary.csv",
            "particles.pvd",
            "scene.toml",
            "png/frame_00000.png",
        ] {
            assert!(out.join(f).is_file(), "{name}: no {f}");
        }
        // The first snapshot and the last (t = 0.02 s).
        let pvd = std::fs::read_to_string(out.join("particles.pvd")).unwrap();
        assert_eq!(pvd.matches("<DataSet").count(), 2, "{name}");
    }
}

#[test]
fn check_accepts_bundled_and_rejects_bad_scenes() {
    let o = floe(&["check", "seed_wave_ice"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("seed_wave_ice: ok"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let bad = dir.join("bad_scene.toml");
    std::fs::write(
        &bad,
        BUNDLED[0].1.replace("thickness = 0.5", "thickness = 0.1"),
    )
    .unwrap();
    let o = floe(&["check", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    // Δx = 0.04 m is more than a quarter of 0.1 m.
    assert!(
        err.contains("resolution.dx") && err.contains("plate[0].thickness"),
        "{err}"
    );
    let o = floe(&["list"]);
    let list = String::from_utf8_lossy(&o.stdout);
    assert!(BUNDLED.iter().all(|(n, _)| list.contains(n)));
}

/// SIGINT stops a run after the step in progress: exit code 130, everything recorded kept
/// (probes, summary, the last good state), `failure.txt` says why.
#[test]
fn sigint_stops_and_keeps_the_run() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("floe_cli_sigint");
    let _ = std::fs::remove_dir_all(&out);
    let mut child = Command::new(env!("CARGO_BIN_EXE_floe"))
        .args([
            "run",
            "small_tank",
            "--out",
            out.to_str().unwrap(),
            "--t-end",
            "1000",
        ])
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Wait (at most 60 s) for the run to be under way: its first snapshot is written.
    let first = out.join("png/frame_00000.png");
    for _ in 0..600 {
        if first.is_file() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    assert!(first.is_file(), "the run did not start");
    std::thread::sleep(std::time::Duration::from_millis(300));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let failure = std::fs::read_to_string(out.join("failure.txt")).unwrap();
    assert!(failure.contains("SIGINT"), "{failure}");
    assert!(out.join("snapshots/last_good.vtu").is_file());
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(summary.contains("failure,"), "{summary}");
    assert!(
        std::fs::read_to_string(out.join("probes.csv"))
            .unwrap()
            .lines()
            .count()
            > 2
    );
}
