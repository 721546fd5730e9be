//! The immutable rotor `Model` (blades, sections, polars), its validating
//! builder, the operating point, and the frames and free-stream kinematics.
//!
//! # Frames (all right-handed, orthonormal)
//! - **Ground frame G**: x_G horizontal, downwind when the yaw misalignment is
//!   zero; z_G vertical up; y_G = z_G × x_G (to the left looking downwind).
//! - **Hub frame H** (non-rotating): x_H along the rotor shaft, downwind; y_H = y_G;
//!   z_H ⟂ both, up-ish. The shaft tilt τ > 0 raises the upwind end of the shaft
//!   (the usual upwind-turbine tilt): x_H = (cos τ, 0, −sin τ)_G.
//! - **Blade frame B** (rotating with the blade, not pitched): the blade at
//!   azimuth ψ (ψ = 0 pointing up along z_H; the rotor turns about +x_H, i.e.
//!   clockwise seen from upwind) has the radial unit vector
//!   e_r = −sin ψ y_H + cos ψ z_H and the tangential e_t = x_H × e_r.
//!   With cone angle β (β > 0 tilts the blade downwind, like positive flap):
//!   x_B = cos β e_r + sin β x_H (along the span, outward),
//!   y_B = e_t (in the direction of rotation, towards the leading edge),
//!   z_B = x_B × y_B = cos β x_H − sin β e_r (downwind, the thrust direction).
//! - **Chord frame C** of a section: the blade frame turned about x_B by the
//!   section angle θ = twist + pitch + elastic torsion (positive towards feather,
//!   i.e. the leading edge turns upwind): y_C = cos θ y_B − sin θ z_B (along the
//!   chord towards the leading edge), z_C = sin θ y_B + cos θ z_B.

use std::f64::consts::PI;

use crate::Error;
use crate::polar::{Interpolation, Polar, blend};

/// Which airfoil a section uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SectionAirfoil {
    /// The `i`-th polar given to the builder (0-based).
    Index(usize),
    /// Relative thickness t/c [-]: the polar is interpolated linearly between the
    /// two builder polars whose thicknesses bracket it (clamped to the thinnest
    /// and thickest); every builder polar must then have a thickness.
    Thickness(f64),
}

/// A blade section as described (before validation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionSpec {
    /// Distance from the rotor centre along the (coned) blade axis x_B [m].
    pub radius: f64,
    /// Chord [m].
    pub chord: f64,
    /// Aerodynamic twist, positive towards feather (lowers α) [rad].
    pub twist: f64,
    /// The section's airfoil.
    pub airfoil: SectionAirfoil,
    /// Chordwise position of the aerodynamic centre (where lift and drag act and
    /// about which the polar's cm is given) from the leading edge [chord fraction],
    /// usually 0.25.
    pub aero_centre: f64,
    /// Chordwise position of the load point (where the force and moment are
    /// reported, e.g. the pitch or elastic axis) from the leading edge [chord fraction].
    pub load_point: f64,
}

/// Rotor-level description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorSpec {
    /// Number of blades [-].
    pub n_blades: usize,
    /// Hub (blade root) radius, the inner end of the annuli and the hub-loss radius [m].
    pub hub_radius: f64,
    /// Tip radius, the rotor radius R and the tip-loss radius [m].
    pub tip_radius: f64,
    /// Cone angle β, positive downwind [rad].
    pub cone: f64,
    /// Shaft tilt τ, positive raising the upwind end [rad].
    pub tilt: f64,
    /// Air density [kg/m³].
    pub air_density: f64,
    /// Hub height above ground [m]; needed only with a wind shear exponent.
    pub hub_height: Option<f64>,
}

/// A validated section.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Distance from the rotor centre along x_B [m].
    pub radius: f64,
    /// Chord [m].
    pub chord: f64,
    /// Twist, positive towards feather [rad].
    pub twist: f64,
    /// Index of the section's (possibly blended) polar in [`Model::polars`].
    pub polar: usize,
    /// Aerodynamic centre from the leading edge [chord fraction].
    pub aero_centre: f64,
    /// Load point from the leading edge [chord fraction].
    pub load_point: f64,
    /// Span length the section stands for in the load sums [m] (trapezoidal rule
    /// over the section radii unless given).
    pub span_weight: f64,
}

impl Section {
    /// The description this section is built from, with its polar as
    /// [`SectionAirfoil::Index`] into [`Model::polars`] (to rebuild a rotor
    /// from a model's polars and sections).
    pub fn spec(&self) -> SectionSpec {
        SectionSpec {
            radius: self.radius,
            chord: self.chord,
            twist: self.twist,
            airfoil: SectionAirfoil::Index(self.polar),
            aero_centre: self.aero_centre,
            load_point: self.load_point,
        }
    }
}

