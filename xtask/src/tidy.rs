//! Tidy checks: the layer graph of `docs/architecture.md` against every
//! crate's `Cargo.toml`, versions pinned once, and a `//!` line at the top of
//! every `.rs` file. Run as `#[test]`s so `cargo test` enforces them.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// The workspace root (the parent of `xtask/`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask has a parent")
        .to_path_buf()
}

/// Allowed internal dependencies per crate, read from the code-map table of
/// `docs/architecture.md`: rows `| `crate` | deps | dev-deps | ... |` where
/// the deps cells list crate names in backticks (or `—` for none).
#[derive(Debug, Default)]
pub struct LayerRules {
    /// crate -> allowed normal (and build) dependencies.
    pub deps: BTreeMap<String, BTreeSet<String>>,
    /// crate -> allowed dev-dependencies (in addition to `deps`).
    pub dev_deps: BTreeMap<String, BTreeSet<String>>,
}

fn backticked(cell: &str) -> BTreeSet<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect()
}

/// Parse the layer table of `docs/architecture.md`.
pub fn layer_rules(architecture_md: &str) -> LayerRules {
    let mut rules = LayerRules::default();
    for line in architecture_md.lines() {
        let cells: Vec<&str> = line
            .trim()
            .trim_matches('|')
            .split('|')
            .map(str::trim)
            .collect();
        if cells.len() < 3 {
            continue;
        }
        let name = backticked(cells[0]);
        let Some(name) = name.into_iter().next() else {
            continue;
        };
        if !(name.starts_with("rotorsid-") || name == "xtask") {
            continue;
        }
        rules.deps.insert(name.clone(), backticked(cells[1]));
        rules.dev_deps.insert(name, backticked(cells[2]));
    }
    rules
}

/// Every package manifest of the workspace: crates/*, xtask.
pub fn manifests(root: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for entry in fs::read_dir(root.join("crates"))? {
        let p = entry?.path().join("Cargo.toml");
        if p.exists() {
            out.push(p);
        }
    }
    out.push(root.join("xtask/Cargo.toml"));
    out.sort();
    Ok(out)
}

fn internal_names(table: Option<&toml::Value>) -> BTreeSet<String> {
    table
        .and_then(|t| t.as_table())
        .map(|t| {
            t.keys()
                .filter(|k| k.starts_with("rotorsid-"))
                .cloned()
                .collect()
        })
        .unwrap_or_default()
}

/// Dependencies that are not `workspace = true` (a version pinned outside the root).
fn unpinned(table: Option<&toml::Value>) -> Vec<String> {
    let Some(t) = table.and_then(|t| t.as_table()) else {
        return Vec::new();
    };
    t.iter()
        .filter(|(_, v)| v.get("workspace").and_then(|w| w.as_bool()) != Some(true))
        .map(|(k, _)| k.clone())
        .collect()
}

/// Layering and version-pinning problems, one line each.
pub fn manifest_problems(root: &Path) -> Result<Vec<String>> {
    let arch =
        fs::read_to_string(root.join("docs/architecture.md")).context("docs/architecture.md")?;
    let rules = layer_rules(&arch);
    let mut problems = Vec::new();
    for path in manifests(root)? {
        let text = fs::read_to_string(&path).with_context(|| path.display().to_string())?;
        let doc: toml::Value = toml::Value::Table(
            toml::from_str::<toml::Table>(&text).with_context(|| path.display().to_string())?,
        );
        let name = doc
            .get("package")
            .and_then(|p| p.get("name"))
            .and_then(|n| n.as_str())
            .unwrap_or("?")
            .to_owned();
        let rel = path
            .strip_prefix(root)
            .unwrap_or(&path)
            .display()
            .to_string();
        let tests_member = name == "rotorsid-tests";
        let Some(allowed) = rules.deps.get(&name) else {
            if !tests_member {
                problems.push(format!(
                    "{rel}: crate `{name}` has no row in docs/architecture.md"
                ));
            }
            continue;
        };
        let allowed_dev = &rules.dev_deps[&name];
        for section in ["dependencies", "build-dependencies"] {
            for dep in internal_names(doc.get(section)) {
                if !allowed.contains(&dep) {
                    problems.push(format!(
                        "{rel}: [{section}] `{dep}` is not allowed for `{name}` by docs/architecture.md"
                    ));
                }
            }
        }
        for dep in internal_names(doc.get("dev-dependencies")) {
            if !allowed.contains(&dep) && !allowed_dev.contains(&dep) {
                problems.push(format!(
                    "{rel}: [dev-dependencies] `{dep}` is not allowed for `{name}` by docs/architecture.md"
                ));
            }
        }
        for section in ["dependencies", "dev-dependencies", "build-dependencies"] {
            for dep in unpinned(doc.get(section)) {
                problems.push(format!(
                    "{rel}: [{section}] `{dep}` must use `workspace = true` (versions are pinned once in the root)"
                ));
            }
        }
    }
    Ok(problems)
}

/// Every `.rs` file under `dir`, skipping `target/`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    for entry in fs::read_dir(dir)? {
        let path = entry?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if path.is_dir() {
            if name != "target" && !name.starts_with('.') {
                rust_files(&path, out)?;
            }
        } else if name.ends_with(".rs") {
            out.push(path);
        }
    }
    Ok(())
}

