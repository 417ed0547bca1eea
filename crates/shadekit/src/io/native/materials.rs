//! Materials: the top-level map of named materials, inline materials, and references by name.
//!
//! Each material type accepts only its own fields (DESIGN.md §4): a field that belongs to another
//! type gets a message saying which type it belongs to, because `specular` on a Lambert material
//! is a likelier mistake than a typo. Named materials enter [`Scene::materials`] in file order;
//! inline materials follow as objects use them; the default material (MeshBasicMaterial, white,
//! as in three.js) is added once, the first time a node needs it.
//!
//! [`Scene::materials`]: crate::scene::Scene::materials

use crate::color::Rgb;
use crate::io::json::Value;
use crate::io::json_reader::{escape_token, type_name as json_type, At, Res};
use crate::scene::{Material, MaterialKind, Shading, Side};
use std::collections::HashMap;

const TYPES: &[&str] = &["MeshBasicMaterial", "MeshLambertMaterial", "MeshPhongMaterial", "MeshStandardMaterial"];

const COMMON: &[&str] = &["type", "color", "opacity", "transparent", "side", "vertexColors"];
const LIT: &[&str] = &["emissive", "emissiveIntensity", "shading", "flatShading"];
const TEXTBOOK: &[&str] = &["ka", "kd"];
const PHONG: &[&str] = &["specular", "shininess", "ks"];
const STANDARD: &[&str] = &["roughness", "metalness"];

/// The fields `kind` accepts.
fn allowed(kind: MaterialKind) -> Vec<&'static str> {
    let mut keys = COMMON.to_vec();
    match kind {
        MaterialKind::Basic => {}
        MaterialKind::Lambert => keys.extend(LIT.iter().chain(TEXTBOOK)),
        MaterialKind::Phong => keys.extend(LIT.iter().chain(TEXTBOOK).chain(PHONG)),
        MaterialKind::Standard => keys.extend(LIT.iter().chain(STANDARD)),
    }
    keys
}

fn type_name(kind: MaterialKind) -> &'static str {
    match kind {
        MaterialKind::Basic => "MeshBasicMaterial",
        MaterialKind::Lambert => "MeshLambertMaterial",
        MaterialKind::Phong => "MeshPhongMaterial",
        MaterialKind::Standard => "MeshStandardMaterial",
    }
}

/// A message for `key` on a material of `kind` when `key` belongs to other material types.
fn misplaced_field(kind: MaterialKind, key: &str) -> Option<String> {
    if kind == MaterialKind::Basic && LIT.iter().chain(TEXTBOOK).chain(PHONG).chain(STANDARD).any(|k| *k == key) {
        return Some(format!("\"{key}\" is a lit-material field, but MeshBasicMaterial is unlit"));
    }
    let owners: Vec<&str> = [MaterialKind::Lambert, MaterialKind::Phong, MaterialKind::Standard]
        .into_iter()
        .filter(|k| allowed(*k).contains(&key))
        .map(type_name)
        .collect();
    if owners.is_empty() {
        None
    } else {
        Some(format!("\"{key}\" is not a field of {} (it belongs to {})", type_name(kind), owners.join(", ")))
    }
}