/// Validating builder of a [`Model`].
#[derive(Debug, Clone)]
pub struct RotorBuilder {
    spec: RotorSpec,
    interpolation: Interpolation,
    airfoils: Vec<Polar>,
    sections: Vec<SectionSpec>,
    span_weights: Option<Vec<f64>>,
}

/// Polars must reach ±180° within this [rad] (the FFA-W3 tables stop at ±179.909°).
pub const COVERAGE_TOLERANCE: f64 = PI / 180.0;

impl RotorBuilder {
    /// Start a rotor; `interpolation` is used for every polar look-up.
    pub fn new(spec: RotorSpec, interpolation: Interpolation) -> Self {
        Self {
            spec,
            interpolation,
            airfoils: Vec::new(),
            sections: Vec::new(),
            span_weights: None,
        }
    }

    /// Add an airfoil; its index is the number of airfoils added before it.
    pub fn airfoil(mut self, polar: Polar) -> Self {
        self.airfoils.push(polar);
        self
    }

    /// Add a section (radii must increase from section to section).
    pub fn section(mut self, section: SectionSpec) -> Self {
        self.sections.push(section);
        self
    }

    /// Give the span length [m] each section stands for in the load sums,
    /// instead of the trapezoidal rule over the section radii.
    pub fn span_weights(mut self, weights: Vec<f64>) -> Self {
        self.span_weights = Some(weights);
        self
    }

