//! `rotorsid-aero`: blade-element momentum (BEM) aerodynamics — polars,
//! uniform and annular induction, rotational induction and dynamic inflow.
//!
//! # The one concept
//! A blade section of chord c at radius r sees a relative flow W made of the
//! free stream reduced by the axial induction a, the rotation increased by the
//! tangential induction a′, and the section's own motion:
//!
//! U_n = V_n (1 − a) − ż,  U_t = (Ω r cos β − V_t)(1 + a′) + ẏ,
//! φ = atan2(U_n, U_t),  α = φ − θ,
//!
//! and carries lift L = ½ρW²c·cl(α) ⟂ W, drag D = ½ρW²c·cd(α) ∥ W and the
//! moment M = ½ρW²c²·cm(α). Momentum theory closes the loop: per annulus
//! (annular induction) dT = 4πrρV²F a(1 − a) dr (Buhl's correction above
//! a = 0.4) and dQ = 4πr³ρVΩF a′(1 − a) dr, or for the whole rotor (uniform
//! induction) C_T = 4a(1 − a). The structural velocity (ẏ, ż) in U_n, U_t is
//! what gives a coupled structure its aerodynamic damping. Equations and
//! references: `docs/theory.md`, section "Aerodynamics (rotorsid-aero)".
//!
//! # Main types and functions
//! - [`Polar`]: cl, cd, cm against α; [`Polar::from_csv_str`] (`alpha_deg,cl,cd,cm`),
//!   [`Polar::from_aerodyn_str`] (OpenFAST AeroDyn v15, CRLF allowed),
//!   [`Polar::eval`] (linear or monotone cubic), [`blend`] (by thickness),
//!   [`viterna_extend`] (to ±180°).
//! - [`RotorBuilder`] → [`Model`] (immutable, validated: blades, hub and tip
//!   radius, cone, tilt, air density, sections and their polars); [`Data`]
//!   (every per-section buffer, allocated once by [`Data::new`]).
//! - [`InductionLayout`] (uniform or annular induction) and [`Wake`] (frozen,
//!   dynamic inflow, quasi-steady): the modelling choices, one type each, with
//!   the names files and JSON use ([`choice`]).
//! - [`bem_solve`]: the steady rigid rotor with [`InductionModel::Momentum`] in
//!   either layout (annular: Ning 2014, a bracketed 1-D residual in φ, never a
//!   fixed point) or [`InductionModel::Frozen`]; returns a [`RotorSummary`].
//! - [`blade_loads`]: allocation-free loads of one blade for a given induction,
//!   geometry (radius, elastic torsion) and structural velocity, with each
//!   section's quasi-steady induction a_qs — the call a coupled RK4 derivative makes;
//!   [`blade_loads_selected`] computes that induction for the sections a caller
//!   needs only (the Prandtl factors are most of a section's cost), the polar
//!   look-up is hinted ([`Polar::eval_hinted`], bit for bit [`Polar::eval`]) and
//!   the inflow angle uses [`polar::fast_atan2`] (within 2 ulp of `atan2`).
//! - [`dynamic_inflow`]: the induction as a continuous state, τ da/dt = a_qs − a
//!   (Pitt–Peters/Johnson, Øye, Øye's two-time-constant filter), with
//!   [`dynamic_inflow::derivative`] for the same RK4 as the structure.
//! - [`unsteady`]: unsteady attached-flow section aerodynamics as states
//!   (Wagner's indicial response by Jones' two-pole approximation, driven by
//!   the 3/4-chord downwash, plus the added-mass lift and moment), with
//!   [`unsteady::derivative`] for the same RK4 and the exact Theodorsen and
//!   Wagner references in [`unsteady::theodorsen`].
//! - [`builtin`]: the NREL 5-MW and NM80 rigid rotors from embedded data.
//!
//! Frames (ground, hub, blade, chord) are defined in [`rotor`]'s module docs;
//! in short the blade frame has x along the span, y in the direction of
//! rotation (towards the leading edge) and z downwind.
//!
//! # Example: the NREL 5-MW rotor near its optimum
//! ```
//! use rotorsid_aero::{bem_solve, builtin, Data, InductionLayout, Interpolation,
//!     OperatingPoint, SolveParams};
//!
//! let model = builtin::nrel5mw(Interpolation::Linear).unwrap();
//! let mut data = Data::new(&model);
//! let omega = 7.55 * 8.0 / 63.0; // tip-speed ratio 7.55 at 8 m/s [rad/s]
//! let op = OperatingPoint::axial(8.0, omega, 0.0);
//! let params = SolveParams::tight(InductionLayout::Annular, true, true);
//! let rotor = bem_solve(&model, &mut data, &op, &params).unwrap();
//! assert!(rotor.cp > 0.45 && rotor.cp < 0.51, "C_P = {}", rotor.cp);
//! // per-section results: angle of attack, induction, loads per unit span
//! let tip = data.sections[15];
//! assert!(tip.a > 0.2 && tip.alpha.to_degrees().abs() < 10.0);
//! ```
//!
//! # External crates
//! - `thiserror`: the typed [`Error`] enum.
//! - `serde` (derive): [`RotorSummary`] and [`SectionState`] serialise, so
//!   front ends can write results (the CLI's JSON).

pub mod bem;
pub mod builtin;
pub mod choice;
pub mod error;
pub mod inflow;
pub mod momentum;
pub mod polar;
pub mod rotor;
pub mod unsteady;

/// Dynamic inflow (the module [`inflow`] under the name the docs use).
pub use inflow as dynamic_inflow;

pub use bem::{
    AxialInduction, BladeInput, BladeTotals, Data, InductionModel, LoadFrame, LoadParams,
    RotorSummary, SectionCorrection, SectionInduction, SectionState, SolveParams,
    area_weighted_induction, bem_solve, blade_loads, blade_loads_corrected, blade_loads_selected,
    uniform_quasi_steady_induction,
};
pub use choice::{InductionFeedback, InductionLayout, UnknownName, Wake};
pub use error::Error;
pub use polar::{Coefficients, Interpolation, Polar, ViternaParams, blend, viterna_extend};
pub use rotor::{
    BladeFrame, Model, OperatingPoint, RotorBuilder, RotorSpec, Section, SectionAirfoil,
    SectionSpec, blade_frame, free_stream_in_blade_frame,
};
