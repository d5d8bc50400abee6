//! The scene kept between sessions, in a file of our own beside eframe's store: written
//! through `io` (complete and flushed, then renamed), so a full disk never cuts it; written
//! soon after each edit ([`SavedScene::pending`]), so a `kill` loses at most the last second;
//! read as a scene file is (a regular file, at most its size limit). A file that cannot be
//! read is never written over unnoticed: it is copied aside under a name of its own and
//! left until the scene is edited, or where it cannot be copied (a FIFO, a device, a
//! directory, no permission) never written at all, and a note says so. One window at a time
//! owns the session (a lock beside it): a second one on the same data folder keeps nothing and
//! says so, so neither discards the other's edits.

use std::path::{Path, PathBuf};

use crate::scene::Scene;

/// Name of the session's scene file in the app's data folder.
const FILE: &str = "session-scene.toml";
/// Name the unreadable session scene is kept under, beside it (`-2`, `-3`... after it when
/// an earlier one is kept there with other contents).
const UNREADABLE: &str = "session-scene.unreadable";
/// How many unreadable session files are kept aside at most.
const MAX_ASIDE: usize = 100;
/// Name of the lock that one window holds while it owns the session file.
const LOCK: &str = "session-scene.lock";
/// Seconds without a change after which an edit is written (egui's clock).
pub const SETTLE_SECONDS: f64 = 1.0;

/// The session's scene file and what is known about it.
pub struct SavedScene {
    path: PathBuf,
    keep: Keep,
    /// The text last written (or read), so an unchanged scene is not written again.
    written: Option<String>,
    /// The scene last seen by [`SavedScene::pending`] and when it changed, while unwritten.
    seen: Option<(Scene, f64, bool)>,
    /// Held while this window owns the session file.
    _lock: Option<crate::io::Lock>,
}

/// When the session file may be written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Keep {
    /// Whenever the scene changes.
    Always,
    /// Once the scene is edited: the file could not be read and is kept aside.
    AfterAnEdit,
    /// Never: the file could not be kept aside, or another window owns it.
    Never,
}

/// What the session file gave at start.
#[derive(Debug, Default)]
pub struct Restored {
    /// The last session's scene, when the file holds one that reads.
    pub scene: Option<Scene>,
    /// What the user is told: why the file could not be read and where it is kept, or that
    /// another window owns the session.
    pub note: Option<String>,
}

impl SavedScene {
    /// The session scene in `dir`: takes its lock and reads it (see the module doc).
    #[must_use]
    pub fn open(dir: &Path) -> (Self, Restored) {
        let lock = std::fs::create_dir_all(dir).and_then(|()| crate::io::try_lock(&dir.join(LOCK)));
        let mut saved = Self {
            path: dir.join(FILE),
            keep: Keep::Always,
            written: None,
            seen: None,
            _lock: None,
        };
        let mut restored = Restored::default();
        match lock {
            Ok(Some(lock)) => saved._lock = Some(lock),
            Ok(None) => {
                saved.keep = Keep::Never;
                restored.note = Some(format!(
                    "another shading-explorer window has the session in {}, so this one's scene is not kept for the next session (save it to a file to keep it)",
                    dir.display()
                ));
            }
            // No lock can be made there (a read-only folder): writing will say why it fails.
            Err(_) => {}
        }
        match saved.read() {
            Ok(scene) => restored.scene = scene,
            Err(why) => {
                let note = saved.unreadable(&why);
                restored.note = Some(restored.note.map_or_else(|| note.clone(), |n| format!("{n}; {note}")));
            }
        }
        (saved, restored)
    }

    /// The scene in the file, `None` when there is no file; `Err` says why it cannot be read.
    fn read(&mut self) -> Result<Option<Scene>, String> {
        if std::fs::metadata(&self.path).is_err_and(|e| e.kind() == std::io::ErrorKind::NotFound) {
            return Ok(None);
        }
        let scene = crate::scene::load(&self.path).map_err(|e| e.to_string())?;
        self.written = Some(scene.to_toml());
        Ok(Some(scene))
    }

    /// The file could not be read (`why`): copies it aside and holds every write until the
    /// scene is edited, or where no copy can be made never writes it. Returns the note.
    fn unreadable(&mut self, why: &str) -> String {
        let note = format!("the last session's scene could not be read ({why})");
        match self.keep_aside() {
            Ok(aside) => {
                if self.keep == Keep::Always {
                    self.keep = Keep::AfterAnEdit;
                }
                format!(
                    "{note}; the unreadable file is kept as {}, and the session file is written again once the scene is edited",
                    aside.display()
                )
            }
            Err(e) => {
                self.keep = Keep::Never;
                format!(
                    "{note}; it cannot be copied aside ({e}), so it is left as it is and this session's scene is not kept"
                )
            }
        }
    }

