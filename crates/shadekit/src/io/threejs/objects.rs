//! Pass 2: the scene's node tree, lights and camera from the [`Tree`] of pass 1.
//!
//! Nodes are visited as WebGLRenderer's `projectObject` visits them: an invisible node ends its
//! subtree; a node whose `layers` share no bit with the camera's is not drawn (a light not used)
//! but its children still are; a `Group` that passes the layer test sets the `groupOrder` of its
//! subtree to its `renderOrder` (the first key of three.js's sort). Meshes become drawing nodes;
//! everything else becomes a group node (its children kept), except `LOD`, whose levels three.js
//! switches by distance: it is skipped with its subtree. Only what a drawn mesh uses is built or
//! checked ([`Geometries::use_geometry`], [`Materials::require`]).

use super::geometry::{Geometries, Sink};
use super::materials::Materials;
use super::tree::Tree;
use super::{hex_color, Warnings};
use crate::color::Rgb;
use crate::geometry::Mesh;
use crate::io::json_reader::{orthographic_extents, At, Invalid, Obj, Res};
use crate::io::primitives::Totals;
use crate::io::Limits;
use crate::scene::{Light, LightKind, Node, Projection};
use glam::DVec3;

const NODE_KEYS: &[&str] = &[
    "uuid",
    "type",
    "name",
    "castShadow",
    "receiveShadow",
    "visible",
    "frustumCulled",
    "renderOrder",
    "static",
    "matrixAutoUpdate",
    "layers",
    "matrix",
    "up",
    "pivot",
    "userData",
    "children",
    "animations",
    "position",
    "rotation",
    "quaternion",
    "scale",
    "morphTargetDictionary",
    "morphTargetInfluences",
    "shadow",
];

/// The keys a node type adds to [`NODE_KEYS`] (for the types we read).
fn type_keys(kind: &str) -> Option<&'static [&'static str]> {
    Some(match kind {
        "Scene" => &[
            "background",
            "environment",
            "fog",
            "backgroundBlurriness",
            "backgroundIntensity",
            "backgroundRotation",
            "environmentIntensity",
            "environmentRotation",
        ],
        "Group" | "Object3D" | "Bone" => &[],
        "Mesh" => &["geometry", "material"],
        "PerspectiveCamera" => &["fov", "zoom", "near", "far", "focus", "aspect", "filmGauge", "filmOffset", "view"],
        "OrthographicCamera" => &["zoom", "left", "right", "top", "bottom", "near", "far", "view"],
        "AmbientLight" => &["color", "intensity"],
        "HemisphereLight" => &["color", "intensity", "groundColor"],
        "DirectionalLight" => &["color", "intensity", "target"],
        "PointLight" => &["color", "intensity", "distance", "decay"],
        "SpotLight" => &["color", "intensity", "distance", "angle", "penumbra", "decay", "target", "map"],
        _ => return None,
    })
}

/// Drawables three.js renders and we cannot: skipped, children kept.
const UNSUPPORTED_DRAWABLES: &[&str] = &[
    "Line",
    "LineLoop",
    "LineSegments",
    "Points",
    "PointCloud",
    "Sprite",
    "SkinnedMesh",
    "InstancedMesh",
    "BatchedMesh",
];

pub(super) struct Builder<'a, 't, 'w> {
    pub tree: &'t Tree<'a>,
    pub camera_layers: u32,
    pub geometries: Geometries<'a>,
    pub materials: Materials<'a>,
    pub meshes: Vec<Mesh>,
    pub lights: Vec<Light>,
    pub limits: &'t Limits,
    pub totals: Totals,
    pub warnings: &'w mut Warnings,
    /// `(groupOrder, renderOrder)` of each drawn mesh; a drawn node's `render_order` indexes it
    /// until [`Builder::finish_render_order`].
    pub order_keys: Vec<(f64, f64)>,
    /// The first drawn material that a scene fog would apply to: (material, mesh).
    pub fogged: Option<(String, String)>,
}

