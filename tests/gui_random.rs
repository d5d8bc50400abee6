//! The real window under abuse (on a copy of the sphere scene in a temp HOME and working
//! folder, so whatever it saves stays there): destroyed from outside (`xdotool windowclose`) it exits with
//! status 0 and no panic; under ten thousand seeded random clicks, drags, scrolls, keys and
//! shortcuts it stays alive, answers and keeps its memory bounded, then closes cleanly.
//! Needs Xvfb and xdotool; skips without them unless SHADING_EXPLORER_REQUIRE_GPU=1.
//! SHADING_EXPLORER_GUI_EVENTS sets the number of random events (default 10,000) and
//! SHADING_EXPLORER_GUI_SEED the seed, for a longer campaign.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The window's size, as the app opens it.
const WINDOW: (u32, u32) = (1280, 800);
/// Events sent by one xdotool process (its clicks and keys 2 ms apart, not its default 100
/// and 12 ms, so ten thousand take seconds rather than minutes).
const BATCH: usize = 500;
/// Largest resident memory allowed at any check: the app holds about 300 MB on lavapipe at
/// 1280x800; a leak of a frame's buffers per event would pass this within a few batches.
const MAX_RSS_KB: u64 = 1_500_000;
/// How long the app may take to show a new UI frame after a batch (lavapipe on two cores).
const ANSWER: Duration = Duration::from_secs(60);
/// How long the app may take to exit once its window is destroyed.
const EXIT: Duration = Duration::from_secs(30);

/// Kills its child on drop, so a failed assertion leaves no window or server behind.
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        // SIGTERM, so that Xvfb removes its lock and socket (kill() is SIGKILL).
        if matches!(self.0.try_wait(), Ok(None)) {
            Command::new("kill").arg(self.0.id().to_string()).status().ok();
        }
        self.0.wait().ok();
    }
}

/// A private X server, the app in it and the temp folder that is its HOME and working folder.
struct Session {
    app: Killed,
    _xvfb: Killed,
    display: String,
    window: String,
    dir: PathBuf,
}

/// Whether the GUI tools are here; without them the test skips unless a GPU run is required.
fn tools_present() -> bool {
    let have = |tool: &str| {
        Command::new("which")
            .arg(tool)
            .output()
            .is_ok_and(|o| o.status.success())
    };
    let present = have("Xvfb") && have("xdotool");
    assert!(
        present || !shading_explorer::render::gpu::gpu_required(),
        "SHADING_EXPLORER_REQUIRE_GPU=1 but Xvfb or xdotool is missing"
    );
    present
}

