//! Writing files so that nothing already saved is lost: new contents go to a temporary file
//! beside the destination, flushed to disk, and replace it by a rename only when complete.
//! A symbolic link is written through (its target is replaced, the link stays); a device or a
//! pipe (`/dev/null`, a FIFO) is written to directly, never replaced by a file; a directory is
//! refused with a message, and so is a read-only file. A command first checks with
//! [`refuse_same_files`] that no output is one of its inputs or another output. A process
//! that is stopped removes its temporary files with [`remove_temporaries_then`]. Errors name
//! no temporary file: the caller names the destination. The scene files, PNGs and CSVs of the
//! CLI and the app all come here.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// New contents for one path, written completely but not yet in place (see [`stage`]).
pub struct Staged {
    target: Target,
}

enum Target {
    /// A regular file (or none yet): the complete temporary file and where it goes.
    Regular(Temporary, PathBuf),
    /// A device or a pipe, written to directly at commit.
    Special(PathBuf, Vec<u8>),
}

impl Staged {
    /// Puts the contents in place: renames the temporary file over the destination, or writes
    /// a device or pipe.
    pub fn commit(self) -> std::io::Result<()> {
        match self.target {
            Target::Regular(file, path) => file.persist(&path),
            Target::Special(path, bytes) => std::fs::OpenOptions::new().write(true).open(&path)?.write_all(&bytes),
        }
    }
}

/// The temporary files of this process that exist now (see [`remove_temporaries_then`]).
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The list of live temporary files, locked: while it is held, no other thread makes, renames
/// or removes one.
fn live() -> MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Removes every temporary file this process is writing, then runs `then` with no new one
/// made meanwhile: for a process being stopped (Ctrl-C, `kill`), where `then` ends it, so it
/// leaves no `.shading-explorer-*.tmp` behind. The files they were to replace are untouched;
/// one renamed into place already stays.
pub fn remove_temporaries_then<T>(then: impl FnOnce() -> T) -> T {
    let live = live();
    for path in live.iter() {
        std::fs::remove_file(path).ok();
    }
    then()
}

/// A temporary file beside a destination, on the live list from its creation until it is
/// renamed into place or removed.
struct Temporary(Option<tempfile::NamedTempFile>);

impl Temporary {
    /// A new empty file `.shading-explorer-XXXXXX.tmp` in `directory` with `mode` (the umask
    /// applies), listed as live.
    fn create(directory: &Path, mode: u32) -> std::io::Result<Self> {
        let mut live = live();
        // Opened here rather than by tempfile, whose errors name the temporary path.
        let file = tempfile::Builder::new()
            .prefix(".shading-explorer-")
            .suffix(".tmp")
            .make_in(directory, |path| create_new(path, mode))?;
        live.push(file.path().to_path_buf());
        Ok(Self(Some(file)))
    }

    /// The open file, to write to.
    fn file(&mut self) -> &mut std::fs::File {
        self.0
            .as_mut()
            .expect("a temporary holds its file until persisted or dropped")
            .as_file_mut()
    }

    /// Renames the file over `destination` and takes it off the live list (on failure the
    /// file is removed).
    fn persist(self, destination: &Path) -> std::io::Result<()> {
        self.rename(destination, Replace::Yes)
    }

    /// Renames the file to `destination`, which must not exist yet ([`ErrorKind::AlreadyExists`]
    /// if it does), and takes it off the live list (on failure the file is removed).
    ///
    /// [`ErrorKind::AlreadyExists`]: std::io::ErrorKind::AlreadyExists
    fn persist_new(self, destination: &Path) -> std::io::Result<()> {
        self.rename(destination, Replace::No)
    }

