//! The layering of `lib.rs`, checked: every `crate::…` path in `src/` (and every
//! `graspd::…` path of the binary) names a module its layer may use, `wire` calls
//! none of the pipelines, and no two files import each other ([`files`]).

mod files;

use std::collections::BTreeSet;
use std::path::Path;

/// Each top-level module and the modules it may use: `cancel` (a leaf every layer may
/// use), the domain chain force ← quality ←
/// object ← scene ← hand ← search, then wire (the models) and service (which runs them); the
/// front ends reach the domain only through the service.
const ALLOWED: &[(&str, &[&str])] = &[
    ("cancel", &[]),
    ("force", &["cancel"]),
    ("quality", &["cancel", "force"]),
    ("object", &["cancel", "force", "quality"]),
    ("scene", &["cancel", "force", "quality", "object"]),
    ("hand", &["cancel", "force", "quality", "object", "scene"]),
    (
        "search",
        &["cancel", "force", "quality", "object", "scene", "hand"],
    ),
    (
        "wire",
        &[
            "cancel", "force", "quality", "object", "scene", "hand", "search",
        ],
    ),
    (
        "service",
        &[
            "cancel", "force", "quality", "object", "scene", "hand", "search", "wire",
        ],
    ),
    ("api", &["cancel", "wire", "service"]),
    ("cli", &["cancel", "service", "api"]),
];

/// What runs a request: the force core, the optimum, the quality measures, the search
/// and the pose check. `wire` only parses and builds, so its code names none of them.
const PIPELINE: &[&str] = &[
    "force::evaluate",
    "evaluate_into(",
    "evaluate_with_x_axis(",
    "optimal::solve",
    "quality::measure(",
    "quality::robust(",
    "search::run",
    "close_jaw(",
    "palm_at(",
    "PoseCheck",
];

/// The pipeline entry points `source` names outside comments.
fn pipeline_calls(source: &str) -> Vec<&'static str> {
    let code = files::strip(source);
    PIPELINE
        .iter()
        .copied()
        .filter(|call| code.contains(call))
        .collect()
}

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

fn sources(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src/ is readable") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn every_module_uses_only_the_layers_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    sources(&src, &mut all);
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
fn wire_runs_nothing() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    sources(&src.join("wire"), &mut all);
    assert!(all.len() > 20, "only {} wire files found", all.len());
    let calls: Vec<String> = all
        .iter()
        .flat_map(|path| {
            let source = std::fs::read_to_string(path).expect("a readable source file");
            let file = path
                .strip_prefix(&src)
                .expect("under src/")
                .display()
                .to_string();
            pipeline_calls(&source)
                .into_iter()
                .map(move |call| format!("{file} calls {call}"))
        })
        .collect();
    assert!(
        calls.is_empty(),
        "wire only parses and builds; run it in service:\n{}",
        calls.join("\n")
    );
}

#[test]
fn the_pipeline_scan_sees_calls_and_skips_comments() {
    let found = pipeline_calls(
        "// crate::search::run(&p)\nlet e = crate::force::evaluate(&c, &l, &o);\n\
         let v = PoseCheck { object };\n#[cfg(test)]\nmod tests {\n    fn t() { palm_at(); }\n}\n",
    );
    assert_eq!(found, ["force::evaluate", "PoseCheck"]);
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

/// Every file under `src/` but this checker's own, as modules.
fn modules() -> Vec<files::Module> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    sources(&src, &mut all);
    all.sort();
    all.iter()
        .filter(|p| !p.starts_with(src.join("layers")))
        .map(|p| {
            let text = std::fs::read_to_string(p).expect("a readable source file");
            files::module(p.strip_prefix(&src).expect("under src/"), &text)
        })
        .collect()
}

#[test]
fn no_file_imports_a_file_that_imports_it_back() {
    let modules = modules();
    let graph = files::graph(&modules);
    let edges: usize = graph.values().map(|to| to.len()).sum();
    assert!(
        edges > 300,
        "only {edges} file imports found: is the scan broken?"
    );
    let circles = files::circles(&graph);
    assert!(
        circles.is_empty(),
        "files that import each other (move the shared types to a file of their own):\n{}",
        circles
            .iter()
            .map(|c| c.join(" -> "))
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn the_file_graph_follows_reexports_and_sees_circles() {
    let m = |file: &str, text: &str| files::module(Path::new(file), text);
    let modules = [
        m(
            "a/mod.rs",
            "mod engine;\nmod parts;\npub use engine::Problem;\n",
        ),
        // `Problem` through the facade is engine's: parts -> engine.
        m("a/parts.rs", "use super::Problem;\n"),
        m(
            "a/engine.rs",
            "use super::parts::{self, Chunk};\npub struct Problem;\n",
        ),
        m(
            "b.rs",
            "use crate::a::{parts::Chunk, engine};\n// use crate::c;\n",
        ),
    ];
    let graph = files::graph(&modules);
    let to = |f: &str| graph[f].iter().cloned().collect::<Vec<_>>();
    assert_eq!(to("a/parts.rs"), ["a/engine.rs"]);
    assert_eq!(to("a/engine.rs"), ["a/parts.rs"]);
    assert_eq!(to("b.rs"), ["a/engine.rs", "a/parts.rs"]);
    assert!(
        to("a/mod.rs").is_empty(),
        "a facade's re-exports are not uses"
    );
    assert_eq!(files::circles(&graph), [["a/engine.rs", "a/parts.rs"]]);
}
