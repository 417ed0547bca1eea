//! The path policy for files a scene refers to (models, later textures).
//!
//! A scene may only reach files inside its own folder: a path is relative, and after removing
//! `.` and resolving `..` lexically it must not climb above the scene file's folder. This keeps a
//! scene downloaded from elsewhere from reading arbitrary files. Both `/` and `\` count as
//! separators, and drive letters and UNC prefixes count as absolute on every platform, so a
//! scene is judged the same wherever it is loaded. (Symbolic links inside the folder are not
//! followed here; the folder's owner controls those.)

use std::path::{Path, PathBuf};

/// Resolves `reference` (as written in the scene) against the folder of `scene_file`, or says
/// why it is refused. The message always contains "path outside the scene's folder" when the
/// path leaves the folder.
pub fn resolve_in_scene_folder(scene_file: &Path, reference: &str) -> Result<PathBuf, String> {
    if reference.is_empty() {
        return Err("the path is empty".into());
    }
    if reference.contains('\0') {
        return Err("the path contains a NUL character".into());
    }
    if is_absolute_anywhere(reference) {
        return Err(format!(
            "path outside the scene's folder: \"{reference}\" is absolute (use a path relative to the scene file)"
        ));
    }
    let mut parts: Vec<&str> = Vec::new();
    for part in reference.split(['/', '\\']) {
        match part {
            "" | "." => {}
            ".." => {
                if parts.pop().is_none() {
                    return Err(format!("path outside the scene's folder: \"{reference}\" leaves it"));
                }
            }
            name => parts.push(name),
        }
    }
    if parts.is_empty() {
        return Err(format!("\"{reference}\" names the scene's folder, not a file"));
    }
    let mut out = match scene_file.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
        _ => PathBuf::from("."),
    };
    out.extend(parts);
    Ok(out)
}

/// `/x`, `\x`, `C:...`, or anything the host calls absolute.
fn is_absolute_anywhere(reference: &str) -> bool {
    let bytes = reference.as_bytes();
    let drive = bytes.len() >= 2 && bytes[0].is_ascii_alphabetic() && bytes[1] == b':';
    drive || reference.starts_with('/') || reference.starts_with('\\') || Path::new(reference).has_root()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_resolve_beside_the_scene() {
        let scene = Path::new("scenes/a.json");
        assert_eq!(resolve_in_scene_folder(scene, "models/bunny.obj").unwrap(), Path::new("scenes/models/bunny.obj"));
        assert_eq!(resolve_in_scene_folder(scene, "./x/../y.obj").unwrap(), Path::new("scenes/y.obj"));
        assert_eq!(resolve_in_scene_folder(Path::new("a.json"), "y.obj").unwrap(), Path::new("./y.obj"));
    }

    #[test]
    fn escapes_are_refused() {
        let scene = Path::new("scenes/a.json");
        for bad in ["../x.obj", "a/../../x.obj", "/etc/passwd", "\\\\server\\x", "C:\\x.obj", "c:x.obj", "..\\x"] {
            let e = resolve_in_scene_folder(scene, bad).unwrap_err();
            assert!(e.contains("path outside the scene's folder"), "{bad}: {e}");
        }
        assert!(resolve_in_scene_folder(scene, "").is_err());
        assert!(resolve_in_scene_folder(scene, "a/..").is_err());
    }
}