    /// Renames the file to `destination`, replacing a file there or not, and takes it off the
    /// live list (on failure the file is removed).
    fn rename(mut self, destination: &Path, replace: Replace) -> std::io::Result<()> {
        let mut live = live();
        let file = self
            .0
            .take()
            .expect("a temporary holds its file until persisted or dropped");
        let path = file.path().to_path_buf();
        let persisted = match replace {
            Replace::Yes => file.persist(destination),
            Replace::No => file.persist_noclobber(destination),
        };
        let persisted = persisted.map(drop).map_err(|e| e.error);
        live.retain(|p| *p != path);
        persisted
    }
}

/// Whether a rename may replace a file at its destination.
enum Replace {
    Yes,
    No,
}

impl Drop for Temporary {
    /// Removes a file not renamed into place and takes it off the live list.
    fn drop(&mut self) {
        if let Some(file) = self.0.take() {
            let mut live = live();
            let path = file.path().to_path_buf();
            drop(file);
            live.retain(|p| *p != path);
        }
    }
}

/// Creates `path`, which must not exist yet, for reading and writing with `mode` (Unix; the
/// umask applies).
#[cfg_attr(not(unix), allow(unused_variables))]
fn create_new(path: &Path, mode: u32) -> std::io::Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true).write(true).create_new(true);
    #[cfg(unix)]
    std::os::unix::fs::OpenOptionsExt::mode(&mut options, mode);
    options.open(path)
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

/// Which file a path names, however it is spelt (`./`, `..`, absolute, through a symbolic or
/// hard link).
#[derive(PartialEq, Eq)]
enum Identity {
    /// An existing file on Unix: its device and inode.
    Existing(u64, u64),
    /// A file not made yet (or any file elsewhere): its canonical directory and name.
    Canonical(PathBuf),
}

/// The file `path` names, or `None` for a device, a pipe or a directory: those are written to
/// directly or refused, never replaced.
fn identity(path: &Path) -> Option<Identity> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => Some(existing(path, &m)),
        Ok(_) => None,
        Err(_) => Some(Identity::Canonical(where_created(path))),
    }
}

/// The identity of the existing regular file at `path`.
#[cfg(unix)]
fn existing(_path: &Path, metadata: &std::fs::Metadata) -> Identity {
    use std::os::unix::fs::MetadataExt as _;
    Identity::Existing(metadata.dev(), metadata.ino())
}

/// The identity of the existing regular file at `path`.
#[cfg(not(unix))]
fn existing(path: &Path, _metadata: &std::fs::Metadata) -> Identity {
    Identity::Canonical(std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()))
}

/// Where a file not there yet would be made: through a dangling link to its target, in its
/// directory resolved (as given when that does not exist either, so the write fails on it).
fn where_created(path: &Path) -> PathBuf {
    let target = resolve(path).unwrap_or_else(|_| path.to_path_buf());
    let (Some(name), Some(directory)) = (target.file_name(), target.parent()) else {
        return target;
    };
    let directory = if directory.as_os_str().is_empty() {
        Path::new(".")
    } else {
        directory
    };
    std::fs::canonicalize(directory).map_or_else(|_| target.clone(), |d| d.join(name))
}

/// A file a command reads or writes, with what names it in messages (`"-o"`, `"the scene"`).
pub type Named<'a> = (&'a str, &'a Path);

/// Refuses, before any work, a command whose output is one of its inputs (the output would
/// replace it) or the same file as another output (one would replace the other), compared as
/// files, not as strings: `./`, `..`, an absolute path, a symbolic or a hard link name the
/// same file. A device or a pipe may be named twice (`/dev/null`): it is written to, not
/// replaced.
pub fn refuse_same_files(inputs: &[Named<'_>], outputs: &[Named<'_>]) -> anyhow::Result<()> {
    let (inputs, outputs) = (identified(inputs), identified(outputs));
    for (k, ((role, path), file)) in outputs.iter().enumerate() {
        if let Some(((input_role, input), _)) = inputs.iter().find(|(_, other)| other == file) {
            anyhow::bail!(
                "{role} {} is the same file as {input_role} {}, which it would replace; give {role} another file",
                path.display(),
                input.display()
            );
        }
        if let Some(((other_role, other), _)) = outputs[..k].iter().find(|(_, other)| other == file) {
            anyhow::bail!(
                "{other_role} {} and {role} {} are the same file, so one would replace the other; give each its own",
                other.display(),
                path.display()
            );
        }
    }
    Ok(())
}

