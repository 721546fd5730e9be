//! The per-evaluation blade loads of a coupled derivative: one blade at an
//! azimuth with its current radii, elastic torsion and structural velocity,
//! no allocation (the steady solves are in the parent module).

use super::*;

/// The state of one blade for [`blade_loads`]: written by the caller (e.g. the
/// structure) before each evaluation; sized by [`BladeInput::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct BladeInput {
    /// Blade azimuth ψ, 0 = pointing up, increasing with rotation [rad].
    pub azimuth: f64,
    /// Current distance of each section from the rotor centre along x_B [m].
    pub radius: Vec<f64>,
    /// Elastic torsion of each section, added to twist and pitch, positive
    /// towards feather [rad].
    pub torsion: Vec<f64>,
    /// Velocity of each section's load point relative to the rotating blade
    /// frame (the structural motion; Ω × r is added here), blade-frame
    /// components [m/s]. Only the y_B and z_B components act (no radial flow).
    pub velocity: Vec<[f64; 3]>,
}

impl BladeInput {
    /// A rigid, undeflected blade at `azimuth`: model radii, no torsion or motion.
    pub fn new(model: &Model, azimuth: f64) -> Self {
        Self {
            azimuth,
            radius: model.sections().iter().map(|s| s.radius).collect(),
            torsion: vec![0.0; model.n_sections()],
            velocity: vec![[0.0; 3]; model.n_sections()],
        }
    }
}

/// The axial induction a [`blade_loads`] uses.
#[derive(Debug, Clone, Copy)]
pub enum AxialInduction<'a> {
    /// One value for every section (uniform model, e.g. a dynamic-inflow state).
    Uniform(f64),
    /// One value per section (annular model).
    PerSection(&'a [f64]),
}

impl<'a> AxialInduction<'a> {
    /// The induction elements `a` of a layout (a dynamic-inflow state's
    /// `x[..n]`): `a[0]` for the whole rotor, or one per section.
    ///
    /// # Panics
    /// If `a` is empty with [`InductionLayout::Uniform`] (a programming error).
    pub fn of(layout: InductionLayout, a: &'a [f64]) -> Self {
        match layout {
            InductionLayout::Uniform => AxialInduction::Uniform(a[0]),
            InductionLayout::Annular => AxialInduction::PerSection(a),
        }
    }
}

/// Knobs of [`blade_loads`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoadParams {
    /// Prandtl tip loss in the quasi-steady induction (a_qs, a′_qs) on/off.
    pub tip_loss: bool,
    /// Prandtl hub loss in the quasi-steady induction on/off.
    pub hub_loss: bool,
    /// Drag in the quasi-steady induction (a_qs, a′_qs and the uniform
    /// a_qs): true takes the section's whole normal and in-plane force,
    /// false their lift parts alone (AeroDyn's `AIDrag = TIDrag = False`);
    /// see [`SolveParams::drag_in_induction`]. The loads carry the drag either way.
    pub drag_in_induction: bool,
    /// Frame of the returned section force and moment.
    pub frame: LoadFrame,
}

/// One blade's totals from [`blade_loads`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeTotals {
    /// This blade's thrust along the shaft x_H [N].
    pub thrust: f64,
    /// This blade's torque about the shaft [N m].
    pub torque: f64,
    /// This blade's power torque·Ω [W].
    pub power: f64,
    /// Quasi-steady uniform induction implied by B × this blade's thrust (the
    /// rotor as B copies of this blade): C_T = B T/(½ρAV_ax²), inverted through
    /// C_T = 4a(1 − a) with Buhl's correction [-]. 0 at zero axial wind.
    pub a_qs_uniform: f64,
}

/// Section loads for given induction, geometry and motion: allocation-free,
/// for use inside a coupled derivative.
///
/// At each section the relative flow in the section plane is
/// U_n = V_n (1 − a) − ż, U_t = (Ω r cos β − V_t)(1 + a′) + ẏ, with V the free
/// stream in the blade frame (shear, yaw, tilt, cross-flow), (ẏ, ż) the
/// structural velocity; φ = atan2(U_n, U_t), α = φ − θ, θ = twist + pitch +
/// torsion. Lift ⟂ and drag ∥ to the relative flow act at the aerodynamic
/// centre; the moment is transferred to the load point. Also gives each
/// section's quasi-steady induction (a_qs, a′_qs) for dynamic inflow.
///
/// # Panics
/// If slice lengths do not match the model (a programming error).
pub fn blade_loads(
    model: &Model,
    data: &mut Data,
    op: &OperatingPoint,
    input: &BladeInput,
    a: AxialInduction<'_>,
    a_prime: &[f64],
    params: &LoadParams,
) -> BladeTotals {
    blade_loads_selected(
        model,
        data,
        op,
        input,
        a,
        a_prime,
        params,
        SectionInduction::All,
    )
}

