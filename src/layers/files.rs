//! The file-level import graph of `src/`: which file names an item of which other
//! file, through `crate::`, `super::`, `self::` and child-module paths, with `pub use`
//! re-exports followed to the file that defines the item. An import circle between
//! files is the sign of a shared type living in an entry-point file.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// A source file as a module: its path from the crate root and its text.
pub struct Module {
    /// The file, relative to `src/`.
    pub file: String,
    /// Its module path inside its crate (`force::kernel`; empty for a crate root).
    pub path: Vec<String>,
    /// Its code: comments and `#[cfg(test)]` modules cut away.
    pub code: String,
    /// The crate it belongs to: `lib` or `bin`.
    pub krate: &'static str,
}

/// The module of `relative` (a file under `src/`), with `text` as its source.
pub fn module(relative: &Path, text: &str) -> Module {
    let mut parts: Vec<String> = relative
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().unwrap_or_default();
    let stem = last.strip_suffix(".rs").unwrap_or(&last).to_owned();
    let krate = match parts.first().map(String::as_str).unwrap_or(&stem) {
        "main" | "cli" | "batch" => "bin",
        _ => "lib",
    };
    if !matches!(stem.as_str(), "mod" | "lib" | "main") {
        parts.push(stem);
    }
    Module {
        file: relative.to_string_lossy().into_owned(),
        path: parts,
        code: strip(text),
        krate,
    }
}

/// `text` without line comments and without its `#[cfg(test)]` modules (a unit test's
/// `use super::*` names its own file).
pub fn strip(text: &str) -> String {
    let mut out = String::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        if line.trim() == "#[cfg(test)]"
            && lines
                .peek()
                .is_some_and(|l| l.trim_start().starts_with("mod "))
            && lines.peek().is_some_and(|l| l.trim_end().ends_with('{'))
        {
            break;
        }
        out.push_str(line.split("//").next().unwrap_or(""));
        out.push('\n');
    }
    out
}

/// One path that a file names, with whether it is a `pub use` re-export.
struct Named {
    segments: Vec<String>,
    reexport: bool,
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Expands a path tree such as `a::{b, c::{d, self}}::*` into its paths.
fn expand(tree: &str) -> Vec<Vec<String>> {
    let tree = tree.trim();
    let mut prefix = Vec::new();
    let mut rest = tree;
    loop {
        rest = rest.trim_start();
        if let Some(group) = rest.strip_prefix('{') {
            let mut out = Vec::new();
            let mut depth = 0;
            let mut start = 0;
            let body: String = group.chars().collect();
            let mut end = body.len();
            for (i, c) in body.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        end = i;
                        break;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.push(body[start..i].to_owned());
                        start = i + 1;
                    }
                    _ => {}
                }
            }
            out.push(body[start..end].to_owned());
            return out
                .iter()
                .filter(|t| !t.trim().is_empty())
                .flat_map(|t| expand(t))
                .map(|tail| {
                    let mut p = prefix.clone();
                    p.extend(tail.into_iter().filter(|s| s != "self"));
                    p
                })
                .collect();
        }
        let ident: String = rest.chars().take_while(|&c| is_ident(c)).collect();
        if ident.is_empty() {
            return vec![prefix];
        }
        prefix.push(ident.clone());
        rest = &rest[ident.len()..];
        match rest.strip_prefix("::") {
            Some(r) => rest = r,
            None => return vec![prefix],
        }
    }
}

/// The paths `m` names that start at a crate root, a parent, itself or one of its
/// child modules, made absolute (inside its crate; `graspd::` paths of the binary are
/// marked with a leading `@lib`).
fn named(m: &Module, children: &BTreeSet<String>) -> Vec<Named> {
    let code = &m.code;
    let mut out = Vec::new();
    let mut starts: Vec<usize> = Vec::new();
    for (i, c) in code.char_indices() {
        let before = code[..i].chars().next_back();
        if before.is_some_and(|b| is_ident(b) || b == ':') || !is_ident(c) {
            continue;
        }
        let word: String = code[i..].chars().take_while(|&c| is_ident(c)).collect();
        let follows = code[i + word.len()..].starts_with("::");
        let root = matches!(word.as_str(), "crate" | "super" | "self" | "graspd")
            || children.contains(&word);
        if follows && root {
            starts.push(i);
        }
    }
    for at in starts {
        // The tree runs to the end of the path: a `;`, a space, `(`, `<` or `>`
        // outside braces.
        let mut depth = 0;
        let mut end = code.len();
        for (i, c) in code[at..].char_indices() {
            match c {
                '{' => depth += 1,
                '}' if depth == 0 => {
                    end = at + i;
                    break;
                }
                '}' => depth -= 1,
                c if depth == 0 && !(is_ident(c) || c == ':' || c == '*') => {
                    end = at + i;
                    break;
                }
                _ => {}
            }
        }
        let line_start = code[..at].rfind('\n').map_or(0, |i| i + 1);
        let head = code[line_start..at].trim();
        let reexport = head.starts_with("pub") && head.ends_with("use");
        for path in expand(&code[at..end]) {
            if let Some(abs) = absolute(m, &path) {
                out.push(Named {
                    segments: abs,
                    reexport,
                });
            }
        }
    }
    out
}

