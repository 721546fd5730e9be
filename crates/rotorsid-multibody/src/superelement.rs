//! Super-element beams (Rauh & Schiehlen): a chain of rigid bodies on lag,
//! flap and torsion hinges built from distributed beam properties.
//!
//! Each element `[r_a, r_b]` of length `L` has a bending-hinge pair at each
//! two-point Gauss station `g₁ = r_a + (1/2 − 1/(2√3)) L ≈ r_a + 0.2113 L` and
//! `g₂ = r_a + (1/2 + 1/(2√3)) L ≈ r_a + 0.7887 L` (a lag hinge about the
//! blade x axis, a small dummy body, then a flap hinge about the blade y
//! axis) and a torsion hinge about the blade z axis at mid-element. Springs:
//! `c_bend = 2 EI(g)/L` (EI at the hinge's own Gauss station), `c_tors = GJ(mid)/L`.
//! The flap and lag compliance `∫ M(s) m̄(s)/EI ds` of the element is then
//! integrated by two-point Gauss quadrature, exact for polynomials of degree
//! 3: the static deflection and rotation at the element ends are exact for a
//! uniform element under any end force and moment and a uniform distributed
//! load (derivation in docs/theory.md). The rigid bodies carry the actual
//! mass of their span (integrated from the station table); the piece between
//! the root and the first hinge is clamped to the parent and has no degree
//! of freedom.
//!
//! Blade frame: z along the span (radial), x flapwise (out of the rotor
//! plane, downwind at zero pitch), y edgewise (in the rotor plane). Stations
//! are at radius `r` along z of the parent frame (the hub's root frame: from
//! the hub centre).

use nalgebra::{Matrix3, Vector3};

use crate::model::{BodySpec, Error, Hub, Joint, Model, ModelBuilder};

/// Distributed structural properties at one radial station (linearly
/// interpolated between stations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamStation {
    /// Radius along the beam axis from the parent frame's origin [m].
    pub radius: f64,
    /// Mass per unit length [kg/m].
    pub mass_per_length: f64,
    /// Flapwise bending stiffness (bending about the blade y axis) [N m²].
    pub ei_flap: f64,
    /// Edgewise bending stiffness (bending about the blade x axis) [N m²].
    pub ei_edge: f64,
    /// Torsional stiffness [N m²].
    pub gj: f64,
    /// Section mass moment of inertia per unit length about the section's x
    /// axis through its centre of mass, `∫ρ y² dA` [kg m].
    pub jx: f64,
    /// Section mass moment of inertia per unit length about the section's y
    /// axis through its centre of mass, `∫ρ x² dA` [kg m].
    pub jy: f64,
    /// Centre-of-mass offset from the elastic (hinge) axis, flapwise x [m].
    pub cg_x: f64,
    /// Centre-of-mass offset from the elastic (hinge) axis, edgewise y [m].
    pub cg_y: f64,
}

impl BeamStation {
    fn lerp(a: &BeamStation, b: &BeamStation, r: f64) -> BeamStation {
        let w = (r - a.radius) / (b.radius - a.radius);
        let l = |x: f64, y: f64| x + w * (y - x);
        BeamStation {
            radius: r,
            mass_per_length: l(a.mass_per_length, b.mass_per_length),
            ei_flap: l(a.ei_flap, b.ei_flap),
            ei_edge: l(a.ei_edge, b.ei_edge),
            gj: l(a.gj, b.gj),
            jx: l(a.jx, b.jx),
            jy: l(a.jy, b.jy),
            cg_x: l(a.cg_x, b.cg_x),
            cg_y: l(a.cg_y, b.cg_y),
        }
    }
}

/// How to cut the beam into super-elements.
#[derive(Debug, Clone, PartialEq)]
pub struct SuperelementParams {
    /// Radius where the beam is clamped to the parent [m].
    pub root_radius: f64,
    /// Tip radius [m].
    pub tip_radius: f64,
    /// Element boundaries strictly increasing from `root_radius` to
    /// `tip_radius` [m]; `None`: `n_elements` of equal length.
    pub boundaries: Option<Vec<f64>>,
    /// Number of equal elements when `boundaries` is `None` (3 gives 15 DOF).
    pub n_elements: usize,
    /// Mass of each dummy body between a lag and a flap hinge, as a fraction
    /// of its element's mass [-] (small, > 0; e.g. 1e-6).
    pub dummy_mass_fraction: f64,
}

