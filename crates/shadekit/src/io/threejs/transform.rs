//! A node's local matrix, computed as three.js computes it after `ObjectLoader.parse`.
//!
//! three.js does not use a loaded `matrix` as it stands. With `matrixAutoUpdate` true (the
//! default, also when the field is missing) `ObjectLoader` decomposes it into position,
//! quaternion and scale (`Matrix4.decompose`), and every frame `Object3D.updateMatrix` composes
//! them again (`Matrix4.compose`); a shear is lost and the last bits can change. Only with
//! `matrixAutoUpdate: false` is the matrix used verbatim. Without `matrix`, the node's
//! `position`, `rotation` (Euler angles in radians, with an order), `quaternion` (which wins over
//! `rotation`, as the loader reads it last) and `scale` are composed. An optional `pivot` moves
//! the translation as `Object3D.updateMatrix` does. Everything here is three.js's own arithmetic
//! in f64, in its operation order and without fused multiply-adds, so the results round as they
//! do in JavaScript; only `Math.sin`/`Math.cos` (for Euler angles) come from the platform's libm.

use crate::io::json_reader::{At, Obj, Res};
use glam::{DMat4, DQuat, DVec3};

/// What [`local_matrix`] noticed that the caller may want to warn about.
#[derive(Debug, Default, PartialEq, Eq)]
pub(super) struct Notes {
    /// The matrix has a zero determinant, so three.js's decomposition gives scale 1 and no rotation.
    pub singular: bool,
}

/// The node's local matrix (see the module doc). `default_position` is where the node's
/// constructor puts it (three.js's directional, spot and hemisphere lights start at (0, 1, 0)),
/// which counts when the node has neither `matrix` nor `position`.
pub(super) fn local_matrix(o: &Obj, default_position: DVec3, notes: &mut Notes) -> Res<DMat4> {
    let pivot = o.opt("pivot", At::vec3)?;
    let m = match o.get("matrix") {
        Some(at) => {
            let m = matrix16(&at)?;
            let auto = o.bool_or("matrixAutoUpdate", true)?;
            if !auto {
                m
            } else {
                let (mut position, quaternion, scale, singular) = decompose(&m);
                notes.singular |= singular;
                if let Some(p) = pivot {
                    position = apply_matrix4(p, &m) - p;
                }
                with_pivot(compose(position, quaternion, scale), pivot)
            }
        }
        None => {
            let position = o.opt("position", At::vec3)?.unwrap_or(default_position);
            let mut quaternion = DQuat::IDENTITY;
            if let Some(at) = o.get("rotation") {
                quaternion = euler(&at)?;
            }
            if let Some(at) = o.get("quaternion") {
                quaternion = quat4(&at)?;
            }
            let scale = o.opt("scale", At::vec3)?.unwrap_or(DVec3::ONE);
            with_pivot(compose(position, quaternion, scale), pivot)
        }
    };
    if !m.is_finite() {
        return Err(o.err("the object's transform is not finite"));
    }
    Ok(m)
}

/// 16 finite numbers, column-major (three.js `Matrix4.toArray`).
fn matrix16(at: &At) -> Res<DMat4> {
    let items = at.array()?;
    if items.len() != 16 {
        return Err(at.err(format!("expected 16 numbers (a column-major 4×4 matrix), found {} elements", items.len())));
    }
    let mut e = [0.0; 16];
    for (i, v) in items.iter().enumerate() {
        e[i] = at.index(i, v).f64()?;
    }
    Ok(DMat4::from_cols_array(&e))
}

/// `[x, y, z]` or `[x, y, z, order]` (three.js `Euler.toArray`), as `Quaternion.setFromEuler`.
fn euler(at: &At) -> Res<DQuat> {
    let items = at.array()?;
    if items.len() != 3 && items.len() != 4 {
        return Err(at.err(format!("expected [x, y, z] or [x, y, z, order] (radians), found {} elements", items.len())));
    }
    let x = at.element(0).f64()?;
    let y = at.element(1).f64()?;
    let z = at.element(2).f64()?;
    let order = match items.get(3) {
        Some(v) => at.index(3, v).one_of(&["XYZ", "YXZ", "ZXY", "ZYX", "YZX", "XZY"])?,
        None => "XYZ",
    };
    Ok(quaternion_from_euler(x, y, z, order))
}

fn quat4(at: &At) -> Res<DQuat> {
    let items = at.array()?;
    if items.len() != 4 {
        return Err(at.err(format!("expected a quaternion [x, y, z, w], found {} elements", items.len())));
    }
    let mut q = [0.0; 4];
    for (i, v) in items.iter().enumerate() {
        q[i] = at.index(i, v).f64()?;
    }
    // three.js does not normalise a loaded quaternion, and neither do we.
    Ok(DQuat::from_xyzw(q[0], q[1], q[2], q[3]))
}

