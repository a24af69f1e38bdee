//! Checkpoints: a run stopped, saved to bytes, rebuilt from its scene and restored continues
//! bit for bit as the run that never stopped; a resumed `run_scene_with` appends to the
//! probes without duplicating rows; the decoder refuses truncated, corrupt and foreign
//! files with `Error::Checkpoint` and never panics.

use floe_coupling::SimulationState;
use floe_scenario::checkpoint::{self, Checkpoint, fnv1a};
use floe_scenario::probes::RecorderState;
use floe_scenario::{Error, RunOptions, Scene, SceneSimulation, run_scene_with};
use proptest::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// `small_tank` (water, a ramped piston wall, heat) with its rigid plate made elastic and a
/// second, rigid plate: every kind of state a scene has.
fn scene() -> Scene {
    small_tank_with(
        "model = \"elastic\"\nyoungs_modulus = 1e7",
        "\n[[plate]]\nmodel = \"rigid\"\ncentre = 0.3\nlength = 0.12\nthickness = 0.08\ndensity = 600.0\n",
    )
}

/// The bundled `small_tank` scene with its plate's `model = "rigid"` line replaced by
/// `plate` and `more` appended.
fn small_tank_with(plate: &str, more: &str) -> Scene {
    let text = floe_scenario::scene::BUNDLED
        .iter()
        .find(|(n, _)| *n == "small_tank")
        .unwrap()
        .1
        .replace("model = \"rigid\"", plate)
        + more;
    Scene::from_toml(&text, "checkpoint test").unwrap()
}

fn build() -> SceneSimulation {
    scene().build().unwrap().simulation
}

fn steps(sim: &mut SceneSimulation, n: usize) {
    for _ in 0..n {
        sim.step().unwrap();
    }
}

/// The bits of every particle field of a state: fluid (position, velocity, mass, density,
/// pressure, free surface), walls (position, velocity, pressure), structures (positions,
/// velocities, volumes, masses, pressures, forces, enthalpies), fluid enthalpies.
fn particle_bits(sim: &SceneSimulation) -> Vec<u64> {
    let mut b = Vec::new();
    let vecs = |b: &mut Vec<u64>, v: &[floe_kernel::Vector<2>]| {
        b.extend(v.iter().flat_map(|x| x.iter().map(|c| c.to_bits())));
    };
    let scalars = |b: &mut Vec<u64>, v: &[f64]| b.extend(v.iter().map(|x| x.to_bits()));
    let f = sim.fluid();
    vecs(&mut b, &f.particles.position);
    vecs(&mut b, &f.particles.velocity);
    scalars(&mut b, &f.particles.mass);
    scalars(&mut b, &f.particles.density);
    scalars(&mut b, &f.pressure);
    b.extend(f.free_surface.iter().map(|&s| u64::from(s)));
    scalars(&mut b, sim.fluid_enthalpy().unwrap());
    for w in sim.walls() {
        vecs(&mut b, &w.particles.position);
        vecs(&mut b, &w.particles.velocity);
        scalars(&mut b, &w.pressure);
    }
    for i in 0..sim.n_structures() {
        let s = sim.structure(i).unwrap();
        vecs(&mut b, s.positions());
        vecs(&mut b, s.velocities());
        scalars(&mut b, s.volumes());
        scalars(&mut b, s.masses());
        scalars(&mut b, sim.structure_pressure(i).unwrap());
        vecs(&mut b, sim.structure_forces(i).unwrap());
        scalars(&mut b, sim.structure_enthalpy(i).unwrap());
    }
    b
}

fn recorder() -> RecorderState {
    RecorderState {
        rows: 0,
        next_probe: 0.0,
        next_snapshot: 0.0,
        pvd: Vec::new(),
        energy0: None,
        melted: 0.0,
    }
}

fn checkpoint_of(state: SimulationState<2>) -> Checkpoint {
    let scene = scene();
    Checkpoint {
        scene_hash: checkpoint::scene_hash(&scene).unwrap(),
        scene: scene.name,
        simulation: state,
        recorder: recorder(),
        next_checkpoint: f64::INFINITY,
    }
}

