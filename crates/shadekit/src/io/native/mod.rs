//! The native JSON scene format of DESIGN.md §4: a parsed JSON tree (`io/json`) → [`Scene`].
//!
//! Split by topic, on top of the strict, pointer-tracking accessor layer of
//! `io/json_reader.rs` (shared with the three.js loader): `scene` reads the
//! top level, the camera and the lights; `materials`, `geometry` and `objects` read their parts.
//! All of them share one [`Ctx`] that carries the file (for the path policy) and the running
//! totals that the [`Limits`] bound (vertices, triangles, nodes), so every size is checked before
//! the memory for it is allocated.
//!
//! Where DESIGN.md's table gives no range, values that three.js would accept but that can only
//! be mistakes are refused, naming the field: negative light intensities, `emissiveIntensity`,
//! `shininess` or `toneMappingExposure`; `opacity`, `roughness` and `metalness` outside [0, 1];
//! a camera `near` ≤ 0 or `zoom` ≤ 0; `lookAt` equal to the camera position, or `up` zero; an
//! orthographic camera with `left == right` or `top == bottom`; a directional or spot light on
//! its own target; a zero scale component; a zero normal given in a file; segment counts of 0
//! where three.js would divide by zero; `computeNormals` together with given `normals`.

pub(crate) mod geometry;
mod materials;
mod objects;
mod scene;

use crate::io::json::Json;
use crate::io::json_reader::{At, Res};
use crate::io::Limits;
use crate::scene::Scene;
use std::path::Path;

/// State shared by the parts of one load.
pub(crate) struct Ctx<'a> {
    /// The scene file; references to other files resolve against its folder.
    pub file: &'a Path,
    pub limits: &'a Limits,
    /// Vertices and triangles of the meshes built so far.
    pub vertices: u64,
    pub triangles: u64,
    /// Nodes read so far.
    pub nodes: usize,
}

/// Reads a whole native scene from its parsed JSON.
pub(crate) fn parse(value: &Json, file: &Path, limits: &Limits) -> Res<Scene> {
    let mut ctx = Ctx { file, limits, vertices: 0, triangles: 0, nodes: 0 };
    scene::parse_scene(&At::root(value), &mut ctx)
}

/// Degrees (as the file holds them) to radians, as `deg / 180 · π`: exact for 90, 180 and 360.
pub(crate) fn deg_to_rad(deg: f64) -> f64 {
    deg / 180.0 * std::f64::consts::PI
}