/// A point wanted on the beam (aerodynamic section, marker).
#[derive(Debug, Clone, PartialEq)]
pub struct SectionPoint {
    /// Unique name.
    pub name: String,
    /// Radius [m].
    pub radius: f64,
    /// Offset from the beam axis in the blade x (flapwise) direction [m].
    pub offset_x: f64,
    /// Offset from the beam axis in the blade y (edgewise) direction [m].
    pub offset_y: f64,
}

/// Where the beam's degrees of freedom and points went.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamLayout {
    /// DOF indices of the lag hinges, root to tip.
    pub lag: Vec<usize>,
    /// DOF indices of the flap hinges, root to tip.
    pub flap: Vec<usize>,
    /// DOF indices of the torsion hinges, root to tip.
    pub torsion: Vec<usize>,
    /// Radii of the bending-hinge pairs [m], root to tip.
    pub bending_hinge_radii: Vec<f64>,
    /// Radii of the torsion hinges [m].
    pub torsion_hinge_radii: Vec<f64>,
    /// Element boundaries [m].
    pub boundaries: Vec<f64>,
    /// Name of the outermost body.
    pub tip_body: String,
    /// Names of the hinge points (`<prefix>e<k>_hinge1`, `..._torsion`,
    /// `..._hinge2`) and the tip point `<prefix>tip`, root to tip.
    pub hinge_points: Vec<String>,
}

impl BeamLayout {
    /// A readable name of DOF `dof`: `lag 1`, `flap 2`, `torsion 1` (1-based
    /// from the root), or `DOF k` for a DOF that is no hinge of the beam.
    ///
    /// ```
    /// use rotorsid_multibody::superelement::BeamLayout;
    /// let layout = BeamLayout {
    ///     lag: vec![0, 3],
    ///     flap: vec![1, 4],
    ///     torsion: vec![2],
    ///     bending_hinge_radii: vec![],
    ///     torsion_hinge_radii: vec![],
    ///     boundaries: vec![],
    ///     tip_body: String::new(),
    ///     hinge_points: vec![],
    /// };
    /// assert_eq!(layout.dof_name(4), "flap 2");
    /// assert_eq!(layout.dof_name(2), "torsion 1");
    /// assert_eq!(layout.dof_name(7), "DOF 8");
    /// ```
    pub fn dof_name(&self, dof: usize) -> String {
        for (g, idx) in [
            ("lag", &self.lag),
            ("flap", &self.flap),
            ("torsion", &self.torsion),
        ] {
            if let Some(k) = idx.iter().position(|&j| j == dof) {
                return format!("{g} {}", k + 1);
            }
        }
        format!("DOF {}", dof + 1)
    }
}

/// Two-point Gauss offset `1/(2√3)`.
const GAUSS_HALF_OFFSET: f64 = 0.288_675_134_594_812_9;

/// Interpolate the station table at `r`.
fn props_at(stations: &[BeamStation], r: f64) -> BeamStation {
    let k = stations
        .windows(2)
        .position(|w| r <= w[1].radius)
        .unwrap_or(stations.len() - 2);
    BeamStation::lerp(&stations[k], &stations[k + 1], r)
}

/// Mass, centre of mass and inertia about the centre of mass of the beam
/// span `[a, b]`, in a frame with origin on the axis at radius `origin`.
/// Integrated exactly for piecewise-linear properties (3-point Gauss on each
/// piece between stations).
fn segment_body(
    stations: &[BeamStation],
    a: f64,
    b: f64,
    origin: f64,
) -> (f64, Vector3<f64>, Matrix3<f64>) {
    const GX: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
    const GW: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
    let mut cuts = vec![a];
    cuts.extend(
        stations
            .iter()
            .map(|s| s.radius)
            .filter(|&r| r > a && r < b),
    );
    cuts.push(b);
    let mut m = 0.0;
    let mut first = Vector3::zeros();
    let mut io = Matrix3::zeros();
    for w in cuts.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        let half = 0.5 * (hi - lo);
        for (x, wt) in GX.iter().zip(GW) {
            let r = lo + half * (1.0 + x);
            let p = props_at(stations, r);
            let ds = half * wt;
            let mu = p.mass_per_length * ds;
            let s = r - origin;
            let c = Vector3::new(p.cg_x, p.cg_y, s);
            m += mu;
            first += c * mu;
            // point-mass line at c plus the section's own inertia
            io += (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * mu;
            io[(0, 0)] += p.jx * ds;
            io[(1, 1)] += p.jy * ds;
            io[(2, 2)] += (p.jx + p.jy) * ds;
        }
    }
    let com = first / m;
    let ic = io - (Matrix3::identity() * com.dot(&com) - com * com.transpose()) * m;
    (m, com, (ic + ic.transpose()) * 0.5)
}

