//! Small CPU renders of every shipped scene held to PNG snapshots in `tests/snapshots/`, so a
//! change to what the reference renderer draws shows up as a failing test naming the scene.
//! After a change that is meant to alter the pictures, look at them and bless the new ones with
//! `SHADING_EXPLORER_BLESS=1 cargo test --test snapshots`.

use std::path::{Path, PathBuf};

use shading_explorer::render::cpu::{SphereMode, render};

/// The size every snapshot is rendered at: small enough to keep, large enough to show a
/// highlight.
const SIZE: (u32, u32) = (64, 48);

/// A pixel counts as changed when a channel moves by more than this many 1/255 steps.
const STEP_TOLERANCE: u8 = 2;

/// At most this fraction of the pixels may change (outline pixels whose coverage flips on
/// another machine's float rounding).
const CHANGED_FRACTION: f64 = 0.01;

/// Every scene file shipped in `scenes/` and `scenes/gallery/`, sorted.
fn shipped_scenes() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut scenes: Vec<PathBuf> = [root.clone(), root.join("gallery")]
        .iter()
        .flat_map(|dir| std::fs::read_dir(dir).expect("scenes/ is shipped"))
        .map(|entry| entry.expect("a readable directory entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "toml"))
        .collect();
    scenes.sort();
    scenes
}

/// The snapshot's file name for a scene: `gallery-light-behind.png` for
/// `scenes/gallery/light-behind.toml`.
fn snapshot_path(scene: &Path) -> PathBuf {
    let stem = scene.file_stem().expect("a scene file has a name").to_string_lossy();
    let in_gallery = scene.parent().and_then(Path::file_name).is_some_and(|d| d == "gallery");
    let name = if in_gallery {
        format!("gallery-{stem}.png")
    } else {
        format!("{stem}.png")
    };
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots").join(name)
}

/// How many pixels of `a` and `b` differ by more than the tolerance in some channel.
fn changed_pixels(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > STEP_TOLERANCE))
        .count()
}

#[test]
fn cpu_renders_of_the_shipped_scenes_match_their_snapshots() {
    let bless = std::env::var_os("SHADING_EXPLORER_BLESS").is_some();
    let scenes = shipped_scenes();
    assert!(
        scenes.len() >= 14,
        "found {} shipped scenes, fewer than the 14 of today",
        scenes.len()
    );
    let mut failures = Vec::new();
    for scene_path in &scenes {
        let scene = shading_explorer::scene::load(scene_path).expect("shipped scenes load");
        let image = render(&scene, SIZE.0, SIZE.1, SphereMode::Tessellated).to_image();
        let snapshot = snapshot_path(scene_path);
        if bless {
            image.save(&snapshot).expect("the snapshot is written");
            continue;
        }
        let Ok(expected) = image::open(&snapshot) else {
            failures.push(format!("{}: no snapshot (bless it)", snapshot.display()));
            continue;
        };
        let expected = expected.to_rgba8();
        if expected.dimensions() != image.dimensions() {
            failures.push(format!(
                "{}: snapshot is {:?}",
                snapshot.display(),
                expected.dimensions()
            ));
            continue;
        }
        let changed = changed_pixels(&image, &expected);
        let allowed = (CHANGED_FRACTION * f64::from(SIZE.0 * SIZE.1)) as usize;
        if changed > allowed {
            failures.push(format!(
                "{}: {changed} pixels changed by more than {STEP_TOLERANCE}/255 (at most {allowed} may)",
                scene_path.display()
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{}\nIf the change is meant, look at the new pictures and bless them with \
         SHADING_EXPLORER_BLESS=1 cargo test --test snapshots",
        failures.join("\n")
    );
}

/// The comparison itself catches a change: a render against itself passes, and against one
/// with a broad highlight (α = 2) fails.
#[test]
fn a_broadened_highlight_counts_as_changed() {
    let scene = shading_explorer::scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sphere.toml"))
        .expect("sphere.toml loads");
    let image = render(&scene, SIZE.0, SIZE.1, SphereMode::Tessellated).to_image();
    assert_eq!(changed_pixels(&image, &image), 0);
    let mut moved = scene.clone();
    moved.objects[0].material.shininess = Some(2.0);
    moved.objects[0].material.halfway_exponent = None;
    let other = render(&moved, SIZE.0, SIZE.1, SphereMode::Tessellated).to_image();
    let changed = changed_pixels(&image, &other);
    assert!(
        changed as f64 > CHANGED_FRACTION * f64::from(SIZE.0 * SIZE.1),
        "α = 2 changed only {changed} pixels"
    );
}
