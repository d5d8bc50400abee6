//! Reading and writing scene files, with errors that point at the file, line, column and field.

use std::ops::Range;
use std::path::Path;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::{FieldError, Scene};

/// Why a scene could not be read: where, which field, and what is allowed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct SceneError {
    /// The file (or a name such as `<built-in>`).
    pub file: String,
    /// 1-based line and column of the offending text, when known.
    pub location: Option<(usize, usize)>,
    /// Field path such as `objects[1].material.shininess`, when known.
    pub path: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some((line, column)) = self.location {
            write!(f, ":{line}:{column}")?;
        }
        if let Some(path) = &self.path {
            write!(f, ": {path}")?;
        }
        write!(f, ": {}", self.message)
    }
}

/// Largest scene file read, in bytes: the largest shipped scene is under 4 kB, and a larger
/// file (or `/dev/zero`) is refused before it is parsed.
pub const MAX_SCENE_BYTES: u64 = 1 << 20;

/// Reads and validates the scene file at `path` (a regular file of at most
/// [`MAX_SCENE_BYTES`], UTF-8; a FIFO, a device or a directory is refused at once).
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let file = path.display().to_string();
    let error = |location: Option<(usize, usize)>, message: String| SceneError {
        file: file.clone(),
        location,
        path: None,
        message,
    };
    let bytes = crate::io::read_regular(path, MAX_SCENE_BYTES).map_err(|e| {
        let message = if e.kind() == std::io::ErrorKind::FileTooLarge {
            format!(
                "the file is larger than {} MB, the limit for a scene file",
                MAX_SCENE_BYTES >> 20
            )
        } else {
            format!("cannot read the file: {e}")
        };
        error(None, message)
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let valid = std::str::from_utf8(valid).expect("valid_up_to ends a valid prefix");
        let at = line_column(valid, valid.len());
        error(
            Some(at),
            format!(
                "byte {} is not UTF-8 text (a scene file is UTF-8 TOML)",
                valid.len() + 1
            ),
        )
    })?;
    parse(&text, &file)
}

/// Parses and validates scene text; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<Scene, SceneError> {
    let error = |span: Option<Range<usize>>, path: Option<String>, message: String| SceneError {
        file: file.to_owned(),
        location: span.map(|s| line_column(text, s.start)),
        path: path.map(|p| shortened(&p)),
        message,
    };
    let tree = DeTable::parse(text).map_err(|e| {
        let mut message = e.message().to_owned();
        if let Some(key) = e
            .span()
            .and_then(|s| text.get(s))
            .filter(|_| message == "duplicate key")
        {
            message = format!("duplicate key `{}`: each key may appear once in a table", key.trim());
        }
        error(e.span(), None, shorten_quoted(&message, SERDE_QUOTES))
    })?;
    check_table_kinds(tree.get_ref()).map_err(|(span, path, message)| error(Some(span), Some(path), message))?;
    let scene: Scene = toml::from_str(text).map_err(|e| {
        let path = e
            .span()
            .and_then(|s| path_at(tree.get_ref(), s.start))
            .filter(|p| !p.is_empty());
        error(e.span(), path, shorten_quoted(e.message().trim(), SERDE_QUOTES))
    })?;
    scene.validate().map_err(|e| {
        let message = as_written(text, tree.get_ref(), &e);
        error(span_of(tree.get_ref(), &e.path), Some(e.path), message)
    })?;
    Ok(scene)
}

/// Writes `scene` to `path` through a temporary file and a rename, so a failed write never
/// leaves a half-written file where a good one was.
pub fn save(scene: &Scene, path: &Path) -> std::io::Result<()> {
    crate::io::write_atomically(path, scene.to_toml().as_bytes())
}

/// Most characters of a bad value a message quotes; a longer one is cut in the middle.
const MAX_QUOTE: usize = 100;
/// The marks toml's and serde's messages quote the file's text between.
const SERDE_QUOTES: &[char] = &['`', '"'];
/// Characters kept from the end of a value cut by [`shortened`].
const QUOTE_TAIL: usize = 20;

/// `text` as a message quotes it: whole up to [`MAX_QUOTE`] characters, otherwise its start
/// and end around a "…", so a megabyte of bad value is not echoed back whole.
#[must_use]
pub fn shortened(text: &str) -> String {
    let count = text.chars().count();
    if count <= MAX_QUOTE {
        return text.to_owned();
    }
    let head: String = text.chars().take(MAX_QUOTE - QUOTE_TAIL - 1).collect();
    let tail: String = text.chars().skip(count - QUOTE_TAIL).collect();
    format!("{head}…{tail}")
}

/// `message` with every part between two of the same `marks` [`shortened`]: toml's and
/// serde's messages (`…`, "…") and clap's ('…') quote the text they were given whole.
#[must_use]
pub fn shorten_quoted(message: &str, marks: &[char]) -> String {
    let mut out = String::new();
    let mut quoted: Option<(char, String)> = None;
    for c in message.chars() {
        match &mut quoted {
            Some((open, part)) if c == *open => {
                out.push_str(&shortened(part));
                out.push(c);
                quoted = None;
            }
            Some((_, part)) => part.push(c),
            None => {
                out.push(c);
                if marks.contains(&c) {
                    quoted = Some((c, String::new()));
                }
            }
        }
    }
    if let Some((_, part)) = quoted {
        out.push_str(&shortened(&part));
    }
    out
}

