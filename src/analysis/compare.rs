//! Comparison grids: one render per combination of parameter values, captioned, in one image.

use super::font;
use crate::scene::{self, Scene};

/// One `--vary KEY=V1,V2,...`: a path into the scene format and the values it takes.
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    /// Path such as `objects[0].material.shininess`.
    pub key: String,
    /// The values as written (TOML values; bare words are strings).
    pub values: Vec<String>,
}

impl std::str::FromStr for Vary {
    type Err = String;

    /// Parses `KEY=V1,V2,...`; commas inside brackets or quotes belong to a value
    /// (`[1,0,0],[1,0.5,0]`, `"a,b"`).
    fn from_str(text: &str) -> Result<Self, String> {
        let (key, list) = text
            .split_once('=')
            .ok_or_else(|| format!("expected KEY=V1,V2,..., got \"{}\"", scene::shortened(text)))?;
        let mut values = Vec::new();
        let (mut depth, mut current, mut quote) = (0i32, String::new(), None::<char>);
        for c in list.chars() {
            match (c, quote) {
                ('"' | '\'', None) => quote = Some(c),
                (q, Some(open)) if q == open => quote = None,
                (_, Some(_)) => {}
                ('[', None) => depth += 1,
                (']', None) => depth -= 1,
                (',', None) if depth == 0 => {
                    values.push(std::mem::take(&mut current).trim().to_owned());
                    continue;
                }
                _ => {}
            }
            current.push(c);
        }
        values.push(current.trim().to_owned());
        if key.trim().is_empty() || values.iter().any(String::is_empty) {
            return Err(format!(
                "expected KEY=V1,V2,... with no empty parts, got \"{}\"",
                scene::shortened(text)
            ));
        }
        Ok(Self {
            key: key.trim().to_owned(),
            values,
        })
    }
}

/// The value text as TOML: numbers, arrays and booleans as written, anything else as a string.
fn toml_value(text: &str) -> toml::Value {
    toml::from_str::<toml::Table>(&format!("v = {text}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.to_owned()))
}

/// `scene` with the field at `key` set to `value`, validated like a scene file.
pub fn with_value(scene: &Scene, key: &str, value: &str) -> Result<Scene, String> {
    let mut root = toml::Value::try_from(scene).map_err(|e| e.to_string())?;
    let shown = scene::shortened(key);
    let steps = scene::field_path(key).map_err(|e| format!("{shown}: {e}"))?;
    let Some((last, walk)) = steps.split_last() else {
        return Err(format!("{shown}: no field named"));
    };
    let mut node = &mut root;
    let mut walked = String::new();
    for step in walk {
        node = step_into(node, *step, &walked).map_err(|e| format!("{shown}: {e}"))?;
        walked = joined(&walked, *step);
    }
    let scene::PathStep::Key(field) = *last else {
        return Err(not_a_value(&shown, Some(node)));
    };
    if !node.is_table() {
        return Err(format!("{shown}: {}", not_a_table(&walked, node, field)));
    }
    let table = node.as_table_mut().expect("checked to be a table");
    if let Some(existing @ (toml::Value::Table(_) | toml::Value::Array(_))) = table.get(field)
        && !existing.as_array().is_some_and(|a| a.iter().all(|v| !v.is_table()))
    {
        return Err(not_a_value(&shown, Some(existing)));
    }
    table.insert(field.to_owned(), toml_value(value));
    let text = toml::to_string(&root).map_err(|e| e.to_string())?;
    // The TOML is ours, not the user's: name the field and the value, not a line in it.
    scene::parse(&text, "--vary").map_err(|e| {
        let field = e.path.unwrap_or_else(|| shown.clone());
        format!("--vary {shown}={}: {field}: {}", scene::shortened(value), e.message)
    })
}

/// `walked` (a path such as `objects[0]`) followed by `step`.
fn joined(walked: &str, step: scene::PathStep<'_>) -> String {
    match step {
        scene::PathStep::Key(key) if walked.is_empty() => key.to_owned(),
        scene::PathStep::Key(key) => format!("{walked}.{key}"),
        scene::PathStep::Index(i) => format!("{walked}[{i}]"),
    }
}

/// The node `step` names inside `node` (the value at `walked`), a missing table key added;
/// `Err` says what `walked` is and what may follow it.
fn step_into<'v>(
    node: &'v mut toml::Value,
    step: scene::PathStep<'_>,
    walked: &str,
) -> Result<&'v mut toml::Value, String> {
    match step {
        scene::PathStep::Key(key) => {
            let message = not_a_table(walked, node, key);
            let table = node.as_table_mut().ok_or(message)?;
            Ok(table
                .entry(key.to_owned())
                .or_insert_with(|| toml::Value::Table(toml::Table::new())))
        }
        scene::PathStep::Index(i) => {
            if !node.is_array() {
                return Err(format!(
                    "{walked} is {}, not a list, so [{i}] cannot follow it",
                    kind(node)
                ));
            }
            let array = node.as_array_mut().expect("checked to be a list");
            let len = array.len();
            array
                .get_mut(i)
                .ok_or_else(|| format!("{walked}[{i}] does not exist ({walked} has {len})"))
        }
    }
}

