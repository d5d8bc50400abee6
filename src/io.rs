//! Writing files so that nothing already saved is lost: new contents go to a temporary file
//! beside the destination, flushed to disk, and replace it by a rename only when complete.
//! A symbolic link is written through (its target is replaced, the link stays); a device or a
//! pipe (`/dev/null`, a FIFO) is written to directly, never replaced by a file; a directory is
//! refused with a message. The scene files, PNGs and CSVs of the CLI and the app all come here.

use std::io::Write as _;
use std::path::{Path, PathBuf};

/// New contents for one path, written completely but not yet in place (see [`stage`]).
pub struct Staged {
    target: Target,
}

enum Target {
    /// A regular file (or none yet): the complete temporary file and where it goes.
    Regular(tempfile::NamedTempFile, PathBuf),
    /// A device or a pipe, written to directly at commit.
    Special(PathBuf, Vec<u8>),
}

impl Staged {
    /// The path the contents will land at (a link's target, not the link).
    #[must_use]
    pub fn destination(&self) -> &Path {
        match &self.target {
            Target::Regular(_, path) | Target::Special(path, _) => path,
        }
    }

    /// Puts the contents in place: renames the temporary file over the destination, or writes
    /// a device or pipe.
    pub fn commit(self) -> std::io::Result<()> {
        match self.target {
            Target::Regular(file, path) => file.persist(&path).map(drop).map_err(|e| e.error),
            Target::Special(path, bytes) => std::fs::OpenOptions::new().write(true).open(&path)?.write_all(&bytes),
        }
    }
}

/// Where writing to `path` must land: through a symbolic link (even a dangling one) to its
/// target.
fn resolve(path: &Path) -> std::io::Result<PathBuf> {
    let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    if !is_link {
        return Ok(path.to_path_buf());
    }
    match std::fs::canonicalize(path) {
        Ok(real) => Ok(real),
        Err(_) => {
            let link = std::fs::read_link(path)?;
            Ok(path.parent().map_or_else(|| link.clone(), |dir| dir.join(&link)))
        }
    }
}

/// Writes `bytes` for `path` without touching what is there yet: to a temporary file in the
/// destination's directory (with the destination's permissions, or the usual ones for a new
/// file), flushed to disk. Nothing changes at `path` until [`Staged::commit`].
pub fn stage(path: &Path, bytes: &[u8]) -> std::io::Result<Staged> {
    let target = resolve(path)?;
    let existing = std::fs::metadata(&target).ok();
    if existing.as_ref().is_some_and(std::fs::Metadata::is_dir) {
        return Err(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "it is a directory; give a file name",
        ));
    }
    if existing.as_ref().is_some_and(|m| !m.is_file()) {
        return Ok(Staged {
            target: Target::Special(target, bytes.to_vec()),
        });
    }
    let directory = match target.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".shading-explorer-").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        // The mode a plain create gives (the umask applies), or the file's own.
        let mode = existing.as_ref().map_or(0o666, |m| m.permissions().mode() & 0o7777);
        builder.permissions(std::fs::Permissions::from_mode(mode));
    }
    let mut file = builder.tempfile_in(directory)?;
    // On the file itself: tempfile's own writer names its temporary path in the error, which
    // means nothing to the user (the error names the destination).
    file.as_file_mut().write_all(bytes)?;
    file.as_file().sync_all()?;
    Ok(Staged {
        target: Target::Regular(file, target),
    })
}

/// Writes `bytes` to `path` through a temporary file and a rename (see the module doc).
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    stage(path, bytes)?.commit()
}

/// `image` encoded as PNG.
pub fn png_bytes(image: &image::RgbaImage) -> anyhow::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .map_err(|e| anyhow::anyhow!("cannot encode the PNG: {e}"))?;
    Ok(bytes)
}

/// Encodes `image` as PNG and writes it to `path` (see [`write_atomically`]); the error names
/// the path.
pub fn write_png(image: &image::RgbaImage, path: &Path) -> anyhow::Result<()> {
    write_atomically(path, &png_bytes(image)?).map_err(|e| cannot_write(path, &e))
}

/// "cannot write PATH: why".
#[must_use]
pub fn cannot_write(path: &Path, e: &std::io::Error) -> anyhow::Error {
    anyhow::anyhow!("cannot write {}: {e}", path.display())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("shading-explorer-io-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        dir
    }

    #[test]
    fn a_write_replaces_a_file_and_leaves_no_temporary_behind() {
        let dir = scratch("plain");
        let path = dir.join("scene.toml");
        std::fs::write(&path, "old").expect("writable");
        write_atomically(&path, b"new").expect("written");
        assert_eq!(std::fs::read_to_string(&path).expect("readable"), "new");
        assert_eq!(
            std::fs::read_dir(&dir).expect("listable").count(),
            1,
            "no temporary left"
        );
        std::fs::remove_dir_all(dir).ok();
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_written_through_and_stays_a_link() {
        let dir = scratch("link");
        let (target, link) = (dir.join("real.png"), dir.join("link.png"));
        std::fs::write(&target, "old").expect("writable");
        std::os::unix::fs::symlink(&target, &link).expect("a link");
        write_atomically(&link, b"new").expect("written");
        assert!(
            std::fs::symlink_metadata(&link)
                .expect("there")
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&target).expect("readable"), "new");
        std::fs::remove_dir_all(dir).ok();
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_written_to_not_replaced_and_a_directory_is_refused() {
        let null = Path::new("/dev/null");
        if null.exists() {
            let staged = stage(null, b"anything").expect("staged");
            assert_eq!(staged.destination(), null);
            staged.commit().expect("/dev/null takes anything");
            let kind = std::fs::metadata(null).expect("still there").file_type();
            use std::os::unix::fs::FileTypeExt as _;
            assert!(kind.is_char_device(), "/dev/null is still a device");
        }
        let dir = scratch("directory");
        let error = write_atomically(&dir, b"x").expect_err("a directory is not a file");
        assert!(error.to_string().contains("is a directory"), "{error}");
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn nothing_changes_until_commit() {
        let dir = scratch("staged");
        let path = dir.join("chart.png");
        std::fs::write(&path, "old").expect("writable");
        let staged = stage(&path, b"new").expect("staged");
        assert_eq!(std::fs::read_to_string(&path).expect("readable"), "old");
        drop(staged);
        assert_eq!(
            std::fs::read_to_string(&path).expect("readable"),
            "old",
            "a dropped stage changes nothing"
        );
        assert_eq!(
            std::fs::read_dir(&dir).expect("listable").count(),
            1,
            "and removes its temporary"
        );
        std::fs::remove_dir_all(dir).ok();
    }
}