    /// Validate and build.
    pub fn build(self) -> Result<Model, Error> {
        let s = self.spec;
        let bad = |what: &str, value: f64, reason: &str| {
            Err(Error::InvalidRotor {
                what: what.into(),
                value,
                reason: reason.into(),
            })
        };
        if s.n_blades == 0 {
            return bad("n_blades", 0.0, "must be at least 1");
        }
        if !(s.hub_radius >= 0.0 && s.hub_radius.is_finite()) {
            return bad("hub_radius", s.hub_radius, "must be finite and >= 0");
        }
        if !(s.tip_radius > s.hub_radius && s.tip_radius.is_finite()) {
            return bad(
                "tip_radius",
                s.tip_radius,
                "must be finite and > hub_radius",
            );
        }
        if !(s.cone.abs() < 0.5 * PI) {
            return bad("cone", s.cone, "must be finite and within ±90°");
        }
        if !(s.tilt.abs() < 0.5 * PI) {
            return bad("tilt", s.tilt, "must be finite and within ±90°");
        }
        if !(s.air_density > 0.0 && s.air_density.is_finite()) {
            return bad("air_density", s.air_density, "must be finite and > 0");
        }
        if let Some(h) = s.hub_height
            && !(h > 0.0 && h.is_finite())
        {
            return bad("hub_height", h, "must be finite and > 0");
        }
        if self.airfoils.is_empty() {
            return bad("n_airfoils", 0.0, "need at least one polar");
        }
        for p in &self.airfoils {
            if !p.covers_full_circle(COVERAGE_TOLERANCE) {
                return Err(Error::RangeNotCovered {
                    name: p.name().to_string(),
                    alpha_min_deg: p.alpha()[0].to_degrees(),
                    alpha_max_deg: p.alpha().last().unwrap().to_degrees(),
                    needed_min_deg: -180.0,
                    needed_max_deg: 180.0,
                });
            }
        }
        let n = self.sections.len();
        if n == 0 {
            return bad("n_sections", 0.0, "need at least one section");
        }
        let sec_bad = |i: usize, what: &str, value: f64, reason: &str| {
            Err(Error::InvalidSection {
                section: i,
                what: what.into(),
                value,
                reason: reason.into(),
            })
        };
        for (i, sec) in self.sections.iter().enumerate() {
            if !(sec.radius >= s.hub_radius && sec.radius <= s.tip_radius) {
                return sec_bad(
                    i,
                    "radius",
                    sec.radius,
                    "must lie in [hub_radius, tip_radius]",
                );
            }
            if !(sec.radius > 0.0) {
                return sec_bad(i, "radius", sec.radius, "must be > 0");
            }
            if i > 0 && !(sec.radius > self.sections[i - 1].radius) {
                return sec_bad(i, "radius", sec.radius, "radii must increase strictly");
            }
            if !(sec.chord > 0.0 && sec.chord.is_finite()) {
                return sec_bad(i, "chord", sec.chord, "must be finite and > 0");
            }
            if !sec.twist.is_finite() {
                return sec_bad(i, "twist", sec.twist, "must be finite");
            }
            if !(sec.aero_centre.is_finite() && sec.load_point.is_finite()) {
                return sec_bad(i, "aero_centre/load_point", f64::NAN, "must be finite");
            }
        }
        let weights = match self.span_weights {
            Some(w) => {
                if w.len() != n {
                    return bad(
                        "span_weights.len",
                        w.len() as f64,
                        "must equal the number of sections",
                    );
                }
                for (i, &x) in w.iter().enumerate() {
                    if !(x >= 0.0 && x.is_finite()) {
                        return sec_bad(i, "span_weight", x, "must be finite and >= 0");
                    }
                }
                w
            }
            None => trapezoid_weights(&self.sections),
        };
        // resolve airfoils: builder polars first, then one blend per thickness section
        let mut polars = self.airfoils.clone();
        let mut by_thickness: Vec<(f64, usize)> = Vec::new();
        let mut sections = Vec::with_capacity(n);
        for (i, sec) in self.sections.iter().enumerate() {
            let polar = match sec.airfoil {
                SectionAirfoil::Index(k) => {
                    if k >= self.airfoils.len() {
                        return sec_bad(i, "airfoil index", k as f64, "no such airfoil");
                    }
                    k
                }
                SectionAirfoil::Thickness(t) => {
                    if !(t > 0.0 && t.is_finite()) {
                        return sec_bad(i, "thickness", t, "must be finite and > 0");
                    }
                    if by_thickness.is_empty() {
                        for (k, p) in self.airfoils.iter().enumerate() {
                            match p.thickness() {
                                Some(tk) => by_thickness.push((tk, k)),
                                None => {
                                    return sec_bad(
                                        i,
                                        "thickness",
                                        t,
                                        &format!(
                                            "airfoil `{}` has no thickness to interpolate by",
                                            p.name()
                                        ),
                                    );
                                }
                            }
                        }
                        by_thickness.sort_by(|x, y| x.0.total_cmp(&y.0));
                    }
                    let first = by_thickness[0];
                    let last = *by_thickness.last().unwrap();
                    if t <= first.0 {
                        first.1
                    } else if t >= last.0 {
                        last.1
                    } else {
                        let j = by_thickness.partition_point(|x| x.0 <= t);
                        let (t0, k0) = by_thickness[j - 1];
                        let (t1, k1) = by_thickness[j];
                        if t == t0 {
                            k0
                        } else {
                            let w = (t - t0) / (t1 - t0);
                            polars.push(blend(&self.airfoils[k0], &self.airfoils[k1], w));
                            polars.len() - 1
                        }
                    }
                }
            };
            sections.push(Section {
                radius: sec.radius,
                chord: sec.chord,
                twist: sec.twist,
                polar,
                aero_centre: sec.aero_centre,
                load_point: sec.load_point,
                span_weight: weights[i],
            });
        }
        Ok(Model {
            spec: s,
            interpolation: self.interpolation,
            polars,
            sections,
        })
    }
}

/// Trapezoidal-rule span weights over the section radii (end sections get half
/// their neighbouring interval; one section alone gets the whole blade).
fn trapezoid_weights(sections: &[SectionSpec]) -> Vec<f64> {
    let n = sections.len();
    if n == 1 {
        return vec![1.0];
    }
    (0..n)
        .map(|i| {
            let lo = if i == 0 {
                sections[0].radius
            } else {
                sections[i - 1].radius
            };
            let hi = if i == n - 1 {
                sections[n - 1].radius
            } else {
                sections[i + 1].radius
            };
            0.5 * (hi - lo)
        })
        .collect()
}

/// An immutable, validated rotor: blades, sections and their polars.
#[derive(Debug, Clone)]
pub struct Model {
    spec: RotorSpec,
    interpolation: Interpolation,
    polars: Vec<Polar>,
    sections: Vec<Section>,
}

impl Model {
    /// Rotor-level description.
    pub fn spec(&self) -> &RotorSpec {
        &self.spec
    }
    /// The sections, root to tip.
    pub fn sections(&self) -> &[Section] {
        &self.sections
    }
    /// Number of sections.
    pub fn n_sections(&self) -> usize {
        self.sections.len()
    }
    /// Number of blades.
    pub fn n_blades(&self) -> usize {
        self.spec.n_blades
    }
    /// Tip radius R [m].
    pub fn tip_radius(&self) -> f64 {
        self.spec.tip_radius
    }
    /// Rotor swept area π R² [m²].
    pub fn rotor_area(&self) -> f64 {
        PI * self.spec.tip_radius * self.spec.tip_radius
    }
    /// All polars: the builder's, then blends made for thickness sections.
    pub fn polars(&self) -> &[Polar] {
        &self.polars
    }
    /// The polar of section `i`.
    pub fn section_polar(&self, i: usize) -> &Polar {
        &self.polars[self.sections[i].polar]
    }
    /// The interpolation used in every polar look-up.
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }
}

