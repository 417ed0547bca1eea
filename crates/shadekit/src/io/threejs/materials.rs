//! The `materials` array: one scene material per entry, **in array order**.
//!
//! three.js's opaque sort compares `material.id`, and `ObjectLoader` creates the materials in
//! array order, so the index of a material in [`Scene::materials`] is its rank among the ids.
//! (A mesh without a `material` field gets a new default `MeshBasicMaterial` in three.js,
//! created after all of the file's; [`Materials::add_default`] appends those in tree order.)
//! When two entries share a uuid the later one is the one meshes get, as in three.js.
//!
//! Reading an entry never fails the load by itself: what three.js would draw differently from us
//! only matters if a drawn mesh uses the material, so each entry keeps its verdict ([`Status`])
//! and [`Materials::require`] reports it (the error, or the entry's warnings, once) when a drawn
//! mesh asks for it. An entry that cannot be used becomes an invisible placeholder in the list, so
//! the indices stay three.js's ids. The per-field choices are in the table of the
//! [module doc](super).
//!
//! [`Scene::materials`]: crate::scene::Scene::materials

use super::{hex_color, Warnings};
use crate::io::json::Value;
use crate::io::json_reader::{escape_token, At, Invalid, Obj, Res};
use crate::scene::{Material, MaterialKind, Shading, Side};
use std::collections::HashMap;

/// Texture references. Any of them set (not `null`) makes the material unusable.
const TEXTURES: &[&str] = &[
    "map",
    "matcap",
    "alphaMap",
    "bumpMap",
    "normalMap",
    "displacementMap",
    "roughnessMap",
    "metalnessMap",
    "emissiveMap",
    "specularMap",
    "specularIntensityMap",
    "specularColorMap",
    "envMap",
    "lightMap",
    "aoMap",
    "gradientMap",
    "clearcoatMap",
    "clearcoatRoughnessMap",
    "clearcoatNormalMap",
    "diffuseRoughnessMap",
    "iridescenceMap",
    "iridescenceThicknessMap",
    "transmissionMap",
    "thicknessMap",
    "anisotropyMap",
    "sheenColorMap",
    "sheenRoughnessMap",
];

/// Fields three.js reads that cannot change the pixels of a Basic, Lambert or Phong material
/// under WebGLRenderer's defaults (no stencil buffer, no shadows, no tone mapping, no MSAA), or
/// that only act together with a texture or a custom blending mode (both refused), or that
/// belong to other material types (three.js stores them and never reads them back).
const NO_EFFECT: &[&str] = &[
    "uuid",
    "type",
    "name",
    "userData",
    "shadowSide",
    "blendSrc",
    "blendDst",
    "blendEquation",
    "blendSrcAlpha",
    "blendDstAlpha",
    "blendEquationAlpha",
    "blendColor",
    "blendAlpha",
    "stencilWriteMask",
    "stencilFunc",
    "stencilRef",
    "stencilFuncMask",
    "stencilFail",
    "stencilZFail",
    "stencilZPass",
    "stencilWrite",
    "clipIntersection",
    "clipShadows",
    "premultipliedAlpha",
    "forceSinglePass",
    "allowOverride",
    "toneMapped",
    "envMapRotation",
    "envMapIntensity",
    "reflectivity",
    "refractionRatio",
    "combine",
    "wireframeLinewidth",
    "wireframeLinecap",
    "wireframeLinejoin",
    "polygonOffsetFactor",
    "polygonOffsetUnits",
    "lightMapIntensity",
    "aoMapIntensity",
    "bumpScale",
    "normalMapType",
    "normalScale",
    "displacementScale",
    "displacementBias",
    "clearcoatNormalScale",
    "roughness",
    "metalness",
    "sheen",
    "sheenColor",
    "sheenRoughness",
    "specularIntensity",
    "specularColor",
    "clearcoat",
    "clearcoatRoughness",
    "diffuseRoughness",
    "dispersion",
    "retroreflectivity",
    "iridescence",
    "iridescenceIOR",
    "iridescenceThicknessMinimum",
    "iridescenceThicknessMaximum",
    "iridescenceThicknessRange",
    "transmission",
    "thickness",
    "attenuationDistance",
    "attenuationColor",
    "anisotropy",
    "anisotropyRotation",
    "size",
    "sizeAttenuation",
    "rotation",
    "linewidth",
    "linecap",
    "linejoin",
    "dashSize",
    "gapSize",
    "scale",
    "depthPacking",
];

