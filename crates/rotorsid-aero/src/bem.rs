//! Blade-element momentum: section loads from velocities, the steady solves
//! (uniform, annular after Ning 2014, frozen) and the allocation-free
//! per-evaluation loads used inside a coupled derivative.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::Error;
use crate::choice::InductionLayout;
use crate::momentum::{brent, induction_from_thrust_coefficient, prandtl_loss, thrust_coefficient};
use crate::polar::{Coefficients, Interpolation, Polar};
use crate::rotor::{
    BladeFrame, Model, OperatingPoint, Section, blade_frame, free_stream_in_blade_frame,
};

/// Below this a velocity component counts as zero [m/s].
pub const SMALL_SPEED: f64 = 1e-6;
const PHI_EPS: f64 = 1e-6;

mod coupling;
pub use coupling::{
    AxialInduction, BladeInput, BladeTotals, LoadParams, SectionCorrection, SectionInduction,
    blade_loads, blade_loads_corrected, blade_loads_selected, uniform_quasi_steady_induction,
};

/// How the induction of a steady solve is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InductionModel {
    /// Solved by momentum balance in the given layout:
    /// [`InductionLayout::Uniform`] finds one axial induction a for the whole
    /// rotor from the rotor thrust balance C_T = 4a(1 − a) (Buhl above a = 0.4)
    /// and a′ per section from the torque balance (the reference study's model);
    /// [`InductionLayout::Annular`] finds a and a′ per annulus with Prandtl
    /// losses and Buhl's correction, as a 1-D residual in the inflow angle
    /// (Ning 2014).
    Momentum(InductionLayout),
    /// The induction already in [`Data`] (`sections[i].a`, `.a_prime`) is kept
    /// (frozen wake).
    Frozen,
}

impl From<InductionLayout> for InductionModel {
    fn from(layout: InductionLayout) -> Self {
        InductionModel::Momentum(layout)
    }
}

/// Knobs of a steady solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveParams {
    /// Induction model.
    pub induction: InductionModel,
    /// Prandtl tip loss on/off.
    pub tip_loss: bool,
    /// Prandtl hub loss on/off.
    pub hub_loss: bool,
    /// Tolerance of the inflow angle φ [rad].
    pub phi_tolerance: f64,
    /// Tolerance of the uniform axial induction [-].
    pub induction_tolerance: f64,
    /// Iteration cap of each Brent solve.
    pub max_iterations: usize,
    /// Points per quadrant of the bracket search in φ (≥ 2).
    pub bracket_points: usize,
    /// Blade azimuths averaged for rotor totals when the inflow is not
    /// axisymmetric (shear, yaw, cross-flow or tilt); ≥ 1. Axisymmetric inflow uses 1.
    pub n_azimuth: usize,
    /// Drag in the momentum balance of the induction (AeroDyn's `AIDrag` and
    /// `TIDrag` together): true puts c_n = c_l cos φ + c_d sin φ and
    /// c_t = c_l sin φ − c_d cos φ into a and a′ (Ning 2014, rotorsid's
    /// default); false uses the lift alone, c_l cos φ and c_l sin φ, as
    /// AeroDyn's defaults (`AIDrag = TIDrag = False`) do. The loads carry
    /// the drag either way.
    pub drag_in_induction: bool,
}

impl SolveParams {
    /// Tight tolerances suited to tests and the CLI: φ to 1e-10 rad, uniform a to
    /// 1e-10, 100 iterations, 10 bracket points per quadrant, 8 azimuths.
    pub fn tight(induction: impl Into<InductionModel>, tip_loss: bool, hub_loss: bool) -> Self {
        Self {
            induction: induction.into(),
            tip_loss,
            hub_loss,
            phi_tolerance: 1e-10,
            induction_tolerance: 1e-10,
            max_iterations: 100,
            bracket_points: 10,
            n_azimuth: 8,
            drag_in_induction: true,
        }
    }

    /// The same knobs with drag in the induction on or off
    /// ([`SolveParams::drag_in_induction`]).
    pub fn with_drag_in_induction(self, drag_in_induction: bool) -> Self {
        Self {
            drag_in_induction,
            ..self
        }
    }
}

