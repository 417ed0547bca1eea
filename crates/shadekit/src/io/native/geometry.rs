//! Geometry objects: three.js's primitive generators by their parameter names, inline
//! `BufferGeometry` meshes, and references to model files.
//!
//! Sizes are checked before memory is spent: a primitive's `counts()` and an inline mesh's array
//! lengths go against the scene's running vertex and triangle totals ([`Limits`]) before the mesh
//! is built or its arrays converted. The primitives' parameters are read by
//! `io/primitives.rs`, shared with the three.js loader (segment counts floored,
//! counts that would divide by zero refused); angles are degrees in the file and radians in the
//! parameter structs. Every mesh is validated ([`Mesh::validate`]) before
//! it enters the scene, so the renderer can index without checks.
//!
//! [`Limits`]: crate::io::Limits

use super::Ctx;
use crate::geometry::{compute_vertex_normals, Mesh};
use crate::io::json::parse::Earlier;
use crate::io::json_reader::{flat_f32, flat_u32, At, Obj, Res};
use crate::io::paths::resolve_in_scene_folder;
use crate::io::primitives::{self, AngleUnit, Totals};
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
            let keys = primitives::keys(kind).unwrap_or(&["type"]);
            o.only(keys)?;
            let params = primitives::parse(kind, &o, AngleUnit::Degrees)?;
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
    let mut totals = Totals { vertices: ctx.vertices, triangles: ctx.triangles };
    primitives::reserve(at, ctx.limits, &mut totals, vertices, triangles)?;
    ctx.vertices = totals.vertices;
    ctx.triangles = totals.triangles;
    Ok(())
}

/// `{"type": "file", "path": ...}`: the path policy first, then "not supported yet".
fn model_file(o: &Obj, ctx: &Ctx) -> crate::io::json_reader::Invalid {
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

/// Whether an object's `key` after `earlier` is a vertex attribute of a `BufferGeometry`, which
/// [`buffer_geometry`] reads only as f32 ([`flat_f32`]), so the parser may store it so. A rule for
/// `io/json/parse.rs`.
pub(crate) fn f32_array(earlier: &Earlier, key: &str) -> bool {
    matches!(key, "positions" | "normals" | "uvs" | "colors") && earlier.str("type") == Some("BufferGeometry")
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