fn invalid(what: &str, reason: String) -> Error {
    Error::InvalidParameter {
        what: what.to_string(),
        reason,
    }
}

fn validate(stations: &[BeamStation], params: &SuperelementParams) -> Result<Vec<f64>, Error> {
    if stations.len() < 2 {
        return Err(invalid(
            "beam stations",
            "need at least two stations".into(),
        ));
    }
    for (k, s) in stations.iter().enumerate() {
        let vals = [
            ("radius", s.radius),
            ("mass_per_length", s.mass_per_length),
            ("ei_flap", s.ei_flap),
            ("ei_edge", s.ei_edge),
            ("gj", s.gj),
            ("jx", s.jx),
            ("jy", s.jy),
            ("cg_x", s.cg_x),
            ("cg_y", s.cg_y),
        ];
        for (field, value) in vals {
            if !value.is_finite() {
                return Err(Error::NonFinite {
                    owner: format!("beam station {k}"),
                    field,
                    value,
                });
            }
        }
        for (field, value) in [
            ("mass_per_length", s.mass_per_length),
            ("ei_flap", s.ei_flap),
            ("ei_edge", s.ei_edge),
            ("gj", s.gj),
        ] {
            if !(value > 0.0) {
                return Err(invalid(
                    &format!("beam station {k}"),
                    format!("{field} = {value} must be > 0"),
                ));
            }
        }
        if s.jx < 0.0 || s.jy < 0.0 || !(s.jx + s.jy > 0.0) {
            return Err(invalid(
                &format!("beam station {k}"),
                format!(
                    "section inertias jx = {}, jy = {} must be >= 0 with jx + jy > 0 \
                     (the torsion hinges need inertia)",
                    s.jx, s.jy
                ),
            ));
        }
        if k > 0 && !(s.radius > stations[k - 1].radius) {
            return Err(invalid(
                &format!("beam station {k}"),
                format!("radius {} must exceed the previous station's", s.radius),
            ));
        }
    }
    let (r0, r1) = (params.root_radius, params.tip_radius);
    if !(r0.is_finite() && r1.is_finite() && r1 > r0) {
        return Err(invalid(
            "superelement radii",
            format!("root {r0} m and tip {r1} m must be finite with tip > root"),
        ));
    }
    if r0 < stations[0].radius || r1 > stations[stations.len() - 1].radius {
        return Err(invalid(
            "beam stations",
            format!(
                "stations cover [{}, {}] m, the beam spans [{r0}, {r1}] m",
                stations[0].radius,
                stations[stations.len() - 1].radius
            ),
        ));
    }
    if !(params.dummy_mass_fraction > 0.0 && params.dummy_mass_fraction < 1e-2) {
        return Err(invalid(
            "dummy_mass_fraction",
            format!("{} must be in (0, 0.01)", params.dummy_mass_fraction),
        ));
    }
    let bounds = match &params.boundaries {
        Some(b) => {
            let ok = b.len() >= 2
                && b[0] == r0
                && b[b.len() - 1] == r1
                && b.windows(2).all(|w| w[1] > w[0]);
            if !ok {
                return Err(invalid(
                    "element boundaries",
                    format!("{b:?} must increase strictly from {r0} to {r1}"),
                ));
            }
            b.clone()
        }
        None => {
            if params.n_elements == 0 {
                return Err(invalid("n_elements", "must be >= 1".into()));
            }
            let n = params.n_elements;
            (0..=n)
                .map(|k| r0 + (r1 - r0) * k as f64 / n as f64)
                .collect()
        }
    };
    Ok(bounds)
}