/// Which sections of [`blade_loads_selected`] get their quasi-steady
/// induction (`a_qs`, `a_prime_qs`, `loss_factor` of [`SectionState`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SectionInduction {
    /// Every section (what [`blade_loads`] does).
    All,
    /// Only this section; the others get NaN in those three fields. The
    /// loads, the totals and `a_qs_uniform` do not depend on the choice
    /// (the Prandtl factors, two `exp` and two `acos` per section, are most
    /// of the cost of a section).
    Only(usize),
}

/// [`blade_loads`] computing the quasi-steady induction of the sections
/// `which` only (bit for bit the same values there, and the same loads and
/// totals): for a coupled derivative that needs the section induction of
/// none or one section (uniform induction), e.g. in a time-stepping loop.
#[allow(clippy::too_many_arguments)]
pub fn blade_loads_selected(
    model: &Model,
    data: &mut Data,
    op: &OperatingPoint,
    input: &BladeInput,
    a: AxialInduction<'_>,
    a_prime: &[f64],
    params: &LoadParams,
    which: SectionInduction,
) -> BladeTotals {
    blade_loads_corrected(
        model,
        data,
        op,
        input,
        a,
        a_prime,
        params,
        which,
        |_, _, _| None,
    )
}

/// A change of one section's polar look-up, from a section model the caller
/// runs (e.g. [`crate::unsteady`]): see [`blade_loads_corrected`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionCorrection {
    /// Angle of attack at which the polar is evaluated instead of the
    /// quarter-chord α (e.g. the 3/4-chord angle α₃/₄) [rad].
    pub alpha: f64,
    /// Added to the polar's lift coefficient (lift ⟂ W) [-].
    pub cl: f64,
    /// Added to the polar's moment coefficient about the aerodynamic
    /// centre, nose up [-].
    pub cm: f64,
}

