//! `rotorsid info`: what this build contains, the crates and their versions.
//!
//! The list is read from the package's own manifest (its `[dependencies]`,
//! so no test-only crate) and the versions from the workspace's
//! `Cargo.lock`, both embedded at compile time: what is printed is what the
//! binary was built from.

use anyhow::{Context, Result};

/// The manifest of `rotorsid-cli`.
const MANIFEST: &str = include_str!("../Cargo.toml");
/// The workspace lock file.
const LOCK: &str = include_str!("../../../Cargo.lock");

/// Each `[dependencies]` name of the manifest with its locked version,
/// workspace crates (`rotorsid-*`) first, each group by name.
pub fn crates() -> Result<Vec<(String, String)>> {
    let manifest: toml::Table = MANIFEST.parse().context("the embedded Cargo.toml")?;
    let lock: toml::Table = LOCK.parse().context("the embedded Cargo.lock")?;
    let packages = lock
        .get("package")
        .and_then(toml::Value::as_array)
        .context("Cargo.lock: no [[package]]")?;
    let version_of = |name: &str| {
        packages
            .iter()
            .filter(|p| p.get("name").and_then(toml::Value::as_str) == Some(name))
            .filter_map(|p| p.get("version").and_then(toml::Value::as_str))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let deps = manifest
        .get("dependencies")
        .and_then(toml::Value::as_table)
        .context("Cargo.toml: no [dependencies]")?;
    let mut list: Vec<(String, String)> = deps
        .keys()
        .map(|name| (name.clone(), version_of(name)))
        .collect();
    list.sort_by_key(|(name, _)| (!name.starts_with("rotorsid-"), name.clone()));
    Ok(list)
}

/// Print the version of `rotorsid` and of every crate it is built from.
pub fn run() -> Result<()> {
    outln!("rotorsid {}", env!("CARGO_PKG_VERSION"));
    for (name, version) in crates()? {
        outln!("  {name} {version}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    /// Every library crate of the workspace the command uses, and its
    /// third-party crates, each with a version; no dev-only crate.
    #[test]
    fn info_lists_the_workspace_and_third_party_crates_with_versions() {
        let list = super::crates().unwrap();
        let names: Vec<&str> = list.iter().map(|(n, _)| n.as_str()).collect();
        for want in [
            "rotorsid-ident",
            "rotorsid-aeroelastic",
            "clap",
            "serde_json",
        ] {
            assert!(names.contains(&want), "{names:?}");
        }
        assert!(!names.contains(&"tempfile"), "{names:?}");
        assert_eq!(
            list.iter().find(|(n, _)| n == "rotorsid-ident").unwrap().1,
            env!("CARGO_PKG_VERSION")
        );
        for (n, v) in &list {
            assert!(
                v.split('.').count() >= 3 && v.chars().next().unwrap().is_ascii_digit(),
                "{n} {v}"
            );
        }
        // workspace crates first
        let first_other = names
            .iter()
            .position(|n| !n.starts_with("rotorsid-"))
            .unwrap();
        assert!(
            names[first_other..]
                .iter()
                .all(|n| !n.starts_with("rotorsid-"))
        );
    }
}