/// The acceptance test: 200 steps straight, and 100 steps, a checkpoint through its bytes,
/// a simulation built again from the scene, the state restored, 100 more steps: every
/// particle field is the same bit for bit, and so is the whole state (its encoding writes
/// each `f64`'s bits). The scene has water, a moving piston, an elastic and a rigid plate
/// and heat; the piston's ramp and the plates' motion make each step differ.
#[test]
fn resumed_run_is_bit_identical() {
    let mut straight = build();
    steps(&mut straight, 100);
    let bytes = checkpoint_of(straight.state()).to_bytes();
    steps(&mut straight, 100);

    let path = Path::new("memory");
    let saved = Checkpoint::from_bytes(&bytes, path).unwrap();
    saved.check_scene(&scene(), path).unwrap();
    let mut resumed = build();
    resumed.restore(&saved.simulation).unwrap();
    assert_eq!(resumed.steps(), 100);
    steps(&mut resumed, 100);

    assert_eq!(straight.steps(), 200);
    assert_eq!(resumed.time().to_bits(), straight.time().to_bits());
    let (a, b) = (particle_bits(&straight), particle_bits(&resumed));
    assert_eq!(a.len(), b.len());
    let differ = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    assert_eq!(differ, 0, "{differ} of {} particle values differ", a.len());
    assert_eq!(
        checkpoint_of(resumed.state()).to_bytes(),
        checkpoint_of(straight.state()).to_bytes()
    );
    // The run moved: the piston and the plates are not where they started.
    let start = build();
    assert_ne!(particle_bits(&start), a);
}

/// A checkpoint survives its bytes unchanged, and a simulation that has run, or one of
/// another scene, refuses it with a typed error.
#[test]
fn round_trip_and_refusals() {
    let mut sim = build();
    steps(&mut sim, 2);
    let ck = checkpoint_of(sim.state());
    let back = Checkpoint::from_bytes(&ck.to_bytes(), Path::new("x")).unwrap();
    assert_eq!(back.to_bytes(), ck.to_bytes());
    assert_eq!(back.simulation, ck.simulation);
    // Into a simulation that has stepped: refused.
    assert!(matches!(
        sim.restore(&ck.simulation),
        Err(floe_coupling::Error::StateMismatch { .. })
    ));
    // Another resolution: another scene hash, and other particle counts.
    let mut other = scene();
    other.resolution.dx = 0.016;
    let e = ck.check_scene(&other, Path::new("x")).unwrap_err();
    assert!(matches!(e, Error::Checkpoint { .. }), "{e}");
    let mut coarse = other.build().unwrap().simulation;
    assert!(coarse.restore(&ck.simulation).is_err());
    // A later end time and other checkpoint times are the same scene.
    let mut later = scene();
    later.time.t_end = 7.0;
    later.time.checkpoint_interval = 0.1;
    ck.check_scene(&later, Path::new("x")).unwrap();
}

/// `run_scene_with` to a step limit, then resumed to the same total: `probes.csv`,
/// `particles.pvd` and the final checkpoint are those of the run that never stopped, byte
/// for byte (the probe row the first part's end added between probe times is dropped, not
/// duplicated), and the periodic checkpoints were written.
#[test]
fn resumed_run_scene_continues_the_files() {
    let mut scene = scene();
    scene.time.probe_interval = 0.025;
    scene.time.snapshot_interval = 0.05;
    scene.time.checkpoint_interval = 0.04;
    let root = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let (whole, split) = (root.join("ckpt_whole"), root.join("ckpt_split"));
    for d in [&whole, &split] {
        let _ = std::fs::remove_dir_all(d);
    }
    let limit = |n| RunOptions {
        resume: false,
        max_steps: Some(n),
    };
    let a = run_scene_with(&scene, &whole, limit(16), &mut []).unwrap();
    assert!(a.stopped && a.failure.is_none());
    assert_eq!(a.steps, 16);
    let b = run_scene_with(&scene, &split, limit(7), &mut []).unwrap();
    assert_eq!(b.steps, 7);
    let rows = |d: &Path| std::fs::read_to_string(d.join("probes.csv")).unwrap();
    let first = rows(&split);
    let c = run_scene_with(
        &scene,
        &split,
        RunOptions {
            resume: true,
            max_steps: Some(9),
        },
        &mut [],
    )
    .unwrap();
    assert_eq!(c.steps, 16);
    let (rw, rs) = (rows(&whole), rows(&split));
    assert_eq!(rs, rw);
    // The first part's rows are kept except its closing one, not on the probe times.
    let kept = first.lines().count() - 1;
    assert!(rs.starts_with(&first.lines().take(kept).collect::<Vec<_>>().join("\n")));
    let times: Vec<&str> = rs
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    let mut unique = times.clone();
    unique.dedup();
    assert_eq!(unique, times, "a probe row is duplicated");
    let read = |d: &Path, f: &str| std::fs::read(d.join(f)).unwrap();
    assert_eq!(read(&split, "particles.pvd"), read(&whole, "particles.pvd"));
    assert_eq!(
        read(&split, checkpoint::FILE),
        read(&whole, checkpoint::FILE)
    );
}

