//! Native Open and Save dialogs (rfd: the XDG desktop portal, or zenity where there is none),
//! each on a thread of its own so the window keeps drawing while it is open. Where neither
//! exists the buttons say so and the file box (or a file dropped on the window) is the way in.

use std::path::{Path, PathBuf};
use std::sync::mpsc;

/// What the chosen file is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// Load it.
    Open,
    /// Save the scene to it.
    Save,
}

/// The dialog on screen, if any, and the answer it will send.
#[derive(Default)]
pub struct FileDialogs {
    waiting: Option<(Purpose, mpsc::Receiver<Option<PathBuf>>)>,
}

/// Whether a dialog can be shown here: a D-Bus session (where the portal lives) or zenity on
/// the PATH.
#[must_use]
pub fn available() -> bool {
    let session = std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some_and(|s| !s.is_empty());
    let zenity = std::env::var_os("PATH")
        .is_some_and(|path| std::env::split_paths(&path).any(|dir| dir.join("zenity").is_file()));
    session || zenity
}

/// The native dialog for `purpose`, starting in the folder of `current` (scene files only).
fn native_dialog(purpose: Purpose, current: &Path) -> Option<PathBuf> {
    let mut dialog = rfd::FileDialog::new().add_filter("scene", &["toml"]);
    // A bare file name lies in the working folder; the dialogs want an absolute one.
    let folder = current
        .parent()
        .map(|f| if f.as_os_str().is_empty() { Path::new(".") } else { f });
    if let Some(folder) = folder.and_then(|f| f.canonicalize().ok()) {
        dialog = dialog.set_directory(folder);
    }
    match purpose {
        Purpose::Open => dialog.set_title("Open a scene").pick_file(),
        Purpose::Save => {
            let name = current
                .file_name()
                .map_or_else(|| "scene.toml".into(), |n| n.to_string_lossy().into_owned());
            dialog.set_title("Save the scene").set_file_name(name).save_file()
        }
    }
}

impl FileDialogs {
    /// Opens the native dialog for `purpose` (see [`FileDialogs::ask`]).
    pub fn open(&mut self, purpose: Purpose, current: PathBuf, ctx: &egui::Context) {
        self.ask(purpose, ctx, move || native_dialog(purpose, &current));
    }

    /// Runs `choose` on a thread of its own (a dialog blocks until it is answered); the answer
    /// comes from [`FileDialogs::answer`] once it is there. Ignored while a dialog is open.
    pub fn ask(
        &mut self,
        purpose: Purpose,
        ctx: &egui::Context,
        choose: impl FnOnce() -> Option<PathBuf> + Send + 'static,
    ) {
        if self.is_open() {
            return;
        }
        let (send, receive) = mpsc::channel();
        let ctx = ctx.clone();
        std::thread::spawn(move || {
            send.send(choose()).ok();
            ctx.request_repaint();
        });
        self.waiting = Some((purpose, receive));
    }

    /// Whether a dialog is on screen.
    #[must_use]
    pub fn is_open(&self) -> bool {
        self.waiting.is_some()
    }

    /// The dialog's answer once it has come: the purpose and the file chosen, or `None` inside
    /// when it was cancelled (or could not be shown).
    pub fn answer(&mut self) -> Option<(Purpose, Option<PathBuf>)> {
        let (purpose, receive) = self.waiting.as_ref()?;
        let answer = match receive.try_recv() {
            Ok(answer) => answer,
            Err(mpsc::TryRecvError::Empty) => return None,
            Err(mpsc::TryRecvError::Disconnected) => None,
        };
        let purpose = *purpose;
        self.waiting = None;
        Some((purpose, answer))
    }
}
