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
//!
//! [`track_sweep`] also reports, per track, the MAC of every step (member
//! against the track's previous member), the label of its first member and
//! a [`Verdict`] on the tracking: `good` when every step's MAC reaches
//! `flag_mac`, `uncertain` when one falls below it (a veering pair, or
//! operating points too far apart to follow the shape), `poor` when a step
//! was kept below `min_mac` only because the labels agree.

use crate::modal::{Mode, PairParams, pair_modes};
use crate::quality::Verdict;

/// Knobs of the tracking.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackParams {
    /// The pairing cost.
    pub pair: PairParams,
    /// A pairing with a MAC below this opens a new track instead (e.g. 0.5),
    /// unless both modes have the same non-empty label.
    pub min_mac: f64,
}

/// A track in the making: its member per set, the MAC of each step, and
/// the (set, index) of its latest member.
struct Building {
    members: Vec<Option<usize>>,
    step_mac: Vec<Option<f64>>,
    latest: (usize, usize),
}

/// One physical mode followed across the operating points.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Index of the track's mode in each set (`None`: no member there).
    pub members: Vec<Option<usize>>,
    /// The label of its member in the first set where it appears.
    pub label: String,
    /// MAC of each member with the track's previous member (`None` at its
    /// first member and where it has no member) [-].
    pub step_mac: Vec<Option<f64>>,
    /// The lowest step MAC (1 for a track of one member) [-].
    pub min_step_mac: f64,
    /// `good`: every step MAC ≥ `flag_mac`; `uncertain`: one below it;
    /// `poor`: one below [`TrackParams::min_mac`], kept by its label.
    pub verdict: Verdict,
}

/// `tracks[t][s]`: the index of track `t`'s mode in set `s` (`None` where the
/// track has no member), tracks ordered by frequency at first appearance.
pub fn track_modes(sets: &[Vec<Mode>], params: &TrackParams) -> Vec<Vec<Option<usize>>> {
    track_sweep(sets, params, params.min_mac)
        .into_iter()
        .map(|t| t.members)
        .collect()
}

