//! The typed errors of `rotorsid-oma`: bad records, bad requests and numerical trouble, each naming where and why.

/// Everything that can go wrong in an output-only identification.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A record is too short for the requested Hankel matrix.
    #[error(
        "{record}: {samples} samples, but {needed} are needed for {block_rows} block rows \
         (use a longer record or fewer block rows / a lower --max-order)"
    )]
    TooShort {
        /// The record (its file, or `record N`).
        record: String,
        /// Its number of samples.
        samples: usize,
        /// The number of samples needed.
        needed: usize,
        /// The block rows asked for.
        block_rows: usize,
    },
    /// A channel that never moves: it carries no modal information and makes
    /// the normalization undefined.
    #[error("{record}: channel `{channel}` is constant (zero variance); drop it from the channels")]
    ConstantChannel {
        /// The record (its file, or `record N`).
        record: String,
        /// The channel name.
        channel: String,
    },
    /// An invalid request (parameters out of range, no channels, ...).
    #[error("invalid request: {0}")]
    Invalid(String),
    /// The data hold fewer independent directions than the order asked for.
    #[error(
        "the Hankel matrix has numerical rank {rank} (singular values above {ratio:.0e} × the largest), \
         below the requested order {order}: ask for an order ≤ {rank}"
    )]
    RankTooLow {
        /// Numerical rank of the Hankel matrix.
        rank: usize,
        /// The order asked for.
        order: usize,
        /// The relative threshold used.
        ratio: f64,
    },
    /// An SVD or eigendecomposition did not converge.
    #[error("{what} did not converge")]
    NoConvergence {
        /// Which decomposition.
        what: &'static str,
    },
    /// A channel lookup or record error.
    #[error(transparent)]
    Capture(#[from] rotorsid_capture::Error),
    /// An error of the modal tools.
    #[error(transparent)]
    Ident(#[from] rotorsid_ident::Error),
}
