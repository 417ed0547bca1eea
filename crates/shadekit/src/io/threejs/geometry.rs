//! The `geometries` array: primitives by their parameters, and `BufferGeometry` data.
//!
//! Geometries are shared by uuid (when two entries share one, the later wins, as in three.js) and
//! built lazily, the first time a drawn mesh uses one, so an unsupported or broken geometry that
//! nothing draws does not fail the load. Every use counts against the vertex and triangle
//! [`Limits`] (the renderer transforms each use), checked before the first build.
//!
//! `BufferGeometry` attributes are read as `BufferGeometryLoader` and WebGL read them: the values
//! of `array` must fit the typed array named by `type` (a value a typed array would wrap or clamp
//! is an error, as no exporter writes one); integer attributes with `normalized: true` become
//! `c / max` (unsigned) or `max(c / max, −1)` (signed), others are converted to float as they are;
//! `Float64Array` attributes, which three.js's WebGLRenderer refuses to upload, are rounded to f32
//! with a warning. A triangle list that does not end on a whole triangle loses its last indices,
//! as `drawElements`/`drawArrays` do. `position` is required; `normal` (3 per vertex), `uv` (2)
//! and `color` (3, or 4 with the alpha kept aside) are used; other attributes draw nothing with
//! our materials and are skipped. Without `normal` the mesh keeps `normals: None` and shades flat,
//! as three.js does; given normals are normalised.
//!
//! [`Limits`]: crate::io::Limits

use super::Warnings;
use crate::geometry::{Group, Mesh};
use crate::io::json::parse::Earlier;
use crate::io::json_reader::{map_numbers, At, Obj, Res};
use crate::io::primitives::{self, AngleUnit, Totals};
use crate::io::Limits;
use glam::{Vec2, Vec3};
use std::collections::HashMap;

/// A geometry after its first drawn use.
#[derive(Clone, Copy, Debug)]
pub(super) struct Built {
    /// Index into `Scene::geometries`.
    pub index: usize,
    pub vertices: u64,
    pub triangles: u64,
    /// Some vertex colour has an alpha other than 1.
    pub vertex_alpha: bool,
    /// The geometry has morph targets (ignored).
    pub morph: bool,
}

struct Entry<'a> {
    obj: Obj<'a>,
    at: At<'a>,
    built: Option<Built>,
}

pub(super) struct Geometries<'a> {
    entries: Vec<Entry<'a>>,
    by_uuid: HashMap<&'a str, usize>,
}

/// Everything a use needs besides the geometry table.
pub(super) struct Sink<'s> {
    pub meshes: &'s mut Vec<Mesh>,
    pub limits: &'s Limits,
    pub totals: &'s mut Totals,
    pub warnings: &'s mut Warnings,
}

impl<'a> Geometries<'a> {
    /// Reads the top-level `geometries` array (absent: none). Only uuids are read here.
    pub fn read(at: Option<At<'a>>) -> Res<Self> {
        let mut g = Geometries { entries: Vec::new(), by_uuid: HashMap::new() };
        let Some(at) = at else { return Ok(g) };
        for item in at.items()? {
            let obj = item.object()?;
            let uuid = obj.req("uuid")?.str()?;
            g.by_uuid.insert(uuid, g.entries.len());
            g.entries.push(Entry { obj, at: item, built: None });
        }
        Ok(g)
    }

    /// The geometry a `geometry` field (a uuid string, `at`) names.
    pub fn lookup(&self, at: &At) -> Res<usize> {
        let uuid = at.str()?;
        self.by_uuid
            .get(uuid)
            .copied()
            .ok_or_else(|| at.err(format!("no geometry with uuid \"{uuid}\" in \"geometries\"")))
    }

