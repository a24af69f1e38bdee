//! The `floe` program: every bundled scene runs through `floe run --t-end` (two steps) and
//! leaves its files; `floe check` accepts the bundled scenes and rejects a bad one naming the
//! key; `floe list` names every bundled scene; `floe resume` continues a run stopped at a
//! step limit or by SIGINT; the README's main command, shortened, writes files that parse.

use floe::scenario::scene::BUNDLED;
use std::path::Path;
use std::process::Command;

fn floe(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_floe"))
        .args(args)
        .output()
        .unwrap()
}

/// `floe args…`, which must succeed; its standard output.
fn floe_ok(args: &[&str]) -> String {
    let o = floe(args);
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{args:?}: {stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    stdout
}

/// Starts `floe args…` in the background and waits (at most 60 s) until it has written
/// `file`: the run is under way.
fn spawn_until(args: &[&str], file: &Path) -> std::process::Child {
    let child = Command::new(env!("CARGO_BIN_EXE_floe"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    for _ in 0..600 {
        if file.is_file() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    assert!(file.is_file(), "{args:?} wrote no {}", file.display());
    child
}

/// The bundled `small_tank` scene with each `(from, to)` of `edits` applied, written to
/// `file`.
fn small_tank_with(file: &Path, edits: &[(&str, &str)]) {
    let text = BUNDLED.iter().find(|(n, _)| *n == "small_tank").unwrap().1;
    let text = edits.iter().fold(text.to_owned(), |t, (a, b)| {
        assert!(t.contains(a), "small_tank has no `{a}`");
        t.replace(a, b)
    });
    std::fs::write(file, text).unwrap();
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
    // The run is under way once its first snapshot is written.
    let out_arg = out.to_str().unwrap();
    let args = ["run", "small_tank", "--out", out_arg, "--t-end", "1000"];
    let mut child = spawn_until(&args, &out.join("png/frame_00000.png"));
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
    let probes = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    assert!(probes.lines().count() > 2);
    // The interrupted run saved its checkpoint: `floe resume` continues it for 3 steps.
    assert!(out.join("checkpoint.bin").is_file());
    floe_ok(&["resume", out_arg, "--steps", "3"]);
    assert!(
        !out.join("failure.txt").exists(),
        "the resumed run did not fail"
    );
    let steps = |text: &str| -> Vec<u64> {
        text.lines()
            .skip(1)
            .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
            .collect()
    };
    let (before, after) = (
        steps(&probes),
        steps(&std::fs::read_to_string(out.join("probes.csv")).unwrap()),
    );
    // probe_interval 0: a row per step. The resumed rows follow on without a repeat: the
    // interrupted run's closing row (written after its checkpoint) is not duplicated.
    let last = *before.last().unwrap();
    assert_eq!(after.len(), before.len() + 3, "{before:?} → {after:?}");
    assert_eq!(
        &after[after.len() - 4..],
        &[last, last + 1, last + 2, last + 3]
    );
}

/// `floe run --steps 12` against `floe run --steps 5` then `floe resume --steps 7`: the
/// resumed run's probes, ParaView series and checkpoint are the uninterrupted run's, byte
/// for byte (the checkpoint holds every particle field's bits; the probe rows are written
/// from them). The scene samples probes every 0.025 s, so the first part's closing row
/// falls between probe times and must be dropped on resume.
#[test]
fn resume_continues_bit_for_bit() {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let scene = root.join("cli_resume_scene.toml");
    small_tank_with(
        &scene,
        &[
            ("probe_interval = 0.0", "probe_interval = 0.025"),
            ("snapshot_interval = 0.5", "snapshot_interval = 0.04"),
        ],
    );
    let (whole, split) = (root.join("cli_resume_whole"), root.join("cli_resume_split"));
    let scene = scene.to_str().unwrap();
    let run = floe_ok;
    for d in [&whole, &split] {
        let _ = std::fs::remove_dir_all(d);
    }
    run(&[
        "run",
        scene,
        "--out",
        whole.to_str().unwrap(),
        "--steps",
        "12",
    ]);
    let first = run(&[
        "run",
        scene,
        "--out",
        split.to_str().unwrap(),
        "--steps",
        "5",
    ]);
    assert!(first.contains("floe resume"), "{first}");
    let second = run(&["resume", split.to_str().unwrap(), "--steps", "7"]);
    assert!(second.contains("steps = 12"), "{second}");
    for f in ["probes.csv", "particles.pvd", "checkpoint.bin"] {
        let (a, b) = (
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(split.join(f)).unwrap(),
        );
        assert!(a == b, "{f} differs");
    }
    // A checkpoint of another scene is refused, naming the checkpoint.
    let other = std::fs::read_to_string(split.join("scene.toml"))
        .unwrap()
        .replace("dx = 0.02", "dx = 0.025");
    std::fs::write(split.join("scene.toml"), other).unwrap();
    let o = floe(&["resume", split.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("checkpoint") && err.contains("not by scene"),
        "{err}"
    );
}

/// A run killed outright (SIGKILL, no handler runs) resumes from its last periodic
/// checkpoint: the checkpoint on disk is whole (written atomically), and the resumed run's
/// probes, ParaView series and final checkpoint equal those of a run that was never killed,
/// byte for byte, over the same number of steps.
#[test]
fn a_killed_run_resumes_from_its_periodic_checkpoint() {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let scene = root.join("cli_kill_scene.toml");
    small_tank_with(
        &scene,
        &[("t_end = 1.0", "t_end = 1000.0\ncheckpoint_interval = 0.05")],
    );
    let scene = scene.to_str().unwrap();
    let (killed, whole) = (root.join("cli_kill_killed"), root.join("cli_kill_whole"));
    for d in [&killed, &whole] {
        let _ = std::fs::remove_dir_all(d);
    }
    let ckpt = killed.join("checkpoint.bin");
    let mut child = spawn_until(&["run", scene, "--out", killed.to_str().unwrap()], &ckpt);
    std::thread::sleep(std::time::Duration::from_millis(200));
    child.kill().unwrap();
    child.wait().unwrap();
    let saved = floe::scenario::Checkpoint::read(&ckpt).unwrap();
    let k = saved.simulation.steps;
    assert!(k > 0);
    let total = (k + 10).to_string();
    floe_ok(&["resume", killed.to_str().unwrap(), "--steps", "10"]);
    floe_ok(&[
        "run",
        scene,
        "--out",
        whole.to_str().unwrap(),
        "--steps",
        &total,
    ]);
    for f in ["probes.csv", "particles.pvd", "checkpoint.bin"] {
        let (a, b) = (
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(killed.join(f)).unwrap(),
        );
        assert!(a == b, "{f} differs (killed after step {k})");
    }
}

/// The README's main command, shortened to 0.1 s of simulated time: it succeeds, and what it
/// writes parses — every probe row has one finite number per column with time increasing,
/// every VTU snapshot of the series holds `NumberOfPoints` = all particles of the summary with
/// every data array complete and finite, and every PNG decodes, the gauge and melt curves
/// (`png/curves.png`) among them and drawn.
#[test]
fn readme_main_command_writes_files_that_parse() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let line = readme
        .lines()
        .find(|l| l.starts_with("cargo run --release --bin floe -- run seed_wave_ice"))
        .expect("README has the main command");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("floe_cli_readme");
    let _ = std::fs::remove_dir_all(&out);
    let mut args: Vec<String> = line
        .split_once(" -- ")
        .unwrap()
        .1
        .split_whitespace()
        .map(String::from)
        .collect();
    for (flag, value) in [("--t-end", "0.1"), ("--out", out.to_str().unwrap())] {
        let k = args.iter().position(|a| a == flag).expect(flag);
        args[k + 1] = value.to_string();
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    floe_ok(&args);

    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let value = |q: &str| -> String {
        summary
            .lines()
            .find_map(|l| l.strip_prefix(&format!("{q},")))
            .unwrap_or_else(|| panic!("summary has no {q}"))
            .to_string()
    };
    assert_eq!(value("failure"), "");
    let particles: usize = ["fluid_particles", "wall_particles", "structure_particles"]
        .iter()
        .map(|q| value(q).parse::<usize>().unwrap())
        .sum();

    let probes = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let mut lines = probes.lines();
    let columns = lines.next().unwrap().split(',').count();
    let mut last_t = f64::NEG_INFINITY;
    let mut rows = 0;
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v.len(), columns, "{l}");
        assert!(v.iter().all(|x| x.is_finite()), "{l}");
        assert!(v[0] > last_t, "time goes back at {l}");
        last_t = v[0];
        rows += 1;
    }
    assert!(
        rows >= 2 && (last_t - 0.1).abs() < 1e-9,
        "{rows} rows to t = {last_t}"
    );

    let pvd = std::fs::read_to_string(out.join("particles.pvd")).unwrap();
    let files: Vec<&str> = pvd
        .split("file=\"")
        .skip(1)
        .map(|s| s.split('"').next().unwrap())
        .collect();
    assert!(files.len() >= 2, "{pvd}");
    for f in files {
        let vtu = std::fs::read_to_string(out.join(f)).unwrap();
        let points: usize = vtu
            .split("NumberOfPoints=\"")
            .nth(1)
            .and_then(|s| s.split('"').next())
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(points, particles, "{f}");
        let arrays = vtu.split("<DataArray").skip(1).collect::<Vec<_>>();
        assert!(arrays.len() >= 4, "{f}");
        for a in arrays {
            let (head, rest) = a.split_once('>').unwrap();
            let components: usize = head
                .split("NumberOfComponents=\"")
                .nth(1)
                .map_or(1, |s| s.split('"').next().unwrap().parse().unwrap());
            let body = rest.split("</DataArray>").next().unwrap();
            let values: Vec<f64> = body
                .split_whitespace()
                .map(|x| x.parse().unwrap())
                .collect();
            assert_eq!(values.len(), points * components, "{f}: {head}");
            assert!(values.iter().all(|x| x.is_finite()), "{f}: {head}");
        }
    }

    let mut pngs = 0;
    for entry in std::fs::read_dir(out.join("png")).unwrap() {
        let path = entry.unwrap().path();
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let frame = reader.next_frame(&mut buf).unwrap();
        assert!(frame.width > 0 && frame.height > 0, "{}", path.display());
        pngs += 1;
    }
    assert!(pngs >= 2, "{pngs} pictures");
    // The curves drawn from probes.csv: something besides the white background (axes,
    // lines, text).
    let curves = out.join("png/curves.png");
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&curves).unwrap(),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    reader.next_frame(&mut buf).unwrap();
    let drawn = buf.iter().filter(|&&b| b < 200).count();
    assert!(
        drawn > buf.len() / 200,
        "curves.png: {drawn} dark bytes of {}",
        buf.len()
    );
}
