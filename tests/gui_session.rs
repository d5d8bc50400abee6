//! The real window keeps the session: an edit survives SIGTERM and SIGINT, and a FIFO in the
//! data folder (as eframe's state or as the session file) neither hangs the start nor is
//! replaced. Needs Xvfb and xdotool; skips without them unless SHADING_EXPLORER_REQUIRE_GPU=1.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// Kills its child on drop, so a failed assertion leaves no window or server behind.
struct Killed(Child);

impl Drop for Killed {
    fn drop(&mut self) {
        // SIGTERM, so that Xvfb removes its lock and socket (kill() is SIGKILL).
        let kill = Command::new("kill")
            .arg(self.0.id().to_string())
            .stderr(Stdio::null())
            .status();
        kill.ok();
        self.0.wait().ok();
    }
}

/// An X server of its own and a home folder for the app's data.
struct Desktop {
    display: String,
    home: PathBuf,
    _xvfb: Killed,
}

impl Desktop {
    /// Starts Xvfb, or `None` (after saying why) without Xvfb or xdotool, unless
    /// SHADING_EXPLORER_REQUIRE_GPU=1 makes that a failure.
    fn start(name: &str) -> Option<Self> {
        let have = |tool: &str| {
            Command::new("which")
                .arg(tool)
                .output()
                .is_ok_and(|o| o.status.success())
        };
        if !(have("Xvfb") && have("xdotool")) {
            assert!(
                !shading_explorer::render::gpu::gpu_required(),
                "SHADING_EXPLORER_REQUIRE_GPU=1 but Xvfb or xdotool is missing"
            );
            eprintln!("skipping the session test: no Xvfb or xdotool");
            return None;
        }
        let mut xvfb = Command::new("Xvfb")
            .args(["-displayfd", "1", "-screen", "0", "1280x800x24", "-nolisten", "tcp"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("Xvfb was found");
        let stdout = xvfb.stdout.take().expect("Xvfb's stdout is piped");
        let xvfb = Killed(xvfb);
        let mut number = String::new();
        std::io::BufRead::read_line(&mut std::io::BufReader::new(stdout), &mut number).expect("Xvfb's display number");
        assert!(!number.trim().is_empty(), "Xvfb exited before it took a display");
        let home = std::env::temp_dir().join(format!("shading-explorer-gui-session-{name}-{}", std::process::id()));
        std::fs::remove_dir_all(&home).ok();
        std::fs::create_dir_all(home.join("xdg")).expect("temp dir");
        Some(Self {
            display: format!(":{}", number.trim()),
            home,
            _xvfb: xvfb,
        })
    }

    /// The app's data folder (eframe's, under this home).
    fn data(&self) -> PathBuf {
        self.home.join(".local/share/shading-explorer")
    }

    /// The app, started in a window on this display.
    fn app(&self) -> Killed {
        let app = Command::new(env!("CARGO_BIN_EXE_shading-explorer"))
            .env("DISPLAY", &self.display)
            .env_remove("WAYLAND_DISPLAY")
            .env_remove("XDG_DATA_HOME")
            .env("XDG_RUNTIME_DIR", self.home.join("xdg"))
            .env("HOME", &self.home)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("the app starts");
        Killed(app)
    }

    /// Runs xdotool on this display (60 s at most) and returns its output.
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

    /// The app's window once it shows (60 s at most), focused.
    fn window(&self) -> String {
        let found = self.xdotool(&["search", "--sync", "--onlyvisible", "--name", "shading-explorer"]);
        let window = found.lines().next().expect("the app's window").to_owned();
        self.xdotool(&["windowfocus", "--sync", &window]);
        window
    }
}

/// Sends `signal` to the app and waits for it to end.
fn stop(app: &mut Killed, signal: &str) {
    let sent = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(app.0.id().to_string())
        .status()
        .expect("kill runs");
    assert!(sent.success());
    app.0.wait().expect("the app ends");
}

/// Makes a FIFO at `path`.
fn mkfifo(path: &Path) {
    std::fs::create_dir_all(path.parent().expect("in a folder")).expect("the data folder");
    let made = Command::new("mkfifo").arg(path).status().expect("mkfifo runs");
    assert!(made.success());
}

#[test]
fn an_edit_survives_sigterm_and_sigint() {
    for signal in ["TERM", "INT"] {
        let Some(desktop) = Desktop::start(signal) else { return };
        let mut app = desktop.app();
        desktop.window();
        // The first frames build the viewport's pipelines; the shortcut needs a running UI.
        std::thread::sleep(Duration::from_secs(5));
        desktop.xdotool(&["key", "m"]);
        // Well past the debounce, well before eframe's 30 s save.
        std::thread::sleep(Duration::from_secs(5));
        stop(&mut app, signal);
        let file = desktop.data().join("session-scene.toml");
        let saved = shading_explorer::scene::load(&file).unwrap_or_else(|e| panic!("SIG{signal}: {e}"));
        assert_eq!(
            saved.model,
            shading_explorer::shading::Model::Blinn,
            "SIG{signal}: the M key's switch from Phong was kept"
        );
        std::fs::remove_dir_all(&desktop.home).ok();
    }
}

#[cfg(unix)]
#[test]
fn a_fifo_in_the_data_folder_neither_hangs_the_start_nor_is_replaced() {
    use std::os::unix::fs::FileTypeExt as _;
    for name in ["app.ron", "session-scene.toml"] {
        let Some(desktop) = Desktop::start(name) else { return };
        let fifo = desktop.data().join(name);
        mkfifo(&fifo);
        let mut app = desktop.app();
        desktop.window();
        desktop.xdotool(&["key", "m"]);
        std::thread::sleep(Duration::from_secs(3));
        stop(&mut app, "TERM");
        let kind = std::fs::metadata(&fifo).expect("still there").file_type();
        assert!(kind.is_fifo(), "{name} is still the FIFO");
        std::fs::remove_dir_all(&desktop.home).ok();
    }
}