    /// Geometry `i` as a drawn mesh uses it: built on first use, counted on every use.
    pub fn use_geometry(&mut self, i: usize, sink: &mut Sink) -> Res<Built> {
        let entry = &mut self.entries[i];
        if let Some(built) = entry.built {
            primitives::reserve(&entry.at, sink.limits, sink.totals, built.vertices, built.triangles)?;
            return Ok(built);
        }
        let (mesh, vertex_alpha, morph) = build(&entry.obj, &entry.at, sink)?;
        mesh.validate().map_err(|e| entry.at.err(format!("invalid mesh: {e}")))?;
        let built = Built {
            index: sink.meshes.len(),
            vertices: mesh.vertex_count() as u64,
            triangles: mesh.triangle_count() as u64,
            vertex_alpha,
            morph,
        };
        sink.meshes.push(mesh);
        entry.built = Some(built);
        Ok(built)
    }
}

const ENTRY_KEYS: &[&str] = &["uuid", "type", "name", "userData"];

/// Builds (after reserving its counts) the mesh of one entry.
fn build(o: &Obj, at: &At, sink: &mut Sink) -> Res<(Mesh, bool, bool)> {
    let type_at = o.req("type")?;
    let kind = type_at.str()?;
    if kind == "BufferGeometry" {
        return buffer_geometry(o, at, sink);
    }
    let Some(keys) = primitives::keys(kind) else {
        return Err(type_at.err(format!("geometry type \"{kind}\" is not supported yet")));
    };
    for key in o.map.keys() {
        if !keys.contains(&key) && !ENTRY_KEYS.contains(&key) {
            sink.warnings
                .push(&o.get(key).unwrap_or_else(|| at.clone()), format!("unknown {kind} field \"{key}\" is ignored"));
        }
    }
    let params = primitives::parse(kind, o, AngleUnit::Radians)?;
    let (vertices, triangles) = params.counts();
    primitives::reserve(at, sink.limits, sink.totals, vertices, triangles)?;
    Ok((params.build(), false, false))
}

const DATA_KEYS: &[&str] = &[
    "attributes",
    "index",
    "groups",
    "drawcalls",
    "offsets",
    "boundingSphere",
    "boundingBox",
    "morphAttributes",
    "morphTargetsRelative",
];

