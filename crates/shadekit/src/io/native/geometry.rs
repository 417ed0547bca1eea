//! Geometry objects: three.js's primitive generators by their parameter names, inline
//! `BufferGeometry` meshes, and references to model files.
//!
//! Sizes are checked before memory is spent: a primitive's `counts()` and an inline mesh's array
//! lengths go against the scene's running vertex and triangle totals ([`Limits`]) before the mesh
//! is built or its arrays converted. Segment counts are floored as three.js floors them; counts
//! that make three.js divide by zero (0 segments of a box, plane, cylinder or torus knot) are
//! refused with the field's name rather than producing NaN vertices. Angles are degrees in the
//! file and radians in the parameter structs. Every mesh is validated ([`Mesh::validate`]) before
//! it enters the scene, so the renderer can index without checks.
//!
//! [`Limits`]: crate::io::Limits

use super::reader::{flat_f32, flat_u32, At, Obj, Res};
use super::{deg_to_rad, Ctx};
use crate::geometry::{
    compute_vertex_normals, BoxGeometry, CylinderGeometry, IcosahedronGeometry, Mesh, PlaneGeometry, SphereGeometry,
    TorusKnotGeometry,
};
use crate::io::paths::resolve_in_scene_folder;
use glam::{Vec2, Vec3};

const TYPES: &[&str] = &[
    "SphereGeometry",
    "BoxGeometry",
    "PlaneGeometry",
    "CylinderGeometry",
    "TorusKnotGeometry",
    "IcosahedronGeometry",
    "BufferGeometry",
    "file",
];

/// Reads a `geometry` object into a validated mesh.
pub(super) fn parse_geometry(at: &At, ctx: &mut Ctx) -> Res<Mesh> {
    let o = at.object()?;
    let kind = o.kind(TYPES)?;
    let mesh = match kind {
        "BufferGeometry" => buffer_geometry(&o, ctx)?,
        "file" => return Err(model_file(&o, ctx)),
        _ => {
            let params = primitive(kind, &o)?;
            let (vertices, triangles) = params.counts();
            reserve(at, ctx, vertices, triangles)?;
            params.build()
        }
    };
    mesh.validate().map_err(|e| at.err(format!("invalid mesh: {e}")))?;
    Ok(mesh)
}

/// Adds a mesh's counts to the scene's totals, or reports the limit it would pass.
fn reserve(at: &At, ctx: &mut Ctx, vertices: u64, triangles: u64) -> Res<()> {
    let total_v = ctx.vertices.saturating_add(vertices);
    let total_t = ctx.triangles.saturating_add(triangles);
    if total_v > ctx.limits.max_vertices {
        return Err(at.err(format!(
            "this geometry has {vertices} vertices, which brings the scene to {total_v}, over the limit of {}",
            ctx.limits.max_vertices
        )));
    }
    if total_t > ctx.limits.max_triangles {
        return Err(at.err(format!(
            "this geometry has {triangles} triangles, which brings the scene to {total_t}, over the limit of {}",
            ctx.limits.max_triangles
        )));
    }
    ctx.vertices = total_v;
    ctx.triangles = total_t;
    Ok(())
}

/// The parameters of one primitive generator.
enum Primitive {
    Sphere(SphereGeometry),
    Box(BoxGeometry),
    Plane(PlaneGeometry),
    Cylinder(CylinderGeometry),
    TorusKnot(TorusKnotGeometry),
    Icosahedron(IcosahedronGeometry),
}

impl Primitive {
    fn counts(&self) -> (u64, u64) {
        match self {
            Primitive::Sphere(g) => g.counts(),
            Primitive::Box(g) => g.counts(),
            Primitive::Plane(g) => g.counts(),
            Primitive::Cylinder(g) => g.counts(),
            Primitive::TorusKnot(g) => g.counts(),
            Primitive::Icosahedron(g) => g.counts(),
        }
    }