/// Parses one material object (named from the map, or inline).
pub(super) fn parse_material(at: &At, name: Option<String>) -> Res<Material> {
    let o = at.object()?;
    let kind = match o.kind(TYPES)? {
        "MeshBasicMaterial" => MaterialKind::Basic,
        "MeshLambertMaterial" => MaterialKind::Lambert,
        "MeshPhongMaterial" => MaterialKind::Phong,
        _ => MaterialKind::Standard,
    };
    o.only_with(&allowed(kind), |key| misplaced_field(kind, key))?;

    let mut m = Material::new(kind);
    m.name = name;
    m.color = o.color_or("color", Rgb::ONE)?;
    m.opacity = o.opt("opacity", |at| at.f32_where(|v| (0.0..=1.0).contains(&v), "in [0, 1]"))?.unwrap_or(1.0);
    m.transparent = o.bool_or("transparent", false)?;
    m.side = match o.one_of_or("side", &["front", "back", "double"], "front")? {
        "back" => Side::Back,
        "double" => Side::Double,
        _ => Side::Front,
    };
    m.vertex_colors = o.bool_or("vertexColors", false)?;

    let non_negative = |at: &At| at.f32_where(|v| v >= 0.0, "a number ≥ 0");
    if kind != MaterialKind::Basic {
        m.emissive = o.color_or("emissive", Rgb::ZERO)?;
        m.emissive_intensity = o.opt("emissiveIntensity", non_negative)?.unwrap_or(1.0);
        let shading = o.opt("shading", |at| at.one_of(&["flat", "gouraud", "phong"]))?;
        let flat = o.opt("flatShading", At::bool)?;
        m.shading = match (shading, flat) {
            (Some(s), Some(f)) if (s == "flat") != f => {
                let at = o.req("flatShading")?;
                return Err(at.err(format!("flatShading: {f} conflicts with shading \"{s}\" (give one of them)")));
            }
            (Some("flat"), _) | (None, Some(true)) => Shading::Flat,
            (Some("gouraud"), _) => Shading::Gouraud,
            _ => Shading::Phong,
        };
    }
    if matches!(kind, MaterialKind::Lambert | MaterialKind::Phong) {
        m.ka = o.opt("ka", non_negative)?.unwrap_or(1.0);
        m.kd = o.opt("kd", non_negative)?.unwrap_or(1.0);
    }
    if kind == MaterialKind::Phong {
        m.specular = o.color_or("specular", Rgb::splat(17.0 / 255.0))?;
        m.shininess = o.opt("shininess", non_negative)?.unwrap_or(30.0);
        m.ks = o.opt("ks", non_negative)?.unwrap_or(1.0);
    }
    if kind == MaterialKind::Standard {
        let unit = |at: &At| at.f32_where(|v| (0.0..=1.0).contains(&v), "in [0, 1]");
        m.roughness = o.opt("roughness", unit)?.unwrap_or(1.0);
        m.metalness = o.opt("metalness", unit)?.unwrap_or(0.0);
        // Parsed and validated above, so the file is checked in full; rendering it comes later.
        return Err(o.req("type")?.err("MeshStandardMaterial is not supported yet"));
    }
    Ok(m)
}

/// The materials of a scene being read, and the names that refer to them.
#[derive(Default)]
pub(super) struct Materials {
    list: Vec<Material>,
    by_name: HashMap<String, usize>,
    default: Option<usize>,
}

/// Reads the top-level `materials` map.
pub(super) fn parse_material_map(at: &At) -> Res<Materials> {
    let o = at.object()?;
    let mut mats = Materials::default();
    for (name, value) in o.map.iter() {
        let field = At { value: value.value(), pointer: format!("{}/{}", o.pointer, escape_token(name)) };
        let material = parse_material(&field, Some(name.to_owned()))?;
        mats.by_name.insert(name.to_owned(), mats.list.len());
        mats.list.push(material);
    }
    Ok(mats)
}

impl Materials {
    /// The index of the default material, adding it on first use.
    pub fn default_index(&mut self) -> usize {
        if let Some(i) = self.default {
            return i;
        }
        self.list.push(Material::default());
        let i = self.list.len() - 1;
        self.default = Some(i);
        i
    }

    /// Resolves an object's `material` field: a name from the map, or an inline material.
    pub fn resolve(&mut self, at: &At) -> Res<usize> {
        match at.value {
            Value::String(name) => match self.by_name.get(name) {
                Some(&i) => Ok(i),
                None => {
                    let mut known: Vec<&str> = self.by_name.keys().map(String::as_str).collect();
                    known.sort_unstable();
                    let defined = if known.is_empty() {
                        "none are defined".to_string()
                    } else {
                        format!("defined: {}", known.join(", "))
                    };
                    Err(at.err(format!("no material named \"{name}\" in \"materials\" ({defined})")))
                }
            },
            Value::Object(_) => {
                let material = parse_material(at, None)?;
                self.list.push(material);
                Ok(self.list.len() - 1)
            }
            other => Err(at.err(format!("expected a material name or a material object, found {}", json_type(other)))),
        }
    }

    pub fn into_list(self) -> Vec<Material> {
        self.list
    }
}
