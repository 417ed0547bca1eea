//! Homogeneous clipping against the near and far planes and a guard band.
//!
//! Clipping happens before the divide by w, so a triangle crossing the camera plane is cut at
//! the near plane and no vertex with w ≤ 0 is ever projected. The x/y guard band (|x|, |y| ≤
//! 8·w) only exists to keep snapped coordinates inside 32-bit fixed point; triangles rarely reach
//! it. Each output vertex carries its barycentric coordinates in the original triangle, so
//! attributes are always interpolated from the original three vertices.

use glam::{Vec3, Vec4};

/// Guard band half-width in NDC units.
pub const GUARD_BAND: f32 = 8.0;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex {
    pub position: Vec4,
    /// Barycentric coordinates in the original triangle.
    pub bary: Vec3,
}

/// The most corners clipping leaves: 3 + one per plane.
pub const MAX_CLIPPED_CORNERS: usize = 9;

/// A clipped polygon: at most [`MAX_CLIPPED_CORNERS`] vertices.
#[derive(Clone, Copy, Debug)]
pub struct Polygon {
    pub vertices: [ClipVertex; MAX_CLIPPED_CORNERS],
    pub len: usize,
}

/// The six planes as signed distances `d(v) ≥ 0` inside ([`is_inside_xyzw`] repeats them).
fn distance(plane: usize, v: Vec4) -> f32 {
    match plane {
        0 => v.z + v.w,              // near
        1 => v.w - v.z,              // far
        2 => GUARD_BAND * v.w - v.x, // right
        3 => GUARD_BAND * v.w + v.x, // left
        4 => GUARD_BAND * v.w - v.y, // top
        _ => GUARD_BAND * v.w + v.y, // bottom
    }
}

#[inline(always)]
fn outcode(v: Vec4) -> u8 {
    (0..6).fold(0, |code, p| code | u8::from(distance(p, v) < 0.0) << p)
}

/// A finite vertex inside all six planes: a triangle of three such vertices is
/// [`Clipped::Inside`], whatever else holds.
#[inline(always)]
pub fn is_inside(v: Vec4) -> bool {
    is_inside_xyzw([v.x, v.y, v.z, v.w])
}

/// [`is_inside`] on the components: `outcode == 0` written out, branch-free, for the vertex
/// stage's SIMD loop.
#[inline(always)]
pub fn is_inside_xyzw([x, y, z, w]: [f32; 4]) -> bool {
    let finite = x.is_finite() & y.is_finite() & z.is_finite() & w.is_finite();
    let g = GUARD_BAND * w;
    let outside = (z + w < 0.0) | (w - z < 0.0) | (g - x < 0.0) | (g + x < 0.0) | (g - y < 0.0) | (g + y < 0.0);
    finite & !outside
}

/// What clipping made of a triangle. Returned by value: the polygon lives on the stack.
#[allow(clippy::large_enum_variant)]
pub enum Clipped {
    /// Entirely outside one plane.
    Rejected,
    /// Entirely inside: no new vertices.
    Inside,
    Polygon(Polygon),
}

/// Also rejects triangles entirely outside the x/y view volume (|x| > w on one side), which
/// cannot cover a pixel, and triangles with a non-finite coordinate (a transform that
/// overflowed f32), which have no meaningful coverage.
pub fn clip_triangle(v: [Vec4; 3]) -> Clipped {
    if !v.iter().all(|p| p.is_finite()) {
        return Clipped::Rejected;
    }
    let codes = [outcode(v[0]), outcode(v[1]), outcode(v[2])];
    if codes[0] & codes[1] & codes[2] != 0 {
        return Clipped::Rejected;
    }
    let outside_view = |f: fn(Vec4) -> bool| v.iter().all(|p| f(*p));
    if outside_view(|p| p.x > p.w)
        || outside_view(|p| p.x < -p.w)
        || outside_view(|p| p.y > p.w)
        || outside_view(|p| p.y < -p.w)
    {
        return Clipped::Rejected;
    }
    let any = codes[0] | codes[1] | codes[2];
    if any == 0 {
        return Clipped::Inside;
    }
    let start = ClipVertex { position: v[0], bary: Vec3::X };
    let mut poly = Polygon { vertices: [start; 9], len: 3 };
    poly.vertices[1] = ClipVertex { position: v[1], bary: Vec3::Y };
    poly.vertices[2] = ClipVertex { position: v[2], bary: Vec3::Z };
    for plane in 0..6 {
        if any & (1 << plane) == 0 {
            continue;
        }
        poly = clip_polygon(&poly, plane);
        if poly.len < 3 {
            return Clipped::Rejected;
        }
    }
    Clipped::Polygon(poly)
}

