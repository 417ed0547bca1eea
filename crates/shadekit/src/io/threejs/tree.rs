//! Pass 1 over the `object` tree: every node's type, uuid, name, flags and matrices.
//!
//! The whole tree is read before anything is built, because later steps need things from
//! anywhere in it: the camera (the first in pre-order, or the one named), a light's target (any
//! node, found by uuid in pre-order as `Object3D.getObjectByProperty` finds it, visible or not)
//! and world matrices (`matrixWorld = parent.matrixWorld × matrix`, composed in f64 as
//! `Scene.updateMatrixWorld` does; invisible nodes are updated too). Node count and depth are
//! checked on entry to each node, before its children are read.

use super::transform::{self, Notes};
use super::Warnings;
use crate::io::json_reader::{At, Obj, Res};
use crate::io::Limits;
use glam::{DMat4, DVec3};
use std::collections::HashMap;

/// One node of the file's tree.
pub(super) struct TreeNode<'a> {
    pub at: At<'a>,
    pub obj: Obj<'a>,
    pub kind: &'a str,
    pub name: Option<&'a str>,
    pub local: DMat4,
    pub world: DMat4,
    pub visible: bool,
    /// `layers.mask`, as a 32-bit set.
    pub layers: u32,
    pub render_order: f64,
    pub children: Vec<usize>,
}

pub(super) struct Tree<'a> {
    /// Pre-order; index 0 is the root.
    pub nodes: Vec<TreeNode<'a>>,
    /// The first node (in pre-order) with each uuid.
    pub by_uuid: HashMap<&'a str, usize>,
}

impl Tree<'_> {
    /// The world translation of node `i` (three.js `Vector3.setFromMatrixPosition`).
    pub fn position(&self, i: usize) -> glam::DVec3 {
        self.nodes[i].world.w_axis.truncate()
    }
}

pub(super) fn read_tree<'a>(root: &At<'a>, limits: &Limits, warnings: &mut Warnings) -> Res<Tree<'a>> {
    let mut tree = Tree { nodes: Vec::new(), by_uuid: HashMap::new() };
    read_node(root, &DMat4::IDENTITY, 1, limits, &mut tree, warnings)?;
    Ok(tree)
}

fn read_node<'a>(
    at: &At<'a>,
    parent_world: &DMat4,
    depth: usize,
    limits: &Limits,
    tree: &mut Tree<'a>,
    warnings: &mut Warnings,
) -> Res<usize> {
    if depth > limits.max_node_depth {
        return Err(at.err(format!("objects nest {depth} deep, over the limit of {}", limits.max_node_depth)));
    }
    if tree.nodes.len() >= limits.max_nodes {
        return Err(at.err(format!("more than {} objects, over the limit", limits.max_nodes)));
    }
    let obj = at.object()?;
    let kind = obj.req("type")?.str()?;
    let uuid = obj.opt("uuid", At::str)?;
    let name = obj.opt("name", At::str)?.filter(|n| !n.is_empty());
    let visible = obj.bool_or("visible", true)?;
    let layers = match obj.get("layers") {
        Some(at) => layers_mask(&at)?,
        None => 1,
    };
    let render_order = obj.f64_or("renderOrder", 0.0)?;
    let mut notes = Notes::default();
    let default_position = match kind {
        "DirectionalLight" | "SpotLight" | "HemisphereLight" => DVec3::Y,
        _ => DVec3::ZERO,
    };
    let local = transform::local_matrix(&obj, default_position, &mut notes)?;
    if notes.singular {
        let at = obj.get("matrix").unwrap_or_else(|| at.clone());
        warnings.push(
            &at,
            "the matrix is singular: three.js's ObjectLoader decomposes it to scale 1 and no rotation, and so do we",
        );
    }
    let world = *parent_world * local;
    if !world.is_finite() {
        return Err(obj.err("the object's world transform is not finite"));
    }
    let index = tree.nodes.len();
    if let Some(uuid) = uuid {
        tree.by_uuid.entry(uuid).or_insert(index);
    }
    tree.nodes.push(TreeNode {
        at: at.clone(),
        obj: obj.clone(),
        kind,
        name,
        local,
        world,
        visible,
        layers,
        render_order,
        children: Vec::new(),
    });
    if let Some(children) = obj.get("children") {
        for child in children.items()? {
            let c = read_node(&child, &world, depth + 1, limits, tree, warnings)?;
            tree.nodes[index].children.push(c);
        }
    }
    Ok(index)
}

/// `layers` (a bit mask; JavaScript's `&` reads it as a 32-bit integer).
fn layers_mask(at: &At) -> Res<u32> {
    let v = at.f64()?;
    if v.fract() != 0.0 || !(-2_147_483_648.0..=4_294_967_295.0).contains(&v) {
        return Err(at.err(format!("expected a 32-bit layer mask (a whole number), found {v}")));
    }
    Ok(if v < 0.0 { v as i32 as u32 } else { v as u32 })
}