/// [`blade_loads_selected`] with a per-section correction: before the polar
/// look-up `correct(i, W, α)` is called with section i's relative speed W
/// [m/s] and quarter-chord angle of attack α [rad]; `Some(c)` evaluates the
/// polar at `c.alpha` and adds `c.cl`, `c.cm`, `None` leaves the section
/// quasi-steady (bit for bit [`blade_loads_selected`]). The recorded
/// [`SectionState::alpha`] stays the quarter-chord α; `cl`, `cd`, `cm` are
/// the corrected coefficients, and the quasi-steady induction follows the
/// corrected loads. Allocation-free if `correct` is.
#[allow(clippy::too_many_arguments)]
pub fn blade_loads_corrected<C: FnMut(usize, f64, f64) -> Option<SectionCorrection>>(
    model: &Model,
    data: &mut Data,
    op: &OperatingPoint,
    input: &BladeInput,
    a: AxialInduction<'_>,
    a_prime: &[f64],
    params: &LoadParams,
    which: SectionInduction,
    mut correct: C,
) -> BladeTotals {
    let n = model.n_sections();
    assert!(
        data.sections.len() == n
            && input.radius.len() == n
            && input.torsion.len() == n
            && input.velocity.len() == n
            && a_prime.len() == n,
        "blade_loads: buffers must have one entry per section ({n})"
    );
    let a = match a {
        AxialInduction::PerSection(v) => {
            assert_eq!(v.len(), n, "blade_loads: one axial induction per section");
            AxialInduction::PerSection(&v[..n])
        }
        u => u,
    };
    // Every per-section slice re-sliced to n: the loop runs unchecked.
    let (radius, torsion, velocity) = (
        &input.radius[..n],
        &input.torsion[..n],
        &input.velocity[..n],
    );
    let a_prime = &a_prime[..n];
    let states = &mut data.sections[..n];
    let hints = &mut data.polar_hints[..n];
    let spec = model.spec();
    let frame = blade_frame(input.azimuth, spec.cone);
    let rho = spec.air_density;
    let b = spec.n_blades as f64;
    let (sb, cb) = spec.cone.sin_cos();
    let mut thrust = 0.0;
    // the thrust the uniform quasi-steady induction sees (lift alone without drag)
    let mut thrust_induction = 0.0;
    let mut torque = 0.0;
    // Without shear the free stream is the same at every radius.
    let uniform_stream =
        (op.shear_exponent == 0.0).then(|| free_stream_in_blade_frame(model, op, &frame, 0.0));
    for (i, sec) in model.sections()[..n].iter().enumerate() {
        let r = radius[i];
        let vel = velocity[i];
        let v = match uniform_stream {
            Some(v) => v,
            None => free_stream_in_blade_frame(model, op, &frame, r),
        };
        let ai = match a {
            AxialInduction::Uniform(x) => x,
            AxialInduction::PerSection(s) => s[i],
        };
        let api = a_prime[i];
        let omega_r = op.rotor_speed * r * cb;
        let u_n = v[2] * (1.0 - ai) - vel[2];
        let u_t = (omega_r - v[1]) * (1.0 + api) + vel[1];
        // |U| by a plain square root (speeds far from overflow), sin φ = U_n/|U|.
        let w = (u_n * u_n + u_t * u_t).sqrt();
        let (phi, sin_phi) = if w > 0.0 {
            (crate::polar::fast_atan2(u_n, u_t), u_n / w)
        } else {
            (0.0, 0.0)
        };
        let theta = sec.twist + op.pitch + torsion[i];
        // α wrapped once: for the look-up and the recorded state
        let alpha = crate::polar::wrap_angle(phi - theta);
        let coef = match correct(i, w, alpha) {
            None => model.section_polar(i).eval_hinted_wrapped(
                alpha,
                model.interpolation(),
                &mut hints[i],
            ),
            Some(c) => {
                let mut coef = model.section_polar(i).eval_hinted_wrapped(
                    crate::polar::wrap_angle(c.alpha),
                    model.interpolation(),
                    &mut hints[i],
                );
                coef.cl += c.cl;
                coef.cm += c.cm;
                coef
            }
        };
        let (fy, fz, mx) = section_forces(rho, sec, w, u_n, u_t, theta, &coef);
        // the forces the momentum balance sees: without drag, lift alone
        // (½ρW²c·cl along (sin φ, cos φ) in (y_B, z_B))
        let (fy_ind, fz_ind) = if params.drag_in_induction || !(w > 0.0) {
            (fy, fz)
        } else {
            let lift = 0.5 * rho * w * sec.chord * coef.cl;
            (lift * u_n, lift * u_t)
        };
        let ws = sec.span_weight;
        thrust += ws * fz * cb;
        thrust_induction += ws * fz_ind * cb;
        torque += ws * (r * cb * fy + mx * sb);
        let vn = v[2];
        let vt = omega_r - v[1];
        // quasi-steady induction of the annulus from its current loads
        let wanted = match which {
            SectionInduction::All => true,
            SectionInduction::Only(k) => k == i,
        };
        let (f, a_qs, ap_qs) = if !wanted {
            (f64::NAN, f64::NAN, f64::NAN)
        } else {
            let f = prandtl_loss(
                b,
                r,
                spec.tip_radius,
                spec.hub_radius,
                sin_phi,
                params.tip_loss,
                params.hub_loss,
            )
            .max(1e-6);
            let (a_qs, ap_qs) = if vn.abs() < SMALL_SPEED || r <= 0.0 {
                (0.0, 0.0)
            } else {
                let ct_loc = b * fz_ind / (rho * PI * r * vn * vn);
                let a_qs = induction_from_thrust_coefficient(ct_loc, f);
                let den = 4.0 * PI * rho * r * f * vn * (1.0 - ai) * vt;
                let ap_qs = if den.abs() > 1e-12 {
                    b * fy_ind / den
                } else {
                    0.0
                };
                (a_qs, ap_qs)
            };
            (f, a_qs, ap_qs)
        };
        let (force, moment) = match params.frame {
            LoadFrame::Blade => ([0.0, fy, fz], [mx, 0.0, 0.0]),
            LoadFrame::Chord => {
                let (st, ct) = theta.sin_cos();
                ([0.0, ct * fy - st * fz, st * fy + ct * fz], [mx, 0.0, 0.0])
            }
        };
        states[i] = SectionState {
            a: ai,
            a_prime: api,
            phi,
            alpha,
            theta,
            cl: coef.cl,
            cd: coef.cd,
            cm: coef.cm,
            relative_speed: w,
            loss_factor: f,
            v_normal: vn,
            v_tangential: vt + vel[1],
            force,
            moment,
            a_qs,
            a_prime_qs: ap_qs,
        };
    }
    let v_ax = op.axial_wind_speed(model);
    let a_qs_uniform = if v_ax.abs() < SMALL_SPEED {
        0.0
    } else {
        uniform_quasi_steady_induction(model, op, b * thrust_induction)
    };
    BladeTotals {
        thrust,
        torque,
        power: torque * op.rotor_speed,
        a_qs_uniform,
    }
}

/// The uniform axial induction implied by a rotor thrust `rotor_thrust` [N]:
/// C_T = T/(½ρAV_ax²) inverted through 4a(1 − a) with Buhl's correction (F = 1).
/// 0 at zero axial wind.
pub fn uniform_quasi_steady_induction(
    model: &Model,
    op: &OperatingPoint,
    rotor_thrust: f64,
) -> f64 {
    let v_ax = op.axial_wind_speed(model);
    if v_ax.abs() < SMALL_SPEED {
        return 0.0;
    }
    let ct = rotor_thrust / (0.5 * model.spec().air_density * model.rotor_area() * v_ax * v_ax);
    induction_from_thrust_coefficient(ct, 1.0)
}