/// One Sutherland–Hodgman pass. The intersection parameter is always computed from the inside
/// vertex toward the outside one, so a shared edge clips to the same point in both triangles.
fn clip_polygon(input: &Polygon, plane: usize) -> Polygon {
    let mut out = Polygon { vertices: input.vertices, len: 0 };
    let mut push = |v: ClipVertex| {
        if out.len < out.vertices.len() {
            out.vertices[out.len] = v;
            out.len += 1;
        }
    };
    for i in 0..input.len {
        let a = input.vertices[i];
        let b = input.vertices[(i + 1) % input.len];
        let da = distance(plane, a.position);
        let db = distance(plane, b.position);
        if da >= 0.0 {
            push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let (inside, outside, di, dout) = if da >= 0.0 { (a, b, da, db) } else { (b, a, db, da) };
            let t = di / (di - dout);
            push(ClipVertex {
                position: inside.position + (outside.position - inside.position) * t,
                bary: inside.bary + (outside.bary - inside.bary) * t,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_inside_is_untouched_and_outside_is_rejected() {
        let inside = [Vec4::new(0.0, 0.0, 0.0, 1.0), Vec4::new(0.5, 0.0, 0.0, 1.0), Vec4::new(0.0, 0.5, 0.0, 1.0)];
        assert!(matches!(clip_triangle(inside), Clipped::Inside));
        let behind = [Vec4::new(0.0, 0.0, 2.0, -1.0), Vec4::new(0.5, 0.0, 2.0, -1.0), Vec4::new(0.0, 0.5, 2.0, -1.0)];
        assert!(matches!(clip_triangle(behind), Clipped::Rejected));
    }

    #[test]
    fn non_finite_vertices_are_rejected() {
        let ok = [Vec4::new(0.0, 0.0, 0.0, 1.0), Vec4::new(0.5, 0.0, 0.0, 1.0), Vec4::new(0.0, 0.5, 0.0, 1.0)];
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let mut v = ok;
            v[1].x = bad;
            assert!(matches!(clip_triangle(v), Clipped::Rejected), "{bad}");
        }
    }

    #[test]
    fn crossing_the_near_plane_keeps_w_positive_and_barycentrics_consistent() {
        // One vertex behind the camera (w < 0).
        let v = [Vec4::new(0.0, 0.0, 0.5, 1.0), Vec4::new(0.5, 0.0, 0.5, 1.0), Vec4::new(0.0, 0.5, -3.0, -2.0)];
        let Clipped::Polygon(p) = clip_triangle(v) else { panic!("expected a clipped polygon") };
        assert_eq!(p.len, 4);
        for cv in &p.vertices[..p.len] {
            assert!(cv.position.w > 0.0);
            assert!(cv.position.z + cv.position.w >= -1e-6);
            let from_bary = v[0] * cv.bary.x + v[1] * cv.bary.y + v[2] * cv.bary.z;
            assert!((from_bary - cv.position).length() < 1e-5);
            assert!((cv.bary.x + cv.bary.y + cv.bary.z - 1.0).abs() < 1e-6);
        }
    }
}