/// Everything computed for one section (per unit span where it is a load).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct SectionState {
    /// Axial induction factor a used [-].
    pub a: f64,
    /// Tangential induction factor a′ used [-].
    pub a_prime: f64,
    /// Inflow angle φ between the relative flow and the rotor plane [rad].
    pub phi: f64,
    /// Angle of attack α = φ − θ [rad].
    pub alpha: f64,
    /// Section angle θ = twist + pitch + torsion, positive towards feather [rad].
    pub theta: f64,
    /// Lift coefficient [-].
    pub cl: f64,
    /// Drag coefficient [-].
    pub cd: f64,
    /// Moment coefficient about the aerodynamic centre [-].
    pub cm: f64,
    /// Relative flow speed W in the section plane [m/s].
    pub relative_speed: f64,
    /// Prandtl loss factor F (1 when losses are off) [-].
    pub loss_factor: f64,
    /// Free-stream component along z_B, normal to the rotor plane [m/s].
    pub v_normal: f64,
    /// Relative in-plane speed without induction, Ω r cos β − V·y_B + ẏ [m/s].
    pub v_tangential: f64,
    /// Aerodynamic force per unit span at the load point [N/m], in the frame of
    /// the computation ([`LoadFrame`]; blade frame for the steady solves).
    pub force: [f64; 3],
    /// Aerodynamic moment per unit span about the load point [N m/m], same frame.
    pub moment: [f64; 3],
    /// Quasi-steady axial induction implied by this section's current thrust,
    /// taken as the thrust of B blades like this one (annulus momentum with
    /// Buhl and the loss factor) [-]. NaN for sections that
    /// [`blade_loads_selected`] skipped (also `a_prime_qs`, `loss_factor`).
    pub a_qs: f64,
    /// Quasi-steady tangential induction implied by this section's current
    /// torque [-].
    pub a_prime_qs: f64,
}

/// Scratch and outputs of every computation on one model.
#[derive(Debug, Clone)]
pub struct Data {
    /// Per-section results, root to tip.
    pub sections: Vec<SectionState>,
    /// Per section, the polar table interval of the last [`blade_loads`]
    /// (the bracket hint of [`crate::Polar::eval_hinted`]).
    polar_hints: Vec<usize>,
}

impl Data {
    /// Buffers for `model` (all zero: zero induction).
    pub fn new(model: &Model) -> Self {
        Self {
            sections: vec![SectionState::default(); model.n_sections()],
            polar_hints: vec![0; model.n_sections()],
        }
    }
}

/// Rotor totals of a steady solve.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RotorSummary {
    /// Rotor thrust along the shaft x_H [N].
    pub thrust: f64,
    /// Aerodynamic torque about the shaft [N m].
    pub torque: f64,
    /// Aerodynamic power torque·Ω [W].
    pub power: f64,
    /// Power coefficient P/(½ρAV³) with the hub-height wind speed (0 at zero wind) [-].
    pub cp: f64,
    /// Thrust coefficient T/(½ρAV²) (0 at zero wind) [-].
    pub ct: f64,
    /// Rotor axial induction: the uniform a, or the annulus-area-weighted mean
    /// Σ a r w / Σ r w of the per-section a [-].
    pub axial_induction: f64,
    /// Root-finding iterations (summed over sections and, for uniform, the outer loop).
    pub iterations: usize,
    /// Sections (over all azimuths) whose φ residual had no bracket and that were
    /// evaluated without induction (never happens in a regular annular solve).
    pub sections_without_root: usize,
}

/// The frame section loads are returned in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadFrame {
    /// The rotating, unpitched blade frame B (x span, y rotation direction, z downwind).
    Blade,
    /// The section's chord frame C (turned by θ about x_B; y_C towards the leading edge).
    Chord,
}

