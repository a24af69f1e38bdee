//! Melting conversion (issue 6, acceptance "melting block"): an ice block held in still warm
//! water in an insulated tank. Heat flows from the water into the block's submerged faces;
//! ice particles whose liquid fraction reaches 1 leave the block and join the fluid with
//! their mass, velocity and enthalpy.
//!
//! **What is scaled for CI, and why.** The real case (ice at −1 °C in water at 20 °C, the
//! example `melting_block`) needs `L + c_ice · 1 K ≈ 3.36e5 J/kg` per ice particle: at
//! Δx = 2 mm the first face layer takes of the order of a minute of simulated time to melt,
//! tens of thousands of fluid steps. Here the block starts at the melting point with 99% of
//! its latent heat already supplied (`φ = 0.995`, a block that has been melting for a
//! while), so its faces melt within 2 s (measured: 28 of 180 particles, the whole bottom
//! row and both submerged side columns, in 5 steps of conversions). Conduction, conversion and every
//! conservation law are the same code; only the latent heat still to supply is smaller.
//! The block is held fixed (`Constraint::Fixed`), its top 16 mm above the water: the
//! dry part receives heat only through the ice, whose particles are all at 0 °C.

use floe_coupling::{Observer, Simulation, SimulationBuilder, StepReport};
use floe_elastic::{Constraint, RigidBody};
use floe_heat::{Heat, HeatParams, MeltingSolid, SinglePhase, ThermalMaterial};
use floe_isph::{ArtificialViscosity, ConjugateGradient, Fluid, FluidParams, Isph};
use floe_kernel::{CubicSpline, Kernel, ParticleSet, Periodicity, Vector, lattice};

type V2 = Vector<2>;
const DX: f64 = 0.002;
/// Tank width and water depth (m).
const WIDTH: f64 = 0.08;
const DEPTH: f64 = 0.04;
/// The block: x ∈ [0.03, 0.05], y ∈ [0.02, 0.056] (20 mm submerged, 16 mm dry).
const BLOCK_LO: (f64, f64) = (0.03, 0.02);
const BLOCK_HI: (f64, f64) = (0.05, 0.056);
const PHI0: f64 = 0.995;

#[derive(Default)]
struct Books {
    particles: usize,
    mass0: f64,
    energy0: f64,
    block_mass: f64,
    worst_mass: f64,
    worst_energy: f64,
    /// Largest decrease of the melted mass from one step to the next (kg).
    worst_melt_drop: f64,
    last_melted: f64,
    /// Positions at which particles were converted.
    converted_at: Vec<V2>,
    steps_with_conversions: usize,
}

fn totals(sim: &Simulation<CubicSpline<2>, 2>) -> (usize, f64) {
    let f = &sim.fluid().particles;
    let mut n = f.len();
    let mut m: f64 = f.mass.iter().sum();
    for i in 0..sim.n_structures() {
        let s = sim.structure(i).unwrap();
        n += s.len();
        m += s.masses().iter().sum::<f64>();
    }
    (n, m)
}

impl Observer<CubicSpline<2>, 2> for Books {
    fn observe(
        &mut self,
        sim: &Simulation<CubicSpline<2>, 2>,
        report: &StepReport<2>,
    ) -> Result<(), String> {
        let (n, m) = totals(sim);
        if n != self.particles {
            return Err(format!(
                "particle count {n}, started with {}",
                self.particles
            ));
        }
        self.worst_mass = self.worst_mass.max(((m - self.mass0) / self.mass0).abs());
        let e = sim.thermal_energy().ok_or("heat is off")?;
        self.worst_energy = self
            .worst_energy
            .max(((e - self.energy0) / self.energy0).abs());
        let melted = report.heat.ok_or("no heat report")?.melted_mass;
        self.worst_melt_drop = self.worst_melt_drop.max(self.last_melted - melted);
        self.last_melted = melted;
        if report.converted > 0 {
            self.steps_with_conversions += 1;
            let x = &sim.fluid().particles.position;
            // Converted particles are appended to the fluid.
            self.converted_at
                .extend_from_slice(&x[x.len() - report.converted..]);
        }
        Ok(())
    }
}