    fn build(&self) -> Mesh {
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

/// An angle in degrees, returned in radians.
fn angle(o: &Obj, key: &str, default_radians: f64) -> Res<f64> {
    Ok(o.opt(key, At::f64)?.map(deg_to_rad).unwrap_or(default_radians))
}

fn primitive(kind: &str, o: &Obj) -> Res<Primitive> {
    Ok(match kind {
        "SphereGeometry" => {
            o.only(&[
                "type",
                "radius",
                "widthSegments",
                "heightSegments",
                "phiStart",
                "phiLength",
                "thetaStart",
                "thetaLength",
            ])?;
            let d = SphereGeometry::default();
            Primitive::Sphere(SphereGeometry {
                radius: o.f64_or("radius", d.radius)?,
                width_segments: segments(o, "widthSegments", d.width_segments, 0)?,
                height_segments: segments(o, "heightSegments", d.height_segments, 0)?,
                phi_start: angle(o, "phiStart", d.phi_start)?,
                phi_length: angle(o, "phiLength", d.phi_length)?,
                theta_start: angle(o, "thetaStart", d.theta_start)?,
                theta_length: angle(o, "thetaLength", d.theta_length)?,
            })
        }
        "BoxGeometry" => {
            o.only(&["type", "width", "height", "depth", "widthSegments", "heightSegments", "depthSegments"])?;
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
            o.only(&["type", "width", "height", "widthSegments", "heightSegments"])?;
            let d = PlaneGeometry::default();
            Primitive::Plane(PlaneGeometry {
                width: o.f64_or("width", d.width)?,
                height: o.f64_or("height", d.height)?,
                width_segments: segments(o, "widthSegments", d.width_segments, 1)?,
                height_segments: segments(o, "heightSegments", d.height_segments, 1)?,
            })
        }
        "CylinderGeometry" => {
            o.only(&[
                "type",
                "radiusTop",
                "radiusBottom",
                "height",
                "radialSegments",
                "heightSegments",
                "openEnded",
                "thetaStart",
                "thetaLength",
            ])?;
            let d = CylinderGeometry::default();
            Primitive::Cylinder(CylinderGeometry {
                radius_top: o.f64_or("radiusTop", d.radius_top)?,
                radius_bottom: o.f64_or("radiusBottom", d.radius_bottom)?,
                height: o.f64_or("height", d.height)?,
                radial_segments: segments(o, "radialSegments", d.radial_segments, 1)?,
                height_segments: segments(o, "heightSegments", d.height_segments, 1)?,
                open_ended: o.bool_or("openEnded", d.open_ended)?,
                theta_start: angle(o, "thetaStart", d.theta_start)?,
                theta_length: angle(o, "thetaLength", d.theta_length)?,
            })
        }
        "TorusKnotGeometry" => {
            o.only(&["type", "radius", "tube", "tubularSegments", "radialSegments", "p", "q"])?;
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
        _ => {
            o.only(&["type", "radius", "detail"])?;
            let d = IcosahedronGeometry::default();
            Primitive::Icosahedron(IcosahedronGeometry {
                radius: o.f64_or("radius", d.radius)?,
                detail: segments(o, "detail", d.detail, 0)?,
            })
        }
    })
}

/// `{"type": "file", "path": ...}`: the path policy first, then "not supported yet".
fn model_file(o: &Obj, ctx: &Ctx) -> super::reader::Invalid {
    let inner = || -> Res<()> {
        o.only(&["type", "path"])?;
        let at = o.req("path")?;
        let path = at.str()?;
        resolve_in_scene_folder(ctx.file, path).map_err(|m| at.err(m))?;
        Err(at.err(format!("model files are not supported yet (\"{path}\")")))
    };
    match inner() {
        Err(e) => e,
        Ok(()) => o.err("model files are not supported yet"),
    }
}

const BUFFER_KEYS: &[&str] = &["type", "positions", "normals", "uvs", "colors", "indices", "computeNormals"];

/// An inline mesh of flat number arrays.
fn buffer_geometry(o: &Obj, ctx: &mut Ctx) -> Res<Mesh> {
    o.only(BUFFER_KEYS)?;
    let positions_at = o.req("positions")?;
    let position_count = positions_at.array()?.len();
    if position_count == 0 {
        return Err(positions_at.err("empty geometry: positions has no vertices"));
    }
    if position_count % 3 != 0 {
        return Err(positions_at.err(format!("has {position_count} numbers, not a multiple of 3 (x, y, z per vertex)")));
    }
    let vertex_count = position_count / 3;
    let index_count = match o.get("indices") {
        Some(at) => {
            let n = at.array()?.len();
            if n == 0 {
                return Err(at.err("empty geometry: indices has no triangles"));
            }
            if n % 3 != 0 {
                return Err(at.err(format!("has {n} indices, not a multiple of 3 (one triangle per 3)")));
            }
            n
        }
        None => {
            if vertex_count % 3 != 0 {
                return Err(positions_at.err(format!(
                    "without indices the vertices form consecutive triangles, but there are {vertex_count} vertices, not a multiple of 3"
                )));
            }
            vertex_count
        }
    };
    if vertex_count > u32::MAX as usize {
        return Err(positions_at.err(format!("{vertex_count} vertices are more than a mesh can index")));
    }
    reserve(&positions_at, ctx, vertex_count as u64, index_count as u64 / 3)?;

    let positions = vec3s(&flat_f32(&positions_at)?);
    let normals = match o.get("normals") {
        Some(at) => {
            let flat = attribute(&at, vertex_count, 3, "normals")?;
            for (i, n) in flat.chunks_exact(3).enumerate() {
                if n.iter().all(|&c| c == 0.0) {
                    return Err(at.element(3 * i).err(format!("the normal of vertex {i} is [0, 0, 0]")));
                }
            }
            Some(vec3s(&flat))
        }
        None => None,
    };
    let uvs = match o.get("uvs") {
        Some(at) => {
            Some(attribute(&at, vertex_count, 2, "uvs")?.chunks_exact(2).map(|c| Vec2::new(c[0], c[1])).collect())
        }
        None => None,
    };
    let colors = match o.get("colors") {
        Some(at) => Some(vec3s(&attribute(&at, vertex_count, 3, "colors")?)),
        None => None,
    };
    let indices = match o.get("indices") {
        Some(at) => {
            let indices = flat_u32(&at)?;
            if let Some(k) = indices.iter().position(|&i| i as usize >= vertex_count) {
                return Err(at
                    .element(k)
                    .err(format!("index {} is out of range (the geometry has {vertex_count} vertices)", indices[k])));
            }
            indices
        }
        None => (0..vertex_count as u32).collect(),
    };
    let compute = o.bool_or("computeNormals", false)?;
    if compute && normals.is_some() {
        return Err(o.req("computeNormals")?.err("computeNormals: true and given normals exclude each other"));
    }
    let mut mesh = Mesh { positions, normals, uvs, colors, indices, groups: Vec::new() };
    if compute {
        compute_vertex_normals(&mut mesh);
    } else {
        mesh.normalize_normals();
    }
    Ok(mesh)
}

/// A per-vertex attribute array of `per_vertex` numbers each, checked against the vertex count.
fn attribute(at: &At, vertex_count: usize, per_vertex: usize, name: &str) -> Res<Vec<f32>> {
    let len = at.array()?.len();
    if len != vertex_count * per_vertex {
        return Err(at.err(format!(
            "{name} has {len} numbers, but {vertex_count} vertices need {} ({per_vertex} per vertex)",
            vertex_count * per_vertex
        )));
    }
    flat_f32(at)
}

fn vec3s(flat: &[f32]) -> Vec<Vec3> {
    flat.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect()
}