/// The bytes of a real checkpoint (small_tank after two steps), made once.
fn sample() -> &'static [u8] {
    static BYTES: OnceLock<Vec<u8>> = OnceLock::new();
    BYTES.get_or_init(|| {
        let mut sim = build();
        steps(&mut sim, 2);
        checkpoint_of(sim.state()).to_bytes()
    })
}

/// Offset of the payload checksum and of the payload in a checkpoint file of `scene`.
fn offsets(name: &str) -> (usize, usize) {
    let sum = 8 + 4 + 4 + 8 + name.len() + 8 + 8;
    (sum, sum + 8)
}

fn refused(bytes: &[u8]) -> bool {
    matches!(
        Checkpoint::from_bytes(bytes, Path::new("p")),
        Err(Error::Checkpoint { .. })
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Arbitrary bytes, with or without the magic, are refused with `Error::Checkpoint`.
    #[test]
    fn random_bytes_are_refused(tail in proptest::collection::vec(any::<u8>(), 0..2000), magic: bool) {
        let mut bytes = if magic { checkpoint::MAGIC.to_vec() } else { Vec::new() };
        bytes.extend(tail);
        prop_assert!(refused(&bytes));
    }

    /// Every truncation of a real checkpoint is refused.
    #[test]
    fn truncations_are_refused(cut in 0.0..1.0f64) {
        let b = sample();
        let n = ((b.len() as f64) * cut) as usize;
        prop_assert!(refused(&b[..n.min(b.len() - 1)]));
    }

    /// A changed payload byte is caught by the checksum; with the checksum made to match,
    /// the decoder still never panics (it decodes or refuses), and neither does restoring
    /// what it decoded into a freshly built simulation.
    #[test]
    fn corrupt_payloads_never_panic(at in 0.0..1.0f64, xor in 1..=255u8) {
        let mut b = sample().to_vec();
        let (sum, payload) = offsets("small_tank");
        let k = payload + ((b.len() - payload) as f64 * at) as usize;
        let k = k.min(b.len() - 1);
        b[k] ^= xor;
        prop_assert!(refused(&b));
        let fixed = fnv1a(&b[payload..]);
        b[sum..sum + 8].copy_from_slice(&fixed.to_le_bytes());
        if let Ok(ck) = Checkpoint::from_bytes(&b, Path::new("p")) {
            let _ = build().restore(&ck.simulation);
        }
    }
}

/// A failed step leaves the checkpoint of its start (the last good state): an elastic plate
/// far too soft to carry its own weight (E = 1 Pa) folds over within a few steps and the
/// step where an element inverts fails. Resumed from the checkpoint, the run fails again at
/// the same step with the same error (the state is the one before it, bit for bit).
#[test]
fn a_failed_run_checkpoints_its_last_good_state() {
    let scene = small_tank_with("model = \"elastic\"\nyoungs_modulus = 1.0", "");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("ckpt_failure");
    let _ = std::fs::remove_dir_all(&out);
    let first = run_scene_with(&scene, &out, RunOptions::default(), &mut []).unwrap();
    let failure = first.failure.clone().expect("the soft plate fails");
    println!("{} steps; {failure}", first.steps);
    let ck = Checkpoint::read(&out.join(checkpoint::FILE)).unwrap();
    assert_eq!(ck.simulation.steps, first.steps);
    let again = run_scene_with(
        &scene,
        &out,
        RunOptions {
            resume: true,
            max_steps: None,
        },
        &mut [],
    )
    .unwrap();
    assert_eq!(again.steps, first.steps);
    assert_eq!(again.failure, Some(failure));
}