/// three.js `Quaternion.setFromEuler` (angles in radians).
pub(crate) fn quaternion_from_euler(x: f64, y: f64, z: f64, order: &str) -> DQuat {
    let (c1, c2, c3) = ((x / 2.0).cos(), (y / 2.0).cos(), (z / 2.0).cos());
    let (s1, s2, s3) = ((x / 2.0).sin(), (y / 2.0).sin(), (z / 2.0).sin());
    let (qx, qy, qz, qw) = match order {
        "YXZ" => (
            s1 * c2 * c3 + c1 * s2 * s3,
            c1 * s2 * c3 - s1 * c2 * s3,
            c1 * c2 * s3 - s1 * s2 * c3,
            c1 * c2 * c3 + s1 * s2 * s3,
        ),
        "ZXY" => (
            s1 * c2 * c3 - c1 * s2 * s3,
            c1 * s2 * c3 + s1 * c2 * s3,
            c1 * c2 * s3 + s1 * s2 * c3,
            c1 * c2 * c3 - s1 * s2 * s3,
        ),
        "ZYX" => (
            s1 * c2 * c3 - c1 * s2 * s3,
            c1 * s2 * c3 + s1 * c2 * s3,
            c1 * c2 * s3 - s1 * s2 * c3,
            c1 * c2 * c3 + s1 * s2 * s3,
        ),
        "YZX" => (
            s1 * c2 * c3 + c1 * s2 * s3,
            c1 * s2 * c3 + s1 * c2 * s3,
            c1 * c2 * s3 - s1 * s2 * c3,
            c1 * c2 * c3 - s1 * s2 * s3,
        ),
        "XZY" => (
            s1 * c2 * c3 - c1 * s2 * s3,
            c1 * s2 * c3 - s1 * c2 * s3,
            c1 * c2 * s3 + s1 * s2 * c3,
            c1 * c2 * c3 + s1 * s2 * s3,
        ),
        // "XYZ"
        _ => (
            s1 * c2 * c3 + c1 * s2 * s3,
            c1 * s2 * c3 - s1 * c2 * s3,
            c1 * c2 * s3 + s1 * s2 * c3,
            c1 * c2 * c3 - s1 * s2 * s3,
        ),
    };
    DQuat::from_xyzw(qx, qy, qz, qw)
}

/// three.js `Matrix4.compose(position, quaternion, scale)`.
pub(crate) fn compose(position: DVec3, q: DQuat, scale: DVec3) -> DMat4 {
    let (x, y, z, w) = (q.x, q.y, q.z, q.w);
    let (x2, y2, z2) = (x + x, y + y, z + z);
    let (xx, xy, xz) = (x * x2, x * y2, x * z2);
    let (yy, yz, zz) = (y * y2, y * z2, z * z2);
    let (wx, wy, wz) = (w * x2, w * y2, w * z2);
    let (sx, sy, sz) = (scale.x, scale.y, scale.z);
    DMat4::from_cols_array(&[
        (1.0 - (yy + zz)) * sx,
        (xy + wz) * sx,
        (xz - wy) * sx,
        0.0,
        (xy - wz) * sy,
        (1.0 - (xx + zz)) * sy,
        (yz + wx) * sy,
        0.0,
        (xz + wy) * sz,
        (yz - wx) * sz,
        (1.0 - (xx + yy)) * sz,
        0.0,
        position.x,
        position.y,
        position.z,
        1.0,
    ])
}

/// `Object3D.updateMatrix`'s pivot step: rotation and scale act about the pivot.
fn with_pivot(m: DMat4, pivot: Option<DVec3>) -> DMat4 {
    let Some(p) = pivot else { return m };
    let mut te = m.to_cols_array();
    te[12] += p.x - te[0] * p.x - te[4] * p.y - te[8] * p.z;
    te[13] += p.y - te[1] * p.x - te[5] * p.y - te[9] * p.z;
    te[14] += p.z - te[2] * p.x - te[6] * p.y - te[10] * p.z;
    DMat4::from_cols_array(&te)
}

/// three.js `Vector3.applyMatrix4` (with the projective divide).
fn apply_matrix4(v: DVec3, m: &DMat4) -> DVec3 {
    let e = m.to_cols_array();
    let (x, y, z) = (v.x, v.y, v.z);
    let w = 1.0 / (e[3] * x + e[7] * y + e[11] * z + e[15]);
    DVec3::new(
        (e[0] * x + e[4] * y + e[8] * z + e[12]) * w,
        (e[1] * x + e[5] * y + e[9] * z + e[13]) * w,
        (e[2] * x + e[6] * y + e[10] * z + e[14]) * w,
    )
}

fn length(x: f64, y: f64, z: f64) -> f64 {
    (x * x + y * y + z * z).sqrt()
}

