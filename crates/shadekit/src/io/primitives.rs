//! three.js's primitive geometries read by their parameter names, shared by the native loader
//! (angles in degrees) and the three.js JSON loader (angles in radians, as `toJSON` writes them).
//!
//! Missing fields take the parameter structs' defaults (three.js's). Segment counts are floored
//! as three.js floors them; counts that make three.js divide by zero (0 segments of a box, plane,
//! cylinder or torus knot) are refused with the field's name rather than producing NaN
//! vertices. Which keys a type accepts is [`keys`]'s answer; each loader applies its own policy
//! to the others (the native loader refuses them, the three.js loader warns). [`reserve`] adds a
//! mesh's counts to the scene's running totals before anything is built, so [`Limits`] bound
//! the memory a file can make us spend.

use crate::geometry::{
    BoxGeometry, CylinderGeometry, IcosahedronGeometry, Mesh, PlaneGeometry, SphereGeometry, TorusKnotGeometry,
};
use crate::io::json_reader::{At, Obj, Res};
use crate::io::Limits;

/// How a file writes angles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum AngleUnit {
    /// Native scenes (DESIGN.md §4), converted with `deg / 180 · π`.
    Degrees,
    /// three.js JSON, used as given.
    Radians,
}

/// The parameters of one primitive generator.
pub(crate) enum Primitive {
    Sphere(SphereGeometry),
    Box(BoxGeometry),
    Plane(PlaneGeometry),
    Cylinder(CylinderGeometry),
    TorusKnot(TorusKnotGeometry),
    Icosahedron(IcosahedronGeometry),
}

impl Primitive {
    pub fn counts(&self) -> (u64, u64) {
        match self {
            Primitive::Sphere(g) => g.counts(),
            Primitive::Box(g) => g.counts(),
            Primitive::Plane(g) => g.counts(),
            Primitive::Cylinder(g) => g.counts(),
            Primitive::TorusKnot(g) => g.counts(),
            Primitive::Icosahedron(g) => g.counts(),
        }
    }

    pub fn build(&self) -> Mesh {
        match self {
            Primitive::Sphere(g) => g.build(),
            Primitive::Box(g) => g.build(),
            Primitive::Plane(g) => g.build(),
            Primitive::Cylinder(g) => g.build(),
            Primitive::TorusKnot(g) => g.build(),
            Primitive::Icosahedron(g) => g.build(),
        }
    }
}

const SPHERE: &[&str] =
    &["type", "radius", "widthSegments", "heightSegments", "phiStart", "phiLength", "thetaStart", "thetaLength"];
const BOX: &[&str] = &["type", "width", "height", "depth", "widthSegments", "heightSegments", "depthSegments"];
const PLANE: &[&str] = &["type", "width", "height", "widthSegments", "heightSegments"];
const CYLINDER: &[&str] = &[
    "type",
    "radiusTop",
    "radiusBottom",
    "height",
    "radialSegments",
    "heightSegments",
    "openEnded",
    "thetaStart",
    "thetaLength",
];
const CONE: &[&str] =
    &["type", "radius", "height", "radialSegments", "heightSegments", "openEnded", "thetaStart", "thetaLength"];
const TORUS_KNOT: &[&str] = &["type", "radius", "tube", "tubularSegments", "radialSegments", "p", "q"];
const ICOSAHEDRON: &[&str] = &["type", "radius", "detail"];

/// The keys (with `type`) a primitive type takes, or `None` when `kind` is not one.
/// `ConeGeometry` is a three.js JSON type only (the native format has no cone).
pub(crate) fn keys(kind: &str) -> Option<&'static [&'static str]> {
    Some(match kind {
        "SphereGeometry" => SPHERE,
        "BoxGeometry" => BOX,
        "PlaneGeometry" => PLANE,
        "CylinderGeometry" => CYLINDER,
        "ConeGeometry" => CONE,
        "TorusKnotGeometry" => TORUS_KNOT,
        "IcosahedronGeometry" => ICOSAHEDRON,
        _ => return None,
    })
}

/// A segment count (floored); `min` is the smallest count three.js builds a valid mesh from.
fn segments(o: &Obj, key: &str, default: u32, min: u32) -> Res<u32> {
    match o.get(key) {
        None => Ok(default),
        Some(at) => {
            let n = at.segments()?;
            if n < min {
                return Err(at.err(format!("must be at least {min} (after rounding down), found {n}")));
            }
            Ok(n)
        }
    }
}

/// An angle in the file's unit, returned in radians.
fn angle(o: &Obj, key: &str, default_radians: f64, unit: AngleUnit) -> Res<f64> {
    Ok(match o.opt(key, At::f64)? {
        None => default_radians,
        Some(v) => match unit {
            AngleUnit::Degrees => super::native::deg_to_rad(v),
            AngleUnit::Radians => v,
        },
    })
}

