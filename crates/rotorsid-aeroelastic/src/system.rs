//! The coupled aero-elastic system: the super-element blade on a hub turning
//! at constant speed, BEM loads at strip-centre section points, and the
//! induction (frozen, a dynamic-inflow state, or quasi-steady).
//!
//! # State layout
//! `x = [q (n), q̇ (n), w (n_w)]`: the n hinge angles [rad] in the beam's DOF
//! order (per element: lag1, flap1, torsion, lag2, flap2), their rates
//! [rad/s] (the multibody second-order form, the reference study's state;
//! the Hamiltonian form's inertial momenta carry the large hub-induced part
//! b(q) ~ Ω J, which spoils finite-difference linearization), and, only with
//! [`Wake::DynamicInflow`](rotorsid_aero::Wake::DynamicInflow), the dynamic-inflow state of
//! `rotorsid_aero::dynamic_inflow` (`w[..n_el]` is the axial induction: one
//! value with uniform induction, one per section with annular induction).
//! Only with unsteady section aerodynamics ([`CouplingParams::unsteady`])
//! follow `u (2 n_s)`, the two lag states of `rotorsid_aero::unsteady` per
//! aerodynamic section, section-major `[x₁,₀, x₂,₀, x₁,₁, …]` [rad]:
//! `x = [q, q̇, w, u]`, so the quasi-steady layout is a prefix.
//!
//! # Unsteady attached flow
//! With [`CouplingParams::unsteady`] each section's polar is evaluated at
//! the 3/4-chord angle α₃/₄ = α + q c/(2W) (q = −θ̇ the chord's nose-up
//! rate from the carrying body's angular velocity relative to the hub,
//! exact: [`AeroelasticSystem::pitch_rates`]), the circulatory lift lags by
//! the two Jones poles (c_lα (α_E − α₃/₄)) and the non-circulatory lift and
//! moment of the pitch rate are added (ẇ₁/₄ = q W cos α, the chord frame's
//! turning). The structural accelerations in the added-mass terms (ż̈, ÿ̈
//! and q̇ of the apparent mass πρc²/4 and inertia) are dropped, so the ODE
//! stays explicit; their size against the blade's mass is in
//! `docs/theory.md`. α, W are the load point's (pitch axis), as
//! quasi-steadily. At the steady state the lag states sit at xᵢ = Aᵢ α and
//! the loads are the polar's to the bit.
//!
//! # Frames
//! Multibody hub frame (rotating): x downwind along the shaft, the blade at
//! azimuth 0 along z, rotation about +x, so the blade moves towards −y.
//! The aerodynamic blade frame B (x span, y direction of rotation, z
//! downwind) is, in hub components, x_B = (sin β, 0, cos β), y_B = (0, −1, 0),
//! z_B = (cos β, 0, −sin β) for cone β. Aerodynamic pitch θ (positive towards
//! feather, leading edge upwind) is the multibody root pitch −θ about the
//! blade axis, so every hinge axis turns with the blade.

use nalgebra::Vector3;
use rotorsid_aero::unsteady::{self, SectionConstants, SectionInput};
use rotorsid_aero::{
    AxialInduction, BladeInput, BladeTotals, InductionFeedback, InductionLayout,
    LoadFrame as AeroFrame, LoadParams, Model as AeroModel, OperatingPoint, SectionCorrection,
    SectionInduction, Wake, dynamic_inflow, uniform_quasi_steady_induction,
};
use rotorsid_integrate::System;
use rotorsid_multibody::superelement::{
    BeamLayout, BeamStation, SectionPoint, SuperelementParams, superelement_beam,
};
use rotorsid_multibody::{
    Data, Hub, Model, add_body_load, kinematics_second_order, second_order_rates,
    update_mass_matrix,
};

use crate::Error;
use crate::steady::SteadyState;
use rotorsid_blade::{Blade, StructuralTable, strip_centre_model};