/// Geometry and inflow of one section for the residuals.
struct Ctx<'a> {
    polar: &'a Polar,
    interp: Interpolation,
    n_blades: f64,
    r: f64,
    tip_r: f64,
    hub_r: f64,
    sigma_p: f64,
    theta: f64,
    vx: f64,
    vy: f64,
    tip: bool,
    hub: bool,
    /// Drag in the induction's force coefficients.
    drag: bool,
}

#[derive(Debug, Clone, Copy)]
struct Eval {
    residual: f64,
    a: f64,
    ap: f64,
}

impl Ctx<'_> {
    fn coef(&self, phi: f64) -> Coefficients {
        self.polar.eval(phi - self.theta, self.interp)
    }

    /// The drag coefficient the induction sees (0 with drag left out).
    fn induction_cd(&self, coef: &Coefficients) -> f64 {
        if self.drag { coef.cd } else { 0.0 }
    }

    fn loss(&self, sphi: f64) -> f64 {
        // floored so that k, k′ stay finite at the hub or tip radius itself
        prandtl_loss(
            self.n_blades,
            self.r,
            self.tip_r,
            self.hub_r,
            sphi,
            self.tip,
            self.hub,
        )
        .max(1e-6)
    }

    /// Ning's residual with a and a′ from blade-element momentum (annular).
    fn ning(&self, phi: f64) -> Eval {
        let (sphi, cphi) = phi.sin_cos();
        let coef = self.coef(phi);
        let cd = self.induction_cd(&coef);
        let cn = coef.cl * cphi + cd * sphi;
        let ct = coef.cl * sphi - cd * cphi;
        let f = self.loss(sphi);
        let mut k = cn * self.sigma_p / (4.0 * f * sphi * sphi);
        let kp = ct * self.sigma_p / (4.0 * f * sphi * cphi);
        if phi < 0.0 {
            k = -k;
        }
        if (k + 1.0).abs() < 1e-6 {
            // state of Vx = 0: any non-zero residual
            return Eval {
                residual: 1.0,
                a: 0.0,
                ap: 0.0,
            };
        }
        // a and 1 − a, the latter computed without cancellation (at φ → 0, k → ∞
        // and a → 1: 1 − a from a rounded a could change sign and fake a root)
        let (a, one_minus_a) = if k <= 2.0 / 3.0 {
            (k / (1.0 + k), 1.0 / (1.0 + k))
        } else {
            let g1 = 2.0 * f * k - (10.0 / 9.0 - f);
            let g2 = (2.0 * f * k - f * (4.0 / 3.0 - f)).max(0.0);
            let g3 = 2.0 * f * k - (25.0 / 9.0 - 2.0 * f);
            if g3.abs() < 1e-6 {
                let x = 1.0 / (2.0 * g2.sqrt());
                (1.0 - x, x)
            } else {
                // g3 − g1 = F − 15/9
                ((g1 - g2.sqrt()) / g3, (g2.sqrt() + f - 15.0 / 9.0) / g3)
            }
        };
        let (kp, ap) = self.tangential(kp);
        let one_minus_a = if one_minus_a.abs() < 1e-300 {
            1e-300
        } else {
            one_minus_a
        };
        let residual = sphi / one_minus_a - self.vx / self.vy * cphi * (1.0 - kp);
        Eval { residual, a, ap }
    }

    /// κ′ with the sign of the in-plane flow V_x, and a′ = κ′/(1 − κ′)
    /// (capped at 1e12 where κ′ → 1).
    fn tangential(&self, kp: f64) -> (f64, f64) {
        let kp = if self.vx < 0.0 { -kp } else { kp };
        let ap = if (1.0 - kp).abs() < 1e-12 {
            1e12
        } else {
            kp / (1.0 - kp)
        };
        (kp, ap)
    }

    /// Residual at a given axial induction `a` (uniform model): a′ from the
    /// section torque balance, tan φ = Vx(1 − a)/(Vy(1 + a′)).
    fn fixed_a(&self, a: f64, phi: f64) -> Eval {
        let (sphi, cphi) = phi.sin_cos();
        let coef = self.coef(phi);
        let ct = coef.cl * sphi - self.induction_cd(&coef) * cphi;
        let f = self.loss(sphi);
        let kp = ct * self.sigma_p / (4.0 * f * sphi * cphi);
        let (kp, ap) = self.tangential(kp);
        let residual = sphi / (1.0 - a) - self.vx / self.vy * cphi * (1.0 - kp);
        Eval { residual, a, ap }
    }
}

