//! The real binary in a real window: Xvfb, `--screenshot`, and a look at the picture.
//! Skips without Xvfb unless SHADING_EXPLORER_REQUIRE_GPU=1 (CI installs it).

use std::process::{Command, Stdio};

#[test]
fn app_window_screenshot_shows_the_lit_objects() {
    // Xvfb picks a free display and writes its number to stdout once it accepts clients (a
    // display chosen from our pid could meet a lock left by another server, and a fixed wait
    // was too short on a loaded machine).
    let xvfb = Command::new("Xvfb")
        .args(["-displayfd", "1", "-screen", "0", "1280x800x24", "-nolisten", "tcp"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn();
    let mut xvfb = match xvfb {
        Ok(child) => child,
        Err(e) if shading_explorer::render::gpu::gpu_required() => {
            panic!("SHADING_EXPLORER_REQUIRE_GPU=1 but Xvfb did not start: {e}")
        }
        Err(e) => return eprintln!("skipping GUI smoke test: no Xvfb ({e})"),
    };
    let mut number = String::new();
    let stdout = xvfb.stdout.take().expect("Xvfb's stdout is piped");
    std::io::BufRead::read_line(&mut std::io::BufReader::new(stdout), &mut number).expect("Xvfb's display number");
    assert!(!number.trim().is_empty(), "Xvfb exited before it took a display");
    let display = format!(":{}", number.trim());
    let dir = std::env::temp_dir().join(format!("shading-explorer-gui-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let shot = dir.join("shot.png");
    let runtime = dir.join("xdg");
    std::fs::create_dir_all(&runtime).expect("runtime dir");
    let app = |shot: &std::path::Path| {
        let mut command = Command::new(env!("CARGO_BIN_EXE_shading-explorer"));
        command
            .arg("--screenshot")
            .arg(shot)
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            .env("XDG_RUNTIME_DIR", &runtime)
            .env("HOME", &dir);
        command
    };
    let out = app(&shot).output();
    // No adapter at all (Vulkan only, its driver missing): one clear line and status 1, no panic.
    let without = dir.join("without.png");
    let no_adapter = app(&without)
        .env("WGPU_BACKEND", "vulkan")
        .env("VK_ICD_FILENAMES", dir.join("no-such-driver.json"))
        .output();
    // SIGTERM, so that Xvfb removes its lock and socket (kill() is SIGKILL).
    Command::new("kill").arg(xvfb.id().to_string()).status().ok();
    xvfb.wait().ok();
    let out = out.expect("binary runs");
    assert!(
        out.status.success(),
        "app failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let image = image::open(&shot).expect("a screenshot PNG").to_rgba8();
    let (w, h) = image.dimensions();
    assert!(w > 200 && h > 200, "viewport-sized: {w}x{h}");
    let background = image.get_pixel(2, 2).0;
    let lit = image
        .pixels()
        .filter(|p| p.0[..3].iter().zip(&background[..3]).any(|(a, b)| a.abs_diff(*b) > 20))
        .count();
    assert!(lit as u32 > w * h / 10, "objects cover the view: {lit} pixels");
    let (mut best, mut at) = (0u32, (0, 0));
    for (x, y, p) in image.enumerate_pixels() {
        let v = p.0[..3].iter().map(|&c| u32::from(c)).sum();
        if v > best {
            (best, at) = (v, (x, y));
        }
    }
    assert!(best > 3 * 230, "a near-white highlight: {best}");
    assert!(
        at.1 < h / 2,
        "the highlight faces the light above the scene: at {at:?} in {w}x{h}"
    );
    let no_adapter = no_adapter.expect("binary runs");
    let stderr = String::from_utf8_lossy(&no_adapter.stderr);
    assert_eq!(no_adapter.status.code(), Some(1), "without an adapter: {stderr}");
    assert!(
        stderr.starts_with("error: cannot open the window")
            && stderr.contains("mesa-vulkan-drivers")
            && !stderr.contains("panicked"),
        "{stderr}"
    );
    assert!(!without.exists(), "no screenshot without an adapter");
    std::fs::remove_dir_all(&dir).ok();
}