/// Knobs of the coupling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingParams {
    /// Wake model.
    pub wake: Wake,
    /// Induction layout.
    pub induction: InductionLayout,
    /// Prandtl tip loss in the induction.
    pub tip_loss: bool,
    /// Prandtl hub loss in the induction.
    pub hub_loss: bool,
    /// Aerodynamic loads on (false: the structure alone).
    pub aerodynamics: bool,
    /// Section aerodynamics: `None` quasi-steady (the polar at the
    /// quarter-chord α), `Some(p)` unsteady attached flow with the indicial
    /// constants `p` (module docs, "Unsteady attached flow").
    pub unsteady: Option<unsteady::Params>,
    /// What drives the induction (dynamic inflow, quasi-steady wake):
    /// [`InductionFeedback::Collective`] B × this blade's loads (the
    /// reference's code), [`InductionFeedback::Single`] only this blade's
    /// load change (the others at the steady state; needs
    /// [`AeroelasticSystem::from_steady`]).
    pub feedback: InductionFeedback,
    /// Drag in the quasi-steady induction
    /// ([`rotorsid_aero::LoadParams::drag_in_induction`]).
    pub drag_in_induction: bool,
}

impl CouplingParams {
    /// The reference study's case: uniform induction, tip and hub loss,
    /// aerodynamics on and quasi-steady, drag in the induction, with the given wake.
    pub fn reference(wake: Wake) -> Self {
        Self {
            wake,
            induction: InductionLayout::Uniform,
            tip_loss: true,
            hub_loss: true,
            aerodynamics: true,
            unsteady: None,
            feedback: InductionFeedback::Collective,
            drag_in_induction: true,
        }
    }
}

/// Knobs of the structural model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StructureParams {
    /// Number of equal super-elements (3 gives the reference study's 15 DOF).
    pub n_elements: usize,
    /// Dummy-body mass between lag and flap hinges, fraction of the element mass.
    pub dummy_mass_fraction: f64,
}

impl StructureParams {
    /// 3 elements, dummy mass fraction 1e-6.
    pub const REFERENCE: StructureParams = StructureParams {
        n_elements: 3,
        dummy_mass_fraction: 1e-6,
    };
}

/// The multibody beam stations of a structural table with its root at
/// `root_radius` (section inertias: x flapwise, y edgewise in multibody's
/// blade frame, so `jx` = the edge inertia, `jy` = the flap inertia).
pub fn beam_stations(table: &StructuralTable, root_radius: f64) -> Vec<BeamStation> {
    table
        .stations()
        .iter()
        .map(|s| BeamStation {
            radius: root_radius + s.span_m,
            mass_per_length: s.mass_per_length_kg_m,
            ei_flap: s.ei_flap_nm2,
            ei_edge: s.ei_edge_nm2,
            gj: s.gj_nm2,
            jx: s.edge_inertia_kg_m,
            jy: s.flap_inertia_kg_m,
            cg_x: 0.0,
            cg_y: 0.0,
        })
        .collect()
}

/// The super-element model of a table on a hub (gravity off).
pub fn structure_model(
    table: &StructuralTable,
    root_radius: f64,
    params: &StructureParams,
    hub: Hub,
    sections: &[SectionPoint],
) -> Result<(Model, BeamLayout), Error> {
    let stations = beam_stations(table, root_radius);
    let se = SuperelementParams {
        root_radius,
        tip_radius: root_radius + table.length_m(),
        boundaries: None,
        n_elements: params.n_elements,
        dummy_mass_fraction: params.dummy_mass_fraction,
    };
    Ok(superelement_beam(
        hub,
        Vector3::zeros(),
        &stations,
        &se,
        sections,
    )?)
}

/// The immutable coupled model at one operating point.
#[derive(Debug, Clone)]
pub struct AeroelasticModel {
    /// Blade name.
    pub blade: String,
    /// The structure (hub speed = rotor speed, root pitch = −θ, cone).
    pub structure: Model,
    /// Where the DOFs and hinge points are.
    pub layout: BeamLayout,
    /// The strip-centre aerodynamic model ([`strip_centre_model`]).
    pub aero: AeroModel,
    /// Wind speed, rotor speed, pitch.
    pub op: OperatingPoint,
    /// Coupling knobs.
    pub coupling: CouplingParams,
    /// The unsteady section model (with [`CouplingParams::unsteady`]): one
    /// section per aerodynamic section, constants from [`attached_line`].
    pub unsteady: Option<unsteady::Model>,
    /// Structural knobs.
    pub structure_params: StructureParams,
    /// Point index of each aerodynamic section.
    pub(crate) section_points: Vec<usize>,
    /// Body carrying each aerodynamic section (None: clamped root piece).
    pub(crate) section_bodies: Vec<Option<usize>>,
    /// Point indices of the hinge points and the tip, root to tip.
    pub hinge_points: Vec<usize>,
    /// Aerodynamic blade frame B in multibody hub components: x, y, z.
    pub(crate) frame: [Vector3<f64>; 3],
    /// Structural damping ratio of every non-rotating mode (the blade's
    /// [`Blade::structural_damping`]) [-].
    pub structural_damping_ratio: f64,
    /// Structural damping matrix C of the hinge rates (n × n, row-major)
    /// [N m s/rad] ([`crate::damping::structural_damping_matrix`]); empty
    /// when the ratio is 0.
    pub structural_damping: Vec<f64>,
}

