//! The real window settles: whatever its size, and after resizes, the last picture the
//! viewport shows is the full frame (`--frame-log`), never a draft left on screen.
//! Needs Xvfb and xdotool; skips without them unless SHADING_EXPLORER_REQUIRE_GPU=1.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The window sizes tried in turn: the projectors' and a desktop's, then a resize down and back.
const SIZES: [(u32, u32); 6] = [
    (1024, 768),
    (1280, 800),
    (1920, 1080),
    (1280, 800),
    (1000, 700),
    (1280, 800),
];
/// How long a size may take to end in a full frame (the first includes the pipelines' build).
const DEADLINE: Duration = Duration::from_secs(90);
/// How long the log must stay unchanged after the full frame to count as settled.
const QUIET: Duration = Duration::from_millis(1500);

/// Kills its child on drop, so a failed assertion leaves no window or server behind.
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        // SIGTERM, so that Xvfb removes its lock and socket (kill() is SIGKILL).
        Command::new("kill").arg(self.0.id().to_string()).status().ok();
        self.0.wait().ok();
    }
}

/// A picture line of the frame log: "seconds quality WxH ms".
#[derive(Clone, Debug, PartialEq)]
struct Picture {
    quality: String,
    size: (u32, u32),
}

/// The pictures the log lists so far, in order (the UI frames' lines left out).
fn pictures(log: &Path) -> Vec<Picture> {
    let text = std::fs::read_to_string(log).unwrap_or_default();
    text.lines()
        .filter_map(|line| {
            let fields: Vec<&str> = line.split_whitespace().collect();
            let [_, quality, size, _] = fields.as_slice() else {
                return None;
            };
            let (w, h) = size.split_once('x')?;
            Some(Picture {
                quality: (*quality).to_owned(),
                size: (w.parse().ok()?, h.parse().ok()?),
            })
        })
        .collect()
}

/// Waits until the log's last picture is a full frame other than `previous` that no picture
/// has followed for [`QUIET`]; the last picture when the deadline passes otherwise.
fn settled(log: &Path, previous: Option<&Picture>) -> (Picture, bool) {
    let deadline = Instant::now() + DEADLINE;
    let mut last = (0, Instant::now());
    loop {
        let shown = pictures(log);
        if shown.len() != last.0 {
            last = (shown.len(), Instant::now());
        }
        let newest = shown.last().cloned().unwrap_or(Picture {
            quality: "none".to_owned(),
            size: (0, 0),
        });
        let full = newest.quality == "Full" && Some(&newest) != previous;
        if full && last.1.elapsed() >= QUIET {
            return (newest, true);
        }
        if Instant::now() > deadline {
            return (newest, false);
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// The app on `scenes/teapot.toml` in a window on a private Xvfb screen of `screen`, logging
/// its pictures; `None` (after saying why) without Xvfb or xdotool, unless required.
struct Desktop {
    // Dropped in order: the app before its server.
    app: Killed,
    _xvfb: Killed,
    display: String,
    dir: std::path::PathBuf,
    log: std::path::PathBuf,
    window: String,
}

impl Desktop {
    fn start(screen: &str, name: &str) -> Option<Desktop> {
        let required = shading_explorer::render::gpu::gpu_required();
        let have = |tool: &str| {
            Command::new("which")
                .arg(tool)
                .output()
                .is_ok_and(|o| o.status.success())
        };
        if !(have("Xvfb") && have("xdotool")) {
            assert!(
                !required,
                "SHADING_EXPLORER_REQUIRE_GPU=1 but Xvfb or xdotool is missing"
            );
            eprintln!("skipping the settling test: no Xvfb or xdotool");
            return None;
        }
        let mut xvfb = Command::new("Xvfb")
            .args(["-displayfd", "1", "-screen", "0", screen, "-nolisten", "tcp"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("Xvfb was found");
        let stdout = xvfb.stdout.take().expect("Xvfb's stdout is piped");
        let xvfb = Killed(xvfb);
        let mut number = String::new();
        std::io::BufRead::read_line(&mut std::io::BufReader::new(stdout), &mut number).expect("Xvfb's display number");
        assert!(!number.trim().is_empty(), "Xvfb exited before it took a display");
        let display = format!(":{}", number.trim());
        let dir = std::env::temp_dir().join(format!("shading-explorer-{name}-{}", std::process::id()));
        let runtime = dir.join("xdg");
        std::fs::create_dir_all(&runtime).expect("temp dir");
        let log = dir.join("frames.log");
        let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/teapot.toml");
        let app = Command::new(env!("CARGO_BIN_EXE_shading-explorer"))
            .arg("--scene")
            .arg(&scene)
            .arg("--frame-log")
            .arg(&log)
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            .env("XDG_RUNTIME_DIR", &runtime)
            .env("HOME", &dir)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("the app starts");
        let mut desktop = Desktop {
            app: Killed(app),
            _xvfb: xvfb,
            display,
            dir,
            log,
            window: String::new(),
        };
        let found = desktop.xdotool(&["search", "--sync", "--name", "shading-explorer"]);
        desktop.window = found.lines().next().expect("the app's window").to_owned();
        Some(desktop)
    }

    /// Runs xdotool on the desktop's display and returns what it printed.
    fn xdotool(&self, args: &[&str]) -> String {
        let out = Command::new("timeout")
            .arg("60")
            .arg("xdotool")
            .args(args)
            .env("DISPLAY", &self.display)
            .output()
            .expect("xdotool runs");
        assert!(
            out.status.success(),
            "xdotool {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// Resizes the app's window to `w` × `h`.
    fn resize(&self, w: u32, h: u32) {
        self.xdotool(&["windowsize", &self.window, &w.to_string(), &h.to_string()]);
    }

    /// Whether the app is still running.
    fn alive(&mut self) -> bool {
        self.app.0.try_wait().is_ok_and(|status| status.is_none())
    }
}

impl Drop for Desktop {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.dir).ok();
    }
}

#[test]
fn every_window_size_ends_in_a_full_frame() {
    let Some(desktop) = Desktop::start("1920x1080x24", "settle") else {
        return;
    };
    let mut previous: Option<Picture> = None;
    for (w, h) in SIZES {
        desktop.resize(w, h);
        let (last, ok) = settled(&desktop.log, previous.as_ref());
        assert!(
            ok,
            "at {w}x{h} the viewport never settled on a new full frame: the last picture is {last:?}"
        );
        assert!(
            last.size.0 < w && last.size.1 < h && last.size.0 > w / 2,
            "the full frame fills the view of a {w}x{h} window: {last:?}"
        );
        previous = Some(last);
    }
}

#[test]
fn a_window_wider_than_the_largest_texture_neither_ends_the_app_nor_stops_its_frames() {
    // Wider than lavapipe's 16384-pixel surfaces and the drawing devices' 8192 textures: wgpu
    // refused the window's surface with a panic on the main thread.
    let Some(mut desktop) = Desktop::start("17100x1200x24", "wide") else {
        return;
    };
    let (first, ok) = settled(&desktop.log, None);
    assert!(ok, "the first full frame: {first:?}");
    desktop.resize(17000, 1000);
    std::thread::sleep(Duration::from_secs(4));
    assert!(desktop.alive(), "the app ended at 17000x1000");
    desktop.resize(1100, 760);
    let (last, ok) = settled(&desktop.log, Some(&first));
    assert!(ok && desktop.alive(), "back at 1100x760 a new full frame: {last:?}");
    assert!(last.size.0 < 1100 && last.size.0 > 550, "{last:?}");
}