/// three.js `Matrix4.decompose`: position, quaternion, scale, and whether the matrix was
/// singular (then scale is 1 and the rotation the identity, as three.js returns them).
pub(crate) fn decompose(m: &DMat4) -> (DVec3, DQuat, DVec3, bool) {
    let te = m.to_cols_array();
    let position = DVec3::new(te[12], te[13], te[14]);
    let (n11, n12, n13) = (te[0], te[4], te[8]);
    let (n21, n22, n23) = (te[1], te[5], te[9]);
    let (n31, n32, n33) = (te[2], te[6], te[10]);
    let det = n11 * (n22 * n33 - n23 * n32) - n12 * (n21 * n33 - n23 * n31) + n13 * (n21 * n32 - n22 * n31);
    if det == 0.0 {
        return (position, DQuat::IDENTITY, DVec3::ONE, true);
    }
    let mut sx = length(te[0], te[1], te[2]);
    let sy = length(te[4], te[5], te[6]);
    let sz = length(te[8], te[9], te[10]);
    if det < 0.0 {
        sx = -sx;
    }
    let (inv_sx, inv_sy, inv_sz) = (1.0 / sx, 1.0 / sy, 1.0 / sz);
    let mut r = te;
    for (column, inv) in [(0, inv_sx), (4, inv_sy), (8, inv_sz)] {
        for e in &mut r[column..column + 3] {
            *e *= inv;
        }
    }
    (position, quaternion_from_rotation(&r), DVec3::new(sx, sy, sz), false)
}

/// three.js `Quaternion.setFromRotationMatrix` of a pure rotation matrix.
pub(crate) fn quaternion_from_rotation_matrix(m: &DMat4) -> DQuat {
    quaternion_from_rotation(&m.to_cols_array())
}

/// three.js `Quaternion.setFromRotationMatrix` (elements column-major).
fn quaternion_from_rotation(te: &[f64; 16]) -> DQuat {
    let (m11, m12, m13) = (te[0], te[4], te[8]);
    let (m21, m22, m23) = (te[1], te[5], te[9]);
    let (m31, m32, m33) = (te[2], te[6], te[10]);
    let trace = m11 + m22 + m33;
    if trace > 0.0 {
        let s = 0.5 / (trace + 1.0).sqrt();
        DQuat::from_xyzw((m32 - m23) * s, (m13 - m31) * s, (m21 - m12) * s, 0.25 / s)
    } else if m11 > m22 && m11 > m33 {
        let s = 2.0 * (1.0 + m11 - m22 - m33).sqrt();
        DQuat::from_xyzw(0.25 * s, (m12 + m21) / s, (m13 + m31) / s, (m32 - m23) / s)
    } else if m22 > m33 {
        let s = 2.0 * (1.0 + m22 - m11 - m33).sqrt();
        DQuat::from_xyzw((m12 + m21) / s, 0.25 * s, (m23 + m32) / s, (m13 - m31) / s)
    } else {
        let s = 2.0 * (1.0 + m33 - m11 - m22).sqrt();
        DQuat::from_xyzw((m13 + m31) / s, (m23 + m32) / s, 0.25 * s, (m21 - m12) / s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compose_of_euler_xyz_is_t_rx_ry_rz_s() {
        let (p, s) = (DVec3::new(1.0, 2.0, 3.0), DVec3::new(2.0, 3.0, 4.0));
        let (x, y, z) = (0.3, -0.7, 1.1);
        let expected = DMat4::from_translation(p)
            * DMat4::from_rotation_x(x)
            * DMat4::from_rotation_y(y)
            * DMat4::from_rotation_z(z)
            * DMat4::from_scale(s);
        let m = compose(p, quaternion_from_euler(x, y, z, "XYZ"), s);
        assert!(m.abs_diff_eq(expected, 1e-12));
        // ZYX is Rz·Ry·Rx.
        let expected = DMat4::from_rotation_z(z) * DMat4::from_rotation_y(y) * DMat4::from_rotation_x(x);
        let m = compose(DVec3::ZERO, quaternion_from_euler(x, y, z, "ZYX"), DVec3::ONE);
        assert!(m.abs_diff_eq(expected, 1e-12));
    }

    #[test]
    fn decompose_inverts_compose() {
        let q = quaternion_from_euler(0.3, -0.7, 1.1, "YXZ");
        let m = compose(DVec3::new(1.0, -2.0, 0.5), q, DVec3::new(-2.0, 3.0, 0.25));
        let (p, q2, s, singular) = decompose(&m);
        assert!(!singular);
        assert!(compose(p, q2, s).abs_diff_eq(m, 1e-12));
        // A singular matrix keeps its translation and loses the rest, as in three.js.
        let flat = DMat4::from_scale(DVec3::new(1.0, 0.0, 1.0)) * DMat4::from_translation(DVec3::X);
        let (p, q, s, singular) = decompose(&flat);
        assert!(singular);
        assert_eq!((p, q, s), (DVec3::X, DQuat::IDENTITY, DVec3::ONE));
    }

    #[test]
    fn translation_and_scale_round_trip_exactly() {
        let m = DMat4::from_cols_array(&[
            2.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 1.5, 0.0, -1.25, 3.0, 0.75, 1.0,
        ]);
        let (p, q, s, _) = decompose(&m);
        assert_eq!(compose(p, q, s), m);
    }
}