/// The bracket search order of the quadrants of φ for the signs of Vx, Vy
/// (after CCBlade, Ning 2021): the physical root of a turbine lies in (0, π/2].
fn quadrant_order(vx: f64, vy: f64) -> [(f64, f64, bool); 3] {
    let q1 = (PHI_EPS, FRAC_PI_2, false);
    let q2 = (-FRAC_PI_2, -PHI_EPS, true);
    let q3 = (FRAC_PI_2, PI - PHI_EPS, false);
    let q4 = (-PI + PHI_EPS, -FRAC_PI_2, true);
    match (vx > 0.0, vy > 0.0) {
        (true, true) => [q1, q2, q3],
        (false, true) => [q2, q1, q4],
        (true, false) => [q3, q4, q1],
        (false, false) => [q4, q3, q2],
    }
}

/// Find φ with `res(φ) = 0`: the first sign change on a grid of each quadrant
/// in turn, then Brent. `None` if no quadrant has a sign change.
fn solve_phi<F: FnMut(f64) -> f64>(
    mut res: F,
    vx: f64,
    vy: f64,
    params: &SolveParams,
    iterations: &mut usize,
) -> Option<f64> {
    let npts = params.bracket_points.max(2);
    for (lo, hi, backward) in quadrant_order(vx, vy) {
        let x_at = |j: usize| {
            let t = j as f64 / (npts - 1) as f64;
            if backward {
                hi - t * (hi - lo)
            } else {
                lo + t * (hi - lo)
            }
        };
        let mut x0 = x_at(0);
        let mut f0 = res(x0);
        *iterations += 1;
        for j in 1..npts {
            let x1 = x_at(j);
            let f1 = res(x1);
            *iterations += 1;
            if f0 == 0.0 {
                return Some(x0);
            }
            if f0 * f1 <= 0.0 {
                let root = brent(
                    &mut res,
                    x0,
                    x1,
                    f0,
                    f1,
                    params.phi_tolerance,
                    params.max_iterations,
                );
                *iterations += root.iterations;
                return Some(root.x);
            }
            x0 = x1;
            f0 = f1;
        }
    }
    None
}

/// Section force (y_B, z_B) per unit span and moment about x_B at the load
/// point of section `sec` (its chord, aerodynamic centre and load point).
#[inline]
fn section_forces(
    rho: f64,
    sec: &Section,
    w: f64,
    u_n: f64,
    u_t: f64,
    theta: f64,
    coef: &Coefficients,
) -> (f64, f64, f64) {
    let chord = sec.chord;
    let ac_minus_lp = sec.aero_centre - sec.load_point;
    let q = 0.5 * rho * w * w;
    let (fy, fz) = if w > 0.0 {
        // lift ⟂ to the relative flow, drag along it
        let (sn, cs) = (u_n / w, u_t / w);
        (
            q * chord * (coef.cl * sn - coef.cd * cs),
            q * chord * (coef.cl * cs + coef.cd * sn),
        )
    } else {
        (0.0, 0.0)
    };
    // aerodynamic centre relative to the load point: d·e_TE, e_TE = (−cos θ, sin θ) in (y_B, z_B)
    let d = ac_minus_lp * chord;
    let mut mx = q * chord * chord * coef.cm;
    if d != 0.0 {
        // (no lever arm, no transfer moment: sin θ, cos θ not needed)
        let (st, ct) = theta.sin_cos();
        let (ry, rz) = (-d * ct, d * st);
        mx = mx + ry * fz - rz * fy;
    }
    (fy, fz, mx)
}

/// Everything about one section that does not depend on the induction.
struct SectionInflow {
    v_normal: f64,
    v_tangential: f64,
}