/// Append a super-element beam to `builder`, clamped at `root_radius` on the
/// z axis of `parent` (`None`: the hub's root frame), with bodies and hinges
/// named `<prefix>e<k>_{lag1,flap1,torsion,lag2,flap2}` (k from 1) and the
/// wanted section points attached to the bodies covering their radii (a
/// point at a hinge goes to the outboard body; points inboard of the first
/// hinge go to the parent).
///
/// DOF indices in the returned layout assume the bodies already in the
/// builder are in parent-before-child order (they then keep their indices).
pub fn add_superelement_beam(
    builder: &mut ModelBuilder,
    parent: Option<&str>,
    prefix: &str,
    stations: &[BeamStation],
    params: &SuperelementParams,
    sections: &[SectionPoint],
) -> Result<BeamLayout, Error> {
    let bounds = validate(stations, params)?;
    let n_el = bounds.len() - 1;
    let base = builder.n_bodies();
    let mut layout = BeamLayout {
        lag: Vec::new(),
        flap: Vec::new(),
        torsion: Vec::new(),
        bending_hinge_radii: Vec::new(),
        torsion_hinge_radii: Vec::new(),
        boundaries: bounds.clone(),
        tip_body: String::new(),
        hinge_points: Vec::new(),
    };
    // (body name, span start, span end, frame origin radius) for point attachment
    let mut spans: Vec<(String, f64, f64, f64)> = Vec::new();
    let mut prev_name: Option<String> = parent.map(str::to_string);
    let mut prev_origin = 0.0;
    let mut idx = base;
    for k in 0..n_el {
        let (ra, rb) = (bounds[k], bounds[k + 1]);
        let l = rb - ra;
        let g1 = ra + (0.5 - GAUSS_HALF_OFFSET) * l;
        let mid = ra + 0.5 * l;
        let g2 = ra + (0.5 + GAUSS_HALF_OFFSET) * l;
        let tip_end = if k + 1 < n_el {
            let l2 = bounds[k + 2] - rb;
            rb + (0.5 - GAUSS_HALF_OFFSET) * l2
        } else {
            rb
        };
        let p1 = props_at(stations, g1);
        let pm = props_at(stations, mid);
        let p2 = props_at(stations, g2);
        let (m_el, _, _) = segment_body(stations, ra, rb, ra);
        let m_d = params.dummy_mass_fraction * m_el;
        let i_d = Matrix3::identity() * (m_d * 1e-2 * l * l);
        let name = |s: &str| format!("{prefix}e{}_{s}", k + 1);
        let add = |b: &mut ModelBuilder,
                   nm: String,
                   par: Option<String>,
                   (mass, com, inertia): (f64, Vector3<f64>, Matrix3<f64>),
                   joint: Joint| {
            b.body(BodySpec {
                name: nm,
                parent: par,
                mass,
                com,
                inertia,
                joint,
            });
        };
        // lag hinge 1 + dummy
        add(
            builder,
            name("lag1"),
            prev_name.clone(),
            (m_d, Vector3::zeros(), i_d),
            Joint::revolute(Vector3::x(), Vector3::new(0.0, 0.0, g1 - prev_origin))
                .with_spring(2.0 * p1.ei_edge / l, 0.0),
        );
        // flap hinge 1, body [g1, mid]
        add(
            builder,
            name("flap1"),
            Some(name("lag1")),
            segment_body(stations, g1, mid, g1),
            Joint::revolute(Vector3::y(), Vector3::zeros()).with_spring(2.0 * p1.ei_flap / l, 0.0),
        );
        // torsion hinge, body [mid, g2]
        add(
            builder,
            name("torsion"),
            Some(name("flap1")),
            segment_body(stations, mid, g2, mid),
            Joint::revolute(Vector3::z(), Vector3::new(0.0, 0.0, mid - g1))
                .with_spring(pm.gj / l, 0.0),
        );
        // lag hinge 2 + dummy
        add(
            builder,
            name("lag2"),
            Some(name("torsion")),
            (m_d, Vector3::zeros(), i_d),
            Joint::revolute(Vector3::x(), Vector3::new(0.0, 0.0, g2 - mid))
                .with_spring(2.0 * p2.ei_edge / l, 0.0),
        );
        // flap hinge 2, body [g2, next g1] (or the tip)
        add(
            builder,
            name("flap2"),
            Some(name("lag2")),
            segment_body(stations, g2, tip_end, g2),
            Joint::revolute(Vector3::y(), Vector3::zeros()).with_spring(2.0 * p2.ei_flap / l, 0.0),
        );
        layout.lag.extend([idx, idx + 3]);
        layout.flap.extend([idx + 1, idx + 4]);
        layout.torsion.push(idx + 2);
        idx += 5;
        layout.bending_hinge_radii.extend([g1, g2]);
        layout.torsion_hinge_radii.push(mid);
        spans.push((name("flap1"), g1, mid, g1));
        spans.push((name("torsion"), mid, g2, mid));
        spans.push((name("flap2"), g2, tip_end, g2));
        builder.point(&name("hinge1"), Some(&name("flap1")), Vector3::zeros());
        builder.point(
            &name("torsion_point"),
            Some(&name("torsion")),
            Vector3::zeros(),
        );
        builder.point(&name("hinge2"), Some(&name("flap2")), Vector3::zeros());
        layout
            .hinge_points
            .extend([name("hinge1"), name("torsion_point"), name("hinge2")]);
        prev_name = Some(name("flap2"));
        prev_origin = g2;
        if k + 1 == n_el {
            layout.tip_body = name("flap2");
            let tip = format!("{prefix}tip");
            builder.point(&tip, Some(&name("flap2")), Vector3::new(0.0, 0.0, rb - g2));
            layout.hinge_points.push(tip);
        }
    }
    for sp in sections {
        let r = sp.radius;
        if !(r.is_finite() && r >= params.root_radius && r <= params.tip_radius) {
            return Err(invalid(
                &format!("section point `{}`", sp.name),
                format!(
                    "radius {r} m outside the beam [{}, {}] m",
                    params.root_radius, params.tip_radius
                ),
            ));
        }
        let off = Vector3::new(sp.offset_x, sp.offset_y, 0.0);
        match spans.iter().rev().find(|(_, a, _, _)| r >= *a) {
            Some((body, _, _, origin)) => {
                builder.point(
                    &sp.name,
                    Some(body),
                    off + Vector3::new(0.0, 0.0, r - origin),
                );
            }
            None => {
                builder.point(&sp.name, parent, off + Vector3::new(0.0, 0.0, r));
            }
        }
    }
    Ok(layout)
}

