//! The layering of `docs/ARCHITECTURE.md`, checked against `cargo metadata`: which
//! workspace crate may depend on which, and which outside crates the core may use.

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

fn metadata() -> Value {
    let out = Command::new(env!("CARGO"))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(xtask::workspace_root())
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("metadata is JSON")
}

/// Normal (non-dev) dependencies of every workspace package, by name.
fn dependencies() -> BTreeMap<String, BTreeSet<String>> {
    let meta = metadata();
    meta["packages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let deps = p["dependencies"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|d| d["kind"].is_null())
                .map(|d| d["name"].as_str().unwrap().to_owned())
                .collect();
            (p["name"].as_str().unwrap().to_owned(), deps)
        })
        .collect()
}

#[test]
fn workspace_crates_respect_the_layers() {
    let deps = dependencies();
    let workspace: BTreeSet<&str> = deps.keys().map(String::as_str).collect();
    for c in [
        "pmcore",
        "pm-md",
        "pm-dpd",
        "pm-sph",
        "pm-walls",
        "pm-io",
        "pm-analysis",
        "pm-render",
        "pm-cli",
        "xtask",
    ] {
        assert!(
            workspace.contains(c),
            "crate {c} is missing from the workspace"
        );
    }
    let allowed: BTreeMap<&str, &[&str]> = BTreeMap::from([
        ("pmcore", &[][..]),
        ("pm-md", &["pmcore"][..]),
        ("pm-dpd", &["pmcore"][..]),
        ("pm-sph", &["pmcore"][..]),
        ("pm-walls", &["pmcore"][..]),
        ("pm-io", &["pmcore"][..]),
        // The analyses: on the core only, so a library user of one engine can have them.
        ("pm-analysis", &["pmcore"][..]),
        ("pm-render", &["pm-io", "pmcore"][..]),
        (
            "pm-cli",
            &[
                "pmcore",
                "pm-md",
                "pm-dpd",
                "pm-sph",
                "pm-walls",
                "pm-io",
                "pm-analysis",
                "pm-render",
            ][..],
        ),
        ("xtask", &["pm-cli", "pm-analysis", "pm-render"][..]),
        // Test support: a dev-dependency of the others, never a normal one.
        ("pm-testkit", &["pmcore"][..]),
    ]);
    for (krate, ds) in &deps {
        let Some(ok) = allowed.get(krate.as_str()) else {
            panic!("crate {krate} has no place in the layers of docs/ARCHITECTURE.md");
        };
        for d in ds.iter().filter(|d| workspace.contains(d.as_str())) {
            assert!(
                ok.contains(&d.as_str()),
                "{krate} must not depend on {d} (allowed: {ok:?})"
            );
        }
    }
}

#[test]
fn the_core_does_no_io_and_knows_no_formats() {
    let deps = dependencies();
    let core = &deps["pmcore"];
    let permitted = [
        "glam",
        "rayon",
        "rand",
        "rand_xoshiro",
        "rand_distr",
        "thiserror",
        // Portable SIMD lanes of the pair loop (arithmetic only).
        "wide",
    ];
    for d in core {
        assert!(
            permitted.contains(&d.as_str()),
            "pmcore depends on {d}; it may use only {permitted:?}"
        );
    }
    for engine in ["pm-md", "pm-dpd", "pm-sph", "pm-walls"] {
        for format in ["ron", "serde", "clap", "mcap", "serde_json"] {
            assert!(
                !deps[engine].contains(format),
                "{engine} must not know the {format} format"
            );
        }
    }
}

#[test]
fn the_pictures_know_no_command_line() {
    let deps = dependencies();
    for cli in ["clap", "miette", "ron", "indicatif"] {
        assert!(
            !deps["pm-render"].contains(cli),
            "pm-render is a library for any program: it must not use {cli}"
        );
    }
}
