//! The model's folders import only the parts before them (docs/architecture.md): the clock,
//! the RNG and the parameters; `body`; the two encodings, neither importing the other;
//! `control`; `genotype`; then `difference` and `viability`; `task` and `cmaes` beside `body`, on the RNG. And no two files of a folder
//! import each other. Read from the source, so a move that breaks the order fails here.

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

fn sources(dir: &Path, found: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, found);
        } else if path.extension().is_some_and(|e| e == "rs") {
            found.push(path);
        }
    }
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
    let mut files = Vec::new();
    sources(&root, &mut files);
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
