//! The layering of `lib.rs`, checked: every `crate::…` path in `src/` (and every
//! `graspd::…` path of the binary) names a module its layer may use.

use std::collections::BTreeSet;
use std::path::Path;

/// Each top-level module and the modules it may use.
const ALLOWED: &[(&str, &[&str])] = &[
    ("force", &[]),
    ("quality", &["force"]),
    ("object", &["force"]),
    ("hand", &["force", "object"]),
    ("search", &["force", "object", "hand", "quality"]),
    ("wire", &["force", "object", "hand", "search", "quality"]),
    (
        "service",
        &["force", "object", "hand", "search", "quality", "wire"],
    ),
    (
        "api",
        &[
            "force", "object", "hand", "search", "quality", "wire", "service",
        ],
    ),
    (
        "cli",
        &[
            "force", "object", "hand", "search", "quality", "wire", "service", "api",
        ],
    ),
];

/// The top-level module of a file under `src/`; `None` for `lib.rs` and this file.
fn layer_of(relative: &Path) -> Option<&'static str> {
    let first = relative.components().next()?.as_os_str().to_str()?;
    let name = first.strip_suffix(".rs").unwrap_or(first);
    match name {
        "main" | "cli" | "batch" => Some("cli"),
        "lib" | "layers" => None,
        other => ALLOWED.iter().map(|(m, _)| *m).find(|m| *m == other),
    }
}

/// The top-level modules `source` names as `crate::X`, `graspd::X` or in a group
/// `crate::{X, Y::z}`, outside comments.
fn uses(source: &str) -> BTreeSet<String> {
    let code: String = source
        .lines()
        .map(|line| line.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let ident = |s: &str| -> String {
        s.trim_start()
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = BTreeSet::new();
    for prefix in ["crate::", "graspd::"] {
        for (at, _) in code.match_indices(prefix) {
            let before = code[..at].chars().next_back();
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue;
            }
            let rest = &code[at + prefix.len()..];
            let names: Vec<String> = match rest.strip_prefix('{') {
                // Top-level names of the group: the first identifier after each comma
                // at depth 0.
                Some(group) => {
                    let mut names = vec![ident(group)];
                    let mut depth = 0;
                    for (i, c) in group.char_indices() {
                        match c {
                            '{' => depth += 1,
                            '}' if depth == 0 => break,
                            '}' => depth -= 1,
                            ',' if depth == 0 => names.push(ident(&group[i + 1..])),
                            _ => {}
                        }
                    }
                    names
                }
                None => vec![ident(rest)],
            };
            out.extend(names.into_iter().filter(|n| !n.is_empty()));
        }
    }
    out
}

fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src/ is readable") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn every_module_uses_only_the_layers_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    files(&src, &mut all);
    let mut back_edges = Vec::new();
    let mut checked = 0;
    for path in &all {
        let relative = path.strip_prefix(&src).expect("under src/");
        let Some(layer) = layer_of(relative) else {
            continue;
        };
        let allowed = ALLOWED
            .iter()
            .find(|(m, _)| *m == layer)
            .map_or(&[][..], |a| a.1);
        let source = std::fs::read_to_string(path).expect("a readable source file");
        for module in uses(&source) {
            checked += 1;
            let known = ALLOWED.iter().any(|(m, _)| *m == module);
            if known && module != layer && !allowed.contains(&module.as_str()) {
                back_edges.push(format!("{} ({layer}) uses {module}", relative.display()));
            }
        }
    }
    assert!(
        checked > 100,
        "only {checked} uses found: is the scan broken?"
    );
    assert!(
        back_edges.is_empty(),
        "back-edges:\n{}",
        back_edges.join("\n")
    );
}

#[test]
fn the_scan_sees_paths_and_skips_comments() {
    let found = uses(
        "use crate::wire::x; // crate::api\nlet y = graspd::service::Z; mycrate::no;\n\
         use crate::{\n    force::{a, b},\n    hand,\n};",
    );
    let want: BTreeSet<String> = ["force", "hand", "service", "wire"]
        .map(String::from)
        .into();
    assert_eq!(found, want);
}