/// Reads the parameters of a primitive of type `kind` (one [`keys`] knows). Keys are not
/// checked here.
pub(crate) fn parse(kind: &str, o: &Obj, unit: AngleUnit) -> Res<Primitive> {
    Ok(match kind {
        "SphereGeometry" => {
            let d = SphereGeometry::default();
            Primitive::Sphere(SphereGeometry {
                radius: o.f64_or("radius", d.radius)?,
                width_segments: segments(o, "widthSegments", d.width_segments, 0)?,
                height_segments: segments(o, "heightSegments", d.height_segments, 0)?,
                phi_start: angle(o, "phiStart", d.phi_start, unit)?,
                phi_length: angle(o, "phiLength", d.phi_length, unit)?,
                theta_start: angle(o, "thetaStart", d.theta_start, unit)?,
                theta_length: angle(o, "thetaLength", d.theta_length, unit)?,
            })
        }
        "BoxGeometry" => {
            let d = BoxGeometry::default();
            Primitive::Box(BoxGeometry {
                width: o.f64_or("width", d.width)?,
                height: o.f64_or("height", d.height)?,
                depth: o.f64_or("depth", d.depth)?,
                width_segments: segments(o, "widthSegments", d.width_segments, 1)?,
                height_segments: segments(o, "heightSegments", d.height_segments, 1)?,
                depth_segments: segments(o, "depthSegments", d.depth_segments, 1)?,
            })
        }
        "PlaneGeometry" => {
            let d = PlaneGeometry::default();
            Primitive::Plane(PlaneGeometry {
                width: o.f64_or("width", d.width)?,
                height: o.f64_or("height", d.height)?,
                width_segments: segments(o, "widthSegments", d.width_segments, 1)?,
                height_segments: segments(o, "heightSegments", d.height_segments, 1)?,
            })
        }
        "CylinderGeometry" | "ConeGeometry" => {
            let d = CylinderGeometry::default();
            // three.js: `ConeGeometry(radius, …)` is `CylinderGeometry(0, radius, …)`, with the
            // cylinder's defaults for everything else.
            let (radius_top, radius_bottom) = if kind == "ConeGeometry" {
                (0.0, o.f64_or("radius", 1.0)?)
            } else {
                (o.f64_or("radiusTop", d.radius_top)?, o.f64_or("radiusBottom", d.radius_bottom)?)
            };
            Primitive::Cylinder(CylinderGeometry {
                radius_top,
                radius_bottom,
                height: o.f64_or("height", d.height)?,
                radial_segments: segments(o, "radialSegments", d.radial_segments, 1)?,
                height_segments: segments(o, "heightSegments", d.height_segments, 1)?,
                open_ended: o.bool_or("openEnded", d.open_ended)?,
                theta_start: angle(o, "thetaStart", d.theta_start, unit)?,
                theta_length: angle(o, "thetaLength", d.theta_length, unit)?,
            })
        }
        "TorusKnotGeometry" => {
            let d = TorusKnotGeometry::default();
            let p = o.f64_or("p", d.p)?;
            if p == 0.0 {
                return Err(o.req("p")?.err("p must not be 0 (the curve divides by it)"));
            }
            Primitive::TorusKnot(TorusKnotGeometry {
                radius: o.f64_or("radius", d.radius)?,
                tube: o.f64_or("tube", d.tube)?,
                tubular_segments: segments(o, "tubularSegments", d.tubular_segments, 1)?,
                radial_segments: segments(o, "radialSegments", d.radial_segments, 1)?,
                p,
                q: o.f64_or("q", d.q)?,
            })
        }
        "IcosahedronGeometry" => {
            let d = IcosahedronGeometry::default();
            Primitive::Icosahedron(IcosahedronGeometry {
                radius: o.f64_or("radius", d.radius)?,
                detail: segments(o, "detail", d.detail, 0)?,
            })
        }
        other => return Err(o.err(format!("\"{other}\" is not a primitive geometry type"))),
    })
}

/// Running totals of the meshes a load has produced, bounded by [`Limits`].
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Totals {
    pub vertices: u64,
    pub triangles: u64,
}

/// Adds a mesh's counts to the scene's totals, or reports (at `at`) the limit it would pass.
pub(crate) fn reserve(at: &At, limits: &Limits, totals: &mut Totals, vertices: u64, triangles: u64) -> Res<()> {
    let total_v = totals.vertices.saturating_add(vertices);
    let total_t = totals.triangles.saturating_add(triangles);
    if total_v > limits.max_vertices {
        return Err(at.err(format!(
            "this geometry has {vertices} vertices, which brings the scene to {total_v}, over the limit of {}",
            limits.max_vertices
        )));
    }
    if total_t > limits.max_triangles {
        return Err(at.err(format!(
            "this geometry has {triangles} triangles, which brings the scene to {total_t}, over the limit of {}",
            limits.max_triangles
        )));
    }
    totals.vertices = total_v;
    totals.triangles = total_t;
    Ok(())
}