/// `files` with the file each names, leaving out devices, pipes and directories (see
/// [`identity`]).
fn identified<'a>(files: &[Named<'a>]) -> Vec<(Named<'a>, Identity)> {
    files
        .iter()
        .filter_map(|&(role, path)| Some(((role, path), identity(path)?)))
        .collect()
}

/// Whether the existing file at `path` is one the user made read-only: no write permission for
/// anyone (`chmod a-w`, refused even to root, whose shell would overwrite it), or none for this
/// user (refused as the shell's `>` refuses it). Renaming over it would bypass its mode.
fn read_only(path: &Path, metadata: &std::fs::Metadata) -> bool {
    metadata.permissions().readonly()
        || std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .is_err_and(|e| e.kind() == std::io::ErrorKind::PermissionDenied)
}

/// Writes `bytes` for `path` without touching what is there yet: to a temporary file in the
/// destination's directory (with the destination's permissions, or the usual ones for a new
/// file), flushed to disk. Nothing changes at `path` until [`Staged::commit`]. A directory
/// and a read-only file (see [`read_only`]) are refused.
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
    if existing.as_ref().is_some_and(|m| read_only(&target, m)) {
        return Err(std::io::Error::new(
            std::io::ErrorKind::PermissionDenied,
            "it is read-only, so it is not replaced; make it writable (chmod u+w) or give another file",
        ));
    }
    let directory = match target.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
        _ => PathBuf::from("."),
    };
    // The mode a plain create gives (the umask applies), or the file's own.
    #[cfg(unix)]
    let mode = {
        use std::os::unix::fs::PermissionsExt as _;
        existing.as_ref().map_or(0o666, |m| m.permissions().mode() & 0o7777)
    };
    #[cfg(not(unix))]
    let mode = 0o666;
    let mut file = Temporary::create(&directory, mode)?;
    file.file().write_all(bytes)?;
    file.file().sync_all()?;
    Ok(Staged {
        target: Target::Regular(file, target),
    })
}

/// Reads the regular file at `path`, at most `limit` bytes, without ever blocking on it: a
/// FIFO, a device, a socket or a directory is refused from its metadata before it is opened
/// (and again from the open file's, should it have been swapped meanwhile; the open does not
/// wait for a FIFO's writer), and a larger file (or a link to `/dev/zero`) is refused with
/// [`std::io::ErrorKind::FileTooLarge`] after `limit + 1` bytes, so memory stays bounded.
pub fn read_regular(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read as _;
    refuse_special(&std::fs::metadata(path)?)?;
    let file = open_without_waiting(path)?;
    refuse_special(&file.metadata()?)?;
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            format!("it is larger than {limit} bytes"),
        ));
    }
    Ok(bytes)
}

/// Checks, from its metadata only, that `path` is a regular file of at most `limit` bytes or
/// none at all, so whoever reads it next will not wait on a FIFO or read without end: the
/// error says what it is ([`read_regular`]'s messages).
pub fn check_regular(path: &Path, limit: u64) -> std::io::Result<()> {
    let metadata = match std::fs::metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        metadata => metadata?,
    };
    refuse_special(&metadata)?;
    if metadata.len() > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            format!("it is larger than {limit} bytes"),
        ));
    }
    Ok(())
}

/// An error naming what `metadata` describes when it is not a regular file ("it is a FIFO
/// (named pipe), not a file").
fn refuse_special(metadata: &std::fs::Metadata) -> std::io::Result<()> {
    let kind = metadata.file_type();
    if kind.is_file() {
        return Ok(());
    }
    let (error, what) = if kind.is_dir() {
        (std::io::ErrorKind::IsADirectory, "a directory")
    } else {
        (std::io::ErrorKind::InvalidInput, special_kind(kind))
    };
    Err(std::io::Error::new(error, format!("it is {what}, not a file")))
}

