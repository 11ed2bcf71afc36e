//! An uploaded bundle of files (path -> bytes) and path resolution that never
//! leaves it: no `..` above its root, no absolute paths, no URLs, no symlinks.

use super::Limits;
use super::error::{LoadError, LoadErrorKind};
use std::collections::BTreeMap;
use std::path::Path;

/// Normalises a relative `/`-separated path, refusing anything that could leave the bundle.
pub fn normalize(path: &str) -> Result<String, LoadError> {
    let escape = |why: &str| {
        LoadError::new(LoadErrorKind::PathEscape, format!("path {path:?} {why}"))
            .at(format!("path {path:?}"))
    };
    if path.is_empty() {
        return Err(escape("is empty"));
    }
    if path.contains('\0') || path.contains('\\') {
        return Err(escape("contains a NUL or backslash"));
    }
    if path.starts_with('/') || path.as_bytes().get(1) == Some(&b':') {
        return Err(escape("is absolute"));
    }
    if path.contains("://") {
        return Err(escape("is a URL"));
    }
    let mut parts: Vec<&str> = Vec::new();
    for part in path.split('/') {
        match part {
            "" | "." => {}
            ".." => {
                if parts.pop().is_none() {
                    return Err(escape("climbs out of the bundle with `..`"));
                }
            }
            p => parts.push(p),
        }
    }
    if parts.is_empty() {
        return Err(escape("names no file"));
    }
    Ok(parts.join("/"))
}

/// A validated bundle: normalised paths, within the limits.
pub struct Bundle<'a> {
    files: BTreeMap<String, &'a [u8]>,
}

impl<'a> Bundle<'a> {
    /// Checks every path and the size limits.
    pub fn new(files: &'a BTreeMap<String, Vec<u8>>, limits: &Limits) -> Result<Self, LoadError> {
        if files.is_empty() {
            return Err(LoadError::new(
                LoadErrorKind::Empty,
                "the bundle has no files",
            ));
        }
        if files.len() > limits.max_files {
            return Err(LoadError::new(
                LoadErrorKind::TooLarge,
                format!(
                    "{} files in the bundle, above the limit of {}",
                    files.len(),
                    limits.max_files
                ),
            ));
        }
        let total: usize = files.values().map(Vec::len).sum();
        if total > limits.max_bytes {
            return Err(LoadError::new(
                LoadErrorKind::TooLarge,
                format!(
                    "the bundle has {total} bytes, above the limit of {}",
                    limits.max_bytes
                ),
            ));
        }
        let mut out = BTreeMap::new();
        for (k, v) in files {
            out.insert(normalize(k)?, v.as_slice());
        }
        Ok(Bundle { files: out })
    }