fn buffer_geometry(o: &Obj, at: &At, sink: &mut Sink) -> Res<(Mesh, bool, bool)> {
    for key in o.map.keys() {
        if key == "isInstancedBufferGeometry" {
            if let Some(flag) = o.get(key) {
                if flag.bool()? {
                    return Err(flag.err("InstancedBufferGeometry is not supported"));
                }
            }
        } else if key != "data" && !ENTRY_KEYS.contains(&key) {
            sink.warnings.push(
                &o.get(key).unwrap_or_else(|| at.clone()),
                format!("unknown BufferGeometry field \"{key}\" is ignored"),
            );
        }
    }
    let data = o.req("data")?.object()?;
    for key in ["interleavedBuffers", "arrayBuffers"] {
        if let Some(at) = data.get(key) {
            return Err(at.err(format!("interleaved buffers (\"{key}\") are not supported yet")));
        }
    }
    for key in data.map.keys() {
        if key == "drawRange" {
            let at = data.get(key).unwrap_or_else(|| at.clone());
            sink.warnings.push(&at, "drawRange is ignored (three.js's BufferGeometryLoader does not read it either)");
        } else if !DATA_KEYS.contains(&key) {
            let at = data.get(key).unwrap_or_else(|| at.clone());
            sink.warnings.push(&at, format!("unknown BufferGeometry data field \"{key}\" is ignored"));
        }
    }
    let attributes = data.req("attributes")?.object()?;
    let position_at = attributes.req("position")?;
    let position = AttributeHead::read(&position_at)?;
    position.item_size_in(&[3], "position")?;
    let vertex_count = position.count;
    if vertex_count == 0 {
        return Err(position_at.err("empty geometry: position has no vertices"));
    }
    if vertex_count > u32::MAX as usize {
        return Err(position_at.err(format!("{vertex_count} vertices are more than a mesh can index")));
    }
    let index_head = match data.get("index") {
        Some(at) => Some(IndexHead::read(&at)?),
        None => None,
    };
    let drawn = match &index_head {
        Some(h) => h.len - h.len % 3,
        None => vertex_count - vertex_count % 3,
    };
    primitives::reserve(&position_at, sink.limits, sink.totals, vertex_count as u64, drawn as u64 / 3)?;

    let positions = vec3s(&position.values(sink.warnings)?);
    let normals = match attributes.get("normal") {
        Some(at) => {
            let head = AttributeHead::read(&at)?;
            head.item_size_in(&[3], "normal")?;
            let flat = head.values(sink.warnings)?;
            if let Some(i) = flat.chunks_exact(3).position(|n| n.iter().all(|&c| c == 0.0)) {
                sink.warnings.push(
                    &head.array_at.element(3 * i),
                    format!("the normal of vertex {i} is [0, 0, 0]: three.js's shading of it is undefined"),
                );
            }
            Some(vec3s(&flat))
        }
        None => None,
    };
    let uvs = match attributes.get("uv") {
        Some(at) => {
            let head = AttributeHead::read(&at)?;
            if head.item_size == 2 {
                Some(head.values(sink.warnings)?.chunks_exact(2).map(|c| Vec2::new(c[0], c[1])).collect())
            } else {
                None
            }
        }
        None => None,
    };
    let mut vertex_alpha = false;
    let colors = match attributes.get("color") {
        Some(at) => {
            let head = AttributeHead::read(&at)?;
            head.item_size_in(&[3, 4], "color")?;
            let flat = head.values(sink.warnings)?;
            let n = head.item_size;
            vertex_alpha = n == 4 && flat.chunks_exact(4).any(|c| c[3] != 1.0);
            Some(flat.chunks_exact(n).map(|c| Vec3::new(c[0], c[1], c[2])).collect())
        }
        None => None,
    };
    let indices = match (&index_head, data.get("index")) {
        (Some(head), Some(at)) => {
            let mut indices = head.values(&at)?;
            if let Some(k) = indices.iter().position(|&i| i as usize >= vertex_count) {
                let array = at.object()?.req("array")?;
                return Err(array
                    .element(k)
                    .err(format!("index {} is out of range (the geometry has {vertex_count} vertices)", indices[k])));
            }
            if indices.len() % 3 != 0 {
                sink.warnings.push(
                    &at,
                    format!(
                        "{} indices are not a whole number of triangles: the last {} are not drawn (as in WebGL)",
                        indices.len(),
                        indices.len() % 3
                    ),
                );
                indices.truncate(drawn);
            }
            indices
        }
        _ => {
            if vertex_count % 3 != 0 {
                sink.warnings.push(
                    &position_at,
                    format!(
                        "{vertex_count} vertices without an index are not a whole number of triangles: the last {} are not drawn (as in WebGL)",
                        vertex_count % 3
                    ),
                );
            }
            (0..drawn as u32).collect()
        }
    };
    let groups = match data.get("groups").or_else(|| data.get("drawcalls")).or_else(|| data.get("offsets")) {
        Some(at) => read_groups(&at)?,
        None => Vec::new(),
    };
    let morph = match data.get("morphAttributes") {
        Some(at) => {
            let m = at.object()?;
            let any = m.map.values().any(|v| v.value().as_array().is_some_and(|a| !a.is_empty()));
            if any {
                sink.warnings.push(&at, "morph targets are ignored (the base shape is drawn)");
            }
            any
        }
        None => false,
    };
    let mut mesh = Mesh { positions, normals, uvs, colors, indices, groups };
    mesh.normalize_normals();
    Ok((mesh, vertex_alpha, morph))
}

