//! The library's shape: no two modules use each other, directly or around a circle.
//!
//! A circle between sibling modules (a ↔ b, or a → b → c → a) means neither can be read,
//! tested or moved alone. A module using its own parent or child is the normal shape of a
//! module tree (a `mod.rs` re-exporting its children, children using the parent's types), so
//! edges along one branch of the tree are not counted. Test modules (`#[cfg(test)]` onwards)
//! are not counted either: a test may reach anywhere.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::Path;

/// Module path (`retime::bounds`) of every library source file.
fn modules(src: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let rel = path
                .strip_prefix(src)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            if rel == "bin" {
                continue;
            }
            if path.is_dir() {
                stack.push(path);
            } else if let Some(stem) = rel.strip_suffix(".rs") {
                let name = match stem {
                    "lib" => String::new(),
                    s => s.trim_end_matches("/mod").replace('/', "::"),
                };
                let text = fs::read_to_string(&path).unwrap();
                let code = text.split("#[cfg(test)]").next().unwrap().to_string();
                out.insert(name, code);
            }
        }
    }
    out
}

/// Expands `use` trees and inline paths into full paths starting at `crate::` or `super::`.
fn paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let code: String = code
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n");
    let bytes = code.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if !code.is_char_boundary(i) {
            i += 1;
            continue;
        }
        let rest = &code[i..];
        let starts = ["crate::", "super::"].iter().any(|p| rest.starts_with(p));
        let boundary = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        if starts && boundary {
            let end = path_end(rest);
            expand("", &rest[..end], &mut out);
            i += end.max(1);
        } else {
            i += 1;
        }
    }
    out
}

/// Length of the path (with any brace groups) at the start of `s`.
fn path_end(s: &str) -> usize {
    let mut depth = 0usize;
    for (k, c) in s.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth > 0 => {
                depth -= 1;
                if depth == 0 {
                    return k + 1;
                }
            }
            c if depth == 0 && !(c.is_alphanumeric() || c == '_' || c == ':') => return k,
            _ => {}
        }
    }
    s.len()
}

fn expand(prefix: &str, tree: &str, out: &mut Vec<String>) {
    let tree = tree.trim();
    match tree.find('{') {
        None => out.push(format!("{prefix}{tree}")),
        Some(open) => {
            let head = format!("{prefix}{}", &tree[..open]);
            let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
            let mut depth = 0;
            let mut start = 0;
            for (k, c) in inner.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        expand(&head, &inner[start..k], out);
                        start = k + 1;
                    }
                    _ => {}
                }
            }
            expand(&head, &inner[start..], out);
        }
    }
}

/// The module a path names: the longest known module prefix, `super` resolved from `from`.
fn target(from: &str, path: &str, known: &BTreeSet<String>) -> Option<String> {
    let mut parts: Vec<&str> = if from.is_empty() {
        vec![]
    } else {
        from.split("::").collect()
    };
    let mut segs = path
        .split("::")
        .filter(|s| !s.trim().is_empty())
        .map(str::trim);
    let mut here: Vec<String> = Vec::new();
    match segs.next()? {
        "crate" => {}
        "super" => {
            parts.pop();
            while let Some(s) = segs.clone().next() {
                if s != "super" {
                    break;
                }
                segs.next();
                parts.pop();
            }
            here = parts.iter().map(|s| s.to_string()).collect();
        }
        _ => return None,
    }
    let mut best = None;
    for s in segs {
        here.push(s.to_string());
        let name = here.join("::");
        if known.contains(&name) {
            best = Some(name);
        } else {
            break;
        }
    }
    best
}

/// One module is the other or its ancestor.
fn on_one_branch(a: &str, b: &str) -> bool {
    let inside = |x: &str, y: &str| y.is_empty() || x == y || x.starts_with(&format!("{y}::"));
    inside(a, b) || inside(b, a)
}

#[test]
fn no_module_uses_a_module_that_uses_it_back() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let modules = modules(&src);
    let known: BTreeSet<String> = modules.keys().cloned().collect();
    let mut edges: BTreeMap<&str, BTreeSet<String>> = BTreeMap::new();
    for (name, code) in &modules {
        for p in paths(code) {
            if let Some(t) = target(name, &p, &known)
                && !on_one_branch(name, &t)
            {
                edges.entry(name).or_default().insert(t);
            }
        }
    }
    // A circle exists exactly when some module reaches itself.
    let mut circles = Vec::new();
    for start in known.iter() {
        let mut seen = BTreeSet::new();
        let mut todo: Vec<(String, Vec<String>)> = vec![(start.clone(), vec![start.clone()])];
        while let Some((m, trail)) = todo.pop() {
            for next in edges.get(m.as_str()).into_iter().flatten() {
                if next == start {
                    circles.push(trail.join(" → ") + " → " + start);
                } else if seen.insert(next.clone()) {
                    let mut t = trail.clone();
                    t.push(next.clone());
                    todo.push((next.clone(), t));
                }
            }
        }
    }
    assert!(
        edges.values().map(BTreeSet::len).sum::<usize>() > 20,
        "the scan found too few uses: {edges:?}"
    );
    assert!(
        circles.is_empty(),
        "import circles:\n{}",
        circles.join("\n")
    );
}

/// The scanner itself: a use tree, a nested group, `super` and an inline path.
#[test]
fn the_scanner_reads_use_trees_and_inline_paths() {
    let code = "use super::lines::{Lines, x::Y};\nuse crate::{drive::{a, b}, model::Motor};\n\
                fn f() { crate::path::derivative::MAX_ORDER; }";
    let got = paths(code);
    assert_eq!(
        got,
        [
            "super::lines::Lines",
            "super::lines::x::Y",
            "crate::drive::a",
            "crate::drive::b",
            "crate::model::Motor",
            "crate::path::derivative::MAX_ORDER",
        ]
    );
    let known: BTreeSet<String> = ["tools", "retime", "retime::lines", "drive"]
        .map(String::from)
        .into();
    assert_eq!(
        target("retime::bounds", "super::lines::Lines", &known).as_deref(),
        Some("retime::lines")
    );
    assert_eq!(
        target("x", "crate::drive::a", &known).as_deref(),
        Some("drive")
    );
}
