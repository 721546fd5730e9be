//! Mode tracking across a parameter sweep (wind speeds, rotor speeds): which
//! mode of each operating point is the same physical mode, so that "mode 2"
//! means one thing on a Campbell diagram.
//!
//! Each track keeps its most recent member. At every next operating point the
//! tracks' latest members are paired with the new modes by the optimal
//! (Hungarian) assignment on the cost `(1 − MAC) + w·|Δf|/f` of
//! [`pair_modes`]; a pair whose MAC is below `min_mac` is refused (unless
//! both modes carry the same non-empty [`Mode::label`]: the caller's physical
//! name, e.g. by hinge-energy participation, then vouches for a shape that
//! turned between two distant operating points), and new modes left over
//! open new tracks. Following shapes rather than frequency
//! order lets two modes cross in frequency without swapping labels. Tracks are
//! numbered by their frequency where they first appear.

use crate::modal::{Mode, PairParams, pair_modes};

/// Knobs of the tracking.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackParams {
    /// The pairing cost.
    pub pair: PairParams,
    /// A pairing with a MAC below this opens a new track instead (e.g. 0.5),
    /// unless both modes have the same non-empty label.
    pub min_mac: f64,
}

/// A track in the making: its member per set, and the (set, index) of its
/// latest member.
type Track = (Vec<Option<usize>>, (usize, usize));

/// `tracks[t][s]`: the index of track `t`'s mode in set `s` (`None` where the
/// track has no member), tracks ordered by frequency at first appearance.
pub fn track_modes(sets: &[Vec<Mode>], params: &TrackParams) -> Vec<Vec<Option<usize>>> {
    let n_sets = sets.len();
    let mut tracks: Vec<Track> = Vec::new();
    for (s, set) in sets.iter().enumerate() {
        let mut taken = vec![false; set.len()];
        if !tracks.is_empty() && !set.is_empty() {
            let latest: Vec<Mode> = tracks
                .iter()
                .map(|(_, (ls, li))| sets[*ls][*li].clone())
                .collect();
            for pair in pair_modes(&latest, set, &params.pair) {
                let named_alike = {
                    let (la, lb) = (&latest[pair.a].label, &set[pair.b].label);
                    !la.is_empty() && la == lb
                };
                if pair.mac >= params.min_mac || named_alike {
                    let track = &mut tracks[pair.a];
                    track.0[s] = Some(pair.b);
                    track.1 = (s, pair.b);
                    taken[pair.b] = true;
                }
            }
        }
        for (i, _) in set.iter().enumerate().filter(|(i, _)| !taken[*i]) {
            let mut members = vec![None; n_sets];
            members[s] = Some(i);
            tracks.push((members, (s, i)));
        }
    }
    let first_frequency = |members: &[Option<usize>]| {
        members
            .iter()
            .enumerate()
            .find_map(|(s, m)| m.map(|i| (s, sets[s][i].frequency_hz)))
            .map_or(f64::INFINITY, |(_, f)| f)
    };
    let mut out: Vec<Vec<Option<usize>>> = tracks.into_iter().map(|(m, _)| m).collect();
    out.sort_by(|a, b| first_frequency(a).total_cmp(&first_frequency(b)));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::C64;

    fn mode(f: f64, shape: &[f64]) -> Mode {
        let omega = 2.0 * std::f64::consts::PI * f;
        Mode {
            eigenvalue: C64::new(-0.01 * omega, omega),
            frequency_hz: f,
            damped_frequency_hz: f,
            damping_ratio: 0.01,
            shape: shape.iter().map(|&x| C64::new(x, 0.0)).collect(),
            dominant_state: 0,
            label: String::new(),
            participation: Vec::new(),
        }
    }

    fn params() -> TrackParams {
        TrackParams {
            pair: PairParams {
                frequency_weight: 0.5,
            },
            min_mac: 0.5,
        }
    }

    #[test]
    fn crossing_modes_keep_their_tracks_by_shape() {
        // Mode A (shape e1) rises through mode B (shape e2) between sets 1 and 2.
        let a = [1.0, 0.1, 0.0];
        let b = [0.1, 1.0, 0.0];
        let c = [0.0, 0.0, 1.0];
        let sets = vec![
            vec![mode(1.0, &a), mode(1.5, &b), mode(3.0, &c)],
            vec![mode(1.3, &a), mode(1.45, &b), mode(3.0, &c)],
            // Sorted by frequency: B now comes first.
            vec![mode(1.4, &b), mode(1.6, &a), mode(3.1, &c)],
        ];
        let t = track_modes(&sets, &params());
        assert_eq!(t.len(), 3);
        assert_eq!(
            t[0],
            vec![Some(0), Some(0), Some(1)],
            "mode A followed across the crossing"
        );
        assert_eq!(
            t[1],
            vec![Some(1), Some(1), Some(0)],
            "mode B followed across the crossing"
        );
        assert_eq!(t[2], vec![Some(2), Some(2), Some(2)]);
    }

    #[test]
    fn a_vanishing_and_a_new_mode_open_and_close_tracks() {
        let a = [1.0, 0.0];
        let b = [0.0, 1.0];
        // Set 1 has only mode A; set 2 has both again; a mode with an unrelated
        // shape (MAC 0 with every track) opens its own track.
        let sets = vec![
            vec![mode(1.0, &a), mode(2.0, &b)],
            vec![mode(1.0, &a)],
            vec![mode(1.0, &a), mode(2.0, &b)],
        ];
        let t = track_modes(&sets, &params());
        assert_eq!(t[0], vec![Some(0), Some(0), Some(0)]);
        // B's latest member is in set 0, and it is picked up again in set 2.
        assert_eq!(t[1], vec![Some(1), None, Some(1)]);
        let sets = vec![vec![mode(1.0, &a)], vec![mode(1.01, &b)]];
        let t = track_modes(&sets, &params());
        assert_eq!(
            t,
            vec![vec![Some(0), None], vec![None, Some(0)]],
            "MAC 0 refused"
        );
    }

    #[test]
    fn a_shared_label_keeps_a_turned_shape_on_its_track() {
        // The same physical mode whose shape turned by 75° between two
        // distant operating points (MAC = cos² 75° = 0.067 < 0.5): refused
        // unnamed, kept when both carry the same label; a different label
        // is still refused.
        let (s, c) = 75f64.to_radians().sin_cos();
        let named = |f: f64, shape: &[f64], label: &str| {
            let mut m = mode(f, shape);
            m.label = label.into();
            m
        };
        let unnamed = vec![vec![mode(5.3, &[1.0, 0.0])], vec![mode(5.5, &[c, s])]];
        assert_eq!(track_modes(&unnamed, &params()).len(), 2);
        let same = vec![
            vec![named(5.3, &[1.0, 0.0], "2nd lag")],
            vec![named(5.5, &[c, s], "2nd lag")],
        ];
        assert_eq!(track_modes(&same, &params()), vec![vec![Some(0), Some(0)]]);
        let other = vec![
            vec![named(5.3, &[1.0, 0.0], "2nd lag")],
            vec![named(5.5, &[c, s], "3rd flap")],
        ];
        assert_eq!(track_modes(&other, &params()).len(), 2);
    }
}
