//! The error type of `floe-scenario`.

use std::path::PathBuf;

/// What can go wrong while building, loading, checking or running a scene, or writing its
/// output. Every variant names what was wrong: the key or parameter, its value and the rule.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A scene value (or builder argument) breaks a rule: `key` is the scene file's dotted
    /// key (`tank.length`, `plate[0].thickness`, …).
    #[error("`{key}` = {value}: {rule}")]
    Invalid {
        /// Dotted key of the value.
        key: String,
        /// The value as given.
        value: String,
        /// The rule it breaks.
        rule: String,
    },
    /// Two bodies of a scene overlap where the builder does not resolve it.
    #[error("{first} and {second} overlap: particles {distance:.3e} m apart (< {limit:.3e} m)")]
    Overlap {
        /// The first body.
        first: String,
        /// The second body.
        second: String,
        /// Smallest distance between their particles (m).
        distance: f64,
        /// The smallest distance allowed (m).
        limit: f64,
    },
    /// A scene file is not valid TOML or does not match the scene format (unknown key,
    /// missing key, wrong type: toml's message names the key and the line).
    #[error("{path}: {message}")]
    Format {
        /// The file (or `<string>`).
        path: String,
        /// The parser's message.
        message: String,
    },
    /// A time-series (CSV) motion file is malformed.
    #[error("{path}, line {line}: {message}")]
    TimeSeries {
        /// The file.
        path: String,
        /// 1-based line number (0: the file as a whole).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A checkpoint file is malformed or belongs to another scene.
    #[error("checkpoint {}: {message}", path.display())]
    Checkpoint {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The SPH core refused a geometry (lattice, particle set).
    #[error(transparent)]
    Kernel(#[from] floe_kernel::Error),
    /// The fluid refused its parameters or particles.
    #[error(transparent)]
    Fluid(#[from] floe_isph::Error),
    /// The heat module refused its parameters or particles.
    #[error(transparent)]
    Heat(#[from] floe_heat::Error),
    /// A solid refused its material, parameters or particles.
    #[error(transparent)]
    Solid(#[from] floe_elastic::Error),
    /// The coupled run failed (with the step, the time and the module).
    #[error(transparent)]
    Coupling(#[from] floe_coupling::Error),
}

impl Error {
    /// An [`Error::Invalid`] for `key` = `value` breaking `rule`.
    pub fn invalid(
        key: impl Into<String>,
        value: impl std::fmt::Display,
        rule: impl Into<String>,
    ) -> Self {
        Self::Invalid {
            key: key.into(),
            value: value.to_string(),
            rule: rule.into(),
        }
    }

    /// An [`Error::Io`] for `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}

/// Result alias of `floe-scenario`.
pub type Result<T> = std::result::Result<T, Error>;