impl AeroelasticModel {
    /// Build the coupled model of `blade` at `op` (`OperatingPoint::axial`).
    pub fn new(
        blade: &Blade,
        op: OperatingPoint,
        coupling: CouplingParams,
        structure: StructureParams,
    ) -> Result<Self, Error> {
        if !(op.wind_speed.is_finite()
            && op.rotor_speed.is_finite()
            && op.pitch.is_finite()
            && op.wind_speed >= 0.0)
        {
            return Err(Error::Operating(format!(
                "wind speed {} m/s, rotor speed {} rad/s and pitch {} rad must be finite, wind >= 0",
                op.wind_speed, op.rotor_speed, op.pitch
            )));
        }
        if op.shear_exponent != 0.0 || op.yaw != 0.0 || op.crossflow != [0.0, 0.0] {
            return Err(Error::Operating(
                "only uniform axial wind is supported (no shear, yaw or cross-flow)".into(),
            ));
        }
        if blade.aero.spec().tilt != 0.0 {
            return Err(Error::Operating("shaft tilt is not supported".into()));
        }
        let aero = strip_centre_model(&blade.aero)?;
        let cone = aero.spec().cone;
        let mut hub = Hub::spinning(op.rotor_speed);
        hub.cone = cone;
        hub.pitch = -op.pitch;
        let points: Vec<SectionPoint> = aero
            .sections()
            .iter()
            .enumerate()
            .map(|(i, s)| SectionPoint {
                name: format!("aero{i}"),
                radius: s.radius,
                offset_x: 0.0,
                offset_y: 0.0,
            })
            .collect();
        let (model, layout) = structure_model(
            &blade.structure,
            blade.root_radius(),
            &structure,
            hub,
            &points,
        )?;
        let section_points: Vec<usize> = points
            .iter()
            .map(|p| model.point_index(&p.name).expect("section point exists"))
            .collect();
        let section_bodies = section_points
            .iter()
            .map(|&k| model.points()[k].body)
            .collect();
        let hinge_points = layout
            .hinge_points
            .iter()
            .map(|n| model.point_index(n).expect("hinge point exists"))
            .collect();
        let unsteady = match coupling.unsteady {
            Some(p) => {
                let sections = (0..aero.n_sections())
                    .map(|i| attached_line(&aero, i))
                    .collect();
                Some(unsteady::Model::new(sections, p)?)
            }
            None => None,
        };
        let (sb, cb) = cone.sin_cos();
        let structural_damping =
            crate::damping::structural_damping_matrix(&model, blade.structural_damping)?;
        Ok(Self {
            blade: blade.name.clone(),
            structural_damping_ratio: blade.structural_damping,
            structural_damping,
            structure: model,
            layout,
            aero,
            op,
            coupling,
            unsteady,
            structure_params: structure,
            section_points,
            section_bodies,
            hinge_points,
            frame: [
                Vector3::new(sb, 0.0, cb),
                Vector3::new(0.0, -1.0, 0.0),
                Vector3::new(cb, 0.0, -sb),
            ],
        })
    }

    /// Number of hinge DOFs n.
    pub fn n_dof(&self) -> usize {
        self.structure.n_dof()
    }

    /// Number of induction elements (1 uniform, sections annular).
    pub fn n_induction(&self) -> usize {
        dynamic_inflow::n_elements(&self.aero, self.coupling.induction)
    }

    /// Length of the inflow part of the state (0 unless dynamic inflow).
    pub fn n_inflow_state(&self) -> usize {
        match self.coupling.wake {
            Wake::DynamicInflow(m) => {
                dynamic_inflow::state_dim(&self.aero, &m, self.coupling.induction)
            }
            _ => 0,
        }
    }

