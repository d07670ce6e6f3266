//! The manual reads as a manual: every section of the model that the code or the docs cite is
//! in docs/model.md, the docs outside docs/studies/ name no issue, and neither the window's code
//! nor any command's help says "SPEC".

use std::fs;
use std::path::Path;
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The numbers after each `marker` in `text`: "SPEC 9.2's" gives "9.2".
fn cited<'a>(text: &'a str, marker: &str) -> Vec<&'a str> {
    text.match_indices(marker)
        .filter_map(|(i, _)| {
            let rest = &text[i + marker.len()..];
            let end = rest
                .find(|c: char| !(c.is_ascii_digit() || c == '.'))
                .unwrap_or(rest.len());
            let number = rest[..end].trim_end_matches('.');
            (!number.is_empty()).then_some(number)
        })
        .collect()
}

/// The section numbers of docs/model.md: "## 9. Controllers" gives "9", "### 9.2 GRN" "9.2".
fn sections() -> Vec<String> {
    let text = fs::read_to_string(root().join("docs/model.md")).unwrap();
    text.lines()
        .filter(|l| l.starts_with("## ") || l.starts_with("### "))
        .filter_map(|l| l.trim_start_matches('#').split_whitespace().next())
        .map(|n| n.trim_end_matches('.').to_string())
        .filter(|n| n.starts_with(|c: char| c.is_ascii_digit()))
        .collect()
}

#[test]
fn every_section_of_the_model_that_is_cited_is_in_docs_model_md() {
    let have = sections();
    assert!(have.len() >= 14, "docs/model.md has sections {have:?}");
    let mut sources = crate::files_under(&root().join("src"), "rs");
    sources.extend(crate::files_under(&root().join("docs"), "md"));
    sources.push(root().join("README.md"));
    let mut missing = Vec::new();
    let mut count = 0;
    for path in sources {
        let text = fs::read_to_string(&path).unwrap();
        for number in cited(&text, "SPEC ").into_iter().chain(cited(&text, "model §")) {
            count += 1;
            if !have.iter().any(|h| h == number) {
                missing.push(format!("{}: section {number}", path.display()));
            }
        }
    }
    assert!(count > 100, "only {count} citations found: is the search right?");
    assert!(missing.is_empty(), "cited but not in docs/model.md: {missing:#?}");
}

#[test]
fn the_manual_names_no_issue() {
    let mut pages = vec![root().join("README.md")];
    for entry in fs::read_dir(root().join("docs")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            pages.push(path);
        }
    }
    let mut found = Vec::new();
    for path in pages {
        let text = fs::read_to_string(&path).unwrap().to_lowercase();
        for (n, line) in text.lines().enumerate() {
            let numbered = line
                .match_indices("issue ")
                .any(|(i, _)| line[i + 6..].starts_with(|c: char| c.is_ascii_digit()));
            if numbered || line.contains("issue's") || line.contains("(issue") {
                found.push(format!("{}:{}: {line}", path.display(), n + 1));
            }
        }
    }
    assert!(found.is_empty(), "{found:#?}");
}

#[test]
fn neither_the_window_nor_any_command_s_help_says_spec() {
    let view = crate::files_under(&root().join("src/view"), "rs");
    let in_view: Vec<_> = view
        .iter()
        .filter(|p| fs::read_to_string(p).unwrap().contains("SPEC"))
        .collect();
    assert!(in_view.is_empty(), "{in_view:?}");
    let help = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_watchmaker"))
            .args(args)
            .output()
            .unwrap();
        String::from_utf8_lossy(&out.stdout).to_string()
    };
    let top = help(&["--help"]);
    let commands: Vec<String> = top
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect();
    assert!(commands.len() > 10, "commands: {commands:?}");
    assert!(!top.contains("SPEC"), "{top}");
    for command in commands {
        let text = help(&[command.as_str(), "--help"]);
        assert!(!text.contains("SPEC"), "watchmaker {command} --help: {text}");
    }
}

#[test]
fn every_link_of_the_manual_leads_to_a_file_that_exists() {
    let mut pages = vec![root().join("README.md")];
    pages.extend(crate::files_under(&root().join("docs"), "md"));
    let mut broken = Vec::new();
    for page in pages {
        let text = fs::read_to_string(&page).unwrap();
        for (i, _) in text.match_indices("](") {
            let rest = &text[i + 2..];
            let Some(end) = rest.find(')') else { continue };
            let target = rest[..end].split('#').next().unwrap();
            if target.is_empty() || target.contains("://") || target.contains(' ') {
                continue;
            }
            if !page.parent().unwrap().join(target).exists() {
                broken.push(format!("{}: {target}", page.display()));
            }
        }
    }
    assert!(broken.is_empty(), "{broken:#?}");
}