/// `path` as named in `m`, from its crate's root.
fn absolute(m: &Module, path: &[String]) -> Option<Vec<String>> {
    let mut here = m.path.clone();
    let mut rest = path;
    match rest.first()?.as_str() {
        "crate" => {
            here.clear();
            rest = &rest[1..];
        }
        "graspd" => {
            let mut v = vec!["@lib".to_owned()];
            v.extend(rest[1..].iter().cloned());
            return Some(v);
        }
        _ => {}
    }
    while let Some(first) = rest.first() {
        match first.as_str() {
            "super" => {
                here.pop()?;
            }
            "self" => {}
            _ => break,
        }
        rest = &rest[1..];
    }
    here.extend(rest.iter().cloned());
    Some(here)
}

/// The import graph: for each file, the other files it names items of.
pub fn graph(modules: &[Module]) -> BTreeMap<String, BTreeSet<String>> {
    let by_path: BTreeMap<(&str, Vec<String>), &Module> = modules
        .iter()
        .map(|m| ((m.krate, m.path.clone()), m))
        .collect();
    let children_of = |m: &Module| -> BTreeSet<String> {
        by_path
            .keys()
            .filter(|(k, p)| *k == m.krate && p.len() == m.path.len() + 1 && p.starts_with(&m.path))
            .map(|(_, p)| p[p.len() - 1].clone())
            .collect()
    };
    let reexports: BTreeMap<&str, Vec<Named>> = modules
        .iter()
        .map(|m| {
            let kids = children_of(m);
            let list = named(m, &kids).into_iter().filter(|n| n.reexport).collect();
            (m.file.as_str(), list)
        })
        .collect();
    // The file that defines `segments` (following re-exports), or `None` outside the
    // crate's sources.
    let resolve = |krate: &'static str, segments: &[String]| -> Option<&Module> {
        let (mut krate, mut segments) = (krate, segments.to_vec());
        if segments.first().is_some_and(|s| s == "@lib") {
            krate = "lib";
            segments.remove(0);
        }
        for _ in 0..8 {
            let mut n = segments.len();
            let found = loop {
                if let Some(m) = by_path.get(&(krate, segments[..n].to_vec())) {
                    break Some((*m, n));
                }
                if n == 0 {
                    break None;
                }
                n -= 1;
            };
            let (m, n) = found?;
            let Some(item) = segments.get(n) else {
                return Some(m);
            };
            let via = reexports[m.file.as_str()].iter().find(|r| {
                r.segments.last() == Some(item) || r.segments.last().is_some_and(|s| s == "*")
            });
            match via {
                Some(r) if r.segments.last().is_some_and(|s| s == "*") => {
                    let mut next = r.segments[..r.segments.len() - 1].to_vec();
                    next.extend(segments[n..].iter().cloned());
                    segments = next;
                }
                Some(r) => {
                    let mut next = r.segments.clone();
                    next.extend(segments[n + 1..].iter().cloned());
                    segments = next;
                }
                None => return Some(m),
            }
        }
        None
    };
    let mut edges = BTreeMap::new();
    for m in modules {
        let kids = children_of(m);
        let mut to = BTreeSet::new();
        for n in named(m, &kids) {
            // A module re-exporting its own children is their facade, not their user.
            if n.reexport && n.segments.starts_with(&m.path) && m.krate == "lib" {
                continue;
            }
            if let Some(target) = resolve(m.krate, &n.segments) {
                if target.file != m.file {
                    to.insert(target.file.clone());
                }
            }
        }
        edges.insert(m.file.clone(), to);
    }
    edges
}

/// The groups of files that import each other, directly or round a longer circle
/// (Tarjan's strongly connected components of more than one file).
pub fn circles(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct Walk<'a> {
        edges: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on_stack: BTreeSet<&'a str>,
        out: Vec<Vec<String>>,
    }
    impl<'a> Walk<'a> {
        fn visit(&mut self, v: &'a str) {
            let i = self.index.len();
            self.index.insert(v, i);
            self.low.insert(v, i);
            self.stack.push(v);
            self.on_stack.insert(v);
            for w in self.edges.get(v).into_iter().flatten() {
                let w = w.as_str();
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let lw = self.low[w];
                    let lv = self.low.get_mut(v).expect("visited");
                    *lv = (*lv).min(lw);
                } else if self.on_stack.contains(w) {
                    let iw = self.index[w];
                    let lv = self.low.get_mut(v).expect("visited");
                    *lv = (*lv).min(iw);
                }
            }
            if self.low[v] == self.index[v] {
                let mut group = Vec::new();
                while let Some(w) = self.stack.pop() {
                    self.on_stack.remove(w);
                    group.push(w.to_owned());
                    if w == v {
                        break;
                    }
                }
                if group.len() > 1 {
                    group.sort();
                    self.out.push(group);
                }
            }
        }
    }
    let mut walk = Walk {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in edges.keys() {
        if !walk.index.contains_key(v.as_str()) {
            walk.visit(v);
        }
    }
    walk.out
}