    /// Length of the unsteady part of the state (0 unless unsteady).
    pub fn n_unsteady_state(&self) -> usize {
        self.unsteady.as_ref().map_or(0, unsteady::Model::state_dim)
    }

    /// State dimension 2n + n_w + n_u.
    pub fn state_dim(&self) -> usize {
        2 * self.n_dof() + self.n_inflow_state() + self.n_unsteady_state()
    }

    /// Index of the aerodynamic section nearest to `fraction`·R.
    pub fn section_near(&self, fraction: f64) -> usize {
        let r = fraction * self.aero.tip_radius();
        let mut best = 0;
        for (i, s) in self.aero.sections().iter().enumerate() {
            if (s.radius - r).abs() < (self.aero.sections()[best].radius - r).abs() {
                best = i;
            }
        }
        best
    }
}

impl AeroelasticModel {
    /// The reference study's model of `blade` at `op` with `wake`:
    /// [`CouplingParams::reference`] and [`StructureParams::REFERENCE`].
    pub fn reference(blade: &Blade, op: OperatingPoint, wake: Wake) -> Result<Self, Error> {
        Self::new(
            blade,
            op,
            CouplingParams::reference(wake),
            StructureParams::REFERENCE,
        )
    }
}

/// The attached-flow line of section `i`'s polar for the unsteady model:
/// [`SectionConstants::from_polar`] over −5°…5°; a polar without a positive
/// slope there (a cylinder at the root) gets slope 0 (no circulatory lag).
pub fn attached_line(aero: &AeroModel, i: usize) -> SectionConstants {
    let chord = aero.sections()[i].chord;
    let (lo, hi) = (-5.0_f64.to_radians(), 5.0_f64.to_radians());
    SectionConstants::from_polar(chord, aero.section_polar(i), aero.interpolation(), lo, hi)
        .unwrap_or(SectionConstants {
            chord,
            lift_slope: 0.0,
            zero_lift_angle: 0.0,
        })
}

/// Where the induction of an evaluation comes from.
#[derive(Clone, Copy)]
enum Source<'x> {
    Fixed,
    State(&'x [f64]),
    QuasiSteady,
}

/// The coupled system (implements [`System`]); every buffer preallocated.
#[derive(Debug, Clone)]
pub struct AeroelasticSystem<'m> {
    model: &'m AeroelasticModel,
    /// Multibody scratch (kinematics of the last evaluation).
    pub mb: Data,
    /// Aerodynamic scratch (section states of the last evaluation).
    pub aero: rotorsid_aero::Data,
    input: BladeInput,
    /// Induction used when frozen, and the warm start of the quasi-steady solve.
    pub(crate) induction: Vec<f64>,
    /// Tangential induction per section (frozen) [-].
    pub(crate) a_prime: Vec<f64>,
    a_qs: Vec<f64>,
    qs: [Vec<f64>; 4],
    /// Sections whose quasi-steady induction the loads compute: all with
    /// annular induction, else only the one nearest 75 % R (the recorded
    /// a′ channel); [`AeroelasticSystem::static_residual`] asks for all.
    section_induction: SectionInduction,
    /// The blade frame B in inertial components at the last evaluation.
    axes_inertial: [Vector3<f64>; 3],
    /// Totals of the last evaluation (one blade).
    pub totals: BladeTotals,
    /// Nose-up pitch rate q = −θ̇ of each section's chord [rad/s] (filled
    /// only with unsteady aerodynamics).
    pitch_rate: Vec<f64>,
    /// d/dt of the unsteady lag states of the last evaluation.
    du: Vec<f64>,
    /// With [`InductionFeedback::Single`], what the B − 1 other blades keep:
    /// the steady blade thrust [N] (uniform, `[T₀, 1]`) or each annulus's
    /// steady local thrust coefficient and loss factor `[C_T,0, F₀]` (annular).
    steady_thrust: Option<Vec<[f64; 2]>>,
}