/// Wind and rotor state of a computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Free-stream wind speed at hub height [m/s].
    pub wind_speed: f64,
    /// Rotor speed Ω about +x_H [rad/s].
    pub rotor_speed: f64,
    /// Collective blade pitch, positive towards feather [rad].
    pub pitch: f64,
    /// Power-law shear exponent of the wind profile V(h) = V (h/h_hub)^α [-].
    pub shear_exponent: f64,
    /// Yaw misalignment γ: the wind blows along (cos γ, sin γ, 0)_G [rad].
    pub yaw: f64,
    /// Extra uniform cross-flow in the rotor plane, (y_H, z_H) components [m/s].
    pub crossflow: [f64; 2],
}

impl OperatingPoint {
    /// Uniform axial inflow: no shear, no yaw, no cross-flow.
    pub fn axial(wind_speed: f64, rotor_speed: f64, pitch: f64) -> Self {
        Self {
            wind_speed,
            rotor_speed,
            pitch,
            shear_exponent: 0.0,
            yaw: 0.0,
            crossflow: [0.0, 0.0],
        }
    }

    /// Whether every blade position sees the same inflow (no shear, yaw,
    /// cross-flow or tilt), so that one blade stands for all.
    pub fn is_axisymmetric(&self, model: &Model) -> bool {
        self.shear_exponent == 0.0
            && self.yaw == 0.0
            && self.crossflow == [0.0, 0.0]
            && model.spec.tilt == 0.0
    }

    /// The free-stream component along the shaft at the hub, V cos γ cos τ [m/s]:
    /// the reference speed of the rotor momentum balance and of dynamic inflow.
    pub fn axial_wind_speed(&self, model: &Model) -> f64 {
        self.wind_speed * self.yaw.cos() * model.spec.tilt.cos()
    }
}

/// Unit vectors of the blade frame B expressed in the hub frame H.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeFrame {
    /// x_B: along the span, outward.
    pub x: [f64; 3],
    /// y_B: direction of rotation (towards the leading edge).
    pub y: [f64; 3],
    /// z_B: downwind (thrust direction).
    pub z: [f64; 3],
}

/// The blade frame at azimuth `azimuth` [rad] (0 = up) and cone `cone` [rad].
pub fn blade_frame(azimuth: f64, cone: f64) -> BladeFrame {
    let (sp, cp) = azimuth.sin_cos();
    let (sb, cb) = cone.sin_cos();
    let e_r = [0.0, -sp, cp];
    let e_t = [0.0, -cp, -sp];
    BladeFrame {
        x: [sb, cb * e_r[1], cb * e_r[2]],
        y: e_t,
        z: [cb, -sb * e_r[1], -sb * e_r[2]],
    }
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Free-stream velocity (no induction) at distance `radius` [m] along x_B of
/// a blade with frame `frame`, in blade-frame components [m/s].
///
/// # Panics
/// If the operating point has a shear exponent but the rotor has no hub height.
pub fn free_stream_in_blade_frame(
    model: &Model,
    op: &OperatingPoint,
    frame: &BladeFrame,
    radius: f64,
) -> [f64; 3] {
    let tilt = model.spec.tilt;
    let (st, ct) = tilt.sin_cos();
    let mut speed = op.wind_speed;
    if op.shear_exponent != 0.0 {
        let h_hub = model
            .spec
            .hub_height
            .expect("a wind shear exponent needs RotorSpec::hub_height");
        // height of the section: the hub-frame position r x_B, with
        // x_H·z_G = −sin τ, y_H·z_G = 0, z_H·z_G = cos τ
        let h = h_hub + radius * (-st * frame.x[0] + ct * frame.x[2]);
        speed *= if h > 0.0 {
            (h / h_hub).powf(op.shear_exponent)
        } else {
            0.0
        };
    }
    let (sg, cg) = op.yaw.sin_cos();
    let v_hub = [
        speed * cg * ct,
        speed * sg + op.crossflow[0],
        speed * cg * st + op.crossflow[1],
    ];
    [
        dot(&v_hub, &frame.x),
        dot(&v_hub, &frame.y),
        dot(&v_hub, &frame.z),
    ]
}