/// What the loader needs to know about a usable material besides the [`Material`] itself.
#[derive(Clone, Copy, Debug)]
pub(super) struct Extra {
    /// `material.fog` (default true): whether a scene fog would apply to it.
    pub fog: bool,
    /// Its alpha matters (transparent, alphaTest or alphaHash), so per-vertex alpha would too.
    pub uses_alpha: bool,
}

/// The verdict on one entry.
struct Status {
    /// Where the entry is (for messages).
    pointer: String,
    result: Result<Extra, Invalid>,
    /// Shown the first time a drawn mesh uses the material.
    warnings: Vec<Invalid>,
    reported: bool,
}

pub(super) struct Materials<'a> {
    /// One per entry (placeholders for the unusable), then the defaults of meshes without one.
    pub list: Vec<Material>,
    status: Vec<Status>,
    by_uuid: HashMap<&'a str, usize>,
}

impl<'a> Materials<'a> {
    /// Reads the top-level `materials` array (absent: none).
    pub fn read(at: Option<At<'a>>) -> Res<Self> {
        let mut mats = Materials { list: Vec::new(), status: Vec::new(), by_uuid: HashMap::new() };
        let Some(at) = at else { return Ok(mats) };
        for item in at.items()? {
            let o = item.object()?;
            let uuid = o.req("uuid")?.str()?;
            let mut warnings = Vec::new();
            let (material, result) = match read_material(&o, &mut warnings) {
                Ok((material, extra)) => (material, Ok(extra)),
                Err(e) => {
                    let mut placeholder = Material::new(MaterialKind::Basic);
                    placeholder.name = o.opt("name", At::str).ok().flatten().map(str::to_owned);
                    placeholder.visible = false;
                    (placeholder, Err(e))
                }
            };
            mats.by_uuid.insert(uuid, mats.list.len());
            mats.list.push(material);
            mats.status.push(Status { pointer: item.pointer.clone(), result, warnings, reported: false });
        }
        Ok(mats)
    }

    /// The material a `material` field (a uuid string, `at`) names.
    pub fn lookup(&self, at: &At) -> Res<usize> {
        let uuid = at.str()?;
        self.by_uuid
            .get(uuid)
            .copied()
            .ok_or_else(|| at.err(format!("no material with uuid \"{uuid}\" in \"materials\"")))
    }

    /// A new default material (white `MeshBasicMaterial`), for a mesh without `material`.
    pub fn add_default(&mut self) -> usize {
        self.list.push(Material::new(MaterialKind::Basic));
        self.status.push(Status {
            pointer: String::new(),
            result: Ok(Extra { fog: true, uses_alpha: false }),
            warnings: Vec::new(),
            reported: true,
        });
        self.list.len() - 1
    }

    /// Material `index` as a drawn mesh (at `user`) uses it: its error, if it cannot be drawn as
    /// three.js draws it; otherwise its warnings are passed on (once) and its [`Extra`] returned.
    pub fn require(&mut self, index: usize, user: &str, warnings: &mut Warnings) -> Res<Extra> {
        let status = &mut self.status[index];
        match &status.result {
            Err(e) => Err(Invalid {
                pointer: e.pointer.clone(),
                message: format!("{} (the material of the mesh at {user})", e.message),
            }),
            Ok(extra) => {
                if !status.reported {
                    status.reported = true;
                    for w in status.warnings.drain(..) {
                        warnings.push_invalid(w);
                    }
                }
                Ok(*extra)
            }
        }
    }