impl<'m> AeroelasticSystem<'m> {
    /// A system with the given frozen (or initial) induction: `induction` has
    /// [`AeroelasticModel::n_induction`] entries, `a_prime` one per section.
    pub fn new(model: &'m AeroelasticModel, induction: &[f64], a_prime: &[f64]) -> Self {
        assert_eq!(induction.len(), model.n_induction(), "induction length");
        assert_eq!(a_prime.len(), model.aero.n_sections(), "a_prime length");
        let ne = model.n_induction();
        Self {
            model,
            mb: Data::new(&model.structure),
            aero: rotorsid_aero::Data::new(&model.aero),
            input: BladeInput::new(&model.aero, 0.0),
            induction: induction.to_vec(),
            a_prime: a_prime.to_vec(),
            a_qs: vec![0.0; ne],
            qs: [vec![0.0; ne], vec![0.0; ne], vec![0.0; ne], vec![0.0; ne]],
            section_induction: match model.coupling.induction {
                InductionLayout::Annular => SectionInduction::All,
                InductionLayout::Uniform => SectionInduction::Only(model.section_near(0.75)),
            },
            axes_inertial: model.frame,
            totals: BladeTotals {
                thrust: 0.0,
                torque: 0.0,
                power: 0.0,
                a_qs_uniform: 0.0,
            },
            pitch_rate: vec![0.0; model.aero.n_sections()],
            du: vec![0.0; model.n_unsteady_state()],
            steady_thrust: None,
        }
    }

    /// A system at `steady` (its induction and a′), with the steady loads
    /// that [`InductionFeedback::Single`] keeps on the other blades.
    pub fn from_steady(model: &'m AeroelasticModel, steady: &SteadyState) -> Self {
        let mut sys = Self::new(model, &steady.induction, &steady.a_prime);
        if model.coupling.feedback == InductionFeedback::Single && model.coupling.aerodynamics {
            let n = model.n_dof();
            let mut qp = vec![0.0; 2 * n];
            let mut dqp = vec![0.0; 2 * n];
            qp[..n].copy_from_slice(&steady.q);
            sys.structure_rates(0.0, &qp, Source::Fixed, None, &mut dqp);
            sys.steady_thrust = Some(match model.coupling.induction {
                InductionLayout::Uniform => vec![[sys.totals.thrust, 1.0]],
                InductionLayout::Annular => (0..model.aero.n_sections())
                    .map(|i| {
                        [
                            sys.annulus_thrust_coefficient(i),
                            sys.aero.sections[i].loss_factor,
                        ]
                    })
                    .collect(),
            });
        }
        sys
    }

    /// Nose-up pitch rate q = −θ̇ [rad/s] of each section's chord at the
    /// last evaluation (unsteady aerodynamics only; zeros otherwise).
    pub fn pitch_rates(&self) -> &[f64] {
        &self.pitch_rate
    }

