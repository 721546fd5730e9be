//! The TOML model file: a documented description of bodies, hinges, points,
//! the hub, gravity and an optional super-element beam, read into a
//! [`Model`] with errors naming file, line, column and field.
//!
//! ```toml
//! gravity = [0.0, 0.0, -9.81]     # inertial frame [m/s²]; [0, 0, 0] for none (required)
//!
//! [hub]                           # required
//! speed_rpm = 16.2                # rotor speed about the shaft (hub x) [rpm] (required)
//!                                 # the other hub keys are optional, default 0:
//! azimuth_deg = 0.0               # azimuth at t = 0 [deg]
//! tilt_deg = 0.0                  # shaft tilt about the yaw-frame y axis [deg]
//! cone_deg = 0.0                  # blade cone about the hub y axis [deg]
//! pitch_deg = 0.0                 # blade pitch about the root-frame z axis [deg]
//! yaw_deg = 0.0                   # yaw at t = 0 about inertial z [deg]
//! yaw_rate_deg_s = 0.0            # prescribed yaw rate [deg/s]
//!
//! [[body]]
//! name = "arm"
//! parent = "hub"                  # a body name, or "hub" (default) for the root frame
//! mass = 2.0                      # [kg]
//! com = [0.0, 0.0, 0.5]           # centre of mass in the body frame [m]
//! inertia = [0.04, 0.04, 0.001]   # about the com: principal [Ixx, Iyy, Izz] or a 3×3 [[..],[..],[..]] [kg m²]
//! axis = [0.0, 1.0, 0.0]          # unit hinge axis in the parent frame
//! position = [0.0, 0.0, 0.0]      # hinge point in the parent frame [m]
//! stiffness = 100.0               # spring [N m/rad] (required; 0 for a free hinge)
//! neutral_deg = 0.0               # spring neutral angle [deg] (default 0)
//! damping = 0.0                   # damper [N m s/rad] (default 0)
//! initial_deg = 5.0               # initial angle for `simulate` [deg] (default 0)
//! [[body.point]]                  # named points of this body
//! name = "tip"
//! position = [0.0, 0.0, 1.0]      # in the body frame [m]
//!
//! [[point]]                       # named points of the hub's root frame
//! name = "root"
//! position = [0.0, 0.0, 0.0]
//!
//! [beam]                          # optional super-element beam (module superelement)
//! parent = "hub"                  # attach to a body or the root frame
//! prefix = ""                     # prefix of the beam's body and point names
//! root_radius = 1.0               # [m]
//! tip_radius = 10.0               # [m]
//! n_elements = 3                  # or boundaries = [1.0, 4.0, 7.0, 10.0] [m]
//! dummy_mass_fraction = 1e-6
//! stations = [                    # linearly interpolated; SI units
//!   { radius = 1.0, mass_per_length = 50.0, ei_flap = 1e7, ei_edge = 3e7, gj = 1e6, jx = 2.0, jy = 0.2 },
//!   { radius = 10.0, mass_per_length = 50.0, ei_flap = 1e7, ei_edge = 3e7, gj = 1e6, jx = 2.0, jy = 0.2 },
//! ]                               # optional cg_x, cg_y [m] (default 0)
//! sections = [ { name = "s5", radius = 5.0 } ]   # optional offset_x, offset_y [m]
//! ```

use std::ops::Range;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use toml::Spanned;

use crate::model::{BodySpec, Error, Hub, Joint, Model, ModelBuilder};
use crate::superelement::{
    BeamLayout, BeamStation, SectionPoint, SuperelementParams, add_superelement_beam,
};

