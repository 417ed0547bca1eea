//! The scene model: plain data, no behaviour beyond small helpers.
//!
//! Every loader (native JSON, three.js JSON, later glTF and OBJ) produces a [`Scene`]; the
//! renderer consumes it. Values are stored as the file gave them: colours sRGB-encoded, angles
//! converted to radians only where noted, transforms as f64 matrices (three.js computes its
//! matrices in f64 on the CPU and uploads them as f32; we do the same at render time).

mod camera;
mod light;
mod material;

pub use camera::{look_at_matrix, Camera, Projection};
pub use light::{Light, LightKind};
pub use material::{Material, MaterialKind, Shading, Side};

use crate::color::Rgb;
use crate::geometry::Mesh;
use glam::DMat4;

/// Which lighting model evaluates the materials (SHADING.md part A or part T).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightingModel {
    Textbook,
    ThreeJs,
}

/// The tone-mapping operators of SHADING.md §T5 (threejs model only).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ToneMapping {
    None,
    Linear,
    Reinhard,
    Cineon,
    AcesFilmic,
    AgX,
    Neutral,
}

/// A whole scene, ready to render.
#[derive(Clone, Debug)]
pub struct Scene {
    pub model: LightingModel,
    /// sRGB-encoded; written to background pixels unchanged.
    pub background: Rgb,
    /// Image size in pixels, `[width, height]`.
    pub size: [u32; 2],
    pub tone_mapping: ToneMapping,
    pub tone_mapping_exposure: f32,
    /// `None`: the automatic view framing the scene's bounding sphere.
    pub camera: Option<Camera>,
    /// World-space lights.
    pub lights: Vec<Light>,
    /// Materials referenced by index from [`Node::material`].
    pub materials: Vec<Material>,
    /// Meshes referenced by index from [`Node::geometry`].
    pub geometries: Vec<Mesh>,
    /// Root nodes.
    pub objects: Vec<Node>,
    pub draw_order: DrawOrder,
}

/// A node of the object tree.
#[derive(Clone, Debug, Default)]
pub struct Node {
    pub name: Option<String>,
    /// Local transform relative to the parent (T·R·S).
    pub matrix: DMat4,
    /// Index into [`Scene::geometries`]; `None` for a group.
    pub geometry: Option<usize>,
    /// Index into [`Scene::materials`].
    pub material: usize,
    /// three.js multi-material: when not empty, each geometry group draws with
    /// `group_materials[group.material_index]` (a group whose index has no material is not
    /// drawn), and [`Node::material`] is unused.
    pub group_materials: Vec<usize>,
    /// three.js `renderOrder`: the first key of the opaque sort ([`DrawOrder::ThreeJs`]).
    pub render_order: i32,
    pub children: Vec<Node>,
}

/// The order opaque draws are rasterized in, which decides depth ties (LessEqual: the later
/// draw wins; DESIGN.md §4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DrawOrder {
    /// Depth-first file order (native scenes).
    #[default]
    FileOrder,
    /// three.js's opaque sort: renderOrder, then material (index in [`Scene::materials`], which
    /// three.js JSON loaders fill in file order, as three.js assigns material ids), then the
    /// clip-space z of the geometry's bounding-sphere centre (front to back), then tree order.
    ThreeJs,
}

impl Node {
    /// A node drawing `geometry` with `material` at `matrix`.
    pub fn mesh(geometry: usize, material: usize, matrix: DMat4) -> Self {
        Node { matrix, geometry: Some(geometry), material, ..Default::default() }
    }
}

impl Scene {
    /// An empty scene with every default of DESIGN.md §4.
    pub fn new() -> Self {
        Scene {
            model: LightingModel::ThreeJs,
            background: Rgb::ZERO,
            size: [800, 600],
            tone_mapping: ToneMapping::None,
            tone_mapping_exposure: 1.0,
            camera: None,
            lights: Vec::new(),
            materials: Vec::new(),
            geometries: Vec::new(),
            objects: Vec::new(),
            draw_order: DrawOrder::FileOrder,
        }
    }

    /// Calls `f(node, world_matrix)` for every node, depth-first in file order.
    pub fn visit(&self, mut f: impl FnMut(&Node, &DMat4)) {
        fn walk(node: &Node, parent: &DMat4, f: &mut dyn FnMut(&Node, &DMat4)) {
            let world = *parent * node.matrix;
            f(node, &world);
            for child in &node.children {
                walk(child, &world, f);
            }
        }
        for node in &self.objects {
            walk(node, &DMat4::IDENTITY, &mut f);
        }
    }
}

impl Default for Scene {
    fn default() -> Self {
        Self::new()
    }
}