    /// The model.
    pub fn model(&self) -> &'m AeroelasticModel {
        self.model
    }

    /// The frozen induction (or the last quasi-steady solution).
    pub fn induction(&self) -> &[f64] {
        &self.induction
    }

    /// The frozen tangential induction per section.
    pub fn a_prime(&self) -> &[f64] {
        &self.a_prime
    }

    /// The quasi-steady induction implied by the last evaluation's loads
    /// (one entry per induction element).
    pub fn quasi_steady_induction(&self) -> &[f64] {
        &self.a_qs
    }

    /// Section geometry and motion from the multibody kinematics.
    fn fill_input(&mut self, t: f64) {
        let m = self.model;
        let [xb, yb, zb] = m.frame;
        self.input.azimuth = m.structure.hub().azimuth0 + m.op.rotor_speed * t;
        // The blade frame B in inertial components (the hub frame turns):
        // components along B are then dot products with inertial vectors.
        let h = *self.mb.hub_rotation();
        let (xi, yi, zi) = (h * xb, h * yb, h * zb);
        self.axes_inertial = [xi, yi, zi];
        let w0 = self.mb.hub_angular_velocity();
        let rates = m.unsteady.is_some();
        // Sections on the same body share its torsion: computed once per body.
        let mut last: Option<(usize, f64, f64)> = None;
        // per-section slices re-sliced to ns: the loop runs unchecked
        let ns = m.section_points.len();
        let (points, bodies) = (&m.section_points[..ns], &m.section_bodies[..ns]);
        let radius = &mut self.input.radius[..ns];
        let velocity = &mut self.input.velocity[..ns];
        let torsion = &mut self.input.torsion[..ns];
        let pitch_rate = &mut self.pitch_rate[..ns];
        for i in 0..ns {
            let k = points[i];
            let pos = *self.mb.point_position(k);
            radius[i] = pos.dot(&xi);
            match bodies[i] {
                Some(b) => {
                    // velocity relative to the rotating hub frame (hub centre fixed)
                    let v = self.mb.point_velocity(k) - w0.cross(&pos);
                    velocity[i] = [v.dot(&xi), v.dot(&yi), v.dot(&zi)];
                    let (tor, rate) = match last {
                        Some((lb, tor, rate)) if lb == b => (tor, rate),
                        _ => {
                            // the body's −y axis (chord line towards the
                            // leading edge): θ = atan2(−e·z_B, e·y_B)
                            let c1 = self.mb.body_rotation(b).column(1);
                            let (u, v) = (c1.dot(&zi), -c1.dot(&yi));
                            let theta = rotorsid_aero::polar::fast_atan2(u, v);
                            // θ̇ exactly: ċ₁ = ω_b × c₁ while y_B, z_B turn with
                            // the hub, so d(c₁·e)/dt = ((ω_b − ω_h) × c₁)·e
                            let rate = if rates {
                                let dc = (self.mb.body_angular_velocity(b) - w0).cross(&c1);
                                let (du, dv) = (dc.dot(&zi), -dc.dot(&yi));
                                -(v * du - u * dv) / (u * u + v * v)
                            } else {
                                0.0
                            };
                            let mut tor = theta - m.op.pitch;
                            if tor > std::f64::consts::PI {
                                tor -= 2.0 * std::f64::consts::PI;
                            } else if tor < -std::f64::consts::PI {
                                tor += 2.0 * std::f64::consts::PI;
                            }
                            last = Some((b, tor, rate));
                            (tor, rate)
                        }
                    };
                    torsion[i] = tor;
                    pitch_rate[i] = rate;
                }
                None => {
                    velocity[i] = [0.0; 3];
                    torsion[i] = 0.0;
                    pitch_rate[i] = 0.0;
                }
            }
        }
    }

    /// Loads with induction `a`; with `lag` (the unsteady states) the
    /// unsteady section model corrects the polar and writes its state
    /// derivative into `self.du`.
    fn loads_with(&mut self, a: &[f64], lag: Option<&[f64]>) -> BladeTotals {
        let m = self.model;
        let ind = AxialInduction::of(m.coupling.induction, a);
        let params = LoadParams {
            tip_loss: m.coupling.tip_loss,
            hub_loss: m.coupling.hub_loss,
            drag_in_induction: m.coupling.drag_in_induction,
            frame: AeroFrame::Blade,
        };
        // the unsteady section model when on (None: the polar at α, bit for
        // bit blade_loads_selected)
        let lagged = m.unsteady.as_ref().zip(lag);
        let (du, rates) = (&mut self.du, &self.pitch_rate);
        let totals = rotorsid_aero::blade_loads_corrected(
            &m.aero,
            &mut self.aero,
            &m.op,
            &self.input,
            ind,
            &self.a_prime,
            &params,
            self.section_induction,
            |i, w, alpha| {
                let (um, xu) = lagged?;
                let q = rates[i];
                let input = SectionInput {
                    speed: w,
                    alpha,
                    normal_velocity_rate: q * w * alpha.cos(),
                    pitch_rate: q,
                    pitch_acceleration: 0.0,
                };
                let j = unsteady::STATES_PER_SECTION * i;
                let (o, d) = unsteady::section_evaluate(
                    &um.sections()[i],
                    um.params(),
                    &input,
                    [xu[j], xu[j + 1]],
                );
                du[j] = d[0];
                du[j + 1] = d[1];
                Some(SectionCorrection {
                    alpha: o.alpha_34,
                    cl: o.cl_lag + o.cl_added_mass,
                    cm: o.cm_added_mass,
                })
            },
        );
        let b = m.aero.n_blades() as f64;
        match (m.coupling.induction, &self.steady_thrust) {
            (InductionLayout::Uniform, None) => self.a_qs[0] = totals.a_qs_uniform,
            (InductionLayout::Annular, None) => {
                for (q, s) in self.a_qs.iter_mut().zip(&self.aero.sections) {
                    *q = s.a_qs;
                }
            }
            (InductionLayout::Uniform, Some(t0)) => {
                let rotor = (b - 1.0) * t0[0][0] + totals.thrust;
                self.a_qs[0] = uniform_quasi_steady_induction(&m.aero, &m.op, rotor);
            }
            (InductionLayout::Annular, Some(_)) => {
                // the annulus balance of blade_loads, its thrust coefficient
                // and loss factor the mean over B − 1 steady blades and this one
                for i in 0..self.a_qs.len() {
                    let [ct0, f0] = self.steady_thrust.as_ref().map_or([0.0; 2], |t| t[i]);
                    let ct = ((b - 1.0) * ct0 + self.annulus_thrust_coefficient(i)) / b;
                    let f = ((b - 1.0) * f0 + self.aero.sections[i].loss_factor) / b;
                    self.a_qs[i] = if self.aero.sections[i].v_normal.abs()
                        < rotorsid_aero::bem::SMALL_SPEED
                        || self.input.radius[i] <= 0.0
                    {
                        0.0
                    } else {
                        rotorsid_aero::momentum::induction_from_thrust_coefficient(ct, f)
                    };
                }
            }
        }
        totals
    }

    /// Section i's local thrust coefficient B f_z/(ρπ r V_n²) at the last
    /// evaluation (the annulus momentum balance of `blade_loads`), 0 where
    /// that balance has no induction (V_n ≈ 0 or r ≤ 0).
    fn annulus_thrust_coefficient(&self, i: usize) -> f64 {
        let m = self.model;
        let s = &self.aero.sections[i];
        let r = self.input.radius[i];
        let vn = s.v_normal;
        if vn.abs() < rotorsid_aero::bem::SMALL_SPEED || r <= 0.0 {
            return 0.0;
        }
        let b = m.aero.n_blades() as f64;
        b * s.force[2] / (m.aero.spec().air_density * std::f64::consts::PI * r * vn * vn)
    }

    /// Secant iteration per element on a = a_qs(a), from the stored warm start.
    fn solve_quasi_steady(&mut self, lag: Option<&[f64]>) -> BladeTotals {
        let ne = self.induction.len();
        let [a0, g0, a1, g1] = std::mem::take(&mut self.qs);
        let (mut a0, mut g0, mut a1, mut g1) = (a0, g0, a1, g1);
        a0.copy_from_slice(&self.induction);
        let t = self.loads_with(&a0, lag);
        let mut totals = t;
        for i in 0..ne {
            g0[i] = self.a_qs[i] - a0[i];
            a1[i] = self.a_qs[i];
        }
        for _ in 0..40 {
            totals = self.loads_with(&a1, lag);
            let mut worst = 0.0_f64;
            for i in 0..ne {
                g1[i] = self.a_qs[i] - a1[i];
                worst = worst.max(g1[i].abs());
            }
            if worst < 1e-13 {
                break;
            }
            for i in 0..ne {
                let d = g1[i] - g0[i];
                let next = if d.abs() > 1e-300 {
                    a1[i] - g1[i] * (a1[i] - a0[i]) / d
                } else {
                    a1[i] + g1[i]
                };
                a0[i] = a1[i];
                g0[i] = g1[i];
                a1[i] = next;
            }
        }
        self.induction.copy_from_slice(&a1);
        self.qs = [a0, g0, a1, g1];
        totals
    }

    /// Kinematics at `(t, [q, q̇])`, loads from the induction `source` (and
    /// the unsteady lag states `lag`, whose rates go to `self.du`),
    /// structural rates `[q̇, q̈]` into `dqp` (2n entries).
    fn structure_rates(
        &mut self,
        t: f64,
        qp: &[f64],
        source: Source<'_>,
        lag: Option<&[f64]>,
        dqp: &mut [f64],
    ) {
        let m = self.model;
        kinematics_second_order(&m.structure, &mut self.mb, t, qp);
        let n = m.n_dof();
        crate::damping::add_damping_forces(
            &m.structural_damping,
            &qp[n..2 * n],
            self.mb.generalized_force_mut(),
        );
        if m.coupling.aerodynamics {
            self.fill_input(t);
            let totals = match source {
                Source::Fixed => {
                    let a = std::mem::take(&mut self.induction);
                    let t = self.loads_with(&a, lag);
                    self.induction = a;
                    t
                }
                Source::State(a) => self.loads_with(a, lag),
                Source::QuasiSteady => self.solve_quasi_steady(lag),
            };
            self.totals = totals;
            // section loads in inertial components, on the carrying bodies
            // (sections on the clamped root piece do no work)
            let [xi, yi, zi] = self.axes_inertial;
            let ns = m.section_points.len();
            let (points, bodies) = (&m.section_points[..ns], &m.section_bodies[..ns]);
            let states = &self.aero.sections[..ns];
            for (i, sec) in m.aero.sections()[..ns].iter().enumerate() {
                let Some(b) = bodies[i] else {
                    continue;
                };
                let s = &states[i];
                let w = sec.span_weight;
                let f = (yi * s.force[1] + zi * s.force[2]) * w;
                let mo = xi * (s.moment[0] * w);
                let x = *self.mb.point_position(points[i]);
                add_body_load(&mut self.mb, b, &x, &f, &mo);
            }
        }
        second_order_rates(&m.structure, &mut self.mb, dqp);
    }

    /// Static residual at rest in the rotating frame (q̇ = 0) with the
    /// induction `induction` and tangential induction `a_prime` frozen:
    /// `force` (n) = M q̈ [N m], `ind` (n_el) = a_qs − a, `ind_prime`
    /// (sections) = a′_qs − a′. Uses the caller's `qp` (2n) and `dqp` (2n) scratch.
    pub(crate) fn static_residual(
        &mut self,
        q: &[f64],
        qp: &mut [f64],
        dqp: &mut [f64],
        force: &mut [f64],
        ind: &mut [f64],
        ind_prime: &mut [f64],
    ) {
        let m = self.model;
        let n = m.n_dof();
        qp[..n].copy_from_slice(q);
        qp[n..].iter_mut().for_each(|v| *v = 0.0);
        // every section's a′_qs is wanted here
        let selection = std::mem::replace(&mut self.section_induction, SectionInduction::All);
        // quasi-steady sections: the unsteady states' steady values give the polar
        self.structure_rates(0.0, qp, Source::Fixed, None, dqp);
        self.section_induction = selection;
        update_mass_matrix(&m.structure, &mut self.mb);
        let mm = self.mb.mass_matrix();
        for (i, f) in force.iter_mut().enumerate() {
            *f = (0..n).map(|j| mm[i * n + j] * dqp[n + j]).sum();
        }
        for i in 0..ind.len() {
            ind[i] = self.a_qs[i] - self.induction[i];
        }
        for (i, r) in ind_prime.iter_mut().enumerate() {
            *r = self.aero.sections[i].a_prime_qs - self.a_prime[i];
        }
    }
}

