//! # floe-elastic — elastic ice by total-Lagrangian SPH, and rigid bodies
//!
//! The solids of Meylan, Tran-Duc & Thamwattana ("Flexible ice floe melting due to waves by
//! SPH", eqs. 8–10 and 14), on top of `floe-kernel` only:
//!
//! - [`Structure`]: what a fluid and the coupling see of a solid — its particles, external
//!   forces in, `advance(dt)` with its own sub-steps, its stable step, particle removal;
//! - [`ElasticBody`]: total-Lagrangian SPH with the corrected reference kernel gradient, the
//!   deformation gradient (eq. 8), Green–Lagrange strain (eq. 9) and stress behind a
//!   [`ConstitutiveModel`] ([`SaintVenantKirchhoff`], eq. 10, plane strain in 2-D;
//!   [`NeoHookean`]), hourglass control (Ganzenmüller 2015), Kelvin–Voigt damping and
//!   kick–drift–kick sub-steps; clamped, driven ([`Motion`]) and free particles;
//! - [`RigidBody`]: the cheaper model when a scene needs no elasticity (free, fixed,
//!   heave-only, moored);
//! - [`cases`]: the validation cases (oscillating plate of Gray, Monaghan & Swift 2001,
//!   cantilever sag) shared by the tests, the examples and `docs/validation/elastic.md`.
//!
//! ```
//! use floe_elastic::{ElasticBody, ElasticParams, Material, SaintVenantKirchhoff, Structure};
//! use floe_kernel::{CubicSpline, lattice};
//!
//! // A 0.2 m × 0.02 m ice strip on a 2 mm lattice, clamped at its left end, under gravity.
//! let dx = 0.002;
//! let points = lattice::fill_box([-0.02, 0.0].into(), [0.2, 0.02].into(), dx).unwrap();
//! let model = SaintVenantKirchhoff::new(Material::sea_ice()).unwrap();
//! let kernel = CubicSpline::<2>::new(1.3 * dx).unwrap();
//! let mut body =
//!     ElasticBody::from_lattice(points, dx, model, kernel, ElasticParams::with_gravity()).unwrap();
//! body.clamp(|x| x[0] < 0.0).unwrap();
//! let substeps = body.advance(1e-4).unwrap(); // one fluid step, several solid sub-steps
//! assert!(substeps > 1);
//! assert!(body.positions().iter().all(|x| x[1] > -1e-3));
//! ```

#![warn(missing_docs)]

pub mod cases;
pub mod critical;
pub mod elastic;
pub mod error;
pub mod gradient;
pub mod material;
pub mod rigid;
pub mod state;
pub mod structure;

pub use elastic::{ClampModel, ElasticBody, ElasticParams, Support};
pub use error::{Error, Result};
pub use gradient::GradientOrder;
pub use material::{ConstitutiveModel, Material, NeoHookean, SaintVenantKirchhoff, green_strain};
pub use rigid::{Constraint, RigidBody};
pub use state::{ElasticState, RigidState, StructureState};
pub use structure::{HarmonicTranslation, Motion, Structure};