/// Files whose first line is not a `//!` module doc.
pub fn doc_header_problems(root: &Path) -> Result<Vec<String>> {
    let mut files = Vec::new();
    for dir in ["crates", "xtask"] {
        rust_files(&root.join(dir), &mut files)?;
    }
    files.sort();
    let mut problems = Vec::new();
    for f in files {
        let text = fs::read_to_string(&f)?;
        if !text.starts_with("//!") {
            let rel = f.strip_prefix(root).unwrap_or(&f).display();
            problems.push(format!(
                "{rel}:1: file must start with a `//!` line saying what it is"
            ));
        }
    }
    Ok(problems)
}

/// The longest a source file under `crates/*/src` or `xtask/src` may be
/// [lines]: past it a file holds more than one concept (issue 12).
pub const MAX_SOURCE_LINES: usize = 1000;

/// Source files (`crates/*/src`, `xtask/src`) longer than [`MAX_SOURCE_LINES`].
pub fn source_size_problems(root: &Path) -> Result<Vec<String>> {
    let mut files = Vec::new();
    for entry in fs::read_dir(root.join("crates"))? {
        let src = entry?.path().join("src");
        if src.is_dir() {
            rust_files(&src, &mut files)?;
        }
    }
    rust_files(&root.join("xtask/src"), &mut files)?;
    files.sort();
    let mut problems = Vec::new();
    for f in files {
        let lines = fs::read_to_string(&f)?.lines().count();
        if lines > MAX_SOURCE_LINES {
            let rel = f.strip_prefix(root).unwrap_or(&f).display();
            problems.push(format!(
                "{rel}: {lines} lines, more than {MAX_SOURCE_LINES}: split it by concept"
            ));
        }
    }
    Ok(problems)
}

/// Entries of the root `[workspace.dependencies]` that no member's manifest
/// names (a declared external dependency is used or removed).
pub fn unused_workspace_dependencies(root: &Path) -> Result<Vec<String>> {
    let text = fs::read_to_string(root.join("Cargo.toml"))?;
    let doc: toml::Value = toml::from_str(&text)?;
    let declared: BTreeSet<String> = doc
        .get("workspace")
        .and_then(|w| w.get("dependencies"))
        .and_then(|d| d.as_table())
        .map(|t| {
            t.iter()
                // internal crates are members in their own right
                .filter(|(_, v)| v.get("path").is_none())
                .map(|(k, _)| k.clone())
                .collect()
        })
        .unwrap_or_default();
    let mut used = BTreeSet::new();
    for manifest in manifests(root)? {
        let m: toml::Value = toml::from_str(&fs::read_to_string(&manifest)?)?;
        for key in ["dependencies", "dev-dependencies", "build-dependencies"] {
            if let Some(t) = m.get(key).and_then(|d| d.as_table()) {
                used.extend(t.keys().cloned());
            }
        }
    }
    Ok(declared
        .difference(&used)
        .map(|d| {
            format!(
                "Cargo.toml: workspace dependency `{d}` is used by no crate: use it or remove it"
            )
        })
        .collect())
}

/// All tidy problems.
pub fn all_problems(root: &Path) -> Result<Vec<String>> {
    let mut p = manifest_problems(root)?;
    p.extend(doc_header_problems(root)?);
    p.extend(source_size_problems(root)?);
    p.extend(unused_workspace_dependencies(root)?);
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layer_table_is_parsed() {
        let md = "| crate | may depend on | tests may also use |\n|---|---|---|\n\
                  | `rotorsid-ident` | `rotorsid-capture` | `rotorsid-integrate` |\n\
                  | `rotorsid-capture` | — | — |\n";
        let r = layer_rules(md);
        assert_eq!(
            r.deps["rotorsid-ident"],
            BTreeSet::from(["rotorsid-capture".to_owned()])
        );
        assert!(r.deps["rotorsid-capture"].is_empty());
        assert_eq!(r.dev_deps["rotorsid-ident"].len(), 1);
    }

    #[test]
    fn every_crate_respects_the_layers_of_architecture_md() {
        let problems = manifest_problems(&workspace_root()).unwrap();
        assert!(
            problems.is_empty(),
            "layering problems:\n{}",
            problems.join("\n")
        );
    }

    #[test]
    fn architecture_md_names_every_crate() {
        let root = workspace_root();
        let rules = layer_rules(&fs::read_to_string(root.join("docs/architecture.md")).unwrap());
        for entry in fs::read_dir(root.join("crates")).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            assert!(
                rules.deps.contains_key(&name),
                "crates/{name} is missing from docs/architecture.md"
            );
        }
    }

    #[test]
    fn no_source_file_is_over_a_thousand_lines() {
        let problems = source_size_problems(&workspace_root()).unwrap();
        assert!(problems.is_empty(), "{}", problems.join("\n"));
    }

    #[test]
    fn every_workspace_dependency_is_used() {
        let problems = unused_workspace_dependencies(&workspace_root()).unwrap();
        assert!(problems.is_empty(), "{}", problems.join("\n"));
    }

    #[test]
    fn every_rust_file_starts_with_a_module_doc() {
        let problems = doc_header_problems(&workspace_root()).unwrap();
        assert!(problems.is_empty(), "{}", problems.join("\n"));
    }
}
