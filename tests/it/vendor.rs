//! `vendor/rapier3d` is the published rapier3d that Cargo.lock pins, plus
//! `vendor/rapier3d.patch` and nothing else: the patch taken back out of a copy, every file
//! must have the SHA-256 that `vendor/rapier3d.published.sha256` records for the published
//! crate (its files' sums, the crate itself being d9961dfc... in crates.io's index), and no
//! file may be missing or extra. Needs `git` (for `git apply`) and `sha256sum`.

use crate::Scratch;
use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The files under `root`, as paths relative to it.
fn relative_files(root: &Path) -> BTreeSet<String> {
    crate::files_under(root, "")
        .iter()
        .map(|p| p.strip_prefix(root).unwrap().to_str().unwrap().to_string())
        .collect()
}

fn copy_tree(from: &Path, to: &Path) {
    for rel in relative_files(from) {
        let target = to.join(&rel);
        fs::create_dir_all(target.parent().unwrap()).unwrap();
        fs::copy(from.join(&rel), target).unwrap();
    }
}

/// What differs (checked in a scratch folder named after `label`) between `tree` with the patch taken out and the published crate; empty when
/// they are the same.
pub fn differences_from_published(label: &str, tree: &Path, patch: &Path, sums: &Path) -> Vec<String> {
    let dir = Scratch::new(&format!("vendor-check-{label}"));
    let copy: PathBuf = dir.path().join("rapier3d");
    copy_tree(tree, &copy);
    let reverse = Command::new("git")
        .args(["apply", "--reverse"])
        .arg(patch)
        .current_dir(&copy)
        .output()
        .expect("git, to take the patch back out");
    if !reverse.status.success() {
        return vec![format!(
            "the patch does not come back out: {}",
            String::from_utf8_lossy(&reverse.stderr).trim()
        )];
    }
    let recorded = fs::read_to_string(sums).unwrap();
    let listed: BTreeSet<String> = recorded
        .lines()
        .filter_map(|l| l.split_once("  ").map(|(_, p)| p.to_string()))
        .collect();
    let present = relative_files(&copy);
    let mut wrong: Vec<String> = listed
        .symmetric_difference(&present)
        .map(|f| format!("{f}: in one of the published crate and the vendored copy only"))
        .collect();
    let check = Command::new("sha256sum")
        .args(["--check", "--quiet", "--strict"])
        .arg(sums)
        .current_dir(&copy)
        .output()
        .expect("sha256sum");
    if !check.status.success() {
        wrong.push(String::from_utf8_lossy(&check.stdout).trim().to_string());
    }
    wrong
}

fn vendored() -> (PathBuf, PathBuf, PathBuf) {
    let vendor = Path::new(env!("CARGO_MANIFEST_DIR")).join("vendor");
    (
        vendor.join("rapier3d"),
        vendor.join("rapier3d.patch"),
        vendor.join("rapier3d.published.sha256"),
    )
}

#[test]
fn the_vendored_rapier_is_the_published_crate_plus_its_patch() {
    let (tree, patch, sums) = vendored();
    let lock = fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.lock")).unwrap();
    assert!(
        lock.contains("name = \"rapier3d\"\nversion = \"0.35.0-glamx0.2\""),
        "Cargo.lock no longer pins the rapier3d whose sums are recorded"
    );
    let wrong = differences_from_published("as-committed", &tree, &patch, &sums);
    assert!(wrong.is_empty(), "{wrong:#?}");
}

/// One line changed by hand, away from the patch's lines and in one of them, is found.
#[test]
fn a_line_changed_by_hand_in_the_vendored_rapier_is_found() {
    let (tree, patch, sums) = vendored();
    for (k, (file, line)) in [("src/lib.rs", 0), ("src/dynamics/joint/generic_joint.rs", 305)]
        .into_iter()
        .enumerate()
    {
        let dir = Scratch::new(&format!("vendor-edited-{k}"));
        let edited = dir.path().join("rapier3d");
        copy_tree(&tree, &edited);
        let path = edited.join(file);
        let mut lines: Vec<String> = fs::read_to_string(&path)
            .unwrap()
            .lines()
            .map(String::from)
            .collect();
        lines[line].push_str(" // changed by hand");
        fs::write(&path, lines.join("\n") + "\n").unwrap();
        let wrong = differences_from_published(&format!("edited-{k}"), &edited, &patch, &sums);
        assert!(!wrong.is_empty(), "{file}:{} changed and not found", line + 1);
    }
}
