//! Prepare: the scene flattened to a draw list, with matrices, lights and materials ready for
//! the frame.
//!
//! Matrices are composed in f64 (three.js's CPU side) and rounded to f32 once, as WebGL
//! uploads them. Each draw records how it shades: unlit, flat, Gouraud or Phong, where a mesh
//! without normals always shades flat (DESIGN.md §4).

use super::auto_camera::auto_camera;
use super::RenderError;
use crate::geometry::Mesh;
use crate::image::{MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE};
use crate::raster::setup::Cull;
use crate::scene::{LightingModel, MaterialKind, Scene, Shading, Side, ToneMapping};
use crate::shading::{tonemap, LightSet, SurfaceMaterial};
use glam::{DMat3, Mat3, Mat4, Vec3};

/// How a draw's pixels get their colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Unlit,
    Flat,
    Gouraud,
    Phong,
}

pub struct Draw<'s> {
    pub mesh: &'s Mesh,
    pub material: usize,
    pub model_view: Mat4,
    pub normal_matrix: Mat3,
    /// The world matrix has a negative determinant: front-face winding flips.
    pub mirrored: bool,
    pub mode: Mode,
    pub side: Side,
    pub vertex_colors: bool,
}

impl Draw<'_> {
    pub fn cull(&self) -> Cull {
        match self.side {
            Side::Front => Cull::Back,
            Side::Back => Cull::Front,
            Side::Double => Cull::None,
        }
    }
}

pub struct Prepared<'s> {
    pub width: u32,
    pub height: u32,
    pub model: LightingModel,
    pub tone_mapping: ToneMapping,
    pub exposure: f32,
    /// sRGB-encoded, as given.
    pub background: Vec3,
    pub orthographic: bool,
    pub near: f32,
    pub far: f32,
    pub projection: Mat4,
    pub lights: LightSet,
    pub materials: Vec<SurfaceMaterial>,
    pub draws: Vec<Draw<'s>>,
}

pub fn prepare<'s>(scene: &'s Scene, size: [u32; 2]) -> Result<Prepared<'s>, RenderError> {
    let [width, height] = size;
    if width == 0
        || height == 0
        || width > MAX_IMAGE_SIDE
        || height > MAX_IMAGE_SIDE
        || width as u64 * height as u64 > MAX_IMAGE_PIXELS
    {
        return Err(RenderError::ImageSize { width, height });
    }
    if !tonemap::is_supported(scene.tone_mapping) {
        return Err(RenderError::Unsupported(format!("tone mapping {:?} is not supported yet", scene.tone_mapping)));
    }
    if scene.model == LightingModel::Textbook && scene.tone_mapping != ToneMapping::None {
        return Err(RenderError::Unsupported(
            "tone mapping belongs to the threejs model; the textbook model has none".into(),
        ));
    }
    for m in &scene.materials {
        if m.kind == MaterialKind::Standard {
            return Err(RenderError::Unsupported("MeshStandardMaterial is not supported yet".into()));
        }
    }
    let aspect = width as f64 / height as f64;
    let camera = scene.camera.unwrap_or_else(|| auto_camera(scene, aspect));
    let view = camera.view_matrix();
    let (near, far) = camera.near_far();
    let materials: Vec<SurfaceMaterial> =
        scene.materials.iter().map(|m| SurfaceMaterial::new(m, scene.model)).collect();
    let mut draws = Vec::new();
    let mut problem = None;
    scene.visit(|node, world| {
        let Some(g) = node.geometry else { return };
        let name = || node.name.clone().unwrap_or_else(|| "(unnamed)".into());
        let (Some(mesh), Some(material)) = (scene.geometries.get(g), scene.materials.get(node.material)) else {
            problem = Some(format!("object {} refers to a missing geometry or material", name()));
            return;
        };
        if material.transparent && material.opacity < 1.0 {
            // The transparent pass (DESIGN.md §3, step 8) is not built yet: refuse rather than
            // draw it opaque.
            problem
                .get_or_insert(format!("object {}: transparent materials (opacity < 1) are not supported yet", name()));
            return;
        }
        let mv = view * *world;
        let normal_matrix = DMat3::from_mat4(mv).inverse().transpose();
        let mode = match (material.is_lit(), &mesh.normals, material.shading) {
            (false, _, _) => Mode::Unlit,
            (true, None, _) | (true, _, Shading::Flat) => Mode::Flat,
            (true, Some(_), Shading::Gouraud) => Mode::Gouraud,
            (true, Some(_), Shading::Phong) => Mode::Phong,
        };
        draws.push(Draw {
            mesh,
            material: node.material,
            model_view: mv.as_mat4(),
            normal_matrix: normal_matrix.as_mat3(),
            mirrored: DMat3::from_mat4(*world).determinant() < 0.0,
            mode,
            side: material.side,
            vertex_colors: material.vertex_colors,
        });
    });
    if let Some(problem) = problem {
        return Err(RenderError::Unsupported(problem));
    }
    Ok(Prepared {
        width,
        height,
        model: scene.model,
        tone_mapping: scene.tone_mapping,
        exposure: scene.tone_mapping_exposure,
        background: scene.background,
        orthographic: camera.is_orthographic(),
        near: near as f32,
        far: far as f32,
        projection: camera.projection_matrix(aspect).as_mat4(),
        lights: LightSet::new(scene, &view, scene.model),
        materials,
        draws,
    })
}
