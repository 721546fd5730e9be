//! Shared by the identification tests: the exact modes they check and the
//! identified mode each is compared with.

use rotorsid_aeroelastic::linear::{ExactMode, Linearization};
use rotorsid_ident::{Mode, TimeInvariantModel};

/// The first `n` oscillatory exact modes (the real ones are inflow relaxations).
pub fn first_oscillatory(exact: &Linearization, n: usize) -> Vec<&ExactMode> {
    exact
        .modes
        .iter()
        .filter(|m| m.eigenvalue.1 != 0.0)
        .take(n)
        .collect()
}

/// The oscillatory identified mode nearest in frequency to `e`.
pub fn nearest<'a>(id: &'a TimeInvariantModel, e: &ExactMode) -> &'a Mode {
    id.modal
        .modes
        .iter()
        .filter(|m| m.eigenvalue.im != 0.0)
        .min_by(|x, y| {
            (x.frequency_hz - e.frequency_hz)
                .abs()
                .total_cmp(&(y.frequency_hz - e.frequency_hz).abs())
        })
        .expect("an oscillatory identified mode")
}
