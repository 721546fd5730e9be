//! Multi-blade coordinates of rotor records: the caller's blade channels → collective / cosine / sine channels, and back.
//!
//! A [`BladeChannels`] group names one quantity on every blade (`flap1`,
//! `flap2`, `flap3`) and the output base name (`flap`); the record's azimuth
//! gives `ψ_b = ψ + 2π b / B` at every sample. Displacement-like groups map
//! by `z = D(ψ) q`. A rate group (`velocity_of` a displacement group) maps by
//! `ż = D q̇ − Ω D C′ z`, so that its MBC channels are the exact
//! time derivatives of the displacement group's MBC channels: the pair
//! `[z, ż]` is then the state of a time-invariant model for an isotropic
//! rotor, ready for `rotorsid_ident::identify`. The inverse
//! ([`blade_record`]) gives back the blade channels.

use rotorsid_capture::{Channel, Record};
use rotorsid_ident::{C64, Group};

use crate::Error;
use crate::average::{ShapeLabel, label_shape};
use crate::transform::{BladePartition, Coefficients, Harmonic};

/// One quantity measured on every blade.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BladeChannels {
    /// Base name of the multi-blade channels (`flap` → `flap_coll`, `flap_cos`, `flap_sin`).
    pub name: String,
    /// The channel of each blade, blade 1 first (`B` names).
    pub blade_channels: Vec<String>,
    /// For a rate group: the `name` of the displacement group it is the time derivative of.
    pub velocity_of: Option<String>,
}

impl BladeChannels {
    /// A displacement-like group.
    pub fn new(name: impl Into<String>, blade_channels: &[&str]) -> Self {
        BladeChannels {
            name: name.into(),
            blade_channels: blade_channels.iter().map(|s| s.to_string()).collect(),
            velocity_of: None,
        }
    }

    /// The time derivative of the group `displacement`.
    pub fn rate_of(name: impl Into<String>, blade_channels: &[&str], displacement: &str) -> Self {
        BladeChannels {
            velocity_of: Some(displacement.to_string()),
            ..Self::new(name, blade_channels)
        }
    }

    /// The multi-blade channel names, slot order (`<name>_coll`, `<name>_cos`, ...).
    pub fn mbc_names(&self) -> Vec<String> {
        let nb = self.blade_channels.len();
        (0..nb)
            .map(|m| format!("{}_{}", self.name, Harmonic::of_slot(m, nb).suffix()))
            .collect()
    }
}

/// Where the azimuth of every sample comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum RecordAzimuth {
    /// Channels of the record: the azimuth of blade 1 [rad] and, needed for
    /// rate groups, the rotor speed [rad/s].
    Channels {
        /// Azimuth channel name.
        azimuth: String,
        /// Rotor-speed channel name.
        speed: Option<String>,
    },
    /// Constant speed: `ψ(t) = azimuth0 + speed (t − t0)`.
    Constant {
        /// Azimuth of blade 1 at the record's first sample [rad].
        azimuth0: f64,
        /// Rotor speed [rad/s].
        speed: f64,
    },
}

struct Plan {
    /// Per group: columns in the source of its slots.
    src: Vec<Vec<usize>>,
    /// Per group: the displacement group's index for a rate group.
    disp: Vec<Option<usize>>,
    /// Columns copied unchanged (not in any group, not generated).
    keep: Vec<usize>,
    azimuth: Option<usize>,
    speed: Option<usize>,
}