impl Builder<'_, '_, '_> {
    /// Node `i` and its subtree, or `None` when nothing of it is drawn (invisible, or LOD).
    pub fn node(&mut self, i: usize, group_order: f64) -> Res<Option<Node>> {
        let tree = self.tree;
        let n = &tree.nodes[i];
        if !n.visible {
            return Ok(None);
        }
        let shown = n.layers & self.camera_layers != 0;
        let mut group_order = group_order;
        let mut node = Node { name: n.name.map(str::to_owned), matrix: n.local, ..Default::default() };
        if let Some(extra) = type_keys(n.kind) {
            for key in n.obj.map.keys() {
                if !NODE_KEYS.contains(&key) && !extra.contains(&key) {
                    let at = n.obj.get(key).unwrap_or_else(|| n.at.clone());
                    self.warnings.push(&at, format!("unknown {} field \"{key}\" is ignored", n.kind));
                }
            }
        }
        match n.kind {
            "Group" => {
                if shown {
                    group_order = n.render_order;
                }
            }
            "Scene" | "Object3D" | "Bone" | "PerspectiveCamera" | "OrthographicCamera" => {}
            "AmbientLight" | "HemisphereLight" | "DirectionalLight" | "PointLight" | "SpotLight" => {
                if shown {
                    self.light(i)?;
                }
            }
            "Mesh" => {
                if shown {
                    self.mesh(i, &mut node, group_order)?;
                }
            }
            "LOD" => {
                self.warnings.push(&n.at, "LOD is not supported: it is skipped with all its levels and children");
                return Ok(None);
            }
            "RectAreaLight" => {
                if shown {
                    self.warnings.push(
                        &n.at,
                        "RectAreaLight is ignored (it lights only MeshStandardMaterial and MeshPhysicalMaterial)",
                    );
                }
            }
            "LightProbe" => {
                if shown {
                    self.warnings.push(&n.at, "LightProbe is not supported: its light is left out");
                }
            }
            kind if UNSUPPORTED_DRAWABLES.contains(&kind) => {
                if shown {
                    self.warnings
                        .push(&n.at, format!("{kind} is not supported: it is not drawn (its children are)"));
                }
            }
            other => self.warnings.push(
                &n.at,
                format!(
                    "unknown object type \"{other}\": three.js's ObjectLoader loads it as a plain Object3D, which draws nothing"
                ),
            ),
        }
        for &c in &n.children {
            if let Some(child) = self.node(c, group_order)? {
                node.children.push(child);
            }
        }
        Ok(Some(node))
    }

    fn mesh(&mut self, i: usize, node: &mut Node, group_order: f64) -> Res<()> {
        let n = &self.tree.nodes[i];
        let o = &n.obj;
        let Some(geometry_at) = o.get("geometry") else {
            self.warnings.push(&n.at, "a Mesh without geometry draws nothing");
            return Ok(());
        };
        let gi = self.geometries.lookup(&geometry_at)?;
        let (material, group_materials) = match o.get("material") {
            None => (self.materials.add_default(), Vec::new()),
            Some(at) if at.value.as_array().is_some() => {
                let list = at.items()?.iter().map(|m| self.materials.lookup(m)).collect::<Res<Vec<_>>>()?;
                let Some(&first) = list.first() else {
                    // An empty material array draws nothing in three.js.
                    return Ok(());
                };
                (first, list)
            }
            Some(at) => (self.materials.lookup(&at)?, Vec::new()),
        };
        if group_materials.is_empty() && !self.materials.visible(material) {
            return Ok(());
        }
        if !group_materials.is_empty() && group_materials.iter().all(|&m| !self.materials.visible(m)) {
            return Ok(());
        }
        let mut sink =
            Sink { meshes: &mut self.meshes, limits: self.limits, totals: &mut self.totals, warnings: self.warnings };
        let built = self.geometries.use_geometry(gi, &mut sink)?;
        let mesh = &self.meshes[built.index];
        let drawn: Vec<usize> = if group_materials.is_empty() {
            vec![material]
        } else {
            if mesh.groups.is_empty() {
                self.warnings.push(
                    &o.get("material").unwrap_or_else(|| n.at.clone()),
                    "a material array on a geometry without groups draws nothing (as in three.js)",
                );
            }
            let mut used: Vec<usize> =
                mesh.groups.iter().filter_map(|g| group_materials.get(g.material_index as usize).copied()).collect();
            used.sort_unstable();
            used.dedup();
            used
        };
        for &m in &drawn {
            if !self.materials.visible(m) {
                continue;
            }
            let extra = self.materials.require(m, &n.at.pointer, self.warnings)?;
            let material = &self.materials.list[m];
            if extra.uses_alpha && material.vertex_colors && built.vertex_alpha {
                return Err(Invalid {
                    pointer: self.materials.pointer(m).to_owned(),
                    message: format!(
                        "per-vertex alpha (a color attribute with itemSize 4) on a material whose alpha matters (transparent, alphaTest or alphaHash) is not supported (the mesh at {})",
                        n.at.pointer
                    ),
                });
            }
            if extra.fog && self.fogged.is_none() {
                self.fogged = Some((self.materials.pointer(m).to_owned(), n.at.pointer.clone()));
            }
        }
        if built.morph {
            if let Some(at) = o.get("morphTargetInfluences") {
                let influences = at.items()?.iter().map(At::f64).collect::<Res<Vec<_>>>()?;
                if influences.iter().any(|&w| w != 0.0) {
                    return Err(at.err("morph targets with an influence other than 0 are not supported"));
                }
            }
        }
        node.geometry = Some(built.index);
        node.material = material;
        node.group_materials = group_materials;
        node.render_order = self.order_keys.len() as i32;
        self.order_keys.push((group_order + 0.0, n.render_order + 0.0));
        Ok(())
    }

    fn light(&mut self, i: usize) -> Res<()> {
        let tree = self.tree;
        let n = &tree.nodes[i];
        let o = &n.obj;
        if self.lights.len() >= self.limits.max_lights {
            return Err(n.at.err(format!("more than {} lights, over the limit", self.limits.max_lights)));
        }
        let color = color_or(o, "color", Rgb::ONE)?;
        let intensity = o.opt("intensity", At::f32)?.unwrap_or(1.0);
        let position = tree.position(i);
        let number = |key: &str, default: f64| -> Res<f64> { o.f64_or(key, default) };
        let narrow = |key: &str, default: f32| -> Res<f32> { Ok(o.opt(key, At::f32)?.unwrap_or(default)) };
        let kind = match n.kind {
            "AmbientLight" => LightKind::Ambient,
            "HemisphereLight" => LightKind::Hemisphere { ground: color_or(o, "groundColor", Rgb::ONE)?, position },
            "DirectionalLight" => LightKind::Directional { position, target: self.target(o)? },
            "PointLight" => LightKind::Point {
                position,
                distance: narrow("distance", 0.0)?,
                decay: narrow("decay", 2.0)?,
                attenuation: [1.0, 0.0, 0.0],
            },
            _ => {
                if let Some(at) = o.get("map") {
                    if !at.value.is_null() {
                        return Err(at.err("a SpotLight's map (a projected texture) is not supported yet"));
                    }
                }
                LightKind::Spot {
                    position,
                    target: self.target(o)?,
                    angle: number("angle", std::f64::consts::PI / 3.0)?,
                    penumbra: narrow("penumbra", 0.0)?,
                    distance: narrow("distance", 0.0)?,
                    decay: narrow("decay", 2.0)?,
                    attenuation: [1.0, 0.0, 0.0],
                }
            }
        };
        self.lights.push(Light { color, intensity, kind });
        Ok(())
    }

    /// A directional or spot light's target: the world position of the node with that uuid,
    /// or the origin (three.js's new `Object3D`) when there is none.
    fn target(&self, o: &Obj) -> Res<DVec3> {
        let Some(at) = o.get("target") else { return Ok(DVec3::ZERO) };
        let uuid = at.str()?;
        Ok(self.tree.by_uuid.get(uuid).map_or(DVec3::ZERO, |&t| self.tree.position(t)))
    }

    /// Replaces each drawn node's key index by its final `render_order`: three.js's
    /// `renderOrder` itself when every `groupOrder` is 0 and every `renderOrder` a 32-bit whole
    /// number, else the rank of `(groupOrder, renderOrder)` among the distinct pairs, which
    /// sorts exactly as three.js's two keys do.
    pub fn finish_render_order(&self, roots: &mut [Node]) {
        let keys = &self.order_keys;
        let plain = keys.iter().all(|&(g, r)| g == 0.0 && r.fract() == 0.0 && r.abs() <= i32::MAX as f64);
        let finals: Vec<i32> = if plain {
            keys.iter().map(|&(_, r)| r as i32).collect()
        } else {
            let mut distinct = keys.clone();
            distinct.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
            distinct.dedup();
            keys.iter().map(|k| distinct.partition_point(|d| d < k) as i32).collect()
        };
        fn walk(node: &mut Node, finals: &[i32]) {
            if node.geometry.is_some() {
                node.render_order = finals[node.render_order as usize];
            }
            for child in &mut node.children {
                walk(child, finals);
            }
        }
        for root in roots {
            walk(root, &finals);
        }
    }
}

