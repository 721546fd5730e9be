//! The typed errors of `rotorsid-ident`: bad data and numerical trouble, each naming where and why.

use std::fmt;

/// A state (row of the data matrix) that takes part in a near-singular direction.
#[derive(Debug, Clone, PartialEq)]
pub struct Involved {
    /// Index of the state (row of `X`).
    pub index: usize,
    /// Its name, when the caller gave names.
    pub name: Option<String>,
    /// Σ of the squared components over the near-singular right singular
    /// vectors (between 0 and the number of such vectors).
    pub weight: f64,
}

impl fmt::Display for Involved {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.name {
            Some(n) => write!(f, "{n} ({:.2})", self.weight),
            None => write!(f, "state {} ({:.2})", self.index, self.weight),
        }
    }
}

fn list(v: &[Involved]) -> String {
    v.iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Everything that can go wrong in identification and modal analysis.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The data matrix is (nearly) rank deficient.
    #[error(
        "near-singular data: condition number {condition_number:.3e} above the limit {limit:.3e} \
         ({n_small} of {n_states} singular values below σ_max/limit); the smallest singular \
         vectors involve {}; drop or merge those channels, or ask for a truncated-SVD solution (a rank)",
        list(.involved)
    )]
    NearSingular {
        /// σ_max / σ_min of the data matrix (∞ when σ_min = 0).
        condition_number: f64,
        /// The caller's limit.
        limit: f64,
        /// Number of singular values below σ_max / limit.
        n_small: usize,
        /// Number of states.
        n_states: usize,
        /// The states most involved in the near-singular directions, largest first.
        involved: Vec<Involved>,
    },
    /// Fewer sample pairs than states: the least-squares problem is underdetermined.
    #[error("{samples} sample pairs for {states} states: at least as many pairs as states needed")]
    TooFewSamples {
        /// Number of columns of `X`.
        samples: usize,
        /// Number of rows of `X`.
        states: usize,
    },
    /// A non-finite value in the data.
    #[error("non-finite value in the data matrix at state {state}, sample {sample}")]
    NonFinite {
        /// Row.
        state: usize,
        /// Column.
        sample: usize,
    },
    /// A discrete eigenvalue on or near the negative real axis: a mode at or
    /// above the Nyquist frequency, which the sampled data cannot represent.
    #[error(
        "discrete eigenvalue {re:.6} {im:+.6}i has angle {fraction:.3} π (limit {limit:.3} π): a mode at or above \
         the Nyquist frequency {nyquist_hz} Hz; sample faster or filter that mode out"
    )]
    AboveNyquist {
        /// Real part of the discrete eigenvalue.
        re: f64,
        /// Imaginary part of the discrete eigenvalue.
        im: f64,
        /// |arg λ| / π.
        fraction: f64,
        /// The limit 1 − nyquist_margin.
        limit: f64,
        /// Nyquist frequency 1/(2 dt) [Hz].
        nyquist_hz: f64,
    },
    /// A discrete eigenvalue at (or numerically at) zero: no logarithm.
    #[error(
        "discrete eigenvalue {re:.3e} {im:+.3e}i is (numerically) zero: no continuous-time equivalent"
    )]
    ZeroEigenvalue {
        /// Real part.
        re: f64,
        /// Imaginary part.
        im: f64,
    },
    /// The matrix logarithm failed one of its guards.
    #[error("matrix logarithm unreliable: {reason}")]
    LogarithmUnreliable {
        /// Which guard failed, with the numbers.
        reason: String,
    },
    /// An eigendecomposition or SVD did not converge.
    #[error("{what} did not converge")]
    NoConvergence {
        /// Which decomposition.
        what: &'static str,
    },
    /// A channel named in a request does not exist, or a group is malformed.
    #[error(transparent)]
    Capture(#[from] rotorsid_capture::Error),
    /// An invalid request (wrong lengths, bad parameters).
    #[error("invalid request: {0}")]
    Invalid(String),
}

impl Error {
    /// Attach state names to a [`Error::NearSingular`] (other errors unchanged).
    pub fn with_state_names<S: AsRef<str>>(mut self, names: &[S]) -> Self {
        if let Error::NearSingular { involved, .. } = &mut self {
            for i in involved {
                if let Some(n) = names.get(i.index) {
                    i.name = Some(n.as_ref().to_string());
                }
            }
        }
        self
    }
}