fn section_inflow(
    model: &Model,
    op: &OperatingPoint,
    frame: &BladeFrame,
    radius: f64,
    velocity: [f64; 3],
) -> SectionInflow {
    let v = free_stream_in_blade_frame(model, op, frame, radius);
    let cone = model.spec().cone;
    SectionInflow {
        v_normal: v[2] - velocity[2],
        v_tangential: op.rotor_speed * radius * cone.cos() - v[1] + velocity[1],
    }
}

struct Totals {
    thrust: f64,
    torque: f64,
}

/// Accumulate one blade's thrust and torque from section states (blade frame).
fn blade_totals(model: &Model, data: &Data) -> Totals {
    let (sb, cb) = model.spec().cone.sin_cos();
    let mut t = Totals {
        thrust: 0.0,
        torque: 0.0,
    };
    for (sec, st) in model.sections().iter().zip(&data.sections) {
        let w = sec.span_weight;
        t.thrust += w * (st.force[0] * sb + st.force[2] * cb);
        t.torque += w * (sec.radius * cb * st.force[1] + st.moment[0] * sb);
    }
    t
}

fn check_params(params: &SolveParams) -> Result<(), Error> {
    if !(params.phi_tolerance > 0.0 && params.induction_tolerance > 0.0) {
        return Err(Error::InvalidParams(format!(
            "tolerances must be > 0 (phi {}, induction {})",
            params.phi_tolerance, params.induction_tolerance
        )));
    }
    if params.max_iterations == 0 || params.bracket_points < 2 || params.n_azimuth == 0 {
        return Err(Error::InvalidParams(format!(
            "max_iterations {} >= 1, bracket_points {} >= 2, n_azimuth {} >= 1 needed",
            params.max_iterations, params.bracket_points, params.n_azimuth
        )));
    }
    Ok(())
}

fn check_op(op: &OperatingPoint) -> Result<(), Error> {
    for (what, v) in [
        ("wind_speed", op.wind_speed),
        ("rotor_speed", op.rotor_speed),
        ("pitch", op.pitch),
        ("shear_exponent", op.shear_exponent),
        ("yaw", op.yaw),
        ("crossflow_y", op.crossflow[0]),
        ("crossflow_z", op.crossflow[1]),
    ] {
        if !v.is_finite() {
            return Err(Error::InvalidParams(format!(
                "operating point: {what} = {v}"
            )));
        }
    }
    Ok(())
}

/// Which induction the rigid-blade evaluation uses at one section.
#[derive(Clone, Copy)]
enum Mode {
    Annular,
    FixedA(f64),
    Frozen,
}