impl System for AeroelasticSystem<'_> {
    fn dim(&self) -> usize {
        self.model.state_dim()
    }

    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        let m = self.model;
        assert!(
            m.coupling.feedback == InductionFeedback::Collective
                || !m.coupling.aerodynamics
                || self.steady_thrust.is_some(),
            "single induction feedback needs AeroelasticSystem::from_steady"
        );
        let n2 = 2 * m.n_dof();
        let nu = m.n_unsteady_state();
        let nx = x.len() - nu;
        let (x, lag) = x.split_at(nx);
        let lag = (nu > 0 && m.coupling.aerodynamics).then_some(lag);
        let (dxdt, du) = dxdt.split_at_mut(nx);
        let (dqp, dw) = dxdt.split_at_mut(n2);
        match m.coupling.wake {
            Wake::Frozen => self.structure_rates(t, &x[..n2], Source::Fixed, lag, dqp),
            Wake::QuasiSteady => self.structure_rates(t, &x[..n2], Source::QuasiSteady, lag, dqp),
            Wake::DynamicInflow(model) => {
                let ne = m.n_induction();
                let w = &x[n2..];
                self.structure_rates(t, &x[..n2], Source::State(&w[..ne]), lag, dqp);
                if m.coupling.aerodynamics {
                    dynamic_inflow::derivative(
                        &m.aero,
                        &model,
                        m.coupling.induction,
                        m.op.wind_speed,
                        &self.a_qs,
                        w,
                        dw,
                    );
                } else {
                    dw.iter_mut().for_each(|v| *v = 0.0);
                }
            }
        }
        if lag.is_some() {
            du.copy_from_slice(&self.du);
        } else {
            du.iter_mut().for_each(|v| *v = 0.0);
        }
    }
}