/// What a file that is neither a regular file nor a directory is, in words.
#[cfg(unix)]
fn special_kind(kind: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt as _;
    if kind.is_fifo() {
        "a FIFO (named pipe)"
    } else if kind.is_char_device() || kind.is_block_device() {
        "a device"
    } else if kind.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// What a file that is neither a regular file nor a directory is, in words.
#[cfg(not(unix))]
fn special_kind(_kind: std::fs::FileType) -> &'static str {
    "not a regular file"
}

/// Opens `path` for reading without waiting: on Unix with `O_NONBLOCK`, so a FIFO put in
/// place of a checked file opens at once (and is then refused) instead of waiting for a writer.
fn open_without_waiting(path: &Path) -> std::io::Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    std::os::unix::fs::OpenOptionsExt::custom_flags(&mut options, libc::O_NONBLOCK);
    options.open(path)
}

/// Copies the regular file `from` to `to`, which must not exist yet: complete and flushed
/// before it appears under its name, never replacing a file ([`ErrorKind::AlreadyExists`] if
/// `to` exists). For keeping a file aside before its place is written over.
///
/// [`ErrorKind::AlreadyExists`]: std::io::ErrorKind::AlreadyExists
pub fn copy_new(from: &Path, to: &Path) -> std::io::Result<()> {
    refuse_special(&std::fs::metadata(from)?)?;
    let mut source = open_without_waiting(from)?;
    refuse_special(&source.metadata()?)?;
    let directory = match to.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let mut copy = Temporary::create(directory, 0o666)?;
    std::io::copy(&mut source, copy.file())?;
    copy.file().sync_all()?;
    copy.persist_new(to)
}

/// Whether the regular files `a` and `b` hold the same bytes (read a block at a time, so a
/// large file is not read whole).
pub fn same_contents(a: &Path, b: &Path) -> std::io::Result<bool> {
    use std::io::Read as _;
    let open = |path: &Path| -> std::io::Result<std::fs::File> {
        refuse_special(&std::fs::metadata(path)?)?;
        let file = open_without_waiting(path)?;
        refuse_special(&file.metadata()?)?;
        Ok(file)
    };
    let (mut a, mut b) = (open(a)?, open(b)?);
    if a.metadata()?.len() != b.metadata()?.len() {
        return Ok(false);
    }
    let (mut block_a, mut block_b) = (vec![0; 1 << 16], vec![0; 1 << 16]);
    loop {
        let n = a.read(&mut block_a)?;
        if n == 0 {
            return Ok(b.read(&mut block_b[..1])? == 0);
        }
        b.read_exact(&mut block_b[..n])?;
        if block_a[..n] != block_b[..n] {
            return Ok(false);
        }
    }
}

/// An exclusive lock on a file, held until dropped (or the process ends, however it ends).
pub struct Lock {
    /// The open file, which holds the lock.
    _file: std::fs::File,
}

