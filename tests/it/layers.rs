//! The folders of src/ import only those before them, and the model's parts only the parts
//! before them (docs/architecture.md): the clock, the RNG and the parameters; `body`, `task`
//! and `cmaes`; the two encodings, neither importing the other; `control`; `genotype`; then
//! `difference` and `viability`. In no folder do two files import each other. Read from the
//! source, so a move that breaks the order fails here.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// Each part of the model and its place in the order (equal places may not import each other).
const ORDER: [(&str, u8); 13] = [
    ("rng", 0),
    ("timing", 0),
    ("params", 0),
    ("fingerprint", 0),
    ("body", 1),
    ("task", 1),
    ("cmaes", 1),
    ("grn", 2),
    ("direct", 2),
    ("control", 3),
    ("genotype", 4),
    ("difference", 5),
    ("viability", 5),
];

fn place(part: &str) -> Option<u8> {
    ORDER.iter().find(|(name, _)| *name == part).map(|&(_, p)| p)
}

/// The names after each `prefix` in `code` (`crate::model::body::X` gives `body`).
fn names_after<'a>(code: &'a str, prefix: &str) -> Vec<&'a str> {
    code.match_indices(prefix)
        .map(|(i, _)| {
            let rest = &code[i + prefix.len()..];
            let end = rest
                .find(|c: char| !(c.is_ascii_lowercase() || c == '_'))
                .unwrap_or(rest.len());
            &rest[..end]
        })
        .collect()
}

#[test]
fn the_model_imports_only_the_parts_before_each_part() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/model");
    let files = crate::files_under(&root, "rs");
    let (mut wrong, mut siblings) = (Vec::new(), BTreeSet::new());
    for path in &files {
        let rel = path.strip_prefix(&root).unwrap();
        let text = fs::read_to_string(path).unwrap();
        let code = text.split("#[cfg(test)]").next().unwrap();
        let part = rel
            .iter()
            .next()
            .unwrap()
            .to_str()
            .unwrap()
            .trim_end_matches(".rs");
        if part == "mod" {
            continue;
        }
        let mine = place(part).unwrap_or_else(|| panic!("{} is in no part of the order", rel.display()));
        let in_folder = rel.components().count() > 1;
        let mut uses = names_after(code, "crate::model::");
        if !in_folder {
            uses.extend(names_after(code, "super::"));
        }
        for other in uses.into_iter().filter(|&o| !o.is_empty() && o != part) {
            match place(other) {
                Some(theirs) if theirs < mine => {}
                _ => wrong.push(format!("{} imports {other}", rel.display())),
            }
        }
        if in_folder && !rel.ends_with("mod.rs") {
            for sibling in names_after(code, "super::") {
                siblings.insert((rel.with_file_name(format!("{sibling}.rs")), rel.to_path_buf()));
            }
        }
    }
    for (a, b) in &siblings {
        if siblings.contains(&(b.clone(), a.clone())) && a < b {
            wrong.push(format!("{} and {} import each other", a.display(), b.display()));
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
}

/// The folders of src/, each importing only those before it (docs/architecture.md).
const LAYERS: [&str; 8] = [
    "model", "breeding", "sim", "files", "export", "runs", "view", "cli",
];

/// A module of the crate: its path (`["view", "history", "lock"]`) and its code without its
/// tests.
struct Module {
    path: Vec<String>,
    file: PathBuf,
    code: String,
}

/// Every module under `src`, as `crate::` names it.
fn modules(src: &Path) -> Vec<Module> {
    let files = crate::files_under(src, "rs");
    files
        .into_iter()
        .filter_map(|file| {
            let rel = file.strip_prefix(src).unwrap().with_extension("");
            let mut path: Vec<String> = rel.iter().map(|p| p.to_str().unwrap().to_string()).collect();
            if path.last().is_some_and(|l| l == "mod") {
                path.pop();
            }
            if path.is_empty() || path == ["lib"] || path == ["main"] {
                return None;
            }
            let text = fs::read_to_string(&file).unwrap();
            let code = text.split("#[cfg(test)]").next().unwrap().to_string();
            Some(Module { path, file, code })
        })
        .collect()
}

/// `use` trees expanded to paths: `use super::{a::B, c};` gives `super::a::B` and `super::c`.
fn expand(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        return vec![tree.split(" as ").next().unwrap().trim().to_string()];
    };
    let (prefix, inner) = (&tree[..open], &tree[open + 1..tree.rfind('}').unwrap()]);
    let (mut parts, mut depth, mut start) = (Vec::new(), 0, 0);
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&inner[start..]);
    parts
        .into_iter()
        .filter(|p| !p.trim().is_empty())
        .flat_map(|p| expand(p).into_iter().map(|e| format!("{prefix}{e}")))
        .collect()
}