/// A model of one super-element beam clamped to the hub's root frame.
pub fn superelement_beam(
    hub: Hub,
    gravity: Vector3<f64>,
    stations: &[BeamStation],
    params: &SuperelementParams,
    sections: &[SectionPoint],
) -> Result<(Model, BeamLayout), Error> {
    let mut b = ModelBuilder::new(hub, gravity);
    let layout = add_superelement_beam(&mut b, None, "", stations, params, sections)?;
    Ok((b.build()?, layout))
}

/// The reference uniform blade of the benchmarks, examples and tests: 38.8 m
/// of NM80-like size and stiffness (root 1.2 m, tip 40 m, 150 kg/m, EI flap
/// 5.3e8 N m², EI edge 8.8e8 N m², GJ 1.6e8 N m²; 3 elements give 15 DOF,
/// lowest flap ≈ 0.75 Hz, highest hinge mode ≈ 75 Hz) with `n_elements`
/// elements (5 DOF each), on a hub spinning at 1.7 rad/s without gravity.
pub fn uniform_reference_blade(n_elements: usize) -> Result<(Model, BeamLayout), Error> {
    let stations = uniform_stations(1.2, 40.0, 150.0, 5.3e8, 8.8e8, 1.6e8, 100.0, 5.0);
    let params = SuperelementParams {
        root_radius: 1.2,
        tip_radius: 40.0,
        boundaries: None,
        n_elements,
        dummy_mass_fraction: 1e-6,
    };
    superelement_beam(
        Hub::spinning(1.7),
        Vector3::zeros(),
        &stations,
        &params,
        &[],
    )
}

/// A uniform beam's two stations (helper for tests and examples).
pub fn uniform_stations(
    root_radius: f64,
    tip_radius: f64,
    mass_per_length: f64,
    ei_flap: f64,
    ei_edge: f64,
    gj: f64,
    jx: f64,
    jy: f64,
) -> Vec<BeamStation> {
    let s = |radius| BeamStation {
        radius,
        mass_per_length,
        ei_flap,
        ei_edge,
        gj,
        jx,
        jy,
        cg_x: 0.0,
        cg_y: 0.0,
    };
    vec![s(root_radius), s(tip_radius)]
}