    /// The bytes at normalised path `path`.
    pub fn get(&self, path: &str) -> Option<&'a [u8]> {
        self.files.get(path).copied()
    }

    /// Paths ending in `ext` (case-insensitive).
    pub fn with_extension(&self, ext: &str) -> Vec<&str> {
        self.files
            .keys()
            .filter(|k| k.to_ascii_lowercase().ends_with(ext))
            .map(String::as_str)
            .collect()
    }

    /// Resolves a URDF mesh `filename` to a path inside the bundle: relative to the
    /// URDF's directory `base`; `package://NAME/...` (ROS) and `model://NAME/...`
    /// (Gazebo) in the package's directory or at the bundle root; `file://` paths by
    /// their longest trailing part that names a bundle file (an absolute path on the
    /// author's machine cannot be read, but its package-relative tail can).
    pub fn resolve(&self, filename: &str, base: &str) -> Result<String, LoadError> {
        let scheme = ["package://", "model://"]
            .iter()
            .find_map(|s| filename.strip_prefix(s));
        let candidates = if let Some(rest) = scheme {
            let (package, inner) = rest.split_once('/').unwrap_or((rest, ""));
            // The bundle may hold the package directory itself or just its contents.
            vec![normalize(&format!("{package}/{inner}"))?, normalize(inner)?]
        } else if let Some(rest) = filename.strip_prefix("file://") {
            let parts: Vec<&str> = rest
                .split('/')
                .filter(|p| !p.is_empty() && *p != ".")
                .collect();
            if parts.contains(&"..") {
                return Err(normalize(filename).unwrap_err());
            }
            let mut c: Vec<String> = Vec::new();
            if !rest.starts_with('/') && !base.is_empty() {
                c.push(normalize(&format!("{base}/{rest}"))?);
            }
            c.extend((0..parts.len()).map(|i| parts[i..].join("/")));
            c
        } else {
            let joined = if base.is_empty() {
                filename.to_string()
            } else {
                format!("{base}/{filename}")
            };
            if filename.starts_with('/') || filename.contains("://") {
                return Err(normalize(filename).unwrap_err());
            }
            vec![normalize(&joined)?]
        };
        candidates
            .iter()
            .find(|c| self.files.contains_key(*c))
            .cloned()
            .ok_or_else(|| {
                let shown: Vec<&str> = candidates.iter().take(4).map(String::as_str).collect();
                LoadError::new(
                    LoadErrorKind::MissingFile,
                    format!(
                        "{filename:?} is not in the bundle (looked for {}{})",
                        shown.join(", "),
                        if candidates.len() > 4 { ", ..." } else { "" }
                    ),
                )
                .at(format!("mesh {filename:?}"))
            })
    }

    /// The bytes of `uri`, relative to the directory `dir` inside the bundle (a glTF
    /// buffer beside its `.gltf`); never outside the bundle.
    pub fn read_beside(&self, uri: &str, dir: &str) -> Result<Vec<u8>, LoadError> {
        if uri.starts_with('/') || uri.contains("://") {
            return Err(normalize(uri).unwrap_err());
        }
        let path = normalize(&if dir.is_empty() {
            uri.to_string()
        } else {
            format!("{dir}/{uri}")
        })?;
        self.get(&path).map(<[u8]>::to_vec).ok_or_else(|| {
            LoadError::new(
                LoadErrorKind::MissingFile,
                format!("{uri:?} is not in the bundle (looked for {path})"),
            )
            .at(format!("buffer {uri:?}"))
        })
    }

    /// The file to load: `main` if given, else the only file ending in one of `exts`.
    pub fn main_file(&self, main: Option<&str>, exts: &[&str]) -> Result<String, LoadError> {
        if let Some(m) = main {
            let p = normalize(m)?;
            return match self.get(&p) {
                Some(_) => Ok(p),
                None => Err(LoadError::new(
                    LoadErrorKind::MissingFile,
                    format!("{p:?} is not in the bundle"),
                )
                .in_file(p)),
            };
        }
        let found: Vec<&str> = exts.iter().flat_map(|e| self.with_extension(e)).collect();
        match found.as_slice() {
            [one] => Ok(one.to_string()),
            [] => Err(LoadError::new(
                LoadErrorKind::MissingFile,
                format!("the bundle has no file ending in {}", exts.join(", ")),
            )),
            many => Err(LoadError::new(
                LoadErrorKind::MissingFile,
                format!(
                    "the bundle has {} files to load ({}); say which one",
                    many.len(),
                    many.join(", ")
                ),
            )),
        }
    }
}

/// The directory part of a normalised path ("" at the root).
pub fn parent(path: &str) -> &str {
    path.rsplit_once('/').map(|(d, _)| d).unwrap_or("")
}

/// Reads a directory tree into a bundle (for the CLI). Symlinks are refused,
/// since they could point anywhere on the machine.
pub fn read_dir(dir: &Path, limits: &Limits) -> Result<BTreeMap<String, Vec<u8>>, LoadError> {
    let mut out = BTreeMap::new();
    let mut total = 0usize;
    let mut stack = vec![(dir.to_path_buf(), String::new())];
    let io = |p: &Path, e: std::io::Error| {
        LoadError::new(LoadErrorKind::MissingFile, format!("cannot read: {e}"))
            .in_file(p.display().to_string())
    };
    while let Some((path, rel)) = stack.pop() {
        for entry in std::fs::read_dir(&path).map_err(|e| io(&path, e))? {
            let entry = entry.map_err(|e| io(&path, e))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            let rel = if rel.is_empty() {
                name
            } else {
                format!("{rel}/{name}")
            };
            let meta = std::fs::symlink_metadata(entry.path()).map_err(|e| io(&entry.path(), e))?;
            if meta.file_type().is_symlink() {
                return Err(LoadError::new(
                    LoadErrorKind::PathEscape,
                    "symlinks are not followed in a bundle",
                )
                .in_file(rel));
            }
            if meta.is_dir() {
                stack.push((entry.path(), rel));
            } else {
                total += meta.len() as usize;
                if total > limits.max_bytes || out.len() >= limits.max_files {
                    return Err(LoadError::new(
                        LoadErrorKind::TooLarge,
                        "the directory exceeds the bundle limits",
                    ));
                }
                out.insert(
                    rel,
                    std::fs::read(entry.path()).map_err(|e| io(&entry.path(), e))?,
                );
            }
        }
    }
    Ok(out)
}