/// Takes an exclusive lock on the regular file `path` (made, empty, if missing), or `None`
/// when another process holds it: one process at a time may own what the lock guards. Unix
/// only (`flock`); elsewhere every call gets the lock.
pub fn try_lock(path: &Path) -> std::io::Result<Option<Lock>> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true).write(true).create(true).truncate(false);
    #[cfg(unix)]
    std::os::unix::fs::OpenOptionsExt::custom_flags(&mut options, libc::O_NONBLOCK);
    let file = options.open(path)?;
    refuse_special(&file.metadata()?)?;
    #[cfg(unix)]
    {
        use std::os::fd::AsRawFd as _;
        // SAFETY: flock on a descriptor this function owns, open until the Lock is dropped.
        if unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) } != 0 {
            let error = std::io::Error::last_os_error();
            if error.kind() == std::io::ErrorKind::WouldBlock {
                return Ok(None);
            }
            return Err(error);
        }
    }
    Ok(Some(Lock { _file: file }))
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

    #[cfg(unix)]
    #[test]
    fn an_output_naming_an_input_or_another_output_is_refused_however_it_is_spelt() {
        let dir = scratch("same-files");
        let scene = dir.join("scene.toml");
        std::fs::write(&scene, "old").expect("writable");
        std::fs::create_dir_all(dir.join("sub")).expect("a subdirectory");
        std::fs::hard_link(&scene, dir.join("hard.toml")).expect("a hard link");
        std::os::unix::fs::symlink(&scene, dir.join("soft.toml")).expect("a link");
        std::os::unix::fs::symlink(dir.join("new.png"), dir.join("dangling.png")).expect("a link");
        // The scene by way of the root, from the current directory: ../../tmp/…/scene.toml.
        let up: PathBuf = std::env::current_dir()
            .expect("a cwd")
            .components()
            .skip(1)
            .map(|_| "..")
            .collect();
        let relative = up.join(scene.strip_prefix("/").expect("an absolute temp dir"));
        let input = [("the scene", scene.as_path())];
        for spelling in [
            dir.join(".").join("scene.toml"),
            dir.join("sub").join("..").join("scene.toml"),
            dir.join("hard.toml"),
            dir.join("soft.toml"),
            relative,
        ] {
            let error = refuse_same_files(&input, &[("-o", &spelling)]).expect_err("the scene itself");
            assert!(error.to_string().contains("is the same file as the scene"), "{error}");
        }
        let (png, dotted) = (dir.join("new.png"), dir.join("sub").join("..").join("new.png"));
        let error = refuse_same_files(&input, &[("-o", &png), ("--csv", &dotted)]).expect_err("one new file");
        assert!(error.to_string().contains("are the same file"), "{error}");
        let error = refuse_same_files(&[], &[("-o", &png), ("--csv", &dir.join("dangling.png"))])
            .expect_err("a dangling link names its target");
        assert!(error.to_string().contains("--csv"), "{error}");
        let null = Path::new("/dev/null");
        refuse_same_files(&input, &[("-o", &png), ("--csv", &dir.join("c.csv"))]).expect("different files");
        refuse_same_files(&input, &[("-o", null), ("--csv", null)]).expect("a device is written to, not replaced");
        assert_eq!(std::fs::read_to_string(&scene).expect("readable"), "old");
        std::fs::remove_dir_all(dir).ok();
    }

    #[cfg(unix)]
    #[test]
    fn a_read_only_file_is_not_replaced_even_for_root() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = scratch("read-only");
        let path = dir.join("kept.png");
        std::fs::write(&path, "old").expect("writable");
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o444)).expect("chmod");
        let error = write_atomically(&path, b"new").expect_err("read-only");
        assert_eq!(error.kind(), std::io::ErrorKind::PermissionDenied);
        assert!(
            cannot_write(&path, &error)
                .to_string()
                .contains("kept.png: it is read-only"),
            "{error}"
        );
        assert_eq!(std::fs::read_to_string(&path).expect("readable"), "old");
        assert_eq!(
            std::fs::read_dir(&dir).expect("listable").count(),
            1,
            "no temporary left"
        );
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn a_failed_write_names_the_destination_not_the_temporary_file() {
        let dir = scratch("failed");
        let not_a_directory = dir.join("file");
        std::fs::write(&not_a_directory, "").expect("writable");
        for path in [dir.join("missing").join("out.png"), not_a_directory.join("out.png")] {
            let error = write_atomically(&path, b"new").expect_err("no such directory");
            let message = cannot_write(&path, &error).to_string();
            assert!(
                message.starts_with(&format!("cannot write {}: ", path.display())),
                "{message}"
            );
            assert!(
                !message.contains(".shading-explorer-") && !message.contains(".tmp"),
                "{message}"
            );
        }
        std::fs::remove_dir_all(dir).ok();
    }
}
