//! The modelling choices of the aerodynamics, one type each: the induction
//! layout ([`InductionLayout`]), the wake model ([`Wake`]) and what drives
//! the induction of a single-blade model ([`InductionFeedback`]), with the names
//! files, JSON documents and command lines spell them by.
//!
//! Every crate above `rotorsid-aero` uses these types; a front end maps its
//! flags to them in one place (the CLI's `args` module). The names are the
//! serde names (kebab-case), never Rust debug names.

use std::fmt;
use std::str::FromStr;

use crate::inflow::DynamicInflowModel;

/// Whether the axial induction is one value for the whole rotor or one value
/// per annulus (section).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InductionLayout {
    /// One axial induction a for the rotor, from the thrust of B identical
    /// blades through C_T = 4a(1 − a) (Buhl above a = 0.4): the reference study.
    Uniform,
    /// One a per annulus (Prandtl losses, Buhl's correction; Ning 2014 for a
    /// steady solve).
    Annular,
}

impl InductionLayout {
    /// Every layout, in the order of the docs.
    pub const ALL: [InductionLayout; 2] = [InductionLayout::Uniform, InductionLayout::Annular];

    /// The name files, JSON and the command line use (`uniform`, `annular`).
    pub const fn name(self) -> &'static str {
        match self {
            InductionLayout::Uniform => "uniform",
            InductionLayout::Annular => "annular",
        }
    }
}

/// Which blades' loads drive the induction of a coupled model of one blade
/// (dynamic inflow and the quasi-steady wake; the steady state is the same).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InductionFeedback {
    /// The rotor as B copies of the modelled blade: B × its thrust (per
    /// annulus with annular induction), as if every blade moved with it.
    Collective,
    /// Only the modelled blade moves: (B − 1) × its steady thrust plus its
    /// current thrust, so its load change drives the induction 1/B as much.
    Single,
}

impl InductionFeedback {
    /// Every choice, in the order of the docs.
    pub const ALL: [InductionFeedback; 2] =
        [InductionFeedback::Collective, InductionFeedback::Single];

    /// The name files, JSON and the command line use (`collective`, `single`).
    pub const fn name(self) -> &'static str {
        match self {
            InductionFeedback::Collective => "collective",
            InductionFeedback::Single => "single",
        }
    }
}

impl FromStr for InductionFeedback {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_named(s, &Self::ALL, Self::name, "induction feedback")
    }
}

impl fmt::Display for InductionFeedback {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How the induction behaves in time (the wake model of a coupled system).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wake {
    /// Frozen wake: a and a′ fixed at their steady values.
    Frozen,
    /// Dynamic inflow: a is a state relaxing to its quasi-steady value; a′ frozen.
    DynamicInflow(DynamicInflowModel),
    /// Quasi-steady: a solved for momentum equilibrium at every evaluation; a′ frozen.
    QuasiSteady,
}

impl Wake {
    /// The wake models that have a name of their own (Øye's two-time-constant
    /// filter has parameters and is built in code), in the order of the docs.
    pub const NAMED: [Wake; 5] = [
        Wake::Frozen,
        Wake::DynamicInflow(DynamicInflowModel::PittPeters),
        Wake::QuasiSteady,
        Wake::DynamicInflow(DynamicInflowModel::PittPetersLinearized),
        Wake::DynamicInflow(DynamicInflowModel::Oye),
    ];

    /// The name files, JSON and the command line use: `frozen`, `dynamic`
    /// (Pitt–Peters), `quasi-steady`, `dynamic-linearized`, `oye`,
    /// `oye-two-time-constant`.
    pub const fn name(self) -> &'static str {
        match self {
            Wake::Frozen => "frozen",
            Wake::QuasiSteady => "quasi-steady",
            Wake::DynamicInflow(m) => match m {
                DynamicInflowModel::PittPeters => "dynamic",
                DynamicInflowModel::PittPetersLinearized => "dynamic-linearized",
                DynamicInflowModel::Oye => "oye",
                DynamicInflowModel::OyeTwoTimeConstant { .. } => "oye-two-time-constant",
            },
        }
    }
}

/// A name that is not one of a choice's names.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{choice} `{text}`: expected one of {expected}")]
pub struct UnknownName {
    /// The choice (`induction layout`, `wake model`).
    pub choice: &'static str,
    /// The offending text.
    pub text: String,
    /// The accepted names, comma-separated.
    pub expected: String,
}

fn parse_named<T: Copy>(
    s: &str,
    all: &[T],
    name: impl Fn(T) -> &'static str,
    choice: &'static str,
) -> Result<T, UnknownName> {
    all.iter()
        .copied()
        .find(|&v| name(v) == s)
        .ok_or_else(|| UnknownName {
            choice,
            text: s.to_owned(),
            expected: all.iter().map(|&v| name(v)).collect::<Vec<_>>().join(", "),
        })
}

impl FromStr for InductionLayout {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_named(s, &Self::ALL, Self::name, "induction layout")
    }
}

impl FromStr for Wake {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_named(s, &Self::NAMED, Self::name, "wake model")
    }
}

impl fmt::Display for InductionLayout {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Wake {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Serialised by its [`Wake::name`] (a string, never the debug form).
impl serde::Serialize for Wake {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_distinct() {
        for w in Wake::NAMED {
            assert_eq!(w.name().parse::<Wake>().unwrap(), w);
        }
        for f in InductionFeedback::ALL {
            assert_eq!(f.name().parse::<InductionFeedback>().unwrap(), f);
            assert_eq!(
                serde_json::to_string(&f).unwrap(),
                format!("\"{}\"", f.name())
            );
        }
        for l in InductionLayout::ALL {
            assert_eq!(l.name().parse::<InductionLayout>().unwrap(), l);
            // serde's kebab-case name is the same name
            assert_eq!(
                serde_json::to_string(&l).unwrap(),
                format!("\"{}\"", l.name())
            );
        }
        let oye2 = Wake::DynamicInflow(DynamicInflowModel::OyeTwoTimeConstant {
            k: 0.6,
            uniform_radius_fraction: 0.7,
        });
        let mut names: Vec<_> = Wake::NAMED.iter().map(|w| w.name()).collect();
        names.push(oye2.name());
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), Wake::NAMED.len() + 1);
        assert_eq!(
            serde_json::to_string(&Wake::QuasiSteady).unwrap(),
            "\"quasi-steady\""
        );
    }

    #[test]
    fn unknown_name_lists_the_accepted_ones() {
        let e = "annulus".parse::<InductionLayout>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "induction layout `annulus`: expected one of uniform, annular"
        );
        assert!("QuasiSteady".parse::<Wake>().is_err());
    }
}