/// Why `.key` cannot follow the value at `walked`: it is a list (index it) or a single value.
fn not_a_table(walked: &str, node: &toml::Value, key: &str) -> String {
    match node {
        toml::Value::Array(_) => format!("{walked} is a list: name one entry, e.g. {walked}[0].{key}"),
        _ => format!("{walked} is {}, so .{key} cannot follow it", kind(node)),
    }
}

/// What a value of the scene is, for messages: "a table of fields", "a list", "a number"...
fn kind(node: &toml::Value) -> &'static str {
    match node {
        toml::Value::Table(_) => "a table of fields",
        toml::Value::Array(_) => "a list",
        toml::Value::String(_) => "a word",
        toml::Value::Boolean(_) => "a switch (true or false)",
        _ => "a number",
    }
}

/// Why `key` cannot be varied: it names a table or a list of tables, not one value.
fn not_a_value(key: &str, node: Option<&toml::Value>) -> String {
    let fields = |t: &toml::Table| t.keys().cloned().collect::<Vec<_>>().join(", ");
    let hint = match node {
        Some(toml::Value::Table(t)) => format!("; name one of its fields: {}", fields(t)),
        Some(toml::Value::Array(a)) => a.first().and_then(toml::Value::as_table).map_or_else(String::new, |t| {
            format!(
                "; name a field of one entry, e.g. {key}.{}",
                t.keys().next().map_or("", String::as_str)
            )
        }),
        _ => String::new(),
    };
    format!("{key} is a whole table, not a value, so --vary cannot set it{hint}")
}

/// How a key is captioned: the lecture's symbol where it has one.
fn symbol(key: &str) -> String {
    let last = key.rsplit('.').next().unwrap_or(key);
    match last {
        "shininess" => "α".to_owned(),
        "halfway_exponent" => "β".to_owned(),
        "attenuation" => "a, b, c".to_owned(),
        "global_ambient" => "A".to_owned(),
        _ => last.to_owned(),
    }
}

