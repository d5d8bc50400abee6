//! The binary as a user runs it: `eval --json` numbers, `render` pixels against the core, errors.

// Expected values are the hand-computed numbers of the lecture example, digits as computed.
#![allow(clippy::approx_constant)]

use std::path::{Path, PathBuf};
use std::process::Command;

use glam::Vec3;
use shading_explorer::render::View;
use shading_explorer::scene;
use shading_explorer::shading::evaluate;

fn binary() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shading-explorer"))
}

/// A fresh directory for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shading-explorer-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("writable temp dir");
    path
}

/// The lecture example: n = z, a directional light at 45°, the eye on the normal;
/// k_a = 0.1, k_d = 0.5, k_s = 0.8, α = 2, β = 8, I_a = 0.2, I_d = I_s = 1.
const LECTURE_SCENE: &str = r#"
model = "blinn"
[camera]
eye = [0.0, 0.0, 5.0]
[[lights]]
direction = [1.0, 0.0, 1.0]
ambient = [0.2, 0.2, 0.2]
[[objects]]
[objects.material]
ambient = [0.1, 0.1, 0.1]
diffuse = [0.5, 0.5, 0.5]
specular = [0.8, 0.8, 0.8]
shininess = 2.0
halfway_exponent = 8.0
"#;

fn eval_json(scene: &Path, extra: &[&str]) -> serde_json::Value {
    let out = binary()
        .args(["eval", "--scene"])
        .arg(scene)
        .args(["--position", "0,0,0", "--normal", "0,0,1", "--json"])
        .args(extra)
        .output()
        .expect("binary runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn number(v: &serde_json::Value) -> f64 {
    v.as_f64().expect("a number")
}

#[test]
fn eval_json_gives_the_hand_computed_lecture_numbers() {
    let dir = scratch("eval");
    let scene = write(&dir, "lecture.toml", LECTURE_SCENE);
    let phong = eval_json(&scene, &["--model", "phong"]);
    for k in 0..3 {
        assert!((number(&phong["color"][k]) - 0.773_553_4).abs() < 1e-6, "{phong}");
        assert!((number(&phong["ambient"][k]) - 0.02).abs() < 1e-6);
        assert!((number(&phong["diffuse"][k]) - 0.353_553_4).abs() < 1e-6);
        assert!((number(&phong["specular"][k]) - 0.4).abs() < 1e-6);
    }
    let light = &phong["lights"][0];
    assert!((number(&light["n_dot_l"]) - 0.707_106_8).abs() < 1e-6);
    assert!((number(&light["v_dot_r"]) - 0.707_106_8).abs() < 1e-6);
    assert!((number(&light["n_dot_h"]) - 0.923_879_5).abs() < 1e-6);
    assert!(light["distance"].is_null(), "directional light has no distance");
    assert_eq!(number(&light["attenuation"]), 1.0);
    assert!((number(&light["h"][0]) - 0.382_683_4).abs() < 1e-6);

    let exposed = write(&dir, "exposed.toml", &format!("exposure = 8.0\n{LECTURE_SCENE}"));
    let exposed = eval_json(&exposed, &["--model", "phong"]);
    assert_eq!(
        exposed["color"], phong["color"],
        "eval never applies the display exposure"
    );

    let blinn = eval_json(&scene, &["--model", "blinn"]);
    assert!((number(&blinn["specular"][1]) - 0.424_632).abs() < 1e-6, "{blinn}");
    assert!((number(&blinn["unclamped"][2]) - 0.798_185_4).abs() < 1e-6);
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn eval_text_names_every_term() {
    let dir = scratch("eval-text");
    let scene = write(&dir, "lecture.toml", LECTURE_SCENE);
    let out = binary()
        .args(["eval", "--scene"])
        .arg(&scene)
        .args(["--position", "0,0,0", "--normal", "0,0,1"])
        .output()
        .expect("binary runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    for needle in [
        "l·n = 0.707107",
        "n·h = 0.923880",
        "r = 2(l·n)n − l",
        "colour",
        "8-bit (204, 204, 204)",
    ] {
        assert!(text.contains(needle), "missing {needle} in\n{text}");
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn bad_input_fails_with_one_clear_message() {
    let dir = scratch("errors");
    let bad = write(&dir, "bad.toml", "[[objects]]\n[objects.material]\nshininess = -1.0\n");
    let out_png = dir.join("out.png");
    let out = binary()
        .arg("render")
        .arg(&bad)
        .arg("-o")
        .arg(&out_png)
        .output()
        .expect("binary runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("bad.toml:3:13: objects[0].material.shininess"),
        "{stderr}"
    );
    assert!(!out_png.exists(), "nothing is written on failure");

    let out = binary()
        .args(["eval", "--position", "0,0", "--normal", "0,0,1"])
        .output()
        .expect("binary runs");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("three numbers"));

    let out = binary()
        .args(["eval", "--position", "0,0,0", "--normal", "0,0,1", "--object", "9"])
        .output()
        .expect("runs");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--object 9 does not exist"));

    let out = binary()
        .args(["render", "-o"])
        .arg(&out_png)
        .args(["--size", "0x10"])
        .output()
        .expect("runs");
    assert!(!out.status.success());
    std::fs::remove_dir_all(dir).ok();
}

/// Renders `scene_text` with the binary and decodes the PNG.
fn render(dir: &Path, scene_text: &str, extra: &[&str]) -> (scene::Scene, image::RgbaImage) {
    let scene_path = write(dir, "scene.toml", scene_text);
    let png = dir.join("out.png");
    let out = binary()
        .arg("render")
        .arg(&scene_path)
        .arg("-o")
        .arg(&png)
        .args(extra)
        .output()
        .expect("binary runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let image = image::open(&png).expect("a PNG").to_rgba8();
    (scene::load(&scene_path).expect("valid"), image)
}

/// The colour the core gives where the ray through pixel (x, y) meets the unit sphere.
fn core_color_on_unit_sphere(scene: &scene::Scene, view: &View, x: u32, y: u32) -> Option<[u8; 4]> {
    let (o, d) = view.ray(x as f32 + 0.5, y as f32 + 0.5);
    let half_b = o.dot(d);
    let disc = half_b * half_b - (o.dot(o) - 1.0);
    if disc < 0.0 {
        return None;
    }
    let p = o + (-half_b - disc.sqrt()) * d;
    let lights = scene.lights();
    let b = evaluate(&scene.lighting(&lights), &scene.objects[0].material(), p, p);
    Some(shading_explorer::render::to_rgba8(b.color))
}

const SPHERE_SCENE: &str = r#"
model = "phong"
[camera]
eye = [0.0, 0.0, 4.0]
fov_y_deg = 40.0
[[lights]]
position = [2.0, 3.0, 4.0]
[[objects]]
[objects.material]
preset = "gold"
"#;

#[test]
fn render_exact_sphere_matches_the_core_pixel_by_pixel() {
    let dir = scratch("render-exact");
    let (scene, image) = render(&dir, SPHERE_SCENE, &["--size", "96x64", "--exact-spheres"]);
    assert_eq!(image.dimensions(), (96, 64));
    let view = View::new(&scene, 96, 64);
    let mut checked = 0;
    let every_pixel = (0..64).flat_map(|y| (0..96).map(move |x| (x, y)));
    for (x, y) in every_pixel {
        let expected = core_color_on_unit_sphere(&scene, &view, x, y);
        let actual = image.get_pixel(x, y).0;
        match expected {
            Some(c) => {
                checked += 1;
                for k in 0..3 {
                    assert!(
                        c[k].abs_diff(actual[k]) <= 1,
                        "pixel ({x}, {y}): core {c:?}, image {actual:?}"
                    );
                }
            }
            None => assert_eq!(
                actual,
                shading_explorer::render::to_rgba8(scene.background),
                "background at ({x}, {y})"
            ),
        }
    }
    assert!(checked > 1000, "the sphere covers {checked} pixels");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn render_tessellated_sphere_is_close_to_the_core() {
    let dir = scratch("render-mesh");
    let text = SPHERE_SCENE.replace("[[objects]]", "[[objects]]\ntessellation = 64");
    let (scene, image) = render(&dir, &text, &["--size", "96x64"]);
    let view = View::new(&scene, 96, 64);
    for (x, y) in [(48, 32), (40, 20), (60, 40)] {
        let c = core_color_on_unit_sphere(&scene, &view, x, y).expect("on the sphere");
        let actual = image.get_pixel(x, y).0;
        for k in 0..3 {
            assert!(
                c[k].abs_diff(actual[k]) <= 3,
                "pixel ({x}, {y}): core {c:?}, image {actual:?}"
            );
        }
    }
    let highlight = Vec3::from(
        image.get_pixel(55, 24).0.map(f32::from)[..3]
            .try_into()
            .unwrap_or([0.0; 3]),
    );
    let shadow = Vec3::from(
        image.get_pixel(36, 44).0.map(f32::from)[..3]
            .try_into()
            .unwrap_or([0.0; 3]),
    );
    assert!(
        highlight.length() > shadow.length() + 50.0,
        "lit toward the light: {highlight} vs {shadow}"
    );
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn shipped_scenes_load_and_render() {
    let dir = scratch("shipped");
    for name in ["sphere", "teapot", "redbook-teapots", "plane", "attenuation"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(format!("{name}.toml"));
        let scene = scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let png = dir.join(format!("{name}.png"));
        let out = binary()
            .arg("render")
            .arg(&path)
            .arg("-o")
            .arg(&png)
            .args(["--size", "100x120"])
            .output()
            .expect("runs");
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let image = image::open(&png).expect("a PNG").to_rgba8();
        let background = shading_explorer::render::to_rgba8(scene.background);
        let lit = image.pixels().filter(|p| p.0 != background).count();
        assert!(lit > 500, "{name}: only {lit} object pixels");
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn eval_at_a_pixel_reports_the_exact_surface_point() {
    let out = binary()
        .args([
            "eval",
            "--scene",
            "scenes/sphere.toml",
            "--pixel",
            "250,130",
            "--size",
            "480x360",
            "--json",
        ])
        .output()
        .expect("binary runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let vector = |key: &str| {
        value[key]
            .as_array()
            .expect("a vector")
            .iter()
            .map(number)
            .collect::<Vec<f64>>()
    };
    let (p, n) = (vector("position"), vector("normal"));
    let radius = p.iter().map(|c| c * c).sum::<f64>().sqrt();
    assert!(
        (radius - 1.0).abs() < 1e-5,
        "on the exact sphere, not a chord: |p| = {radius}"
    );
    let length = n.iter().map(|c| c * c).sum::<f64>().sqrt();
    for k in 0..3 {
        assert!(
            (n[k] / length - p[k]).abs() < 1e-4,
            "n = p on the unit sphere: {n:?} {p:?}"
        );
    }
    assert!(p[2] > 0.5 && p[1] > 0.0, "the upper front of the sphere: {p:?}");
    assert_eq!(value["object"], 0);

    let miss = binary()
        .args([
            "eval",
            "--scene",
            "scenes/sphere.toml",
            "--pixel",
            "2,2",
            "--size",
            "480x360",
        ])
        .output()
        .expect("binary runs");
    assert!(!miss.status.success());
    assert!(String::from_utf8_lossy(&miss.stderr).contains("no surface there"));
}

#[test]
fn lobe_chart_writes_the_plot_and_its_numbers() {
    let dir = scratch("lobe");
    let (png, csv) = (dir.join("lobe.png"), dir.join("lobe.csv"));
    let out = binary()
        .args([
            "chart",
            "scenes/sphere.toml",
            "--kind",
            "lobe",
            "--light-angle",
            "20",
            "-o",
        ])
        .arg(&png)
        .arg("--csv")
        .arg(&csv)
        .output()
        .expect("binary runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(image::open(&png).is_ok(), "a PNG");
    let text = std::fs::read_to_string(&csv).expect("the CSV");
    assert!(text.starts_with("view_deg,phong,blinn,blinn_best\n"), "{text}");
    let peak: Vec<f64> = text
        .lines()
        .find(|line| line.starts_with("-20,"))
        .expect("a row at the mirror direction")
        .split(',')
        .skip(1)
        .map(|v| v.parse().expect("a number"))
        .collect();
    assert!(
        peak.iter().all(|&s| s > 0.99999),
        "all three peak at the mirror direction: {peak:?}"
    );
    let bad = binary()
        .args(["chart", "--kind", "lobe", "--light-angle", "95", "-o", "x.png"])
        .output()
        .expect("runs");
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("[0, 89]"));
}

#[test]
fn eval_names_the_preset_of_the_object_at_a_pixel() {
    let out = binary()
        .args([
            "eval",
            "--scene",
            "scenes/redbook-teapots.toml",
            "--pixel",
            "170,60",
            "--size",
            "640x480",
        ])
        .output()
        .expect("binary runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("material of object 0 (emerald)"),
        "the plate's first teapot is emerald: {text}"
    );
}

#[test]
fn plate_labels_are_written_under_each_teapot_and_the_gallery_is_captioned() {
    let dir = scratch("labels");
    let plate = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/redbook-teapots.toml");
    let render_plate = |labels: bool| {
        let png = dir.join(format!("plate-{labels}.png"));
        let out = binary()
            .arg("render")
            .arg(&plate)
            .arg("-o")
            .arg(&png)
            .args(["--size", "500x600", "--backend", "cpu"])
            .args(if labels { &["--labels"][..] } else { &[][..] })
            .output()
            .expect("runs");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        image::open(&png).expect("a PNG").to_rgba8()
    };
    let (plain, labelled) = (render_plate(false), render_plate(true));
    // Light text in the band under the first teapot (emerald, top left), nowhere else changed
    // by more than the text's own rows.
    let scene = scene::load(&plate).expect("shipped");
    let view = View::new(&scene, 500, 600);
    let clip = view.clip(scene.objects[0].translate);
    let (x, y) = (250.0 * (clip.x / clip.w + 1.0), 300.0 * (1.0 - clip.y / clip.w));
    let changed = |x0: f32, y0: f32, x1: f32, y1: f32| {
        (y0 as u32..y1 as u32)
            .flat_map(|py| (x0 as u32..x1 as u32).map(move |px| (px, py)))
            .filter(|&(px, py)| plain.get_pixel(px, py) != labelled.get_pixel(px, py))
            .count()
    };
    assert!(
        changed(x - 40.0, y + 15.0, x + 40.0, y + 45.0) > 40,
        "\"emerald\" is written under it"
    );
    assert_eq!(
        changed(x - 40.0, y - 30.0, x + 40.0, y),
        0,
        "the teapot itself is untouched"
    );
    let grid = dir.join("gallery.png");
    let out = binary()
        .args(["gallery", "--size", "80x60", "--columns", "3", "-o"])
        .arg(&grid)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let image = image::open(&grid).expect("a PNG");
    assert_eq!(
        (image.width(), image.height()),
        (240, 30 + 3 * (60 + 24)),
        "3 × 3 cases, captioned"
    );
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_closed_pipe_ends_quietly_and_a_full_disk_is_one_line() {
    let eval = || {
        let mut command = binary();
        command.args(["eval", "--position", "0,0,1", "--normal", "0,0,1"]);
        command
    };
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    let out = eval()
        .stdout(writer)
        .stderr(std::process::Stdio::piped())
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "closed pipe: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "closed pipe: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return eprintln!("skipping the full-disk half: no /dev/full here");
    };
    let out = eval().stdout(full).output().expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("cannot write to standard output"), "{stderr}");
}

#[test]
fn a_screenshot_of_a_scene_that_cannot_be_read_fails_with_the_load_error() {
    let dir = scratch("screenshot-missing");
    let shot = dir.join("shot.png");
    let broken = write(&dir, "broken.toml", "model = \"gouraud\"\n");
    for scene in [dir.join("missing.toml"), broken] {
        let out = binary()
            .arg("--scene")
            .arg(&scene)
            .arg("--screenshot")
            .arg(&shot)
            .output()
            .expect("runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(
            stderr.contains(&*scene.file_name().expect("a file").to_string_lossy()),
            "{stderr}"
        );
        assert!(!shot.exists(), "no screenshot of the default scene");
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn chart_writes_both_files_or_neither_and_refuses_a_scene_it_would_ignore() {
    let dir = scratch("chart-files");
    let chart = |extra: &[&str]| binary().arg("chart").args(extra).output().expect("runs");
    let png = dir.join("c.png");
    let missing = dir.join("no-such-dir").join("c.csv");
    let out = chart(&[
        "--kind",
        "normals",
        "-o",
        png.to_str().expect("utf-8"),
        "--csv",
        missing.to_str().expect("utf-8"),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("c.csv"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!png.exists(), "no chart without its CSV");
    let out = chart(&[
        "--kind",
        "normals",
        "-o",
        png.to_str().expect("utf-8"),
        "--csv",
        png.to_str().expect("utf-8"),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("are the same file"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!png.exists());
    let out = chart(&[
        "scenes/missing.toml",
        "--kind",
        "beta",
        "-o",
        png.to_str().expect("utf-8"),
    ]);
    assert_eq!(out.status.code(), Some(1), "a scene the beta study would ignore");
    assert!(String::from_utf8_lossy(&out.stderr).contains("reads no scene"));
    #[cfg(unix)]
    {
        // Through a link: the target gets the chart, the link stays a link.
        let (target, link) = (dir.join("real.png"), dir.join("link.png"));
        std::fs::write(&target, "old").expect("writable");
        std::os::unix::fs::symlink(&target, &link).expect("a link");
        let out = chart(&["--kind", "normals", "-o", link.to_str().expect("utf-8")]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(
            std::fs::symlink_metadata(&link)
                .expect("there")
                .file_type()
                .is_symlink()
        );
        assert!(image::open(&target).is_ok(), "the link's target holds the chart");
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn limits_refuse_oversized_input_with_the_numbers() {
    let dir = scratch("limits");
    let run = |args: &[&std::ffi::OsStr]| {
        let out = binary().args(args).output().expect("runs");
        assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stdout));
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let png = dir.join("out.png");
    // A file past 1 MB, however it starts.
    let big = write(&dir, "big.toml", &format!("# {}\n", "x".repeat(1 << 20)));
    let error = run(&["render".as_ref(), big.as_os_str(), "-o".as_ref(), png.as_os_str()]);
    assert!(error.contains("larger than 1 MB"), "{error}");
    // Not UTF-8: the line, column and byte are named.
    let path = dir.join("latin1.toml");
    std::fs::write(&path, b"# ok\nmodel = \"caf\xe9\"\n").expect("writable");
    let error = run(&["render".as_ref(), path.as_os_str(), "-o".as_ref(), png.as_os_str()]);
    assert!(error.contains("latin1.toml:2:13: byte 18 is not UTF-8"), "{error}");
    // 64 teapots at level 128: 67 million triangles, refused before any is built.
    let mut teapots = String::from("[camera]\neye = [0.0, 0.0, 60.0]\n");
    for i in 0..64 {
        teapots.push_str(&format!(
            "[[objects]]\nshape = \"teapot\"\ntessellation = 128\ntranslate = [{}.0, 0.0, 0.0]\n",
            i % 8
        ));
    }
    let path = write(&dir, "teapots.toml", &teapots);
    let error = run(&[
        "render".as_ref(),
        path.as_os_str(),
        "-o".as_ref(),
        png.as_os_str(),
        "--size".as_ref(),
        "16x16".as_ref(),
    ]);
    assert!(
        error.contains("67108864 triangles at 16x16, over the budget of 8000000"),
        "{error}"
    );
    // A grid of 200 cells at 8192x8192.
    let values: Vec<String> = (1..=200).map(|a| a.to_string()).collect();
    let vary = format!("objects[0].material.shininess={}", values.join(","));
    let error = run(&[
        "compare".as_ref(),
        "--vary".as_ref(),
        vary.as_ref(),
        "-o".as_ref(),
        png.as_os_str(),
        "--size".as_ref(),
        "8192x8192".as_ref(),
    ]);
    assert!(error.contains("200 cells of 8192x8192 make a picture of"), "{error}");
    assert!(!png.exists(), "nothing written");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn without_an_adapter_render_falls_back_to_the_cpu_and_says_what_to_install() {
    let dir = scratch("no-adapter");
    let png = dir.join("out.png");
    let run = |extra: &[&str]| {
        binary()
            .args(["render", "scenes/sphere.toml", "--size", "64x48", "-o"])
            .arg(&png)
            .args(extra)
            .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
            .env("WGPU_BACKEND", "vulkan")
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("runs")
    };
    let out = run(&[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("(64x48, cpu)"),
        "drawn on the CPU"
    );
    assert!(
        stderr.contains("mesa-vulkan-drivers") && stderr.contains("rendering on the CPU"),
        "{stderr}"
    );
    assert!(image::open(&png).is_ok());
    let out = run(&["--backend", "gpu"]);
    assert_eq!(out.status.code(), Some(1), "the GPU was asked for and there is none");
    assert!(String::from_utf8_lossy(&out.stderr).contains("no GPU adapter found"));
    std::fs::remove_dir_all(dir).ok();
}

/// The number after `key` in `text`.
fn number_after(text: &str, key: &str) -> f64 {
    let rest = &text[text.find(key).unwrap_or_else(|| panic!("{key:?} in {text}")) + key.len()..];
    let word = rest.split_whitespace().next().unwrap_or_default();
    word.parse()
        .unwrap_or_else(|_| panic!("a number after {key:?} in {text}"))
}

/// One CPU frame of `bench scenes/teapot.toml` at 96x96 with `extra` flags.
fn bench_teapot_at_96(extra: &[&std::ffi::OsStr]) -> std::process::Output {
    binary()
        .args([
            "bench",
            "scenes/teapot.toml",
            "--backend",
            "cpu",
            "--frames",
            "1",
            "--size",
            "96x96",
        ])
        .args(extra)
        .output()
        .expect("runs")
}

/// `bench --accuracy` reports the frame's error against the ground truth and the peer's
/// method's beside it: exact normals per fragment are far more accurate inside than per-vertex
/// shading at freeglut's level 7.
#[test]
fn bench_accuracy_reports_the_error_beside_the_peers_method() {
    let output = bench_teapot_at_96(&["--accuracy".as_ref()]);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{text} {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let own = number_after(&text, "error: interior RMS ");
    let peer = number_after(&text, "(the peer's method): interior RMS ");
    assert!(own < 1.0 && peer > 4.0 * own, "own {own}, peer's method {peer}: {text}");
}

/// `bench --error-map` writes where the frame differs from the ground truth: the picture's
/// size with the legend below, the background black, the teapot's exact pixels grey; a
/// folder that does not exist fails with the path named.
#[test]
fn bench_error_map_shows_the_objects_and_their_errors() {
    let dir = scratch("error-map");
    let path = dir.join("map.png");
    let run = |path: &Path| bench_teapot_at_96(&["--error-map".as_ref(), path.as_os_str()]);
    let output = run(&path);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{text} {}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(
        text.contains("error: interior RMS ") && text.contains(&format!("error map written to {}", path.display())),
        "{text}"
    );
    let map = image::open(&path).expect("a PNG").to_rgb8();
    assert_eq!(map.width(), 96);
    assert!(map.height() > 96, "a legend below the picture");
    assert_eq!(map.get_pixel(0, 0).0, [0, 0, 0], "the background is black");
    let grey = (0..96)
        .flat_map(|y| (0..96).map(move |x| (x, y)))
        .filter(|&(x, y)| map.get_pixel(x, y).0 == [48, 48, 48])
        .count();
    let interior = number_after(&text, " over ") as usize;
    assert!(
        grey > 9 * interior / 10 && grey <= interior,
        "nearly every interior pixel has no difference: {grey} grey of {interior}"
    );
    let missing = dir.join("no such folder").join("map.png");
    let failed = run(&missing);
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert!(
        !failed.status.success() && stderr.contains(&missing.display().to_string()),
        "{stderr}"
    );
}

/// A tiny tmpfs mounted for one test, unmounted when dropped (needs root; `None` otherwise).
struct TinyDisk(PathBuf);

impl TinyDisk {
    fn mount(name: &str, size: &str) -> Option<Self> {
        let dir = scratch(name);
        let mounted = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(&dir)
            .output()
            .is_ok_and(|o| o.status.success());
        mounted.then_some(Self(dir))
    }
}

impl Drop for TinyDisk {
    fn drop(&mut self) {
        Command::new("umount").arg(&self.0).status().ok();
        std::fs::remove_dir_all(&self.0).ok();
    }
}

/// On a disk that fills up while the PNG is written, `render` fails with one line naming the
/// file, the picture already there is kept as it was, and no temporary file is left behind.
#[test]
fn a_full_disk_keeps_the_old_file_and_leaves_no_temporary() {
    let Some(disk) = TinyDisk::mount("full-disk", "256k") else {
        return eprintln!("skipping: cannot mount a tmpfs here (needs root)");
    };
    let out_png = disk.0.join("plate.png");
    std::fs::write(&out_png, b"the picture saved before").expect("room for a small file");
    let filler = vec![7u8; 200 * 1024];
    std::fs::write(disk.0.join("filler"), &filler).expect("room for the filler");
    let output = binary()
        .args([
            "render",
            "scenes/redbook-teapots.toml",
            "--backend",
            "cpu",
            "--size",
            "500x600",
            "-o",
        ])
        .arg(&out_png)
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.lines().count() == 1
            && stderr.contains("plate.png: No space left on device")
            && !stderr.contains(".tmp"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(&out_png).expect("kept"), b"the picture saved before");
    let mut names: Vec<String> = std::fs::read_dir(&disk.0)
        .expect("listable")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["filler", "plate.png"], "no temporary file left");
}

/// Every entry of `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("listable")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// An output that is an input, or two outputs that are one file, by any spelling: refused
/// before any work with one line naming both, and nothing written.
#[cfg(unix)]
#[test]
fn an_output_naming_an_input_or_another_output_is_refused_and_nothing_written() {
    let dir = scratch("same-files");
    let scene = write(&dir, "s.toml", LECTURE_SCENE);
    std::fs::hard_link(&scene, dir.join("hard.toml")).expect("a hard link");
    std::os::unix::fs::symlink("s.toml", dir.join("soft.toml")).expect("a link");
    let before = listing(&dir);
    let refused = |args: Vec<std::ffi::OsString>, says: &str| {
        let out = binary().args(&args).current_dir(&dir).output().expect("runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.lines().count() == 1 && stderr.contains(says),
            "{args:?}: {stderr}"
        );
        assert_eq!(
            std::fs::read_to_string(&scene).expect("kept"),
            LECTURE_SCENE,
            "{args:?}"
        );
        assert_eq!(listing(&dir), before, "{args:?}: nothing written");
    };
    let os = |args: &[&str]| args.iter().map(std::ffi::OsString::from).collect::<Vec<_>>();
    let through_parent = format!("../{}/s.toml", dir.file_name().expect("named").to_string_lossy());
    let absolute = dir.join("s.toml").to_string_lossy().into_owned();
    let same_as_scene = "is the same file as the scene s.toml";
    for output in [
        "s.toml",
        "./s.toml",
        &through_parent,
        &absolute,
        "hard.toml",
        "soft.toml",
    ] {
        refused(
            os(&["render", "s.toml", "--backend", "cpu", "--size", "8x8", "-o", output]),
            same_as_scene,
        );
    }
    refused(
        os(&[
            "compare",
            "s.toml",
            "--vary",
            "objects[0].material.shininess=2,8",
            "-o",
            "soft.toml",
        ]),
        same_as_scene,
    );
    refused(
        os(&[
            "bench",
            "s.toml",
            "--backend",
            "cpu",
            "--frames",
            "1",
            "--error-map",
            "hard.toml",
        ]),
        same_as_scene,
    );
    refused(
        os(&["--scene", "s.toml", "--screenshot", "./s.toml"]),
        "--screenshot ./s.toml is the same file as --scene s.toml",
    );
    refused(
        os(&["--scene", "s.toml", "--frame-log", "hard.toml"]),
        "--frame-log hard.toml is the same file",
    );
    refused(
        os(&["chart", "--kind", "normals", "-o", "c.png", "--csv", "./c.png"]),
        "-o c.png and --csv ./c.png are the same file",
    );
    std::fs::remove_dir_all(dir).ok();
}

/// A file the user made read-only (`chmod a-w`) is not replaced, even by root (renaming over
/// it would bypass its mode): one line names it and says so.
#[cfg(unix)]
#[test]
fn a_read_only_file_is_not_replaced() {
    use std::os::unix::fs::PermissionsExt as _;
    let dir = scratch("read-only");
    let png = write(&dir, "kept.png", "the picture saved before");
    std::fs::set_permissions(&png, std::fs::Permissions::from_mode(0o444)).expect("chmod a-w");
    let out = binary()
        .args(["render", "--backend", "cpu", "--size", "8x8", "-o"])
        .arg(&png)
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.lines().count() == 1 && stderr.contains("kept.png: it is read-only"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(&png).expect("kept"), b"the picture saved before");
    assert_eq!(listing(&dir), ["kept.png"], "no temporary file left");
    std::fs::remove_dir_all(dir).ok();
}

/// A write that fails (its directory is missing, or is a file) names the destination, never
/// the temporary file it would have gone through.
#[test]
fn a_failed_write_names_the_destination_not_the_temporary_file() {
    let dir = scratch("failed-write");
    let file = write(&dir, "file", "");
    for png in [dir.join("missing").join("out.png"), file.join("out.png")] {
        let out = binary()
            .args(["render", "--backend", "cpu", "--size", "8x8", "-o"])
            .arg(&png)
            .output()
            .expect("runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(
            stderr.starts_with(&format!("error: cannot write {}: ", png.display())) && !stderr.contains(".tmp"),
            "{stderr}"
        );
    }
    std::fs::remove_dir_all(dir).ok();
}

/// The temporary files `.shading-explorer-*.tmp` in `dir`.
fn temporaries(dir: &Path) -> Vec<String> {
    listing(dir).into_iter().filter(|n| n.ends_with(".tmp")).collect()
}

/// SIGTERM or SIGINT while a PNG is being written (strace holds its flush to disk for three
/// seconds) ends the process by that signal, removes the temporary file and keeps the picture
/// saved before.
#[cfg(target_os = "linux")]
#[test]
fn an_interrupted_write_leaves_no_temporary_and_keeps_the_old_file() {
    use std::os::unix::process::ExitStatusExt as _;
    if Command::new("strace").arg("-V").output().is_err() {
        return eprintln!("skipping: no strace here to hold a write open");
    }
    for (signal, name) in [(15, "TERM"), (2, "INT")] {
        let dir = scratch(&format!("interrupted-{name}"));
        let png = write(&dir, "kept.png", "the picture saved before");
        let tracer = Command::new("strace")
            .args(["-f", "-qq", "-o", "/dev/null", "-e", "trace=fsync"])
            .args(["-e", "inject=fsync:delay_enter=3000000"])
            .arg(env!("CARGO_BIN_EXE_shading-explorer"))
            .args([
                "render",
                "scenes/sphere.toml",
                "--backend",
                "cpu",
                "--size",
                "64x64",
                "-o",
            ])
            .arg(&png)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("strace runs");
        let start = std::time::Instant::now();
        while temporaries(&dir).is_empty() && start.elapsed().as_secs() < 60 {
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        assert_eq!(temporaries(&dir).len(), 1, "the write is under way");
        let children = format!("/proc/{0}/task/{0}/children", tracer.id());
        let renderer = std::fs::read_to_string(children).expect("strace's child");
        let killed = Command::new("kill")
            .arg(format!("-{name}"))
            .arg(renderer.trim())
            .status()
            .expect("kill runs");
        assert!(killed.success());
        let out = tracer.wait_with_output().expect("strace ends");
        let ended_by_signal = out.status.signal() == Some(signal) || out.status.code() == Some(128 + signal);
        assert!(
            ended_by_signal,
            "SIG{name}: {:?} {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(
            std::fs::read(&png).expect("kept"),
            b"the picture saved before",
            "SIG{name}"
        );
        assert_eq!(listing(&dir), ["kept.png"], "SIG{name}: no temporary file left");
        std::fs::remove_dir_all(dir).ok();
    }
}

/// Runs `command` with its output captured, failing the test if it runs past `seconds` (the
/// process is killed first, so a hang fails instead of stalling the suite).
fn output_within(mut command: Command, seconds: u64) -> std::process::Output {
    use std::process::Stdio;
    let mut child = command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary runs");
    let start = std::time::Instant::now();
    while child.try_wait().expect("waitable").is_none() {
        if start.elapsed().as_secs() >= seconds {
            child.kill().ok();
            child.wait().ok();
            panic!("{command:?} still ran after {seconds} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().expect("ended")
}

/// A FIFO, a directory or a device given as the scene is refused at once, by what it is, and
/// nothing is written.
#[cfg(unix)]
#[test]
fn a_fifo_a_directory_or_a_device_as_the_scene_is_refused_at_once() {
    let dir = scratch("special");
    let fifo = dir.join("scene.toml");
    std::fs::remove_file(&fifo).ok();
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo runs");
    assert!(made.success());
    let png = dir.join("out.png");
    for (scene, what) in [
        (fifo.as_path(), "is a FIFO (named pipe), not a file"),
        (dir.as_path(), "is a directory, not a file"),
        (Path::new("/dev/zero"), "is a device, not a file"),
    ] {
        let mut command = binary();
        command.arg("render").arg(scene).arg("-o").arg(&png);
        let out = output_within(command, 20);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(
            stderr.contains(&format!("{}: cannot read the file: it {what}", scene.display())),
            "{stderr}"
        );
        assert!(!png.exists(), "nothing written");
    }
    std::fs::remove_dir_all(dir).ok();
}

/// Every grid limit is checked before a cell is built, on the picture as written (captions and
/// title counted): a 20000 x 20000 grid, 8192 one-pixel rows and the gallery at 8192x8192 in
/// one column are each refused at once, with the limit and the value.
#[test]
fn grid_limits_are_checked_before_any_cell_is_built() {
    let dir = scratch("grid-limits");
    let png = dir.join("grid.png");
    let values = |n: usize| (1..=n).map(|v| v.to_string()).collect::<Vec<_>>().join(",");
    let many = values(20000);
    let refused = |args: &[&str]| {
        let mut command = binary();
        command.args(args).arg("-o").arg(&png);
        let out = output_within(command, 30);
        assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stdout));
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let error = refused(&[
        "compare",
        "--vary",
        &format!("objects[0].material.shininess={many}"),
        "--vary",
        &format!("exposure={many}"),
        "--size",
        "1x1",
    ]);
    assert!(
        error.contains("400000000 cells, over the grid's limit of 4096 cells"),
        "{error}"
    );
    let error = refused(&[
        "compare",
        "--vary",
        "model=phong",
        "--vary",
        &format!("objects[0].material.shininess={}", values(8192)),
        "--size",
        "8192x1",
        "--backend",
        "cpu",
    ]);
    assert!(error.contains("8192 cells"), "{error}");
    let error = refused(&[
        "compare",
        "--vary",
        "model=phong",
        "--vary",
        &format!("objects[0].material.shininess={}", values(4000)),
        "--size",
        "8192x1",
        "--backend",
        "cpu",
    ]);
    assert!(
        error.contains("make a picture of 8192x100030 pixels with its captions, over the grid's budget of 67108864"),
        "{error}"
    );
    let error = refused(&["gallery", "--size", "8192x8192", "--columns", "1", "--backend", "cpu"]);
    assert!(
        error.contains("9 cells of 8192x8192 make a picture of 8192x73974 pixels with its captions, over the grid's budget of 67108864"),
        "{error}"
    );
    assert!(!png.exists(), "nothing written");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_successful_command_prints_no_error_line_without_xdg_runtime_dir() {
    let dir = scratch("no-xdg");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sphere.toml");
    let out = binary()
        .args(["render", "--size", "64x48", "-o"])
        .arg(dir.join("out.png"))
        .arg(&scene)
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("NODEVICE_SELECT")
        .output()
        .expect("binary runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(!stderr.contains("error:"), "a successful render printed: {stderr}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_chart_of_a_scene_with_nothing_to_measure_is_refused() {
    let dir = scratch("chart-empty");
    let scene = write(&dir, "empty.toml", "objects = []\n");
    let png = dir.join("c.png");
    let out = binary()
        .args(["chart", "--backend", "cpu", "--size", "32x24", "-o"])
        .arg(&png)
        .arg(&scene)
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("the scene has none"), "{stderr}");
    assert!(!png.exists(), "no chart of zeros");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_long_bad_argument_is_quoted_to_about_a_hundred_characters() {
    // One argument may hold at most 128 kB (MAX_ARG_STRLEN).
    let long = "9".repeat(100_000);
    let dir = scratch("long-arg");
    let cases: [Vec<String>; 3] = [
        vec![
            "render".into(),
            "--size".into(),
            format!("{long}x1"),
            "-o".into(),
            "x.png".into(),
        ],
        vec![
            "compare".into(),
            "--vary".into(),
            format!("objects[0].material.preset={long}"),
            "-o".into(),
            "x.png".into(),
        ],
        vec![
            "compare".into(),
            "--vary".into(),
            format!("{long}=1"),
            "-o".into(),
            "x.png".into(),
        ],
    ];
    for args in cases {
        let out = binary().current_dir(&dir).args(&args).output().expect("runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(if args[0] == "render" { 2 } else { 1 }),
            "{}",
            &stderr[..stderr.len().min(300)]
        );
        let run = stderr.split(|c| c != '9').map(str::len).max().unwrap_or(0);
        assert!(
            run <= 100 && stderr.len() < 2000,
            "{}",
            &stderr[..stderr.len().min(600)]
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
