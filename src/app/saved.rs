//! The scene kept between sessions, in a file of our own beside eframe's store: written
//! through `io` (complete and flushed, then renamed), so a full disk never cuts it, and never
//! written over a saved scene that could not be read until the user changes the scene; the
//! unreadable file is kept beside it.

use std::path::{Path, PathBuf};

use crate::scene::Scene;

/// Name of the session's scene file in the app's data folder.
const FILE: &str = "session-scene.toml";
/// Name the unreadable session scene is kept under, beside it.
const UNREADABLE: &str = "session-scene.unreadable.toml";

/// The session's scene file and what is known about it.
#[derive(Debug)]
pub struct SavedScene {
    path: PathBuf,
    /// The file could not be read: leave it until the scene is edited.
    hold: bool,
    /// The text last written (or read), so an unchanged scene is not written again.
    written: Option<String>,
}

impl SavedScene {
    /// The session scene in `dir`, and its text if there is one.
    #[must_use]
    pub fn open(dir: &Path) -> (Self, Option<String>) {
        let path = dir.join(FILE);
        let text = std::fs::read_to_string(&path).ok();
        let saved = Self {
            path,
            hold: false,
            written: text.clone(),
        };
        (saved, text)
    }

    /// The text could not be read as a scene: copies the file beside itself (its name is
    /// returned for the note) and holds every write until the scene is edited.
    pub fn unreadable(&mut self) -> std::io::Result<PathBuf> {
        self.hold = true;
        let aside = self.path.with_file_name(UNREADABLE);
        std::fs::copy(&self.path, &aside)?;
        Ok(aside)
    }

    /// Writes `scene` unless it is what the file holds already, or the file could not be read
    /// and the scene is still the one shown in its place (`edited` false).
    pub fn write(&mut self, scene: &Scene, edited: bool) -> std::io::Result<()> {
        if self.hold && !edited {
            return Ok(());
        }
        let text = scene.to_toml();
        if self.written.as_deref() == Some(text.as_str()) {
            return Ok(());
        }
        if let Some(dir) = self.path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        crate::io::write_atomically(&self.path, text.as_bytes())?;
        self.hold = false;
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

    #[test]
    fn an_unreadable_session_is_kept_until_the_scene_is_edited() {
        let dir = scratch("hold");
        std::fs::write(dir.join(FILE), "model = \"gouraud\"\n").expect("writable");
        let (mut saved, text) = SavedScene::open(&dir);
        assert_eq!(text.as_deref(), Some("model = \"gouraud\"\n"));
        let aside = saved.unreadable().expect("copied aside");
        saved.write(&Scene::default(), false).expect("held");
        assert_eq!(
            std::fs::read_to_string(dir.join(FILE)).expect("there"),
            "model = \"gouraud\"\n",
            "not overwritten"
        );
        let edited = Scene {
            exposure: 2.0,
            ..Scene::default()
        };
        saved.write(&edited, true).expect("written");
        let reread = crate::scene::parse(&std::fs::read_to_string(dir.join(FILE)).expect("there"), "s").expect("valid");
        assert_eq!(reread, edited);
        assert_eq!(
            std::fs::read_to_string(aside).expect("kept"),
            "model = \"gouraud\"\n",
            "the unreadable file stays beside"
        );
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn a_new_session_file_is_made_with_its_folder() {
        let dir = scratch("new").join("nested");
        let (mut saved, text) = SavedScene::open(&dir);
        assert!(text.is_none());
        saved.write(&Scene::default(), false).expect("written");
        assert!(dir.join(FILE).exists());
        std::fs::remove_dir_all(dir.parent().expect("scratch")).ok();
    }
}