/// The tracks of [`track_modes`] with the MAC of every step, the first
/// member's label and the verdict on the tracking (`flag_mac`, e.g. 0.8: a
/// step below it makes the track `uncertain`).
pub fn track_sweep(sets: &[Vec<Mode>], params: &TrackParams, flag_mac: f64) -> Vec<Track> {
    let n_sets = sets.len();
    let mut tracks: Vec<Building> = Vec::new();
    for (s, set) in sets.iter().enumerate() {
        let mut taken = vec![false; set.len()];
        if !tracks.is_empty() && !set.is_empty() {
            let latest: Vec<Mode> = tracks
                .iter()
                .map(|t| sets[t.latest.0][t.latest.1].clone())
                .collect();
            for pair in pair_modes(&latest, set, &params.pair) {
                let named_alike = {
                    let (la, lb) = (&latest[pair.a].label, &set[pair.b].label);
                    !la.is_empty() && la == lb
                };
                if pair.mac >= params.min_mac || named_alike {
                    let track = &mut tracks[pair.a];
                    track.members[s] = Some(pair.b);
                    track.step_mac[s] = Some(pair.mac);
                    track.latest = (s, pair.b);
                    taken[pair.b] = true;
                }
            }
        }
        for (i, _) in set.iter().enumerate().filter(|(i, _)| !taken[*i]) {
            let mut members = vec![None; n_sets];
            members[s] = Some(i);
            tracks.push(Building {
                members,
                step_mac: vec![None; n_sets],
                latest: (s, i),
            });
        }
    }
    let first = |members: &[Option<usize>]| {
        members
            .iter()
            .enumerate()
            .find_map(|(s, m)| m.map(|i| &sets[s][i]))
    };
    let first_frequency =
        |members: &[Option<usize>]| first(members).map_or(f64::INFINITY, |m| m.frequency_hz);
    tracks.sort_by(|a, b| first_frequency(&a.members).total_cmp(&first_frequency(&b.members)));
    tracks
        .into_iter()
        .map(|t| {
            let min_step_mac = t.step_mac.iter().flatten().fold(1.0f64, |a, &m| a.min(m));
            let verdict = if min_step_mac < params.min_mac {
                Verdict::Poor
            } else if min_step_mac < flag_mac {
                Verdict::Uncertain
            } else {
                Verdict::Good
            };
            Track {
                label: first(&t.members).map_or_else(String::new, |m| m.label.clone()),
                members: t.members,
                step_mac: t.step_mac,
                min_step_mac,
                verdict,
            }
        })
        .collect()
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
    /// The two modes of `K = [[1 + d, c], [c, 1]]` (unit mass) sorted by
    /// frequency: `(f [Hz], shape)`. The upper mode's shape is at the angle
    /// θ = ½ atan2(2c, d), the lower one at θ + 90°.
    fn veering_pair(d: f64, c: f64) -> (Vec<Mode>, f64) {
        let (mean, half) = (1.0 + 0.5 * d, (0.25 * d * d + c * c).sqrt());
        let f = |l: f64| l.sqrt() / std::f64::consts::TAU;
        let theta = 0.5 * (2.0 * c).atan2(d);
        let (s, co) = theta.sin_cos();
        (
            vec![
                mode(f(mean - half), &[-s, co]),
                mode(f(mean + half), &[co, s]),
            ],
            theta,
        )
    }

    #[test]
    fn a_veering_pair_stays_on_its_branches_and_a_coarse_step_is_flagged() {
        // A veering: the frequencies approach (closest 2c apart at d = 0)
        // and do not cross while the shapes turn by 90° over the sweep. The
        // step MAC of a branch is cos²(Δθ) exactly, the MAC with the other
        // branch sin²(Δθ): while each step turns the shapes by less than
        // 45°, the tracks follow the branches.
        let c = 0.05;
        for (step, n, flagged) in [(0.2, 5, true), (0.05, 17, false)] {
            let points: Vec<(Vec<Mode>, f64)> = (0..n)
                .map(|k| veering_pair(-0.4 + step * k as f64, c))
                .collect();
            let sets: Vec<Vec<Mode>> = points.iter().map(|(m, _)| m.clone()).collect();
            let tracks = track_sweep(&sets, &params(), 0.8);
            assert_eq!(tracks.len(), 2, "step {step}");
            for (b, t) in tracks.iter().enumerate() {
                assert!(t.members.iter().all(|m| *m == Some(b)), "branch {b}");
                assert_eq!(t.step_mac[0], None);
                for s in 1..n {
                    let dtheta = points[s].1 - points[s - 1].1;
                    let expected = dtheta.cos().powi(2);
                    let got = t.step_mac[s].unwrap();
                    assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
                }
            }
            // the largest turn is the step into or out of d = 0
            let worst = (points[n / 2].1 - points[n / 2 - 1].1).cos().powi(2);
            assert!((tracks[0].min_step_mac - worst).abs() < 1e-12);
            let expected = if flagged {
                Verdict::Uncertain
            } else {
                Verdict::Good
            };
            assert_eq!(tracks[0].verdict, expected, "step {step}: min MAC {worst}");
            assert_eq!(tracks[1].verdict, expected);
            assert_eq!(flagged, worst < 0.8);
        }
    }

    #[test]
    fn crossing_tracks_report_their_step_mac_and_first_label() {
        // Modes that cross in frequency (shapes kept): the tracks follow the
        // shapes, every step's MAC is 1, the label is the first point's even
        // where a later point names the mode otherwise.
        let a = [1.0, 0.0];
        let b = [0.0, 1.0];
        let named = |f: f64, shape: &[f64], label: &str| {
            let mut m = mode(f, shape);
            m.label = label.into();
            m
        };
        let sets = vec![
            vec![named(1.0, &a, "flap"), named(1.2, &b, "lag")],
            vec![named(1.1, &a, "flap"), named(1.15, &b, "lag")],
            vec![named(1.1, &b, "lag"), named(1.2, &a, "edge")],
        ];
        let t = track_sweep(&sets, &params(), 0.8);
        assert_eq!(t[0].members, vec![Some(0), Some(0), Some(1)]);
        assert_eq!(t[0].label, "flap");
        assert_eq!(t[1].members, vec![Some(1), Some(1), Some(0)]);
        assert_eq!(t[1].label, "lag");
        for tr in &t {
            assert_eq!(tr.step_mac, vec![None, Some(1.0), Some(1.0)]);
            assert_eq!(tr.verdict, Verdict::Good);
        }
    }

    #[test]
    fn equal_shapes_are_told_apart_by_frequency() {
        // MAC 1 between every pair: the frequency term of the cost decides,
        // whatever the order of the modes in the set.
        let s = [1.0, 0.5];
        let sets = vec![
            vec![mode(1.0, &s), mode(2.0, &s)],
            vec![mode(2.05, &s), mode(1.05, &s)],
        ];
        let t = track_modes(&sets, &params());
        assert_eq!(t, vec![vec![Some(0), Some(1)], vec![Some(1), Some(0)]]);
    }

    #[test]
    fn tracks_do_not_depend_on_the_order_of_modes_in_a_set() {
        // The veering sweep with every set's modes listed in reverse: the
        // same tracks (through the permutation), the same MACs to the bit.
        let sets: Vec<Vec<Mode>> = (0..9)
            .map(|k| veering_pair(-0.4 + 0.1 * k as f64, 0.05).0)
            .collect();
        let reversed: Vec<Vec<Mode>> = sets
            .iter()
            .map(|s| s.iter().rev().cloned().collect())
            .collect();
        let a = track_sweep(&sets, &params(), 0.8);
        let b = track_sweep(&reversed, &params(), 0.8);
        assert_eq!(a.len(), b.len());
        for (ta, tb) in a.iter().zip(&b) {
            let back: Vec<Option<usize>> = tb.members.iter().map(|m| m.map(|i| 1 - i)).collect();
            assert_eq!(ta.members, back);
            let bits = |t: &Track| -> Vec<Option<u64>> {
                t.step_mac.iter().map(|m| m.map(f64::to_bits)).collect()
            };
            assert_eq!(bits(ta), bits(tb));
        }
    }
}
