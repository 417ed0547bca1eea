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
use crate::raster::setup::{Cull, MAX_DRAWS};
use crate::raster::triangles::MAX_CHUNKS;
use crate::scene::{DrawOrder, LightingModel, MaterialKind, Scene, Shading, Side, ToneMapping};
use crate::shading::{tonemap, LightSet, SurfaceMaterial};
use glam::{DMat3, DVec3, Mat3, Mat4, Vec3};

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
    /// The part of `mesh.indices` this draw rasterizes (a whole mesh, or one geometry group).
    pub first_index: usize,
    pub index_count: usize,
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

/// The most triangles one frame draws: raster triangle ids are 32 bits (set-up chunk, index
/// within it; see `raster::triangles`). Ten times the loaders' default limit.
pub const MAX_DRAWN_TRIANGLES: usize = 500_000_000;
const _: () = assert!(MAX_DRAWN_TRIANGLES.div_ceil(super::geometry_pass::SETUP_CHUNK) < MAX_CHUNKS);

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
    let mut sort_keys = Vec::new();
    let mut problem = None;
    let mut tree_index = 0usize;
    let view_projection = camera.projection_matrix(aspect) * view;
    scene.visit(|node, world| {
        tree_index += 1;
        let Some(g) = node.geometry else { return };
        let name = || node.name.clone().unwrap_or_else(|| "(unnamed)".into());
        let Some(mesh) = scene.geometries.get(g) else {
            problem = Some(format!("object {} refers to a missing geometry", name()));
            return;
        };
        // (material, first index, index count) of each part drawn.
        let all = mesh.indices.len();
        let parts: Vec<(usize, usize, usize)> = if node.group_materials.is_empty() {
            vec![(node.material, 0, all)]
        } else {
            mesh.groups
                .iter()
                .filter_map(|grp| {
                    let material = *node.group_materials.get(grp.material_index as usize)?;
                    let start = (grp.start as usize).min(all);
                    let end = (grp.start as usize).saturating_add(grp.count as usize).min(all);
                    Some((material, start, end - start))
                })
                .collect()
        };
        let mv = view * *world;
        let normal_matrix = DMat3::from_mat4(mv).inverse().transpose();
        let mirrored = DMat3::from_mat4(*world).determinant() < 0.0;
        let sort_z = (view_projection * *world * bounding_center(mesh).extend(1.0)).z;
        for (material_index, first_index, index_count) in parts {
            let Some(material) = scene.materials.get(material_index) else {
                problem = Some(format!("object {} refers to a missing material", name()));
                return;
            };
            if !material.visible || index_count < 3 {
                continue;
            }
            if material.transparent && material.opacity < 1.0 {
                // The transparent pass (DESIGN.md §3, step 8) is not built yet: refuse rather
                // than draw it opaque.
                problem.get_or_insert(format!(
                    "object {}: transparent materials (opacity < 1) are not supported yet",
                    name()
                ));
                return;
            }
            let mode = match (material.is_lit(), &mesh.normals, material.shading) {
                (false, _, _) => Mode::Unlit,
                (true, None, _) | (true, _, Shading::Flat) => Mode::Flat,
                (true, Some(_), Shading::Gouraud) => Mode::Gouraud,
                (true, Some(_), Shading::Phong) => Mode::Phong,
            };
            sort_keys.push((node.render_order, material_index, sort_z, tree_index));
            draws.push(Draw {
                mesh,
                first_index,
                index_count,
                material: material_index,
                model_view: mv.as_mat4(),
                normal_matrix: normal_matrix.as_mat3(),
                mirrored,
                mode,
                side: material.side,
                vertex_colors: material.vertex_colors,
            });
        }
    });
    if scene.draw_order == DrawOrder::ThreeJs {
        let mut order: Vec<usize> = (0..draws.len()).collect();
        order.sort_by(|&a, &b| {
            let (ka, kb) = (&sort_keys[a], &sort_keys[b]);
            (ka.0, ka.1).cmp(&(kb.0, kb.1)).then(ka.2.total_cmp(&kb.2)).then(ka.3.cmp(&kb.3))
        });
        let mut slots: Vec<Option<Draw>> = draws.into_iter().map(Some).collect();
        draws = order.into_iter().filter_map(|i| slots[i].take()).collect();
    }
    if let Some(problem) = problem {
        return Err(RenderError::Unsupported(problem));
    }
    check_frame_counts(draws.len(), draws.iter().map(|d| d.index_count / 3).sum())?;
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

/// Refuses a frame of more draws (meshes, or each material group of one) or triangles than its
/// raster triangles can address.
fn check_frame_counts(draws: usize, triangles: usize) -> Result<(), RenderError> {
    if triangles > MAX_DRAWN_TRIANGLES {
        return Err(RenderError::Unsupported(format!(
            "{triangles} triangles to draw: more than the {MAX_DRAWN_TRIANGLES} a frame can hold"
        )));
    }
    if draws > MAX_DRAWS {
        return Err(RenderError::Unsupported(format!(
            "{draws} meshes and material groups to draw: more than the {MAX_DRAWS} a frame can hold"
        )));
    }
    Ok(())
}

/// three.js `computeBoundingSphere`'s centre: the centre of the bounding box, in f64.
fn bounding_center(mesh: &Mesh) -> DVec3 {
    let mut min = DVec3::splat(f64::INFINITY);
    let mut max = DVec3::splat(f64::NEG_INFINITY);
    for p in &mesh.positions {
        min = min.min(p.as_dvec3());
        max = max.max(p.as_dvec3());
    }
    if mesh.positions.is_empty() {
        DVec3::ZERO
    } else {
        (min + max) * 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_of_more_draws_or_triangles_than_it_can_address_is_refused() {
        assert!(check_frame_counts(MAX_DRAWS, MAX_DRAWN_TRIANGLES).is_ok());
        let too_many_draws = check_frame_counts(MAX_DRAWS + 1, MAX_DRAWN_TRIANGLES).unwrap_err().to_string();
        assert!(too_many_draws.contains("134217729 meshes and material groups"), "{too_many_draws}");
        let too_many_triangles = check_frame_counts(1, MAX_DRAWN_TRIANGLES + 1).unwrap_err().to_string();
        assert!(too_many_triangles.contains("500000001 triangles"), "{too_many_triangles}");
    }
}