/// The paths a module names: its `use` trees expanded, and the `crate::`, `super::` and
/// `self::` paths written in its code.
fn named_paths(code: &str) -> Vec<String> {
    let mut paths = Vec::new();
    let mut rest = String::new();
    let mut text = code;
    while let Some(at) = text.find("use ") {
        let before = &text[..at];
        let starts_statement = before.trim_end_matches(' ').ends_with(['\n', ';', '{', ')', '}'])
            || before.is_empty()
            || before.ends_with("pub ")
            || before.ends_with("pub(crate) ")
            || before.ends_with("pub(super) ");
        let end = text[at..].find(';').map_or(text.len(), |e| at + e);
        if starts_statement {
            rest.push_str(before);
            paths.extend(expand(&text[at + 4..end]));
            text = &text[end..];
        } else {
            rest.push_str(&text[..at + 4]);
            text = &text[at + 4..];
        }
    }
    rest.push_str(text);
    for prefix in ["crate::", "super::", "self::"] {
        for (i, _) in rest.match_indices(prefix) {
            if rest[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_' || c == ':') {
                continue;
            }
            let end = rest[i..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .map_or(rest.len(), |e| i + e);
            paths.push(rest[i..end].to_string());
        }
    }
    paths
}

/// The module a path names from `from`: the longest run of its segments that is a module.
fn resolve<'a>(path: &str, from: &[String], known: &'a [Module]) -> Option<&'a Module> {
    let mut segments: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
    let mut base: Vec<String> = match segments.first() {
        Some(&"crate") => Vec::new(),
        Some(&"self") => from.to_vec(),
        Some(&"super") => from.to_vec(),
        _ => return None,
    };
    if segments[0] == "crate" || segments[0] == "self" {
        segments.remove(0);
    }
    while segments.first() == Some(&"super") {
        base.pop();
        segments.remove(0);
    }
    let full: Vec<String> = base
        .into_iter()
        .chain(segments.iter().map(|s| s.to_string()))
        .collect();
    (1..=full.len())
        .rev()
        .find_map(|n| known.iter().find(|m| m.path[..] == full[..n]))
}

/// What is wrong with the imports of the crate under `src`: a folder importing one after it,
/// or two modules of one folder (files, or subfolders by their mod.rs) importing each other.
pub fn wrong_imports(src: &Path) -> Vec<String> {
    check_imports(src).0
}

/// [`wrong_imports`], and how many imports between two modules of the crate it read.
fn check_imports(src: &Path) -> (Vec<String>, usize) {
    let known = modules(src);
    let mut read = 0;
    let layer = |m: &Module| LAYERS.iter().position(|l| *l == m.path[0]);
    let mut wrong = Vec::new();
    let mut edges = BTreeSet::new();
    for m in &known {
        let Some(mine) = layer(m) else {
            wrong.push(format!("{} is in no layer", m.file.display()));
            continue;
        };
        for path in named_paths(&m.code) {
            let Some(target) = resolve(&path, &m.path, &known) else {
                continue;
            };
            read += 1;
            match layer(target) {
                Some(theirs) if theirs <= mine => {}
                _ => wrong.push(format!("{} imports {path}, a later layer", m.file.display())),
            }
            // Two modules of one folder, each a file or a subfolder's mod.rs; a file importing
            // its own folder's facade is not among them (its path is shorter).
            let siblings = target.path.len() == m.path.len()
                && target.path[..m.path.len() - 1] == m.path[..m.path.len() - 1];
            if siblings && target.path != m.path {
                edges.insert((m.file.clone(), target.file.clone()));
            }
        }
    }
    for (a, b) in &edges {
        if a < b && edges.contains(&(b.clone(), a.clone())) {
            wrong.push(format!("{} and {} import each other", a.display(), b.display()));
        }
    }
    (wrong, read)
}

#[test]
fn every_folder_imports_only_the_folders_before_it_and_no_two_files_import_each_other() {
    let (wrong, read) = check_imports(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    assert!(read > 500, "only {read} imports read: is the reading right?");
    assert!(wrong.is_empty(), "{wrong:#?}");
}

/// The check itself fails on both faults: a model file that imports the view, two files of
/// the view that import each other, and a file and a subfolder of it that do.
#[test]
fn the_import_check_finds_a_later_layer_and_two_files_importing_each_other() {
    let dir = crate::Scratch::new("layers");
    let src = dir.path();
    let files = [
        ("model/mod.rs", "mod body;\n"),
        ("model/body.rs", "use crate::view::Thing;\n"),
        ("view/mod.rs", "mod a;\nmod b;\npub struct Thing;\n"),
        ("view/a.rs", "use super::b::B;\npub struct A;\n"),
        ("view/b.rs", "use super::{a::A, Thing};\npub struct B;\n"),
        (
            "view/c/mod.rs",
            "pub struct C;\nfn f() -> crate::view::d::D {\n    todo!()\n}\n",
        ),
        ("view/d.rs", "use super::c::C;\npub struct D;\n"),
    ];
    for (name, text) in files {
        let path = src.join(name);
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(path, text).unwrap();
    }
    let wrong = wrong_imports(src);
    assert_eq!(wrong.len(), 3, "{wrong:#?}");
    assert!(wrong[0].ends_with("model/body.rs imports crate::view::Thing, a later layer"));
    assert!(wrong[1].contains("view/a.rs and ") && wrong[1].ends_with("view/b.rs import each other"));
    assert!(wrong[2].contains("view/c/mod.rs and ") && wrong[2].ends_with("view/d.rs import each other"));
}