fn plan(
    record: &Record,
    groups: &[BladeChannels],
    azimuth: &RecordAzimuth,
    inputs: impl Fn(&BladeChannels) -> Vec<String>,
) -> Result<Plan, Error> {
    let mut used = vec![false; record.n_channels()];
    let mut src = Vec::with_capacity(groups.len());
    let mut disp = Vec::with_capacity(groups.len());
    let nb = groups.first().map_or(3, |g| g.blade_channels.len());
    if nb < 3 {
        return Err(Error::TooFewBlades { n_blades: nb });
    }
    for g in groups {
        if g.blade_channels.len() != nb {
            return Err(Error::GroupSize {
                group: g.name.clone(),
                expected: nb,
                found: g.blade_channels.len(),
            });
        }
        let mut cols = Vec::with_capacity(nb);
        for name in inputs(g) {
            let j = record.channel_index(&name)?;
            if used[j] {
                return Err(Error::ChannelTwice { channel: name });
            }
            used[j] = true;
            cols.push(j);
        }
        src.push(cols);
        disp.push(match &g.velocity_of {
            None => None,
            Some(d) => Some(
                groups
                    .iter()
                    .position(|h| &h.name == d && h.velocity_of.is_none())
                    .ok_or_else(|| Error::UnknownDisplacementGroup {
                        group: g.name.clone(),
                        displacement: d.clone(),
                    })?,
            ),
        });
    }
    let (az, sp) = match azimuth {
        RecordAzimuth::Channels { azimuth, speed } => (
            Some(record.channel_index(azimuth)?),
            match speed {
                Some(s) => Some(record.channel_index(s)?),
                None => None,
            },
        ),
        RecordAzimuth::Constant { azimuth0, speed } => {
            if !(azimuth0.is_finite() && speed.is_finite()) {
                return Err(Error::InvalidSpeed { speed: *speed });
            }
            (None, None)
        }
    };
    if matches!(azimuth, RecordAzimuth::Channels { speed: None, .. })
        && let Some(g) = groups.iter().find(|g| g.velocity_of.is_some())
    {
        return Err(Error::MissingSpeed {
            group: g.name.clone(),
        });
    }
    for j in [az, sp].into_iter().flatten() {
        if used[j] {
            return Err(Error::ChannelTwice {
                channel: record.channels()[j].name.clone(),
            });
        }
    }
    let keep = (0..record.n_channels()).filter(|&j| !used[j]).collect();
    Ok(Plan {
        src,
        disp,
        keep,
        azimuth: az,
        speed: sp,
    })
}

fn motion_at(record: &Record, plan: &Plan, azimuth: &RecordAzimuth, k: usize) -> (f64, f64) {
    let s = record.sample(k);
    match azimuth {
        RecordAzimuth::Channels { .. } => (
            s[plan.azimuth.expect("azimuth channel")],
            plan.speed.map_or(0.0, |j| s[j]),
        ),
        RecordAzimuth::Constant { azimuth0, speed } => {
            (azimuth0 + speed * (record.time(k) - record.t0()), *speed)
        }
    }
}

/// Which way [`convert`] maps a group's values.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Direction {
    /// blade → multi-blade: `z = D q`, `ż = D q̇ − Ω D C′ z`.
    ToMbc,
    /// multi-blade → blade: `q = C z`, `q̇ = C ż + Ω C′ z`.
    ToBlades,
}

/// Transform `record` with the groups; the output keeps every other channel
/// in order, then appends each group's new channels.
fn convert(
    record: &Record,
    groups: &[BladeChannels],
    azimuth: &RecordAzimuth,
    direction: Direction,
) -> Result<Record, Error> {
    let outputs: Vec<Vec<String>> = groups
        .iter()
        .map(|g| match direction {
            Direction::ToMbc => g.mbc_names(),
            Direction::ToBlades => g.blade_channels.clone(),
        })
        .collect();
    let p = plan(record, groups, azimuth, |g| match direction {
        Direction::ToMbc => g.blade_channels.clone(),
        Direction::ToBlades => g.mbc_names(),
    })?;
    let nb = groups.first().map_or(3, |g| g.blade_channels.len());
    let mut channels: Vec<Channel> = p
        .keep
        .iter()
        .map(|&j| record.channels()[j].clone())
        .collect();
    for (gi, names) in outputs.iter().enumerate() {
        let unit = record.channels()[p.src[gi][0]].unit.clone();
        for name in names {
            channels.push(Channel {
                name: name.clone(),
                unit: unit.clone(),
            });
        }
    }
    let n_out = channels.len();
    let mut values = vec![0.0; n_out * record.n_samples()];
    let mut coef = Coefficients::new(nb);
    let mut zbuf = vec![0.0; groups.len() * nb];
    for k in 0..record.n_samples() {
        let (psi, om) = motion_at(record, &p, azimuth, k);
        coef.set(psi);
        let s = record.sample(k);
        let out = &mut values[k * n_out..(k + 1) * n_out];
        for (o, &j) in out.iter_mut().zip(&p.keep) {
            *o = s[j];
        }
        // Displacement groups first (rate groups need their z), then rates.
        for pass in [false, true] {
            for (gi, g) in groups.iter().enumerate() {
                if g.velocity_of.is_some() != pass {
                    continue;
                }
                let cols = &p.src[gi];
                for m in 0..nb {
                    let v = match direction {
                        Direction::ToMbc => {
                            let mut acc = 0.0;
                            for b in 0..nb {
                                acc += coef.d[m * nb + b] * s[cols[b]];
                            }
                            if let Some(dg) = p.disp[gi] {
                                for b in 0..nb {
                                    acc -= om * coef.k[m * nb + b] * zbuf[dg * nb + b];
                                }
                            }
                            acc
                        }
                        Direction::ToBlades => {
                            // Here m is the blade and cols the slots.
                            let mut acc = 0.0;
                            for slot in 0..nb {
                                acc += coef.c[m * nb + slot] * s[cols[slot]];
                            }
                            if let Some(dg) = p.disp[gi] {
                                let zcols = &p.src[dg];
                                for slot in 0..nb {
                                    acc += om * coef.c1[m * nb + slot] * s[zcols[slot]];
                                }
                            }
                            acc
                        }
                    };
                    if direction == Direction::ToMbc && !pass {
                        zbuf[gi * nb + m] = v;
                    }
                    out[p.keep.len() + gi * nb + m] = v;
                }
            }
        }
    }
    let mut rec = Record::from_sample_major(channels, record.dt(), record.t0(), values)?;
    rec.metadata = record.metadata.clone();
    Ok(rec.with_source(record.source().map(|p| p.to_path_buf())))
}