#[test]
fn a_held_ice_block_melts_on_its_submerged_faces_conserving_mass_and_energy() {
    let in_block =
        |p: &V2| p[0] > BLOCK_LO.0 && p[0] < BLOCK_HI.0 && p[1] > BLOCK_LO.1 && p[1] < BLOCK_HI.1;
    let water =
        lattice::fill_region(V2::zeros(), V2::new(WIDTH, DEPTH), DX, |p| !in_block(p)).unwrap();
    let t = 3.0 * DX;
    let walls = lattice::fill_region(V2::new(-t, -t), V2::new(WIDTH + t, 0.07), DX, |p| {
        p[0] < 0.0 || p[0] > WIDTH || p[1] < 0.0
    })
    .unwrap();
    let block = lattice::fill_box(
        V2::new(BLOCK_LO.0, BLOCK_LO.1),
        V2::new(BLOCK_HI.0, BLOCK_HI.1),
        DX,
    )
    .unwrap();
    let n_block = block.len();
    let mut params = FluidParams::<2>::water();
    params.artificial_viscosity = Some(ArtificialViscosity::for_depth(9.81, DEPTH));
    let g = params.gravity;
    let kernel = CubicSpline::<2>::new(1.3 * DX).unwrap();
    let isph = Isph::new(
        kernel,
        params,
        Periodicity::none(),
        Box::new(ConjugateGradient::default()),
    )
    .unwrap();
    let fluid = Fluid::new(ParticleSet::from_lattice(water, DX, 1000.0).unwrap()).unwrap();
    let n_fluid = fluid.particles.len();
    let (h2o, ice) = (SinglePhase::water(), MeltingSolid::ice());
    let body = RigidBody::from_lattice(block, DX, 917.0, Constraint::Fixed, g).unwrap();
    let heat = Heat::new(kernel, HeatParams::default(), Periodicity::none()).unwrap();
    let mut sim = SimulationBuilder::new(isph, fluid)
        .wall(ParticleSet::from_lattice(walls, DX, 1000.0).unwrap())
        .thermal_structure(
            Box::new(body),
            Box::new(ice.clone()),
            vec![ice.enthalpy(0.0, PHI0); n_block],
        )
        .heat(
            heat,
            Box::new(h2o.clone()),
            vec![h2o.enthalpy(20.0, 1.0); n_fluid],
        )
        .build()
        .unwrap();
    println!("{}", sim.modules());
    let (particles, mass0) = totals(&sim);
    let block_mass = sim.structure(0).unwrap().masses().iter().sum::<f64>();
    let mut books = Books {
        particles,
        mass0,
        energy0: sim.thermal_energy().unwrap(),
        block_mass,
        last_melted: PHI0 * block_mass,
        ..Books::default()
    };
    sim.run(2.0, &mut [&mut books]).unwrap();
    let (count, mass) = sim.converted();
    let waterline = DEPTH;
    let reach = kernel.support_radius();
    let dry = books
        .converted_at
        .iter()
        .filter(|x| x[1] > waterline + reach)
        .count();
    let bottom = books
        .converted_at
        .iter()
        .filter(|x| x[1] < BLOCK_LO.1 + DX)
        .count();
    let left = books
        .converted_at
        .iter()
        .filter(|x| x[0] < BLOCK_LO.0 + DX && x[1] < waterline)
        .count();
    let right = books
        .converted_at
        .iter()
        .filter(|x| x[0] > BLOCK_HI.0 - DX && x[1] < waterline)
        .count();
    println!(
        "{} steps; converted {count} of {n_block} particles ({mass:.4e} kg/m, in {} steps): \
         bottom face {bottom}, left {left}, right {right}, dry top (> {reach:.4} m above the \
         waterline) {dry}; worst |Δm|/m {:.2e}, |ΔE|/E {:.2e}; largest melted-mass drop \
         {:.2e} kg/m of a {:.3e} kg/m block",
        sim.steps(),
        books.steps_with_conversions,
        books.worst_mass,
        books.worst_energy,
        books.worst_melt_drop,
        books.block_mass,
    );
    // Every submerged face melts; nothing beyond the water's reach does.
    assert!(bottom > 0 && left > 0 && right > 0);
    assert_eq!(dry, 0);
    assert_eq!(count, books.converted_at.len());
    // Mass moves, never changes: the sums differ by their round-off only (≤ n ε with
    // n ≈ 900 terms, 1e-13).
    assert!(books.worst_mass <= 1e-13);
    // Energy: the 1e-9 (the conduction sum is antisymmetric, conversions move `m e`).
    assert!(books.worst_energy <= 1e-9);
    // The melted mass (converted plus Σ m φ of the particles still in the block) never
    // drops, beyond the round-off of its sum.
    assert!(books.worst_melt_drop <= 1e-12 * books.block_mass);
}