fn read_groups(at: &At) -> Res<Vec<Group>> {
    let mut groups = Vec::new();
    for item in at.items()? {
        let g = item.object()?;
        let start = index_number(&g.req("start")?)?;
        let count = index_number(&g.req("count")?)?;
        let material_index = match g.get("materialIndex") {
            Some(at) => index_number(&at)?,
            None => 0,
        };
        groups.push(Group { start, count, material_index });
    }
    Ok(groups)
}

/// A whole number in `0..=u32::MAX`.
fn index_number(at: &At) -> Res<u32> {
    let v = at.f64()?;
    if v.fract() != 0.0 || !(0.0..=u32::MAX as f64).contains(&v) {
        return Err(at.err(format!("expected a whole number from 0 to {}, found {v}", u32::MAX)));
    }
    Ok(v as u32)
}

/// The JavaScript typed arrays `BufferGeometryLoader` knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ArrayType {
    I8,
    U8,
    U8Clamped,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

const ARRAY_TYPES: &[&str] = &[
    "Int8Array",
    "Uint8Array",
    "Uint8ClampedArray",
    "Int16Array",
    "Uint16Array",
    "Int32Array",
    "Uint32Array",
    "Float32Array",
    "Float64Array",
];

impl ArrayType {
    fn read(at: &At) -> Res<Self> {
        Ok(match at.one_of(ARRAY_TYPES)? {
            "Int8Array" => ArrayType::I8,
            "Uint8Array" => ArrayType::U8,
            "Uint8ClampedArray" => ArrayType::U8Clamped,
            "Int16Array" => ArrayType::I16,
            "Uint16Array" => ArrayType::U16,
            "Int32Array" => ArrayType::I32,
            "Uint32Array" => ArrayType::U32,
            "Float32Array" => ArrayType::F32,
            _ => ArrayType::F64,
        })
    }

    fn name(self) -> &'static str {
        match self {
            ArrayType::I8 => "Int8Array",
            ArrayType::U8 => "Uint8Array",
            ArrayType::U8Clamped => "Uint8ClampedArray",
            ArrayType::I16 => "Int16Array",
            ArrayType::U16 => "Uint16Array",
            ArrayType::I32 => "Int32Array",
            ArrayType::U32 => "Uint32Array",
            ArrayType::F32 => "Float32Array",
            ArrayType::F64 => "Float64Array",
        }
    }

    /// The value range of an integer type, and whether it is signed.
    fn int_range(self) -> Option<(f64, f64, bool)> {
        Some(match self {
            ArrayType::I8 => (-128.0, 127.0, true),
            ArrayType::U8 | ArrayType::U8Clamped => (0.0, 255.0, false),
            ArrayType::I16 => (-32768.0, 32767.0, true),
            ArrayType::U16 => (0.0, 65535.0, false),
            ArrayType::I32 => (-2147483648.0, 2147483647.0, true),
            ArrayType::U32 => (0.0, 4294967295.0, false),
            ArrayType::F32 | ArrayType::F64 => return None,
        })
    }

    /// One finite element as the typed array stores it (a JavaScript number), or why it does
    /// not fit.
    fn element(self, v: f64) -> Result<f64, String> {
        match self.int_range() {
            Some((lo, hi, _)) => {
                if v.fract() != 0.0 || v < lo || v > hi {
                    return Err(format!("{v} does not fit a {} (whole numbers from {lo} to {hi})", self.name()));
                }
                Ok(v)
            }
            None if self == ArrayType::F32 => {
                let f = v as f32;
                if !f.is_finite() {
                    return Err(format!("{v} is too large for a Float32Array"));
                }
                Ok(f as f64)
            }
            None => Ok(v),
        }
    }
}

/// Whether an object's `key` after `earlier` is the `array` of a float attribute, which
/// [`AttributeHead::values`] reads only as f32 (every element rounded to f32, as WebGL gets it),
/// so the parser may store it so. A rule for `io/json/parse.rs`.
pub(crate) fn f32_array(earlier: &Earlier, key: &str) -> bool {
    key == "array" && matches!(earlier.str("type"), Some("Float32Array" | "Float64Array"))
}