/// One cell's caption, e.g. `α = 32, model = blinn`.
fn caption(varies: &[&Vary], values: &[&str]) -> String {
    varies
        .iter()
        .zip(values)
        .map(|(v, value)| format!("{} = {value}", symbol(&v.key)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// For a Blinn cell where α varies, the β its picture used (", β = 32"): β follows α, so the
/// caption's α alone would not say which exponent shaped the highlight.
fn exponent_used(cell: &Scene, applied: &[&Vary]) -> String {
    if cell.model != crate::shading::Model::Blinn {
        return String::new();
    }
    applied
        .iter()
        .filter_map(|v| {
            let index = v.key.strip_prefix("objects[")?.strip_suffix("].material.shininess")?;
            let index: usize = index.parse().ok()?;
            (index < cell.objects.len()).then(|| format!(", β = {}", cell.material(index).halfway_exponent))
        })
        .collect()
}

/// The fixed parameters of the title line: the scene-wide settings not varied.
fn title(scene: &Scene, name: &str, varies: &[Vary]) -> String {
    let settings = [
        ("model", format!("{:?}", scene.model)),
        ("shading", format!("{:?} shading", scene.shading)),
        ("convention", format!("{:?} convention", scene.convention)),
        ("viewer", format!("{:?} viewer", scene.viewer)),
    ];
    let fixed: Vec<String> = settings
        .into_iter()
        .filter(|(key, _)| varies.iter().all(|v| v.key != *key))
        .map(|(_, text)| text)
        .collect();
    format!("{name}: {}", fixed.join(", "))
}

/// Every scene of the grid, row by row, with its caption: the first `Vary` runs along columns,
/// the second (if any) along rows.
pub fn cells(scene: &Scene, varies: &[Vary]) -> Result<(usize, Vec<(Scene, String)>), String> {
    distinct_keys(varies)?;
    let (columns, rows) = match varies {
        [a] => (a, None),
        [a, b] => (a, Some(b)),
        _ => return Err("give one or two --vary options".to_owned()),
    };
    let row_values: Vec<Option<&String>> = rows.map_or(vec![None], |r| r.values.iter().map(Some).collect());
    let mut out = Vec::new();
    for row in &row_values {
        for column in &columns.values {
            let mut cell = with_value(scene, &columns.key, column)?;
            let mut applied = vec![columns];
            let mut values = vec![column.as_str()];
            if let (Some(r), Some(value)) = (rows, row) {
                cell = with_value(&cell, &r.key, value)?;
                applied.push(r);
                values.push(value.as_str());
            }
            let caption = caption(&applied, &values) + &exponent_used(&cell, &applied);
            out.push((cell, caption));
        }
    }
    Ok((columns.values.len(), out))
}

/// Most pixels a comparison grid's picture may hold, its title and captions counted: 64
/// million, about 450 MB with the cells' own images.
pub const MAX_GRID_PIXELS: u64 = 64 << 20;
/// Most cells a comparison grid may hold (each is a scene of its own before it is drawn).
pub const MAX_GRID_CELLS: u64 = 4096;

/// Refuses one field varied twice, however written (`objects[0].x` and `objects[00].x`): the
/// second value would replace the first in every picture while the caption named both.
fn distinct_keys(varies: &[Vary]) -> Result<(), String> {
    let [a, b] = varies else {
        return Ok(());
    };
    let same =
        a.key == b.key || matches!((scene::field_path(&a.key), scene::field_path(&b.key)), (Ok(x), Ok(y)) if x == y);
    if same {
        return Err(format!(
            "--vary {} is given twice; give it once with all its values, and vary another key along the rows",
            scene::shortened(&b.key)
        ));
    }
    Ok(())
}

/// How many columns and cells the grid of `varies` has, counted from the values alone: the
/// first `Vary` runs along columns, the second (if any) along rows.
fn grid_shape(varies: &[Vary]) -> Result<(usize, u64), String> {
    distinct_keys(varies)?;
    match varies {
        [a] => Ok((a.values.len(), a.values.len() as u64)),
        [a, b] => Ok((a.values.len(), a.values.len() as u64 * b.values.len() as u64)),
        _ => Err("give one or two --vary options".to_owned()),
    }
}

/// Refuses, before anything is built, a grid of `count` cells of `size`, `columns` wide,
/// over [`MAX_GRID_CELLS`] or whose picture (title and captions counted) is over
/// [`MAX_GRID_PIXELS`]; the message names the limit and the value.
pub fn check_grid(count: u64, columns: usize, (w, h): (u32, u32)) -> Result<(), String> {
    if count > MAX_GRID_CELLS {
        return Err(format!(
            "{count} cells, over the grid's limit of {MAX_GRID_CELLS} cells; use fewer values"
        ));
    }
    let columns = columns.max(1) as u64;
    let width = u64::from(w) * columns;
    let height = u64::from(TITLE_HEIGHT) + count.div_ceil(columns) * (u64::from(h) + u64::from(CAPTION_HEIGHT));
    if width * height > MAX_GRID_PIXELS {
        return Err(format!(
            "{count} cells of {w}x{h} make a picture of {width}x{height} pixels with its captions, \
             over the grid's budget of {MAX_GRID_PIXELS}; use fewer values or a smaller size"
        ));
    }
    Ok(())
}

/// The captioned grid of `scene` (named `name` in the heading) under `varies`, each cell
/// `size` and drawn by `render`, and the number of cells: what `compare` writes and the app's
/// comparison window shows. Refused before any cell is built when the grid is over its limits
/// ([`check_grid`]), and before any is drawn when a cell is over the frame's triangle budget.
pub fn render_grid(
    scene: &Scene,
    name: &str,
    varies: &[Vary],
    (w, h): (u32, u32),
    mut render: impl FnMut(&Scene, u32, u32) -> Result<image::RgbaImage, String>,
) -> Result<(image::RgbImage, usize), String> {
    let (columns, count) = grid_shape(varies)?;
    check_grid(count, columns, (w, h))?;
    let (columns, cells) = cells(scene, varies)?;
    for (cell, caption) in &cells {
        crate::render::check_frame_budget(cell, w, h).map_err(|e| format!("cell \"{caption}\": {e}"))?;
    }
    let images = cells
        .iter()
        .map(|(cell, _)| render(cell, w, h))
        .collect::<Result<Vec<_>, _>>()?;
    let captions: Vec<String> = cells.into_iter().map(|(_, c)| c).collect();
    let grid = grid_image(&images, &captions, columns, &heading(scene, name, varies))?;
    Ok((grid, images.len()))
}

/// Height of the title line and of each caption, in pixels.
const TITLE_HEIGHT: u32 = 30;
const CAPTION_HEIGHT: u32 = 24;

/// Lays out the rendered `images` (row by row, `columns` wide) with their captions and a title.
pub fn grid_image(
    images: &[image::RgbaImage],
    captions: &[String],
    columns: usize,
    heading: &str,
) -> Result<image::RgbImage, String> {
    font::ensure_registered();
    let (cw, ch) = images.first().map(image::RgbaImage::dimensions).ok_or("no cells")?;
    let rows = images.len().div_ceil(columns);
    let (w, h) = (cw * columns as u32, TITLE_HEIGHT + rows as u32 * (ch + CAPTION_HEIGHT));
    let mut canvas = white_canvas(w, h)?;
    for (k, cell) in images.iter().enumerate() {
        let (x0, y0) = (
            (k % columns) as u32 * cw,
            TITLE_HEIGHT + (k / columns) as u32 * (ch + CAPTION_HEIGHT),
        );
        for (x, y, p) in cell.enumerate_pixels() {
            canvas.put_pixel(x0 + x, y0 + y, image::Rgb([p.0[0], p.0[1], p.0[2]]));
        }
    }
    // The title and each caption take the largest size up to 17 / 16 px that fits the width.
    let fitting = |text: &str, largest: f32, width: u32| {
        [largest, 14.0, 12.0, 11.0]
            .into_iter()
            .find(|&size| font::text_width(text, size) + 12.0 <= width as f32)
            .unwrap_or(10.0)
    };
    font::draw_text(&mut canvas, heading, (8.0, 6.0), fitting(heading, 17.0, w), [0, 0, 0]);
    for (k, caption) in captions.iter().enumerate() {
        let x = (k % columns) as u32 * cw + 6;
        let y = TITLE_HEIGHT + (k / columns) as u32 * (ch + CAPTION_HEIGHT) + ch + 3;
        font::draw_text(
            &mut canvas,
            caption,
            (x as f32, y as f32),
            fitting(caption, 16.0, cw),
            [0, 0, 0],
        );
    }
    Ok(canvas)
}

/// A white picture of `w` x `h`, or an error (not an abort) when its memory cannot be had.
fn white_canvas(w: u32, h: u32) -> Result<image::RgbImage, String> {
    let bytes = u64::from(w) * u64::from(h) * 3;
    let mut data = Vec::new();
    usize::try_from(bytes)
        .ok()
        .and_then(|n| data.try_reserve_exact(n).ok())
        .ok_or_else(|| format!("cannot get {} MB for the {w}x{h} grid", bytes >> 20))?;
    data.resize(data.capacity(), 255);
    Ok(image::RgbImage::from_raw(w, h, data).expect("the buffer holds w x h pixels"))
}

/// The heading for a grid of `scene` named `name` under `varies`.
#[must_use]
fn heading(scene: &Scene, name: &str, varies: &[Vary]) -> String {
    title(scene, name, varies)
}

/// Writes each object's material name (its preset, else "object N") centred under it on
/// `image`, a render of `scene` at the image's size: the plate's captions.
pub fn label_objects(image: &mut image::RgbaImage, scene: &Scene) {
    let (w, h) = image.dimensions();
    let view = crate::render::View::new(scene, w, h);
    let mut canvas = image::DynamicImage::ImageRgba8(image.clone()).to_rgb8();
    let px = 12.0;
    for (index, object) in scene.objects.iter().enumerate() {
        let clip = view.clip(object.translate);
        if clip.w <= 0.0 {
            continue;
        }
        let (x, y) = (
            0.5 * (clip.x / clip.w + 1.0) * w as f32,
            0.5 * (1.0 - clip.y / clip.w) * h as f32,
        );
        let below = view.projected_radius(object.translate, object.label_drop());
        let name = object.label(index);
        let left = x - 0.5 * font::text_width(&name, px);
        font::draw_text(&mut canvas, &name, (left, y + below), px, [230, 230, 230]);
    }
    *image = image::DynamicImage::ImageRgb8(canvas).to_rgba8();
}