/// Solve (or evaluate) every section of one rigid blade at `azimuth`, writing
/// `data`; returns the blade thrust and torque. Rigid: model radii and twists,
/// no structural velocity.
fn rigid_blade(
    model: &Model,
    data: &mut Data,
    op: &OperatingPoint,
    params: &SolveParams,
    azimuth: f64,
    mode: Mode,
    iterations: &mut usize,
    without_root: &mut usize,
) -> Totals {
    let spec = model.spec();
    let frame = blade_frame(azimuth, spec.cone);
    let rho = spec.air_density;
    let b = spec.n_blades as f64;
    for (i, sec) in model.sections().iter().enumerate() {
        let inflow = section_inflow(model, op, &frame, sec.radius, [0.0; 3]);
        let (vx, vy) = (inflow.v_normal, inflow.v_tangential);
        let theta = sec.twist + op.pitch;
        let ctx = Ctx {
            polar: model.section_polar(i),
            interp: model.interpolation(),
            n_blades: b,
            r: sec.radius,
            tip_r: spec.tip_radius,
            hub_r: spec.hub_radius,
            sigma_p: b * sec.chord / (2.0 * PI * sec.radius),
            theta,
            vx,
            vy,
            tip: params.tip_loss,
            hub: params.hub_loss,
            drag: params.drag_in_induction,
        };
        let st = &mut data.sections[i];
        // induction (a, a′) and inflow angle
        // hover / parked: the momentum balance is undefined; evaluate without
        // induction (uniform keeps its a on the normal component)
        let degenerate = vx.abs() < SMALL_SPEED || vy.abs() < SMALL_SPEED;
        let (a, ap) = match mode {
            Mode::Frozen => (st.a, st.a_prime),
            Mode::Annular if degenerate => (0.0, 0.0),
            Mode::FixedA(a) if degenerate => (a, 0.0),
            Mode::Annular => {
                match solve_phi(|phi| ctx.ning(phi).residual, vx, vy, params, iterations) {
                    Some(phi) => {
                        let e = ctx.ning(phi);
                        (e.a, e.ap)
                    }
                    None => {
                        *without_root += 1;
                        (0.0, 0.0)
                    }
                }
            }
            Mode::FixedA(a) => {
                match solve_phi(
                    |phi| ctx.fixed_a(a, phi).residual,
                    vx,
                    vy,
                    params,
                    iterations,
                ) {
                    Some(phi) => (a, ctx.fixed_a(a, phi).ap),
                    None => {
                        *without_root += 1;
                        (a, 0.0)
                    }
                }
            }
        };
        let u_n = vx * (1.0 - a);
        let u_t = vy * (1.0 + ap);
        let w = u_n.hypot(u_t);
        let phi = if w > 0.0 { u_n.atan2(u_t) } else { 0.0 };
        let coef = ctx.coef(phi);
        let (fy, fz, mx) = section_forces(rho, sec, w, u_n, u_t, theta, &coef);
        *st = SectionState {
            a,
            a_prime: ap,
            phi,
            alpha: crate::polar::wrap_angle(phi - theta),
            theta,
            cl: coef.cl,
            cd: coef.cd,
            cm: coef.cm,
            relative_speed: w,
            loss_factor: ctx.loss(phi.sin()),
            v_normal: vx,
            v_tangential: vy,
            force: [0.0, fy, fz],
            moment: [mx, 0.0, 0.0],
            a_qs: a,
            a_prime_qs: ap,
        };
    }
    blade_totals(model, data)
}

fn azimuths(model: &Model, op: &OperatingPoint, params: &SolveParams) -> usize {
    if op.is_axisymmetric(model) {
        1
    } else {
        params.n_azimuth
    }
}