/// An attribute's description, read before its values are converted.
struct AttributeHead<'a> {
    at: At<'a>,
    array_at: At<'a>,
    ty: ArrayType,
    item_size: usize,
    count: usize,
    normalized: bool,
}

impl<'a> AttributeHead<'a> {
    fn read(at: &At<'a>) -> Res<Self> {
        let o = at.object()?;
        for (flag, what) in [
            ("isInterleavedBufferAttribute", "interleaved attributes"),
            ("isInstancedBufferAttribute", "instanced attributes"),
        ] {
            if let Some(f) = o.get(flag) {
                if f.bool()? {
                    return Err(f.err(format!("{what} are not supported yet")));
                }
            }
        }
        let ty = ArrayType::read(&o.req("type")?)?;
        let item_size_at = o.req("itemSize")?;
        let item_size = item_size_at.positive_integer()?;
        if item_size > 16 {
            return Err(item_size_at.err(format!("itemSize {item_size} is too large")));
        }
        let item_size = item_size as usize;
        let array_at = o.req("array")?;
        let len = array_at.array()?.len();
        if len % item_size != 0 {
            return Err(array_at.err(format!("has {len} numbers, not a multiple of itemSize {item_size}")));
        }
        let normalized = o.bool_or("normalized", false)?;
        if let Some(g) = o.get("gpuType") {
            let v = g.f64()?;
            if v != 1015.0 {
                return Err(g.err(format!("gpuType {v} is not supported (only FloatType, 1015)")));
            }
        }
        Ok(AttributeHead { at: at.clone(), array_at, ty, item_size, count: len / item_size, normalized })
    }

    fn item_size_in(&self, allowed: &[usize], name: &str) -> Res<()> {
        if allowed.contains(&self.item_size) {
            return Ok(());
        }
        let at = self.at.object()?.req("itemSize")?;
        let list: Vec<String> = allowed.iter().map(|n| n.to_string()).collect();
        Err(at.err(format!("the {name} attribute needs itemSize {}, found {}", list.join(" or "), self.item_size)))
    }

    /// The values as the vertex shader sees them (f32).
    fn values(&self, warnings: &mut Warnings) -> Res<Vec<f32>> {
        if self.ty == ArrayType::F64 {
            warnings.push(
                &self.at,
                "Float64Array attributes are rounded to 32-bit floats (three.js's WebGLRenderer refuses to draw them)",
            );
        }
        let norm = if self.normalized { self.ty.int_range() } else { None };
        map_numbers(&self.array_at, |v| {
            let x = self.ty.element(v)?;
            Ok(match norm {
                Some((_, max, true)) => (x / max).max(-1.0) as f32,
                Some((_, max, false)) => (x / max) as f32,
                None => x as f32,
            })
        })
    }
}

/// `data.index`: its type and length, read before its values.
struct IndexHead {
    ty: ArrayType,
    len: usize,
}

impl IndexHead {
    fn read(at: &At) -> Res<Self> {
        let o = at.object()?;
        let type_at = o.req("type")?;
        let ty = ArrayType::read(&type_at)?;
        if !matches!(ty, ArrayType::U8 | ArrayType::U16 | ArrayType::U32) {
            return Err(type_at.err(format!(
                "an index must be a Uint8Array, Uint16Array or Uint32Array (WebGL draws no other), found {}",
                ty.name()
            )));
        }
        let len = o.req("array")?.array()?.len();
        Ok(IndexHead { ty, len })
    }

    fn values(&self, at: &At) -> Res<Vec<u32>> {
        let array = at.object()?.req("array")?;
        map_numbers(&array, |v| self.ty.element(v).map(|x| x as u32))
    }
}

fn vec3s(flat: &[f32]) -> Vec<Vec3> {
    flat.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect()
}
