//! The small pieces of three.js's `Vector3` arithmetic that the generators need, in f64 and in
//! the same operation order, so that results round exactly as they do in JavaScript.
//!
//! The order matters: `normalize` multiplies by the reciprocal of the length (three.js's
//! `divideScalar` is `multiplyScalar(1 / s)`), and a zero or NaN length is replaced by 1
//! (`length() || 1`), which leaves a zero vector zero. `min`/`max` propagate NaN like
//! `Math.min`/`Math.max` (Rust's `f64::min` would drop it). None of this code uses fused
//! multiply-add, which JavaScript never does either.

use glam::{Vec2, Vec3};

/// A three.js `Vector3` in f64.
pub(super) type D3 = [f64; 3];

pub(super) fn add(a: D3, b: D3) -> D3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(super) fn sub(a: D3, b: D3) -> D3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(super) fn scale(a: D3, s: f64) -> D3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// `Vector3.crossVectors(a, b)`.
pub(super) fn cross(a: D3, b: D3) -> D3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

pub(super) fn length(a: D3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// `Vector3.normalize()`: `a · (1 / (|a| || 1))`.
pub(super) fn normalize(a: D3) -> D3 {
    let len = length(a);
    let len = if len == 0.0 || len.is_nan() { 1.0 } else { len };
    scale(a, 1.0 / len)
}

/// `Vector3.lerp(b, t)` on a copy of `a`: `a + (b − a)·t`, per component.
pub(super) fn lerp(a: D3, b: D3, t: f64) -> D3 {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t]
}

/// `Math.min(a, b)` (NaN wins; the sign of zero does not matter to our callers).
pub(super) fn js_min(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else if a < b {
        a
    } else {
        b
    }
}

/// `Math.max(a, b)` (NaN wins).
pub(super) fn js_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else if a > b {
        a
    } else {
        b
    }
}

/// Storing into a `Float32Array`: round to nearest, ties to even (what `as f32` does).
pub(super) fn f32x3(a: D3) -> Vec3 {
    Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32)
}

pub(super) fn f32x2(u: f64, v: f64) -> Vec2 {
    Vec2::new(u as f32, v as f32)
}

/// Reading a `Float32Array` element back into a JavaScript number.
pub(super) fn f64x3(a: Vec3) -> D3 {
    [a.x as f64, a.y as f64, a.z as f64]
}

/// The attribute arrays a generator fills, three.js's `vertices`/`normals`/`uvs`/`indices`
/// buffers plus its groups; [`into_mesh`](Self::into_mesh) turns them into a [`Mesh`](super::Mesh).
#[derive(Default)]
pub(super) struct Buffers {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub indices: Vec<u32>,
    pub groups: Vec<super::Group>,
}

impl Buffers {
    pub fn with_capacity(vertices: u64, triangles: u64) -> Self {
        let n = vertices as usize;
        Buffers {
            positions: Vec::with_capacity(n),
            normals: Vec::with_capacity(n),
            uvs: Vec::with_capacity(n),
            indices: Vec::with_capacity(3 * triangles as usize),
            groups: Vec::new(),
        }
    }

    /// Appends one vertex, rounding each value to f32.
    pub fn vertex(&mut self, position: D3, normal: D3, u: f64, v: f64) {
        self.positions.push(f32x3(position));
        self.normals.push(f32x3(normal));
        self.uvs.push(f32x2(u, v));
    }

    /// The next vertex's index.
    pub fn next_index(&self) -> u32 {
        self.positions.len() as u32
    }

    /// Adds a group covering the indices pushed since `start` (three.js's `addGroup`).
    pub fn group_since(&mut self, start: u32, material_index: u32) {
        let count = self.indices.len() as u32 - start;
        self.groups.push(super::Group { start, count, material_index });
    }

    pub fn into_mesh(self) -> super::Mesh {
        super::Mesh {
            positions: self.positions,
            normals: Some(self.normals),
            uvs: Some(self.uvs),
            colors: None,
            indices: self.indices,
            groups: self.groups,
        }
    }
}

/// three.js's `normalizeNormals`: each stored (f32) normal normalised in f64 and stored again.
/// A zero (or NaN-length) normal is left as it is.
pub(super) fn normalize_f32_normals(normals: &mut [Vec3]) {
    for n in normals {
        *n = f32x3(normalize(f64x3(*n)));
    }
}