/// A model read from a file, with what the file says beyond the model.
#[derive(Debug, Clone)]
pub struct ModelFile {
    /// The validated model.
    pub model: Model,
    /// Initial hinge angles given in the file (`initial_deg`) [rad].
    pub initial_q: Vec<f64>,
    /// The beam's layout if the file has a `[beam]`.
    pub beam: Option<BeamLayout>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    gravity: Spanned<[f64; 3]>,
    hub: RawHub,
    #[serde(default)]
    body: Vec<RawBody>,
    #[serde(default)]
    point: Vec<RawPoint>,
    beam: Option<Spanned<RawBeam>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHub {
    speed_rpm: Spanned<f64>,
    azimuth_deg: Option<Spanned<f64>>,
    tilt_deg: Option<Spanned<f64>>,
    cone_deg: Option<Spanned<f64>>,
    pitch_deg: Option<Spanned<f64>>,
    yaw_deg: Option<Spanned<f64>>,
    yaw_rate_deg_s: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum RawInertia {
    Principal([f64; 3]),
    Full([[f64; 3]; 3]),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBody {
    name: Spanned<String>,
    parent: Option<Spanned<String>>,
    mass: Spanned<f64>,
    com: Spanned<[f64; 3]>,
    inertia: Spanned<RawInertia>,
    axis: Spanned<[f64; 3]>,
    position: Spanned<[f64; 3]>,
    stiffness: Spanned<f64>,
    neutral_deg: Option<Spanned<f64>>,
    damping: Option<Spanned<f64>>,
    initial_deg: Option<Spanned<f64>>,
    #[serde(default)]
    point: Vec<RawPoint>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPoint {
    name: Spanned<String>,
    body: Option<Spanned<String>>,
    position: Spanned<[f64; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStation {
    radius: f64,
    mass_per_length: f64,
    ei_flap: f64,
    ei_edge: f64,
    gj: f64,
    jx: f64,
    jy: f64,
    #[serde(default)]
    cg_x: f64,
    #[serde(default)]
    cg_y: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSection {
    name: String,
    radius: f64,
    #[serde(default)]
    offset_x: f64,
    #[serde(default)]
    offset_y: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBeam {
    parent: Option<String>,
    #[serde(default)]
    prefix: String,
    root_radius: f64,
    tip_radius: f64,
    n_elements: Option<usize>,
    boundaries: Option<Vec<f64>>,
    dummy_mass_fraction: f64,
    stations: Vec<RawStation>,
    #[serde(default)]
    sections: Vec<RawSection>,
}

/// Read and validate a model file.
pub fn read_model_file(path: &Path) -> Result<ModelFile, Error> {
    let label = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: label.clone(),
        message: e.to_string(),
    })?;
    parse_model(&text, &label)
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before.len(), |k| before.len() - k - 1)
        + 1;
    (line, col)
}

fn is_root(name: &Option<Spanned<String>>) -> bool {
    name.as_ref().is_none_or(|n| n.get_ref() == "hub")
}

/// Parse and validate a model from TOML text; `origin` names the source in errors.
pub fn parse_model(text: &str, origin: &str) -> Result<ModelFile, Error> {
    let raw: RawFile = toml::from_str(text).map_err(|e| {
        let (line, column) = e.span().map_or((1, 1), |s| line_col(text, s.start));
        Error::Parse {
            path: origin.to_string(),
            line,
            column,
            message: e.message().to_string(),
        }
    })?;
    let at = |span: Range<usize>, field: String, source: Error| {
        let (line, column) = line_col(text, span.start);
        Error::InFile {
            path: origin.to_string(),
            line,
            column,
            field,
            source: Box::new(source),
        }
    };
    let deg = |v: &Option<Spanned<f64>>| v.as_ref().map_or(0.0, |s| s.get_ref().to_radians());
    let h = &raw.hub;
    let hub = Hub {
        speed: h.speed_rpm.get_ref() * std::f64::consts::PI / 30.0,
        azimuth0: deg(&h.azimuth_deg),
        tilt: deg(&h.tilt_deg),
        cone: deg(&h.cone_deg),
        pitch: deg(&h.pitch_deg),
        yaw0: deg(&h.yaw_deg),
        yaw_rate: deg(&h.yaw_rate_deg_s),
    };
    let gravity = Vector3::from(*raw.gravity.get_ref());
    let mut builder = ModelBuilder::new(hub, gravity);
    let mut initial = Vec::new();
    for b in &raw.body {
        let name = b.name.get_ref();
        let reserved = if name.trim().is_empty() {
            Some("a body name must not be empty")
        } else if name == "hub" {
            Some("`hub` is reserved for the root frame (`parent = \"hub\"`): choose another name")
        } else {
            None
        };
        if let Some(reason) = reserved {
            return Err(at(
                b.name.span(),
                "body.name".into(),
                Error::InvalidParameter {
                    what: format!("body `{name}`"),
                    reason: reason.into(),
                },
            ));
        }
        let inertia = match b.inertia.get_ref() {
            RawInertia::Principal(d) => Matrix3::from_diagonal(&Vector3::from(*d)),
            RawInertia::Full(m) => Matrix3::from_fn(|i, j| m[i][j]),
        };
        let val = |v: &Option<Spanned<f64>>| v.as_ref().map_or(0.0, |s| *s.get_ref());
        builder.body(BodySpec {
            name: b.name.get_ref().clone(),
            parent: if is_root(&b.parent) {
                None
            } else {
                b.parent.as_ref().map(|p| p.get_ref().clone())
            },
            mass: *b.mass.get_ref(),
            com: Vector3::from(*b.com.get_ref()),
            inertia,
            joint: Joint {
                axis: Vector3::from(*b.axis.get_ref()),
                position: Vector3::from(*b.position.get_ref()),
                stiffness: *b.stiffness.get_ref(),
                neutral: deg(&b.neutral_deg),
                damping: val(&b.damping),
            },
        });
        initial.push((b.name.get_ref().clone(), deg(&b.initial_deg)));
        for p in &b.point {
            if p.body.is_some() {
                let span = p.body.as_ref().map(|s| s.span()).unwrap_or_default();
                return Err(at(
                    span,
                    format!("body.point.{}.body", p.name.get_ref()),
                    Error::InvalidParameter {
                        what: format!("point `{}`", p.name.get_ref()),
                        reason: "a point inside a [[body]] belongs to that body: remove `body`"
                            .into(),
                    },
                ));
            }
            builder.point(
                p.name.get_ref(),
                Some(b.name.get_ref()),
                Vector3::from(*p.position.get_ref()),
            );
        }
    }
    for p in &raw.point {
        let body = if is_root(&p.body) {
            None
        } else {
            p.body.as_ref().map(|s| s.get_ref().as_str())
        };
        builder.point(p.name.get_ref(), body, Vector3::from(*p.position.get_ref()));
    }
    let mut beam_layout = None;
    if let Some(beam) = &raw.beam {
        let rb = beam.get_ref();
        let stations: Vec<BeamStation> = rb
            .stations
            .iter()
            .map(|s| BeamStation {
                radius: s.radius,
                mass_per_length: s.mass_per_length,
                ei_flap: s.ei_flap,
                ei_edge: s.ei_edge,
                gj: s.gj,
                jx: s.jx,
                jy: s.jy,
                cg_x: s.cg_x,
                cg_y: s.cg_y,
            })
            .collect();
        let params = SuperelementParams {
            root_radius: rb.root_radius,
            tip_radius: rb.tip_radius,
            boundaries: rb.boundaries.clone(),
            n_elements: rb.n_elements.unwrap_or(0),
            dummy_mass_fraction: rb.dummy_mass_fraction,
        };
        let sections: Vec<SectionPoint> = rb
            .sections
            .iter()
            .map(|s| SectionPoint {
                name: s.name.clone(),
                radius: s.radius,
                offset_x: s.offset_x,
                offset_y: s.offset_y,
            })
            .collect();
        let parent = rb.parent.as_deref().filter(|p| *p != "hub");
        let layout = add_superelement_beam(
            &mut builder,
            parent,
            &rb.prefix,
            &stations,
            &params,
            &sections,
        )
        .map_err(|e| at(beam.span(), "beam".into(), e))?;
        beam_layout = Some(layout);
    }
    let model = builder.build().map_err(|e| match locate(&raw, e) {
        Ok((s, f, e)) => at(s, f, e),
        Err(e) => at(0..0, "body".into(), e),
    })?;
    let mut initial_q = vec![0.0; model.n_dof()];
    for (name, q0) in initial {
        if let Some(i) = model.body_index(&name) {
            initial_q[i] = q0;
        }
    }
    Ok(ModelFile {
        model,
        initial_q,
        beam: beam_layout,
    })
}

/// Where in the file a builder error comes from.
fn locate(raw: &RawFile, e: Error) -> Result<(Range<usize>, String, Error), Error> {
    let body = |name: &str| raw.body.iter().position(|b| b.name.get_ref() == name);
    let field_of = |i: usize, f: &str| -> (Range<usize>, String) {
        let b = &raw.body[i];
        let span = match f {
            "mass" => b.mass.span(),
            "com" => b.com.span(),
            "inertia" => b.inertia.span(),
            "axis" => b.axis.span(),
            "position" => b.position.span(),
            "stiffness" => b.stiffness.span(),
            "damping" => b
                .damping
                .as_ref()
                .map(|s| s.span())
                .unwrap_or(b.name.span()),
            "neutral" => b
                .neutral_deg
                .as_ref()
                .map(|s| s.span())
                .unwrap_or(b.name.span()),
            "parent" => b.parent.as_ref().map(|s| s.span()).unwrap_or(b.name.span()),
            _ => b.name.span(),
        };
        let f = if f == "neutral" { "neutral_deg" } else { f };
        (span, format!("body[{i}].{f}"))
    };
    let all_points = || {
        raw.body
            .iter()
            .enumerate()
            .flat_map(|(i, b)| {
                b.point
                    .iter()
                    .enumerate()
                    .map(move |(k, p)| (p, format!("body[{i}].point[{k}]")))
            })
            .chain(
                raw.point
                    .iter()
                    .enumerate()
                    .map(|(k, p)| (p, format!("point[{k}]"))),
            )
    };
    let found = match &e {
        Error::NonPositiveMass { body: b, .. } => body(b).map(|i| field_of(i, "mass")),
        Error::InertiaNotSymmetric { body: b, .. }
        | Error::InertiaNotPositiveDefinite { body: b, .. }
        | Error::InertiaTriangleInequality { body: b, .. } => {
            body(b).map(|i| field_of(i, "inertia"))
        }
        Error::ZeroAxis { body: b } | Error::NonUnitAxis { body: b, .. } => {
            body(b).map(|i| field_of(i, "axis"))
        }
        Error::NegativeCoefficient { body: b, field, .. } => body(b).map(|i| field_of(i, field)),
        Error::UnknownParent { body: b, .. } => body(b).map(|i| field_of(i, "parent")),
        Error::Cycle { bodies } => bodies
            .first()
            .and_then(|b| body(b))
            .map(|i| field_of(i, "parent")),
        Error::NonFinite { owner, field, .. } => {
            if *owner == "hub" {
                let h = &raw.hub;
                let (v, key) = match *field {
                    "speed" => (Some(&h.speed_rpm), "speed_rpm"),
                    "azimuth0" => (h.azimuth_deg.as_ref(), "azimuth_deg"),
                    "tilt" => (h.tilt_deg.as_ref(), "tilt_deg"),
                    "cone" => (h.cone_deg.as_ref(), "cone_deg"),
                    "pitch" => (h.pitch_deg.as_ref(), "pitch_deg"),
                    "yaw0" => (h.yaw_deg.as_ref(), "yaw_deg"),
                    _ => (h.yaw_rate_deg_s.as_ref(), "yaw_rate_deg_s"),
                };
                v.map(|s| (s.span(), format!("hub.{key}")))
            } else if *owner == "gravity" {
                Some((raw.gravity.span(), "gravity".to_string()))
            } else if let Some(i) = body(owner) {
                Some(field_of(i, field))
            } else {
                all_points()
                    .find(|(p, _)| p.name.get_ref() == owner)
                    .map(|(p, f)| (p.position.span(), format!("{f}.position")))
            }
        }
        Error::DuplicateName { kind, name } => {
            if *kind == "body" {
                raw.body
                    .iter()
                    .enumerate()
                    .filter(|(_, b)| b.name.get_ref() == name)
                    .nth(1)
                    .map(|(i, b)| (b.name.span(), format!("body[{i}].name")))
            } else {
                all_points()
                    .filter(|(p, _)| p.name.get_ref() == name)
                    .nth(1)
                    .map(|(p, f)| (p.name.span(), format!("{f}.name")))
            }
        }
        Error::UnknownPointBody { point, .. } => all_points()
            .find(|(p, _)| p.name.get_ref() == point)
            .and_then(|(p, f)| p.body.as_ref().map(|b| (b.span(), format!("{f}.body")))),
        _ => None,
    };
    match found {
        Some((span, field)) => Ok((span, field, e)),
        None => Err(e),
    }
}
