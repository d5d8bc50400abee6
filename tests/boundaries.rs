//! The layers hold: every `crate::…` path in `src/` names only a module its own module may use
//! (ARCHITECTURE.md, "Invariants"). Data flows one way: the shading core and the geometry
//! import nothing of ours but `math`; nothing below the app and the CLI imports them.

use std::path::Path;

/// Each top-level module and the modules of ours it may import.
const ALLOWED: [(&str, &[&str]); 10] = [
    ("math", &[]),
    ("io", &[]),
    ("shading", &["math"]),
    ("geometry", &["math"]),
    ("scene", &["math", "shading", "geometry", "io"]),
    ("render", &["math", "shading", "geometry", "scene"]),
    ("report", &["math", "shading", "geometry", "scene", "render"]),
    ("analysis", &["math", "shading", "geometry", "scene", "render", "io"]),
    (
        "cli",
        &[
            "math", "shading", "geometry", "scene", "render", "report", "analysis", "io",
        ],
    ),
    (
        "app",
        &[
            "math", "shading", "geometry", "scene", "render", "report", "analysis", "io",
        ],
    ),
];

/// Every `.rs` file under `dir`.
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

/// The modules of ours a line names: `crate::x::…` and each entry of `use crate::{x, y::…}`.
fn named(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (at, _) in line.match_indices("crate::") {
        let rest = &line[at + "crate::".len()..];
        if let Some(list) = rest.strip_prefix('{') {
            let list = list.split('}').next().unwrap_or_default();
            out.extend(list.split(',').filter_map(|item| {
                let name = item.trim().split("::").next()?.trim();
                (!name.is_empty()).then(|| name.to_owned())
            }));
        } else {
            let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            out.push(name);
        }
    }
    out
}

#[test]
fn every_module_imports_only_the_layers_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mut violations = Vec::new();
    let mut checked = 0;
    for file in &files {
        let relative = file.strip_prefix(&src).expect("under src/");
        let top = relative
            .components()
            .next()
            .and_then(|c| c.as_os_str().to_str())
            .map(|c| c.trim_end_matches(".rs"))
            .unwrap_or_default();
        let Some((_, allowed)) = ALLOWED.iter().find(|(name, _)| *name == top) else {
            assert!(
                ["lib", "main"].contains(&top),
                "{}: a module the boundary rules do not know; add it to ALLOWED",
                relative.display()
            );
            continue;
        };
        let text = std::fs::read_to_string(file).expect("readable source");
        for (n, line) in text.lines().enumerate() {
            for name in named(line) {
                checked += 1;
                if name != top && !allowed.contains(&name.as_str()) {
                    violations.push(format!("{}:{}: {top} uses crate::{name}", relative.display(), n + 1));
                }
            }
        }
    }
    assert!(
        checked > 100,
        "the scan found only {checked} paths: is it reading src/?"
    );
    assert!(
        violations.is_empty(),
        "imports that run against the layers:\n{}",
        violations.join("\n")
    );
}

#[test]
fn the_scan_sees_grouped_and_nested_paths() {
    assert_eq!(named("use crate::{scene::Scene, shading};"), ["scene", "shading"]);
    assert_eq!(
        named("let x = crate::render::to_rgba8(c) + crate::math::f(y);"),
        ["render", "math"]
    );
    assert!(named("use super::x;").is_empty());
}