    /// Copies the file to the first free name beside it (or finds a copy kept earlier with
    /// the same contents), and returns that name.
    fn keep_aside(&self) -> std::io::Result<PathBuf> {
        for n in 1..=MAX_ASIDE {
            let name = if n == 1 {
                format!("{UNREADABLE}.toml")
            } else {
                format!("{UNREADABLE}-{n}.toml")
            };
            let aside = self.path.with_file_name(name);
            match crate::io::copy_new(&self.path, &aside) {
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    if crate::io::same_contents(&self.path, &aside).unwrap_or(false) {
                        return Ok(aside);
                    }
                }
                copied => return copied.map(|()| aside),
            }
        }
        Err(std::io::Error::other(format!(
            "{MAX_ASIDE} unreadable session files are kept beside it already"
        )))
    }

    /// Follows the scene on show at egui time `now`: how long until it should be written
    /// ([`SETTLE_SECONDS`] after its last change; zero: now), or `None` with nothing to write.
    pub fn pending(&mut self, scene: &Scene, now: f64) -> Option<f64> {
        match &mut self.seen {
            Some((seen, since, waiting)) if seen != scene => {
                seen.clone_from(scene);
                (*since, *waiting) = (now, true);
            }
            Some(_) => {}
            None => self.seen = Some((scene.clone(), now, false)),
        }
        let (_, since, waiting) = self.seen.as_mut().expect("set above");
        if !*waiting {
            return None;
        }
        let left = (*since + SETTLE_SECONDS - now).max(0.0);
        *waiting = left > 0.0;
        Some(left)
    }

    /// Writes `scene` unless it is what the file holds already, or the file is held (see
    /// [`Keep`]; `edited`: the scene is no longer the one shown in the unreadable file's place).
    pub fn write(&mut self, scene: &Scene, edited: bool) -> std::io::Result<()> {
        match self.keep {
            Keep::Never => return Ok(()),
            Keep::AfterAnEdit if !edited => return Ok(()),
            _ => {}
        }
        let text = scene.to_toml();
        if self.written.as_deref() == Some(text.as_str()) {
            return Ok(());
        }
        if let Some(dir) = self.path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        crate::io::write_atomically(&self.path, text.as_bytes())?;
        self.keep = Keep::Always;
        self.written = Some(text);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("shading-explorer-saved-{name}-{}", std::process::id()));
        std::fs::remove_dir_all(&dir).ok();
        std::fs::create_dir_all(&dir).expect("temp dir");
        dir
    }

    fn edited() -> Scene {
        Scene {
            exposure: 2.0,
            ..Scene::default()
        }
    }

    /// Opens the session in `dir` on a thread of its own, failing if that takes 10 s (a FIFO
    /// read would wait for a writer forever).
    fn open_within(dir: &Path) -> (SavedScene, Restored) {
        let (send, receive) = std::sync::mpsc::channel();
        let dir = dir.to_path_buf();
        std::thread::spawn(move || send.send(SavedScene::open(&dir)).ok());
        receive
            .recv_timeout(std::time::Duration::from_secs(10))
            .expect("opening the session does not wait")
    }

    #[test]
    fn an_unreadable_session_is_kept_until_the_scene_is_edited() {
        let dir = scratch("hold");
        std::fs::write(dir.join(FILE), "model = \"gouraud\"\n").expect("writable");
        let (mut saved, restored) = SavedScene::open(&dir);
        assert!(restored.scene.is_none());
        let note = restored.note.expect("a note");
        let aside = dir.join("session-scene.unreadable.toml");
        assert!(
            note.contains("gouraud") && note.contains(&format!("kept as {}", aside.display())),
            "{note}"
        );
        saved.write(&Scene::default(), false).expect("held");
        assert_eq!(
            std::fs::read_to_string(dir.join(FILE)).expect("there"),
            "model = \"gouraud\"\n",
            "not overwritten"
        );
        saved.write(&edited(), true).expect("written");
        let reread = crate::scene::load(&dir.join(FILE)).expect("valid");
        assert_eq!(reread, edited());
        assert_eq!(
            std::fs::read_to_string(aside).expect("kept"),
            "model = \"gouraud\"\n",
            "the unreadable file stays beside"
        );
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn a_bad_byte_or_a_file_past_the_limit_is_copied_aside_not_lost() {
        let big = format!("# {}\n", "x".repeat(2 << 20));
        for (name, bytes, why) in [
            ("byte", b"model = \"caf\xe9\"\n".to_vec(), "byte 13 is not UTF-8"),
            ("large", big.into_bytes(), "larger than 1 MB"),
        ] {
            let dir = scratch(name);
            std::fs::write(dir.join(FILE), &bytes).expect("writable");
            let (mut saved, restored) = SavedScene::open(&dir);
            let note = restored.note.expect("a note");
            assert!(note.contains(why) && note.contains("kept as"), "{note}");
            saved.write(&Scene::default(), false).expect("held");
            assert_eq!(std::fs::read(dir.join(FILE)).expect("there"), bytes, "{name}: held");
            saved.write(&edited(), true).expect("written");
            let aside = std::fs::read(dir.join("session-scene.unreadable.toml")).expect("kept");
            assert_eq!(aside, bytes, "{name}: the copy is whole");
            std::fs::remove_dir_all(dir).ok();
        }
    }

    #[test]
    fn an_earlier_unreadable_copy_is_never_replaced() {
        let dir = scratch("earlier");
        let first = dir.join("session-scene.unreadable.toml");
        std::fs::write(&first, "kept from before").expect("writable");
        std::fs::write(dir.join(FILE), "model = 1\n").expect("writable");
        let (saved, restored) = SavedScene::open(&dir);
        let second = dir.join("session-scene.unreadable-2.toml");
        assert!(restored.note.expect("a note").contains(&second.display().to_string()));
        assert_eq!(std::fs::read_to_string(&first).expect("kept"), "kept from before");
        assert_eq!(std::fs::read_to_string(&second).expect("kept"), "model = 1\n");
        drop(saved);
        // The same unreadable file at the next start is not copied again.
        let (_saved, restored) = SavedScene::open(&dir);
        assert!(restored.note.expect("a note").contains(&second.display().to_string()));
        assert!(!dir.join("session-scene.unreadable-3.toml").exists());
        std::fs::remove_dir_all(dir).ok();
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_a_device_or_a_directory_as_the_session_is_refused_at_once_and_never_written() {
        use std::os::unix::fs::FileTypeExt as _;
        for (name, what) in [
            ("fifo", "it is a FIFO (named pipe), not a file"),
            ("zero", "it is a device, not a file"),
            ("directory", "it is a directory, not a file"),
        ] {
            let dir = scratch(name);
            let file = dir.join(FILE);
            match name {
                "fifo" => assert!(
                    std::process::Command::new("mkfifo")
                        .arg(&file)
                        .status()
                        .expect("mkfifo runs")
                        .success()
                ),
                "zero" => std::os::unix::fs::symlink("/dev/zero", &file).expect("a link"),
                _ => std::fs::create_dir(&file).expect("a directory"),
            }
            let kind = || std::fs::metadata(&file).expect("there").file_type();
            let before = kind();
            let (mut saved, restored) = open_within(&dir);
            let note = restored.note.expect("a note");
            assert!(note.contains(what) && note.contains("is not kept"), "{note}");
            saved.write(&edited(), true).expect("nothing written");
            assert_eq!(kind(), before, "{name}: left as it is");
            assert!(kind().is_fifo() == (name == "fifo"));
            std::fs::remove_dir_all(dir).ok();
        }
    }

    #[cfg(unix)]
    #[test]
    fn a_session_without_read_permission_is_left_as_it_is_and_never_written() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = scratch("permission");
        let file = dir.join(FILE);
        std::fs::write(&file, "model = \"phong\"\n").expect("writable");
        std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o200)).expect("chmod");
        if std::fs::read(&file).is_ok() {
            std::fs::remove_dir_all(dir).ok();
            return eprintln!("skipping: this user (root) reads a file without read permission");
        }
        let (mut saved, restored) = SavedScene::open(&dir);
        let note = restored.note.expect("a note");
        assert!(
            note.contains("Permission denied") && note.contains("is not kept"),
            "{note}"
        );
        saved.write(&edited(), true).expect("nothing written");
        std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o600)).expect("chmod");
        assert_eq!(std::fs::read_to_string(&file).expect("there"), "model = \"phong\"\n");
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn a_second_window_on_the_same_folder_keeps_nothing_and_says_so() {
        let dir = scratch("second");
        let (mut first, restored) = SavedScene::open(&dir);
        assert!(restored.note.is_none(), "{:?}", restored.note);
        let (mut second, restored) = SavedScene::open(&dir);
        let note = restored.note.expect("a note");
        assert!(note.contains("another shading-explorer window"), "{note}");
        first.write(&edited(), true).expect("written");
        second.write(&Scene::default(), true).expect("nothing written");
        assert_eq!(crate::scene::load(&dir.join(FILE)).expect("valid"), edited());
        drop((first, second));
        let (_third, restored) = SavedScene::open(&dir);
        assert_eq!(
            restored.scene,
            Some(edited()),
            "the lock is free once the first has gone"
        );
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn an_edit_is_due_a_second_after_the_scene_last_changed() {
        let dir = scratch("pending");
        let (mut saved, _) = SavedScene::open(&dir);
        assert_eq!(saved.pending(&Scene::default(), 0.0), None, "the scene at start");
        assert_eq!(saved.pending(&edited(), 1.0), Some(SETTLE_SECONDS));
        let dragged = Scene {
            exposure: 3.0,
            ..Scene::default()
        };
        assert_eq!(
            saved.pending(&dragged, 1.5),
            Some(SETTLE_SECONDS),
            "each change waits anew"
        );
        assert_eq!(saved.pending(&dragged, 2.0), Some(0.5));
        assert_eq!(saved.pending(&dragged, 2.5), Some(0.0), "due");
        assert_eq!(saved.pending(&dragged, 3.0), None, "once");
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn a_new_session_file_is_made_with_its_folder() {
        let dir = scratch("new").join("nested");
        let (mut saved, restored) = SavedScene::open(&dir);
        assert!(restored.scene.is_none() && restored.note.is_none());
        saved.write(&Scene::default(), false).expect("written");
        assert!(dir.join(FILE).exists());
        std::fs::remove_dir_all(dir.parent().expect("scratch")).ok();
    }
}
