//! Shading one visible pixel: interpolate what its triangle carries and evaluate the model.
//!
//! flat = the face normal (textbook: the colour computed once per face); Gouraud = the vertex
//! components, interpolated perspective-correctly; Phong = the interpolated, renormalised
//! normal, lit here. Back faces that are drawn use the negated normal (SHADING.md §S).

use super::geometry_pass::{view_vector, GeometryPass};
use super::prepare::{Mode, Prepared};
use crate::scene::LightingModel;
use crate::shading::{shade, Components, SurfacePoint};
use glam::Vec3;

/// What shading a pixel produced, before resolve.
pub struct Sample {
    pub components: Components,
    /// Unit view-space shading normal.
    pub normal: Vec3,
    /// View-space distance along −Z.
    pub view_depth: f32,
}

impl Prepared<'_> {
    pub fn shade_pixel(&self, pass: &GeometryPass, triangle_id: u32, px: u32, py: u32) -> Sample {
        let tri = &pass.triangles[triangle_id as usize];
        let draw = &self.draws[tri.draw as usize];
        let verts = &pass.vertices[tri.draw as usize];
        let (_, b) = tri.interpolation_weights(px, py);
        let t = draw.first_index + tri.triangle as usize * 3;
        let idx = [draw.mesh.indices[t], draw.mesh.indices[t + 1], draw.mesh.indices[t + 2]];
        let w = [b.x, b.y, b.z];
        let lerp3 = |v: &[Vec3]| v[idx[0] as usize] * w[0] + v[idx[1] as usize] * w[1] + v[idx[2] as usize] * w[2];
        let position = lerp3(&verts.out.view_position);
        let sign = if tri.back_facing { -1.0 } else { 1.0 };
        let face = &pass.faces[triangle_id as usize];
        let smooth_normal = || verts.out.view_normal.as_ref().map(|n| lerp3(n).normalize_or_zero() * sign);
        let base_color = || match &verts.base_color {
            Some(c) => lerp3(c),
            None => self.materials[draw.material].color,
        };
        let material = &self.materials[draw.material];
        let lit = |normal: Vec3| {
            let point = SurfacePoint {
                position,
                normal,
                view: view_vector(self.orthographic, position),
                base_color: base_color(),
            };
            (shade(self.model, material, &self.lights, &point), normal)
        };
        let (components, normal) = match draw.mode {
            Mode::Unlit => {
                (Components { emissive: base_color(), ..Components::ZERO }, smooth_normal().unwrap_or(face.normal))
            }
            Mode::Flat if self.model == LightingModel::Textbook => (face.components, face.normal),
            Mode::Flat => lit(face.normal),
            Mode::Gouraud => {
                let per_vertex = if tri.back_facing { &verts.gouraud_back } else { &verts.gouraud_front };
                let g = per_vertex.as_ref().expect("gouraud results for the drawn side");
                let c = Components::blend(&idx.map(|i| g[i as usize]), w);
                (c, smooth_normal().unwrap_or(face.normal))
            }
            Mode::Phong => lit(smooth_normal().unwrap_or(face.normal)),
        };
        Sample { components, normal, view_depth: -position.z }
    }
}