    /// Whether material `index` would draw anything in three.js (an entry we cannot use counts
    /// as visible, so that [`Materials::require`] reports it).
    pub fn visible(&self, index: usize) -> bool {
        self.status[index].result.is_err() || self.list[index].visible
    }

    /// Where material `index` is in the file (empty for the defaults).
    pub fn pointer(&self, index: usize) -> &str {
        &self.status[index].pointer
    }
}

fn read_material(o: &Obj, warnings: &mut Vec<Invalid>) -> Res<(Material, Extra)> {
    let type_at = o.req("type")?;
    let type_name = type_at.str()?;
    let kind = match type_name {
        "MeshBasicMaterial" => MaterialKind::Basic,
        "MeshLambertMaterial" => MaterialKind::Lambert,
        "MeshPhongMaterial" => MaterialKind::Phong,
        "MeshStandardMaterial" | "MeshPhysicalMaterial" => {
            return Err(type_at.err(format!("{type_name} is not supported yet")))
        }
        other => {
            return Err(type_at.err(format!(
                "material type \"{other}\" is not supported (supported: MeshBasicMaterial, MeshLambertMaterial, MeshPhongMaterial)"
            )))
        }
    };
    let mut m = Material::new(kind);
    m.name = o.opt("name", At::str)?.filter(|n| !n.is_empty()).map(str::to_owned);
    m.visible = o.bool_or("visible", true)?;
    if !m.visible {
        // Draws nothing, whatever else it says.
        return Ok((m, Extra { fog: true, uses_alpha: false }));
    }
    let lit = kind != MaterialKind::Basic;
    let phong = kind == MaterialKind::Phong;
    let mut fog = true;
    let mut alpha_test = 0.0f64;
    let mut alpha_hash = false;
    let mut alpha_to_coverage = false;
    let mut blending = 1i64;
    let mut depth_func = 3i64;
    let mut depth_write = true;
    let mut polygon_offset = false;
    let mut dithering = false;
    for (key, value) in o.map.iter() {
        let value = value.value();
        let at = At { value, pointer: format!("{}/{}", o.pointer, escape_token(key)) };
        match key {
            "visible" => {}
            "color" => m.color = hex_color(&at)?,
            "emissive" if lit => m.emissive = hex_color(&at)?,
            "emissiveIntensity" if lit => m.emissive_intensity = at.f32()?,
            "specular" if phong => m.specular = hex_color(&at)?,
            "shininess" if phong => m.shininess = at.f32()?,
            "flatShading" if lit => m.shading = if at.bool()? { Shading::Flat } else { Shading::Phong },
            "side" => {
                m.side = match whole(&at)? {
                    0 => Side::Front,
                    1 => Side::Back,
                    2 => Side::Double,
                    v => {
                        return Err(at.err(format!("expected 0 (FrontSide), 1 (BackSide) or 2 (DoubleSide), found {v}")))
                    }
                }
            }
            "vertexColors" => {
                m.vertex_colors = match value {
                    Value::Number(_) => at.f64()? > 0.0,
                    _ => at.bool()?,
                }
            }
            "opacity" => m.opacity = at.f32_where(|v| (0.0..=1.0).contains(&v), "in [0, 1]")?,
            "transparent" => m.transparent = at.bool()?,
            "fog" => fog = at.bool()?,
            "alphaTest" => alpha_test = at.f64()?,
            "alphaHash" => alpha_hash = at.bool()?,
            "alphaToCoverage" => alpha_to_coverage = at.bool()?,
            "blending" => blending = whole(&at)?,
            "depthFunc" => depth_func = whole(&at)?,
            "depthTest" => {
                if !at.bool()? {
                    return Err(
                        at.err("depthTest: false is not supported (the mesh would draw over what is in front of it)")
                    );
                }
            }
            "depthWrite" => depth_write = at.bool()?,
            "colorWrite" => {
                if !at.bool()? {
                    return Err(at.err(
                        "colorWrite: false is not supported (the mesh would hide what is behind it without being drawn)",
                    ));
                }
            }
            "polygonOffset" => polygon_offset = at.bool()?,
            "dithering" => dithering = at.bool()?,
            "wireframe" => {
                if at.bool()? {
                    return Err(at.err("wireframe: true is not supported (three.js draws the triangle edges as lines)"));
                }
            }
            "clippingPlanes" => {
                if !at.array()?.is_empty() {
                    warnings.push(at.err(
                        "clippingPlanes are ignored (three.js applies them only with renderer.localClippingEnabled, off by default)",
                    ));
                }
            }
            k if TEXTURES.contains(&k) => {
                if !value.is_null() {
                    return Err(at.err(format!("textures are not supported yet (\"{k}\")")));
                }
            }
            k if NO_EFFECT.contains(&k) => {}
            // Lit fields on a material type that lacks them: three.js ignores them too.
            "emissive" | "emissiveIntensity" | "specular" | "shininess" | "flatShading" => {}
            k => warnings.push(at.err(format!("unknown material field \"{k}\" is ignored"))),
        }
    }
    let pointer = |key: &str| format!("{}/{}", o.pointer, escape_token(key));
    let err = |key: &str, message: String| Invalid { pointer: pointer(key), message };
    match blending {
        1 => {}
        0 if !m.transparent => {}
        0 => return Err(err("blending", "NoBlending on a transparent material is not supported".into())),
        2 => return Err(err("blending", "AdditiveBlending is not supported".into())),
        3 => return Err(err("blending", "SubtractiveBlending is not supported".into())),
        4 => return Err(err("blending", "MultiplyBlending is not supported".into())),
        5 => return Err(err("blending", "CustomBlending is not supported".into())),
        v => return Err(err("blending", format!("unknown blending mode {v}"))),
    }
    match depth_func {
        3 => {}
        2 => warnings.push(err(
            "depthFunc",
            "LessDepth is drawn as LessEqualDepth (the two differ only where two surfaces have exactly the same depth)"
                .into(),
        )),
        v => return Err(err("depthFunc", format!("depthFunc {v} is not supported (only LessEqualDepth, 3)"))),
    }
    if !depth_write {
        if m.transparent {
            warnings.push(err(
                "depthWrite",
                "depthWrite: false is ignored (on a transparent material it only changes how transparent surfaces cover each other)".into(),
            ));
        } else {
            return Err(err(
                "depthWrite",
                "depthWrite: false on an opaque material is not supported (meshes drawn after it would show through it)"
                    .into(),
            ));
        }
    }
    if polygon_offset {
        let factor = o.f64_or("polygonOffsetFactor", 0.0)?;
        let units = o.f64_or("polygonOffsetUnits", 0.0)?;
        if factor != 0.0 || units != 0.0 {
            warnings.push(err(
                "polygonOffset",
                "polygonOffset is ignored (it only changes which of two nearly coincident surfaces is in front)".into(),
            ));
        }
    }
    if dithering {
        warnings.push(err("dithering", "dithering is ignored (three.js adds at most ±0.25/255 of noise)".into()));
    }
    if alpha_hash && m.opacity < 1.0 {
        return Err(err(
            "alphaHash",
            "alphaHash with opacity < 1 is not supported (three.js discards pixels at random)".into(),
        ));
    }
    if alpha_test > 0.0 {
        if alpha_to_coverage {
            return Err(err("alphaToCoverage", "alphaToCoverage with alphaTest > 0 is not supported".into()));
        }
        // Without textures or vertex alpha every fragment's alpha is the opacity (both f32 uniforms).
        if m.opacity < alpha_test as f32 {
            m.visible = false;
        }
    }
    let uses_alpha = m.transparent || alpha_test > 0.0 || alpha_hash;
    Ok((m, Extra { fog, uses_alpha }))
}

/// A whole number (an enum value such as `side`).
fn whole(at: &At) -> Res<i64> {
    let v = at.f64()?;
    if v.fract() != 0.0 || v.abs() > 1e15 {
        return Err(at.err(format!("expected a whole number, found {v}")));
    }
    Ok(v as i64)
}
