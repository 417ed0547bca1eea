//! The object tree: nodes with a transform, an optional geometry and a material, and children.
//!
//! A node's local matrix is T·R·S, built as three.js's `Object3D.updateMatrix` builds it: the
//! Euler angles (degrees in the file, order XYZ, i.e. the matrix Rx·Ry·Rz) become a quaternion
//! (`Quaternion.setFromEuler`) and the matrix comes from `Matrix4.compose`, in f64, so the
//! rounding follows three.js's. Depth and node count are checked on entry to each node, before
//! its children are read, so recursion is bounded by the depth limit (and serde_json's own
//! nesting limit of 128 already bounds the document). Each geometry object becomes one mesh in
//! the scene's list; a node without `geometry` is a group.

use super::geometry::parse_geometry;
use super::materials::Materials;
use super::{deg_to_rad, Ctx};
use crate::geometry::Mesh;
use crate::io::json::Value;
use crate::io::json_reader::{At, Obj, Res};
use crate::io::threejs::transform;
use crate::scene::Node;
use glam::{DMat4, DVec3};

const OBJECT_KEYS: &[&str] = &["name", "geometry", "material", "position", "rotation", "scale", "children"];

/// Reads the top-level `objects` list (its nodes have depth 1).
pub(super) fn parse_objects(
    at: &At,
    ctx: &mut Ctx,
    mats: &mut Materials,
    geometries: &mut Vec<Mesh>,
) -> Res<Vec<Node>> {
    parse_list(at, 1, ctx, mats, geometries)
}

fn parse_list(
    at: &At,
    depth: usize,
    ctx: &mut Ctx,
    mats: &mut Materials,
    geometries: &mut Vec<Mesh>,
) -> Res<Vec<Node>> {
    let items = at.array()?;
    let mut nodes = Vec::new();
    for (i, value) in items.iter().enumerate() {
        nodes.push(parse_node(&at.index(i, value), depth, ctx, mats, geometries)?);
    }
    Ok(nodes)
}

fn parse_node(at: &At, depth: usize, ctx: &mut Ctx, mats: &mut Materials, geometries: &mut Vec<Mesh>) -> Res<Node> {
    if depth > ctx.limits.max_node_depth {
        return Err(at.err(format!("objects nest {depth} deep, over the limit of {}", ctx.limits.max_node_depth)));
    }
    ctx.nodes += 1;
    if ctx.nodes > ctx.limits.max_nodes {
        return Err(at.err(format!("more than {} objects, over the limit", ctx.limits.max_nodes)));
    }
    let o = at.object()?;
    o.only(OBJECT_KEYS)?;
    let name = o.opt("name", |at| at.str().map(str::to_owned))?;
    let matrix = local_matrix(&o)?;
    let geometry = match o.get("geometry") {
        Some(g) => {
            let mesh = parse_geometry(&g, ctx)?;
            geometries.push(mesh);
            Some(geometries.len() - 1)
        }
        None => None,
    };
    let material = match (o.get("material"), geometry) {
        (Some(m), Some(_)) => mats.resolve(&m)?,
        (Some(m), None) => {
            return Err(m.err("a material needs a geometry on the same object (an object without geometry is a group)"))
        }
        (None, _) => mats.default_index(),
    };
    let children = match o.get("children") {
        Some(c) => parse_list(&c, depth + 1, ctx, mats, geometries)?,
        None => Vec::new(),
    };
    Ok(Node { name, matrix, geometry, material, children, ..Default::default() })
}

/// `position`, `rotation` (degrees, XYZ) and `scale` (a number or a triple) as T·R·S.
fn local_matrix(o: &Obj) -> Res<DMat4> {
    let position = o.vec3_or("position", DVec3::ZERO)?;
    let rotation = o.vec3_or("rotation", DVec3::ZERO)?;
    let scale = match o.get("scale") {
        None => DVec3::ONE,
        Some(at) => {
            let s = match at.value {
                Value::Number(_) => DVec3::splat(at.f64()?),
                Value::Array(_) => at.vec3()?,
                other => {
                    return Err(at.err(format!(
                        "expected a number or an array of 3 numbers, found {}",
                        crate::io::json_reader::type_name(other)
                    )))
                }
            };
            if s.x == 0.0 || s.y == 0.0 || s.z == 0.0 {
                return Err(at.err("scale must not be 0 (the object would collapse and its normals be undefined)"));
            }
            s
        }
    };
    let matrix = compose(position, rotation, scale);
    if !matrix.is_finite() {
        return Err(o.err("the object's transform is not finite"));
    }
    Ok(matrix)
}

/// three.js `Quaternion.setFromEuler(order XYZ)` followed by `Matrix4.compose` (the same code
/// the three.js JSON loader composes with, so the two formats agree to the bit).
fn compose(position: DVec3, rotation_degrees: DVec3, scale: DVec3) -> DMat4 {
    let (x, y, z) = (deg_to_rad(rotation_degrees.x), deg_to_rad(rotation_degrees.y), deg_to_rad(rotation_degrees.z));
    transform::compose(position, transform::quaternion_from_euler(x, y, z, "XYZ"), scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compose_is_translation_times_rx_ry_rz_times_scale() {
        let (p, r, s) = (DVec3::new(1.0, 2.0, 3.0), DVec3::new(30.0, 45.0, 60.0), DVec3::new(2.0, 3.0, 4.0));
        let expected = DMat4::from_translation(p)
            * DMat4::from_rotation_x(r.x.to_radians())
            * DMat4::from_rotation_y(r.y.to_radians())
            * DMat4::from_rotation_z(r.z.to_radians())
            * DMat4::from_scale(s);
        let m = compose(p, r, s);
        assert!(m.abs_diff_eq(expected, 1e-12), "{m:?} vs {expected:?}");
    }
}