fn color_or(o: &Obj, key: &str, default: Rgb) -> Res<Rgb> {
    Ok(o.opt(key, hex_color)?.unwrap_or(default))
}

/// The projection of camera node `o` and its aspect (width / height), with the place to blame
/// for a bad aspect.
pub(super) fn projection<'a>(o: &Obj<'a>, at: &At<'a>) -> Res<(Projection, f64, At<'a>)> {
    let perspective = o.req("type")?.str()? == "PerspectiveCamera";
    if let Some(view) = o.get("view") {
        if !view.value.is_null() {
            let enabled = match view.object()?.get("enabled") {
                Some(e) => e.bool()?,
                None => true,
            };
            if enabled {
                return Err(view.err("a camera view offset (setViewOffset) is not supported"));
            }
        }
    }
    let zoom = o.opt("zoom", |at| at.f64_where(|v| v > 0.0, "a number > 0"))?.unwrap_or(1.0);
    if perspective {
        if let Some(f) = o.get("filmOffset") {
            if f.f64()? != 0.0 {
                return Err(f.err("a camera filmOffset other than 0 is not supported"));
            }
        }
        let fov = o.opt("fov", |at| at.f64_where(|v| v > 0.0 && v < 180.0, "in (0, 180) degrees"))?.unwrap_or(50.0);
        let aspect_at = o.get("aspect");
        let aspect = o.opt("aspect", |at| at.f64_where(|v| v > 0.0, "a number > 0"))?.unwrap_or(1.0);
        let near = o.opt("near", |at| at.f64_where(|v| v > 0.0, "a number > 0"))?.unwrap_or(0.1);
        let far = far(o, near)?;
        let blame = aspect_at.unwrap_or_else(|| at.clone());
        Ok((Projection::Perspective { fov, near, far, aspect: Some(aspect), zoom }, aspect, blame))
    } else {
        let (left, right, top, bottom) = orthographic_extents(o)?;
        let near = o.f64_or("near", 0.1)?;
        let far = far(o, near)?;
        let aspect = ((right - left) / (top - bottom)).abs();
        Ok((Projection::Orthographic { left, right, top, bottom, near, far, zoom }, aspect, at.clone()))
    }
}

fn far(o: &Obj, near: f64) -> Res<f64> {
    match o.get("far") {
        Some(at) => at.f64_where(|v| v > near, &format!("a number > near ({near})")),
        None if 2000.0 > near => Ok(2000.0),
        None => Err(o.err(format!("near ({near}) must be less than far (default 2000)"))),
    }
}
