//! The error type of `floe-coupling`.

/// Which module of a coupled step failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Module {
    /// The fluid step (`floe-isph`).
    Fluid,
    /// The structure with this index (`floe-elastic`).
    Structure(usize),
    /// The coupling itself (interface forces, neighbour search between sets).
    Interface,
    /// Heat conduction (`floe-heat`).
    Heat,
}

impl std::fmt::Display for Module {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Module::Fluid => write!(f, "fluid"),
            Module::Structure(i) => write!(f, "structure {i}"),
            Module::Interface => write!(f, "fluid–structure interface"),
            Module::Heat => write!(f, "heat"),
        }
    }
}

/// What can go wrong in a coupled run: bad builder input, or a module's error during a step,
/// wrapped with the step number, the simulated time at the start of the step and the module.
/// After a step error the simulation keeps the state of the last good step
/// ([`Simulation::last_good`](crate::Simulation::last_good)) and refuses further steps.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A builder argument or run parameter is out of its valid range.
    #[error("parameter `{name}` = {value} is invalid: {rule}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// The fluid failed during a step.
    #[error("step {step} (t = {time} s), {module}: {source}")]
    Fluid {
        /// Step number (0-based) of the failed step.
        step: u64,
        /// Simulated time at the start of the failed step (s).
        time: f64,
        /// Always [`Module::Fluid`].
        module: Module,
        /// The fluid's error.
        source: floe_isph::Error,
    },
    /// A structure failed during a step.
    #[error("step {step} (t = {time} s), {module}: {source}")]
    Structure {
        /// Step number (0-based) of the failed step.
        step: u64,
        /// Simulated time at the start of the failed step (s).
        time: f64,
        /// [`Module::Structure`] with the structure's index.
        module: Module,
        /// The structure's error.
        source: floe_elastic::Error,
    },
    /// The interface computation (neighbour search between fluid and a structure) failed.
    #[error("step {step} (t = {time} s), {module}: {source}")]
    Interface {
        /// Step number (0-based) of the failed step.
        step: u64,
        /// Simulated time at the start of the failed step (s).
        time: f64,
        /// [`Module::Interface`].
        module: Module,
        /// The SPH core's error.
        source: floe_kernel::Error,
    },
    /// Heat conduction failed during a step.
    #[error("step {step} (t = {time} s), {module}: {source}")]
    Heat {
        /// Step number (0-based) of the failed step.
        step: u64,
        /// Simulated time at the start of the failed step (s).
        time: f64,
        /// Always [`Module::Heat`].
        module: Module,
        /// The heat solver's error.
        source: floe_heat::Error,
    },
    /// The coupling iterations of a step ended at their cap above the tolerance, and
    /// [`Unconverged::Fail`](crate::Unconverged::Fail) was asked for.
    #[error(
        "step {step} (t = {time} s): the fluid–structure coupling did not converge in \
         {iterations} iterations (residual {residual:e} > tolerance {tolerance:e})"
    )]
    CouplingNotConverged {
        /// Step number (0-based) of the failed step.
        step: u64,
        /// Simulated time at the start of the failed step (s).
        time: f64,
        /// Iterations taken (the cap).
        iterations: usize,
        /// The last iteration's relative velocity residual.
        residual: f64,
        /// The tolerance it missed.
        tolerance: f64,
    },
    /// An observer failed.
    #[error("step {step} (t = {time} s): observer {index} failed: {message}")]
    Observer {
        /// Steps completed when the observer was called.
        step: u64,
        /// Simulated time (s).
        time: f64,
        /// The observer's position in the list given to `run`.
        index: usize,
        /// Its message.
        message: String,
    },
    /// An earlier step failed; the simulation holds the last good state and takes no more
    /// steps.
    #[error("step {step} (t = {time} s): the simulation stopped after an error at this step")]
    Halted {
        /// The step that failed.
        step: u64,
        /// Simulated time at its start (s).
        time: f64,
    },
    /// A saved [`SimulationState`](crate::SimulationState) does not fit the simulation it is
    /// restored into (another scene: other particle counts, other modules), or the
    /// simulation has already run.
    #[error("restoring a simulation state: {what}")]
    StateMismatch {
        /// What does not fit.
        what: String,
    },
}

/// Result alias of `floe-coupling`.
pub type Result<T> = std::result::Result<T, Error>;