impl Session {
    /// Starts Xvfb and the app on the sphere scene in a temp HOME, and waits for its window.
    fn start(name: &str) -> Self {
        let mut xvfb = Command::new("Xvfb")
            .args(["-displayfd", "1", "-screen", "0", "1400x900x24", "-nolisten", "tcp"])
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
        std::fs::remove_dir_all(&dir).ok();
        let runtime = dir.join("xdg");
        std::fs::create_dir_all(&runtime).expect("temp dir");
        // A copy: a random click on Save writes the open scene back.
        let scene = dir.join("sphere.toml");
        std::fs::copy(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sphere.toml"), &scene)
            .expect("the shipped scene copies");
        let app = Command::new(env!("CARGO_BIN_EXE_shading-explorer"))
            .arg("--scene")
            .arg(&scene)
            .arg("--frame-log")
            .arg(dir.join("frames.log"))
            .current_dir(&dir)
            .env("DISPLAY", &display)
            .env_remove("WAYLAND_DISPLAY")
            .env("XDG_RUNTIME_DIR", &runtime)
            .env("HOME", &dir)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the app starts");
        let mut session = Self {
            app: Killed(app),
            _xvfb: xvfb,
            display,
            window: String::new(),
            dir,
        };
        let found = session.xdotool(&["search", "--sync", "--name", "shading-explorer"]);
        session.window = found.lines().next().expect("the app's window").to_owned();
        session
    }

    /// Runs one xdotool process with `args` (many commands chained) and returns its stdout.
    fn xdotool(&self, args: &[&str]) -> String {
        let out = Command::new("timeout")
            .arg("120")
            .arg("xdotool")
            .args(args)
            .env("DISPLAY", &self.display)
            .output()
            .expect("xdotool runs");
        assert!(
            out.status.success(),
            "xdotool {:?}…: {}",
            &args[..args.len().min(8)],
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// Lines in the frame log so far (one per UI frame and one per picture shown).
    fn frames(&self) -> usize {
        std::fs::read_to_string(self.dir.join("frames.log")).map_or(0, |t| t.lines().count())
    }

    /// Waits until the frame log has more than `seen` lines; false if [`ANSWER`] passes first.
    fn answers_after(&self, seen: usize) -> bool {
        let deadline = Instant::now() + ANSWER;
        while Instant::now() < deadline {
            if self.frames() > seen {
                return true;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        false
    }

    /// The app's resident memory in kB, from /proc.
    fn rss_kb(&self) -> u64 {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.app.0.id())).unwrap_or_default();
        status
            .lines()
            .find_map(|l| l.strip_prefix("VmRSS:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .unwrap_or(0)
    }

    /// Panics unless the app is still running.
    fn assert_alive(&mut self, when: &str) {
        if let Some(status) = self.app.0.try_wait().expect("the app's status") {
            panic!("the app exited {when}: {status}; stderr: {}", self.stderr());
        }
    }

    /// The app's stderr (once it has exited).
    fn stderr(&mut self) -> String {
        let mut text = String::new();
        if let Some(mut pipe) = self.app.0.stderr.take() {
            std::io::Read::read_to_string(&mut pipe, &mut text).ok();
        }
        text
    }

    /// Destroys the window from outside and checks the app exits with 0 and without a panic.
    fn close_from_outside(mut self) {
        self.xdotool(&["windowclose", &self.window.clone()]);
        let deadline = Instant::now() + EXIT;
        let status = loop {
            if let Some(status) = self.app.0.try_wait().expect("the app's status") {
                break status;
            }
            assert!(
                Instant::now() < deadline,
                "the app still runs {EXIT:?} after its window was destroyed"
            );
            std::thread::sleep(Duration::from_millis(50));
        };
        let stderr = self.stderr();
        assert!(
            status.success() && !stderr.contains("panicked"),
            "a window destroyed from outside: {status}, stderr: {stderr}"
        );
        std::fs::remove_dir_all(&self.dir).ok();
    }
}

#[test]
fn a_window_destroyed_from_outside_exits_cleanly() {
    if !tools_present() {
        return eprintln!("skipping the window tests: no Xvfb or xdotool");
    }
    // At once (the first frames are being drawn), and once the window is idle.
    for wait in [Duration::ZERO, Duration::from_millis(700), Duration::from_secs(6)] {
        let session = Session::start("close");
        std::thread::sleep(wait);
        session.close_from_outside();
    }
}

/// A seeded xorshift generator: the same seed sends the same events.
struct Random(u64);

impl Random {
    /// A number in `0..n`.
    fn below(&mut self, n: u32) -> u32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % u64::from(n)) as u32
    }

    /// A point inside the window.
    fn point(&mut self) -> [String; 2] {
        [self.below(WINDOW.0).to_string(), self.below(WINDOW.1).to_string()]
    }
}

/// Keys pressed at random: the shortcuts (not Ctrl+S, Ctrl+O or F12, which write or load
/// files), editing keys, letters and digits.
const KEYS: [&str; 24] = [
    "m",
    "v",
    "p",
    "F11",
    "F1",
    "Home",
    "ctrl+z",
    "ctrl+y",
    "ctrl+shift+z",
    "Escape",
    "Tab",
    "Return",
    "BackSpace",
    "Left",
    "Right",
    "Up",
    "Down",
    "a",
    "q",
    "x",
    "0",
    "5",
    "9",
    "minus",
];

/// One random event as xdotool commands, relative to `window`.
fn event(random: &mut Random, window: &str) -> Vec<String> {
    let words = |list: &[&str]| list.iter().map(|&s| s.to_owned()).collect::<Vec<_>>();
    let at = |random: &mut Random| {
        let [x, y] = random.point();
        words(&["mousemove", "--window", window, &x, &y])
    };
    match random.below(10) {
        0..=2 => at(random),
        3 | 4 => [
            at(random),
            words(&["click", "--delay", "2", ["1", "1", "3"][random.below(3) as usize]]),
        ]
        .concat(),
        5 => [
            at(random),
            words(&["mousedown", "1"]),
            at(random),
            at(random),
            words(&["mouseup", "1"]),
        ]
        .concat(),
        6 => [
            at(random),
            words(&["click", "--delay", "2", ["4", "5"][random.below(2) as usize]]),
        ]
        .concat(),
        _ => words(&["key", "--delay", "2", KEYS[random.below(KEYS.len() as u32) as usize]]),
    }
}

/// A number from the environment, or `default`.
fn setting(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

#[test]
fn random_input_leaves_the_app_alive_and_bounded() {
    if !tools_present() {
        return eprintln!("skipping the window tests: no Xvfb or xdotool");
    }
    let events = setting("SHADING_EXPLORER_GUI_EVENTS", 10_000) as usize;
    let seed = setting("SHADING_EXPLORER_GUI_SEED", 0x5eed_cafe).max(1);
    let mut random = Random(seed);
    let mut session = Session::start("random");
    assert!(session.answers_after(0), "the app drew no frame");
    let started = Instant::now();
    let mut peak = 0;
    for batch in 0..events.div_ceil(BATCH) {
        let count = BATCH.min(events - batch * BATCH);
        let commands: Vec<String> = (0..count).flat_map(|_| event(&mut random, &session.window)).collect();
        let args: Vec<&str> = commands.iter().map(String::as_str).collect();
        session.xdotool(&args);
        session.assert_alive(&format!("during batch {batch} (seed {seed})"));
        let seen = session.frames();
        let [x, y] = random.point();
        session.xdotool(&["mousemove", "--window", &session.window, &x, &y]);
        assert!(
            session.answers_after(seen),
            "the app drew nothing for {ANSWER:?} after batch {batch} (seed {seed})"
        );
        peak = peak.max(session.rss_kb());
        assert!(
            peak < MAX_RSS_KB,
            "after batch {batch} (seed {seed}) the app holds {peak} kB"
        );
    }
    eprintln!(
        "{events} random events (seed {seed}) in {:.0?}: {} frame-log lines, peak resident memory {} MB",
        started.elapsed(),
        session.frames(),
        peak / 1024
    );
    session.close_from_outside();
}