/// The multi-blade record: every channel not in a group is kept (the azimuth
/// and speed too), then each group's `B` multi-blade channels are appended
/// (`<name>_coll`, `<name>_cos`, `<name>_sin`, ...), with the first blade
/// channel's unit.
///
/// Errors: an unknown channel (the capture error naming it and the
/// available ones), a group of another size than the first, fewer than 3
/// blades, a channel in two groups, a rate group without its displacement
/// group or without a speed channel, a clash of a new name with a kept one.
pub fn mbc_record(
    record: &Record,
    groups: &[BladeChannels],
    azimuth: &RecordAzimuth,
) -> Result<Record, Error> {
    convert(record, groups, azimuth, Direction::ToMbc)
}

/// The inverse of [`mbc_record`]: from the multi-blade channels of `groups`
/// back to their blade channels (`q = C z`, `q̇ = C ż + Ω C′ z`).
pub fn blade_record(
    record: &Record,
    groups: &[BladeChannels],
    azimuth: &RecordAzimuth,
) -> Result<Record, Error> {
    convert(record, groups, azimuth, Direction::ToBlades)
}

/// The fixed-frame label of a mode identified from a multi-blade record:
/// `shape` over `channels` (the phase of `e^{λt}`, `Im λ > 0`), in which
/// every group's multi-blade channels ([`BladeChannels::mbc_names`]) are
/// present; each other channel is a fixed-frame participant of its own.
/// The label is the dominant group with its whirl (`flap BW`, `edge
/// collective`) or the dominant fixed channel's name.
///
/// Errors: a group whose multi-blade channels are not all in `channels`
/// ([`Error::MissingMbcChannel`]), fewer than 3 blades, groups of unequal size.
pub fn record_shape_label(
    shape: &[C64],
    channels: &[String],
    groups: &[BladeChannels],
) -> Result<ShapeLabel, Error> {
    assert_eq!(
        shape.len(),
        channels.len(),
        "record_shape_label: one shape entry per channel"
    );
    let nb = groups.first().map_or(3, |g| g.blade_channels.len());
    let mut slots = vec![Vec::with_capacity(groups.len()); nb];
    let mut in_group = vec![false; channels.len()];
    for g in groups {
        let names = g.mbc_names();
        if names.len() != nb {
            return Err(Error::GroupSize {
                group: g.name.clone(),
                expected: nb,
                found: names.len(),
            });
        }
        for (m, name) in names.iter().enumerate() {
            let i = channels.iter().position(|c| c == name).ok_or_else(|| {
                Error::MissingMbcChannel {
                    group: g.name.clone(),
                    channel: name.clone(),
                }
            })?;
            in_group[i] = true;
            slots[m].push(i);
        }
    }
    let part = BladePartition::new(channels.len(), &slots)?;
    let names: Vec<String> = groups.iter().map(|g| g.name.clone()).collect();
    let fixed: Vec<Group> = (0..channels.len())
        .filter(|&i| !in_group[i])
        .map(|i| Group {
            name: channels[i].clone(),
            states: vec![i],
        })
        .collect();
    Ok(label_shape(shape, &[(&part, 0, &names)], &fixed, ""))
}
