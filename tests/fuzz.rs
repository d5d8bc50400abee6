//! The front door, fuzzed: scene text (raw bytes, mutations of the shipped scenes at the
//! values' limits), `--vary` strings and the CLI's vector and size arguments never panic, and
//! every scene error is located (a line and column, or a field path). Scenes that parse are
//! drawn at 8x8 on the CPU when they fit the frame budget.
//!
//! `cargo test --test fuzz` runs 3,000 cases per property; for a campaign, say how many:
//! `SHADING_EXPLORER_FUZZ_CASES=250000 cargo test --release --test fuzz` (four properties).

use proptest::prelude::*;
use shading_explorer::analysis::compare::{Vary, with_value};
use shading_explorer::cli::{parse_size, parse_vec3};
use shading_explorer::render::check_frame_budget;
use shading_explorer::render::cpu::{SphereMode, render};
use shading_explorer::scene::{self, Scene};

/// Cases per property: SHADING_EXPLORER_FUZZ_CASES, or 3,000.
fn config() -> ProptestConfig {
    let cases = std::env::var("SHADING_EXPLORER_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3000);
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

const SHIPPED: [&str; 4] = [
    include_str!("../scenes/sphere.toml"),
    include_str!("../scenes/teapot.toml"),
    include_str!("../scenes/plane.toml"),
    include_str!("../scenes/attenuation.toml"),
];

/// Values at and past every limit, and TOML of the wrong kind.
const TOKENS: [&str; 28] = [
    "0",
    "-0.0",
    "1e39",
    "-1e39",
    "nan",
    "inf",
    "-inf",
    "1e-45",
    "9223372036854775808",
    "-1",
    "128",
    "129",
    "2",
    "100.0",
    "100.1",
    "1000000.0",
    "[]",
    "[1.0, 2.0, 3.0, 4.0]",
    "[0.0, 0.0, 0.0]",
    "\"\"",
    "\"auto\"",
    "{}",
    "true",
    "\n[[objects]]\n",
    "\n[[lights]]\n",
    "\n[camera]\n",
    "\"teapot\"",
    "\"\u{1F4CB}\"",
];

/// Parses `text`: every error must be located; a scene that parses and fits the budget is drawn.
fn check(text: &str) -> Result<(), TestCaseError> {
    match scene::parse(text, "fuzz.toml") {
        Ok(scene) => draw(&scene),
        Err(e) => {
            prop_assert!(e.location.is_some() || e.path.is_some(), "unlocated: {e}");
            prop_assert!(e.to_string().len() < 600, "a long message: {e}");
            Ok(())
        }
    }
}

fn draw(scene: &Scene) -> Result<(), TestCaseError> {
    if check_frame_budget(scene, 8, 8).is_ok_and(|triangles| triangles < 200_000) {
        let frame = render(scene, 8, 8, SphereMode::Tessellated);
        prop_assert_eq!(frame.pixels.len(), 64);
    }
    Ok(())
}

/// `text` with the value of its `at`-th `key = value` line replaced by `token`.
fn replace_value(text: &str, at: prop::sample::Index, token: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let assignments: Vec<usize> = (0..lines.len()).filter(|&i| lines[i].contains(" = ")).collect();
    if assignments.is_empty() {
        return text.to_owned();
    }
    let line = assignments[at.index(assignments.len())];
    let mut out = String::new();
    for (i, l) in lines.iter().enumerate() {
        match l.split_once(" = ") {
            Some((key, _)) if i == line => out.push_str(&format!("{key} = {token}")),
            _ => out.push_str(l),
        }
        out.push('\n');
    }
    out
}

/// A shipped scene with a few values set to tokens at and past the limits (most edits), or
/// bytes replaced, removed or followed by a token.
fn mutated() -> impl Strategy<Value = String> {
    (
        0..SHIPPED.len(),
        prop::collection::vec((any::<prop::sample::Index>(), 0..TOKENS.len(), 0..6u8, 0..8usize), 1..4),
    )
        .prop_map(|(k, edits)| {
            let mut text = SHIPPED[k].to_owned();
            for (at, token, kind, len) in edits {
                if kind >= 3 {
                    text = replace_value(&text, at, TOKENS[token]);
                    continue;
                }
                let mut i = at.index(text.len().max(1)).min(text.len());
                while !text.is_char_boundary(i) {
                    i -= 1;
                }
                let mut j = (i + len).min(text.len());
                while !text.is_char_boundary(j) {
                    j -= 1;
                }
                match kind {
                    0 => text.replace_range(i..j, TOKENS[token]),
                    1 => text.replace_range(i..j, ""),
                    _ => text.insert_str(i, TOKENS[token]),
                }
            }
            text
        })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn raw_bytes_never_panic_and_errors_are_located(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn mutated_shipped_scenes_never_panic_and_errors_are_located(text in mutated()) {
        check(&text)?;
    }

    #[test]
    fn vary_strings_never_panic(key in "[a-z_\\[\\]0-9.]{0,40}", values in "[a-z0-9,.\\[\\]\"' -]{0,40}") {
        let scene = Scene::default();
        if let Ok(vary) = format!("{key}={values}").parse::<Vary>() {
            for value in &vary.values {
                if let Ok(cell) = with_value(&scene, &vary.key, value) {
                    draw(&cell)?;
                } else {
                    prop_assert!(with_value(&scene, &vary.key, value).is_err_and(|e| !e.is_empty()));
                }
            }
        }
    }

    #[test]
    fn cli_vectors_and_sizes_never_panic(text in "[-0-9eE.,x inaf+]{0,30}") {
        if let Ok(v) = parse_vec3(&text) {
            prop_assert!(v.is_finite());
        }
        if let Ok((w, h)) = parse_size(&text) {
            prop_assert!((1..=8192).contains(&w) && (1..=8192).contains(&h));
        }
    }
}