/// Steady BEM solve of the rigid rotor at `op`: fills `data.sections` (for the
/// blade at azimuth 0, pointing up) and returns the rotor totals. With
/// non-axisymmetric inflow each azimuth is solved as a local quasi-steady
/// state and the totals are B × the mean over `n_azimuth` blade positions.
///
/// Annular induction always converges (bracketed Brent in φ). Uniform
/// induction reports a missing root as [`Error::UniformNotConverged`].
pub fn bem_solve(
    model: &Model,
    data: &mut Data,
    op: &OperatingPoint,
    params: &SolveParams,
) -> Result<RotorSummary, Error> {
    check_params(params)?;
    check_op(op)?;
    assert_eq!(
        data.sections.len(),
        model.n_sections(),
        "bem_solve: Data made for another model"
    );
    let n_az = azimuths(model, op, params);
    let b = model.n_blades() as f64;
    let mut iterations = 0;
    let mut without_root = 0;
    // B × mean over azimuths, azimuth 0 last so that `data` holds it
    let run = |data: &mut Data, mode: Mode, iterations: &mut usize, without_root: &mut usize| {
        let mut thrust = 0.0;
        let mut torque = 0.0;
        for j in (0..n_az).rev() {
            let az = 2.0 * PI * j as f64 / n_az as f64;
            let t = rigid_blade(model, data, op, params, az, mode, iterations, without_root);
            thrust += t.thrust;
            torque += t.torque;
        }
        (b * thrust / n_az as f64, b * torque / n_az as f64)
    };
    let v_ax = op.axial_wind_speed(model);
    let q_area = 0.5 * model.spec().air_density * model.rotor_area();
    let mut uniform_a = None;
    let (thrust, torque) = match params.induction {
        InductionModel::Momentum(InductionLayout::Annular) => {
            run(data, Mode::Annular, &mut iterations, &mut without_root)
        }
        InductionModel::Frozen => run(data, Mode::Frozen, &mut iterations, &mut without_root),
        InductionModel::Momentum(InductionLayout::Uniform) => {
            let a = if v_ax.abs() < SMALL_SPEED {
                0.0
            } else {
                let denom = q_area * v_ax * v_ax;
                let mut g = |a: f64, it: &mut usize, wr: &mut usize| {
                    let (t, _) = run(data, Mode::FixedA(a), it, wr);
                    t / denom - thrust_coefficient(a, 1.0)
                };
                let mut wr_scan = 0;
                // scan the physical branch first, then negative induction
                // (C_T,blade falls and C_T,momentum rises with a: one root is usual)
                let grid_up = [0.0, 0.5, 0.99];
                let grid_down = [0.0, -0.1, -0.2, -0.35, -0.5];
                let mut bracket = None;
                let mut best = (f64::INFINITY, 0.0);
                'scan: for grid in [&grid_up[..], &grid_down[..]] {
                    let mut a0 = grid[0];
                    let mut g0 = g(a0, &mut iterations, &mut wr_scan);
                    if g0.abs() < best.0 {
                        best = (g0.abs(), a0);
                    }
                    for &a1 in &grid[1..] {
                        let g1 = g(a1, &mut iterations, &mut wr_scan);
                        if g1.abs() < best.0 {
                            best = (g1.abs(), a1);
                        }
                        if g0 * g1 <= 0.0 {
                            bracket = Some((a0, a1, g0, g1));
                            break 'scan;
                        }
                        a0 = a1;
                        g0 = g1;
                    }
                }
                let Some((a0, a1, g0, g1)) = bracket else {
                    return Err(Error::UniformNotConverged {
                        a: best.1,
                        residual: best.0,
                        iterations,
                    });
                };
                let mut wr = 0;
                let mut it_inner = 0;
                let root = brent(
                    |a| g(a, &mut it_inner, &mut wr),
                    a0,
                    a1,
                    g0,
                    g1,
                    params.induction_tolerance,
                    params.max_iterations,
                );
                iterations += it_inner + root.iterations;
                if !root.converged {
                    return Err(Error::UniformNotConverged {
                        a: root.x,
                        residual: root.fx,
                        iterations,
                    });
                }
                root.x
            };
            uniform_a = Some(a);
            run(data, Mode::FixedA(a), &mut iterations, &mut without_root)
        }
    };
    let power = torque * op.rotor_speed;
    let v = op.wind_speed;
    let (cp, ct) = if v.abs() < SMALL_SPEED {
        (0.0, 0.0)
    } else {
        (power / (q_area * v * v * v), thrust / (q_area * v * v))
    };
    let axial_induction = uniform_a.unwrap_or_else(|| area_weighted_induction(model, data));
    // Finite inputs so large that ½ρW²c or T·Ω overflow would give NaN:
    // refuse them rather than pass a NaN on.
    for (what, value) in [
        ("thrust", thrust),
        ("torque", torque),
        ("power", power),
        ("C_P", cp),
        ("C_T", ct),
        ("axial induction", axial_induction),
    ] {
        if !value.is_finite() {
            return Err(Error::InvalidParams(format!(
                "operating point out of range (wind {} m/s, rotor speed {} rad/s, pitch {} rad): \
                 {what} is {value}",
                op.wind_speed, op.rotor_speed, op.pitch
            )));
        }
    }
    Ok(RotorSummary {
        thrust,
        torque,
        power,
        cp,
        ct,
        axial_induction,
        iterations,
        sections_without_root: without_root,
    })
}

/// Annulus-area-weighted mean of the per-section axial induction,
/// Σ aᵢ rᵢ wᵢ / Σ rᵢ wᵢ (wᵢ the span weights).
pub fn area_weighted_induction(model: &Model, data: &Data) -> f64 {
    let mut num = 0.0;
    let mut den = 0.0;
    for (sec, st) in model.sections().iter().zip(&data.sections) {
        num += st.a * sec.radius * sec.span_weight;
        den += sec.radius * sec.span_weight;
    }
    if den > 0.0 { num / den } else { 0.0 }
}