/// The top-level keys that are one table (`[camera]`) and those that are lists of tables
/// (`[[lights]]`): a file that writes one as the other gets a message saying which to write.
fn check_table_kinds(root: &DeTable<'_>) -> Result<(), (Range<usize>, String, String)> {
    for (key, value) in root {
        let name = key.get_ref().as_ref();
        let span = key.span();
        match (name, value.get_ref()) {
            ("camera" | "terms", DeValue::Array(_)) => {
                return Err((
                    span,
                    name.to_owned(),
                    format!("is one table: write [{name}], not [[{name}]]"),
                ));
            }
            ("lights" | "objects", DeValue::Table(_)) => {
                return Err((
                    span,
                    name.to_owned(),
                    format!("is a list: write [[{name}]] once for each entry, not [{name}]"),
                ));
            }
            _ => {}
        }
    }
    Ok(())
}

/// 1-based line and column (in characters) of byte offset `at`.
fn line_column(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The item of a table or array that `step` names.
fn child<'t, 'i>(value: &'t DeValue<'i>, step: &PathStep<'_>) -> Option<&'t Spanned<DeValue<'i>>> {
    match (value, step) {
        (DeValue::Table(table), PathStep::Key(key)) => {
            table.iter().find(|(k, _)| k.get_ref().as_ref() == *key).map(|(_, v)| v)
        }
        (DeValue::Array(array), PathStep::Index(i)) => array.get(*i),
        _ => None,
    }
}

/// The message of `error` with its number as the file writes it: `1e308` read as an f32 is
/// infinite and `5e-324` is 0, so the value as parsed would misquote the file.
fn as_written(text: &str, root: &DeTable<'_>, error: &FieldError) -> String {
    let Some((shown, component)) = &error.number else {
        return error.message.clone();
    };
    let written = node_at(root, &error.path)
        .and_then(|node| match component {
            Some(k) => child(node.get_ref(), &PathStep::Index(*k)),
            None => Some(node),
        })
        .filter(|node| matches!(node.get_ref(), DeValue::Integer(_) | DeValue::Float(_)))
        .and_then(|node| text.get(node.span()));
    match written {
        Some(written) => error.message.replacen(shown.as_str(), &shortened(written.trim()), 1),
        None => error.message.clone(),
    }
}

/// The node at exactly `path` in the file, if every step of it is there.
fn node_at<'t, 'i>(root: &'t DeTable<'i>, path: &str) -> Option<&'t Spanned<DeValue<'i>>> {
    let steps = field_path(path).ok()?;
    let (PathStep::Key(first), rest) = steps.split_first()? else {
        return None;
    };
    let mut node = root
        .iter()
        .find(|(k, _)| k.get_ref().as_ref() == *first)
        .map(|(_, v)| v)?;
    for step in rest {
        node = child(node.get_ref(), step)?;
    }
    Some(node)
}

/// Span of the deepest part of `path` present in the file (a default-filled field has none).
fn span_of(root: &DeTable<'_>, path: &str) -> Option<Range<usize>> {
    // The paths come from serde's errors, so they are well formed.
    let steps = field_path(path).ok()?;
    let (PathStep::Key(first), rest) = steps.split_first()? else {
        return None;
    };
    let mut node = root
        .iter()
        .find(|(k, _)| k.get_ref().as_ref() == *first)
        .map(|(_, v)| v)?;
    for step in rest {
        match child(node.get_ref(), step) {
            Some(next) => node = next,
            None => break,
        }
    }
    Some(node.span())
}

/// The field path of the deepest key or value whose text contains byte offset `at`.
fn path_at(root: &DeTable<'_>, at: usize) -> Option<String> {
    root.iter().find_map(|(key, value)| {
        if key.span().contains(&at) {
            return Some(key.get_ref().to_string());
        }
        path_below(value, at).map(|rest| format!("{}{rest}", key.get_ref()))
    })
}

/// The rest of the path (`""`, `".x"`, `"[1].y"`) inside `value` down to offset `at`.
/// Tables and arrays are searched by content: an array-of-tables item spans only its header.
fn path_below(value: &Spanned<DeValue<'_>>, at: usize) -> Option<String> {
    let inner = match value.get_ref() {
        DeValue::Table(table) => path_at(table, at).map(|p| format!(".{p}")),
        DeValue::Array(array) => array
            .iter()
            .enumerate()
            .find_map(|(i, item)| path_below(item, at).map(|rest| format!("[{i}]{rest}"))),
        _ => None,
    };
    inner.or_else(|| value.span().contains(&at).then(String::new))
}

/// One step of a field path: a key of a table or an index into an array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathStep<'a> {
    /// A table's key.
    Key(&'a str),
    /// An array's index.
    Index(usize),
}

/// The steps of a field path as the error messages and `compare --vary` write it, e.g.
/// `objects[1].material.shininess`; `Err` names the part that is not `name` or `name[i]...`.
pub fn field_path(path: &str) -> Result<Vec<PathStep<'_>>, String> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, indices) = part.split_once('[').unwrap_or((part, ""));
        if key.is_empty() {
            return Err(format!("empty name in \"{}\"", shortened(part)));
        }
        out.push(PathStep::Key(key));
        if indices.is_empty() {
            continue;
        }
        for index in indices.split('[') {
            let i = index
                .strip_suffix(']')
                .and_then(|i| i.parse().ok())
                .ok_or_else(|| format!("bad index in \"{}\"", shortened(part)))?;
            out.push(PathStep::Index(i));
        }
    }
    Ok(out)
}
