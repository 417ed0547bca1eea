//! shadekit: a CPU renderer of the classic lighting and shading models.
//!
//! The pipeline, module by module: [`io`] loads a file into a [`scene::Scene`]; [`render`]
//! prepares it (draw list, view-space lights) and runs the [`raster`] stages, which call the
//! lighting models of [`shading`] for every visible pixel; [`image`] holds the resulting
//! [`image::Frame`] and writes PNG and EXR files. Architecture: `shared/DESIGN.md`; maths:
//! `shared/SHADING.md`.

pub mod ab;
pub mod color;
pub mod geometry;
pub mod image;
pub mod io;
pub mod parallel;
pub mod raster;
pub mod render;
pub mod scene;
pub mod shading;
#[cfg(test)]
mod test_rng;
