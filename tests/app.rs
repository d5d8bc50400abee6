//! UI tests with egui_kittest: the panel edits the scene, and the renderer receives it.

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use shading_explorer::app::{ExplorerApp, Options, Quality, Viewport, starting_scene};
use shading_explorer::shading::Model;

/// The app in a wgpu-backed harness; `None` (after saying why) without an adapter, unless
/// SHADING_EXPLORER_REQUIRE_GPU=1 makes that a failure.
fn harness() -> Option<Harness<'static, ExplorerApp>> {
    shading_explorer::render::gpu::or_skip(shading_explorer::render::gpu::GpuContext::new())?;
    Some(
        Harness::builder()
            .with_size(egui::vec2(1100.0, 900.0))
            // Each picture a drawing thread finishes asks for one more frame.
            .with_max_steps(64)
            .wgpu()
            .build_eframe(|cc| {
                ExplorerApp::new(
                    cc,
                    Options {
                        ephemeral: true,
                        ..Options::default()
                    },
                )
            }),
    )
}

/// Runs frames until the viewport's drawing threads have delivered the full-quality picture of
/// the current scene (they draw on threads of their own; 180 s at most).
fn settle(harness: &mut Harness<'static, ExplorerApp>) {
    let start = std::time::Instant::now();
    loop {
        // One frame at a time: the drawing threads ask for a frame whenever a picture is ready,
        // so `run` (which fails past its step budget) could see them as a UI that never settles.
        harness.step();
        let app = harness.state();
        let viewport = app.viewport.as_ref().expect("the harness has a wgpu render state");
        if !viewport.busy() && viewport.showing(&app.scene) == Some((Quality::Full, true)) {
            // One frame more: the status line above the view was laid out before the picture
            // arrived.
            harness.step();
            return;
        }
        assert!(
            start.elapsed().as_secs() < 180,
            "the viewport never drew the scene: busy {}, showing {:?}",
            viewport.busy(),
            viewport.showing(&app.scene)
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// The object uniforms behind the picture on show.
fn uploaded_objects(app: &ExplorerApp) -> Vec<shading_explorer::render::gpu::layout::GpuObject> {
    let viewport = app.viewport.as_ref().expect("the harness has a wgpu render state");
    viewport.uploaded().expect("a picture is on show").1.to_vec()
}

/// The model flag behind the picture on show (0 Phong, 1 Blinn).
fn uploaded_model(app: &ExplorerApp) -> u32 {
    let viewport = app.viewport.as_ref().expect("the harness has a wgpu render state");
    viewport
        .uploaded()
        .and_then(|u| u.0)
        .expect("a frame was drawn")
        .flags
        .model
}

#[test]
fn switching_the_model_reaches_the_renderer() {
    let Some(mut harness) = harness() else { return };
    settle(&mut harness);
    assert_eq!(
        harness.state().scene.model,
        Model::Phong,
        "the lecture begins with Phong"
    );
    assert_eq!(uploaded_model(harness.state()), 0);
    harness.get_by_label("Blinn (n·h)^β").click();
    settle(&mut harness);
    assert_eq!(harness.state().scene.model, Model::Blinn);
    assert_eq!(uploaded_model(harness.state()), 1);
}

#[test]
fn moving_the_shininess_slider_changes_alpha_and_uniforms() {
    let Some(mut harness) = harness() else { return };
    harness.run();
    harness
        .get_by_role_and_label(Role::Slider, "α")
        .set_value_accesskit(500.0);
    settle(&mut harness);
    let app = harness.state();
    let material = app.scene.objects[0].material();
    assert!((material.shininess - 500.0).abs() < 1.0, "α = {}", material.shininess);
    assert!(
        (material.halfway_exponent - 4.0 * material.shininess).abs() < 1e-3,
        "β follows 4α while linked"
    );
    let objects = uploaded_objects(app);
    assert!(
        (objects[0].material.exponents[0] - material.shininess).abs() < 1e-3,
        "uniform α"
    );
}

/// The app in a wgpu-backed harness of `size` points, as [`harness`] makes it.
fn harness_of_size(size: egui::Vec2) -> Option<Harness<'static, ExplorerApp>> {
    let mut harness = harness()?;
    harness.set_size(size);
    harness.run();
    Some(harness)
}

#[test]
fn at_1280x800_the_model_terms_exponents_and_a_lights_numbers_show_unscrolled() {
    let Some(harness) = harness_of_size(egui::vec2(1280.0, 800.0)) else {
        return;
    };
    let on_screen = |role: Option<Role>, label: &str| {
        let rect = match role {
            Some(role) => harness.get_by_role_and_label(role, label).rect(),
            // A label and the swatch it names share the name: the first is the label.
            None => harness.get_all_by_label(label).next().expect("shown").rect(),
        };
        assert!(rect.max.y <= 800.0, "{label} is below the window's bottom: {rect:?}");
        rect
    };
    for label in [
        "Phong (v·r)^α",
        "Blinn (n·h)^β",
        "Terms",
        "alone:",
        "I_a",
        "I_d",
        "I_s",
        "position",
    ] {
        on_screen(None, label);
    }
    let alpha = on_screen(Some(Role::Slider), "α");
    on_screen(Some(Role::Slider), "β");
    // A slider the panel's width: 240 points for five decades, where 95 made a 46-point drag
    // go from 32 to 10000.
    assert!(alpha.width() >= 200.0, "α's slider is {} points wide", alpha.width());
}

#[test]
fn choosing_a_preset_sets_the_material() {
    let Some(mut harness) = harness() else { return };
    harness.run();
    // Below the fold at this window size: scroll to it, as a user would.
    harness.get_by_role_and_label(Role::ComboBox, "preset").scroll_to_me();
    for _ in 0..8 {
        harness.step();
    }
    harness.get_by_role_and_label(Role::ComboBox, "preset").click();
    harness.run();
    harness.get_by_label("ruby").click();
    settle(&mut harness);
    let app = harness.state();
    assert_eq!(app.scene.objects[0].material.preset.as_deref(), Some("ruby"));
    let ruby = shading_explorer::scene::preset_material("ruby").expect("known");
    assert_eq!(app.scene.objects[0].material(), ruby);
    let objects = uploaded_objects(app);
    assert!((objects[0].material.diffuse[0] - 0.61424).abs() < 1e-6, "uniform k_d");
}

/// Scrolls the panel to the control `label` and clicks it.
fn click_in_panel(harness: &mut Harness<'static, ExplorerApp>, label: &str) {
    harness.get_by_label(label).scroll_to_me();
    harness.run();
    harness.get_by_label(label).click();
    harness.run();
}

/// Opens the panel's "More" section (the convention, the viewer, the studies and the objects).
fn open_more(harness: &mut Harness<'static, ExplorerApp>) {
    harness.get_by_label("More").click();
    harness.run();
}

#[test]
fn gallery_case_loads_with_its_explanation() {
    let Some(mut harness) = harness() else { return };
    harness.run();
    open_more(&mut harness);
    harness.get_by_role_and_label(Role::ComboBox, "failure gallery").click();
    harness.run();
    harness.get_by_label("Gouraud at 8 bands, α = 200").click();
    harness.run();
    let app = harness.state();
    assert_eq!(app.scene.shading, shading_explorer::scene::ShadingFrequency::Vertex);
    assert!(app.explanation.starts_with("Gouraud at 8 bands"), "{}", app.explanation);
    harness.get_by_label_contains("Gouraud at 8 bands with").hover();
}

#[test]
fn compare_window_renders_a_grid() {
    let Some(mut harness) = harness() else { return };
    harness.run();
    open_more(&mut harness);
    click_in_panel(&mut harness, "Compare parameters…");
    harness.get_by_label("Render grid").click();
    harness.run();
    harness.get_by_role(Role::Image);
    // A key that names no value: the error speaks of the field, and the old grid goes.
    harness.state_mut().compare.varies = "objects[0]=1,2".to_owned();
    harness.run();
    harness.get_by_label("Render grid").click();
    harness.run();
    harness.get_by_label_contains("objects[0] is a whole table, not a value");
    assert!(
        harness.query_by_role(Role::Image).is_none(),
        "no stale grid beside the error"
    );
    // The key picker adds a line with example values.
    harness.state_mut().compare.varies.clear();
    harness.get_by_role_and_label(Role::ComboBox, "add a key").click();
    harness.run();
    harness.get_by_label("objects[1].material.shininess").click_accesskit();
    harness.run();
    assert_eq!(harness.state().compare.varies, "objects[1].material.shininess=8,32,128");
}

#[test]
fn clicking_the_view_inspects_the_surface_point() {
    let Some(mut harness) = harness() else { return };
    harness.run();
    let viewport = harness.state().viewport.as_ref().expect("viewport");
    assert!(viewport.inspected.is_none());
    // The default scene's sphere sits left of the viewport's centre.
    let panel_right = 340.0;
    let centre = egui::pos2(panel_right + (1100.0 - panel_right) * 0.3, 450.0);
    harness.input_mut().events.push(egui::Event::PointerMoved(centre));
    harness.input_mut().events.push(egui::Event::PointerButton {
        pos: centre,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    harness.input_mut().events.push(egui::Event::PointerButton {
        pos: centre,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    harness.run();
    let probe = harness
        .state()
        .viewport
        .as_ref()
        .expect("viewport")
        .inspected
        .expect("a surface was hit");
    assert_eq!(probe.object, 0, "the sphere");
    let on_sphere = (probe.position - harness.state().scene.objects[0].translate).length();
    assert!(
        (on_sphere - 1.0).abs() < 1e-4,
        "the point lies on the exact unit sphere, not on a chord: {on_sphere}"
    );
    harness.get_by_label_contains("The lighting model at the clicked point");
    // The equation in large type: the sum with the numbers, r and h computed before the eyes.
    harness.get_by_label_contains("I = e + k_a A + Σ [k_a I_a + f(d) (k_d I_d max(l·n, 0)");
    harness.get_by_label_contains("r = 2(l·n)n − l = 2·");
    harness.get_by_label_contains("h = (l + v)/|l + v| = (");
    keep_screenshot(&harness.render().expect("the harness renders"), "app-inspector.png");
    // The table: the equation per channel with its numbers, and the 8-bit result.
    harness.get_by_label("every term, per light and channel").scroll_to_me();
    harness.run();
    harness.get_by_label("every term, per light and channel").click();
    harness.run();
    harness.get_by_label_contains("object 0 (gold), Phong model, Lecture convention");
    assert!(
        harness.get_all_by_label_contains("  R: ").count() >= 2,
        "the equation and the table"
    );
    assert!(harness.get_all_by_label_contains("-> 8-bit (").count() >= 2, "the sums");
    // The vectors, in the colours of their arrows: n and v, then l, r and h of the light.
    for name in ["n = (", "v = (", "l = (", "r = (", "h = ("] {
        // r's and h's rows; r = 2(l·n)n − l and h = (l + v)/|l + v| begin alike.
        assert!(harness.get_all_by_label_contains(name).next().is_some(), "{name}");
    }
    // The overlay's arrows start where the point projects: back at the click.
    let app = harness.state();
    let viewport = app.viewport.as_ref().expect("viewport");
    let at = viewport.screen_position(probe.position).expect("in front of the eye");
    assert!(
        (at - centre).length() < 1.5,
        "the point projects to {at:?}, clicked at {centre:?}"
    );
    // The window is on the far side of the view from the point (the sphere is left of the
    // centre: the window right of it), clear of the point and of the diagram around it.
    let window = harness.get_by_label("Inspector").rect();
    let view = viewport.rect().expect("laid out");
    assert!(
        window.left() > at.x + 139.0 && window.right() <= view.right(),
        "window {window:?}, point {at:?}, view {view:?}"
    );
    assert!(!window.contains(at), "the window {window:?} covers the point {at:?}");
    // Collapsed, it stays collapsed through an orbit (it used to open anew, expanded).
    harness.get_by_label("Hide").click();
    harness.run();
    assert!(
        harness
            .query_by_label_contains("The lighting model at the clicked point")
            .is_none()
    );
    shading_explorer::app::orbit(&mut harness.state_mut().scene.camera, 0.2, 0.0);
    harness.run();
    assert!(
        harness
            .query_by_label_contains("The lighting model at the clicked point")
            .is_none(),
        "still collapsed after the orbit"
    );
    harness.get_by_label("Show").click();
    harness.run();
    // Diagram only: the window goes, the figures stay, and a button brings it back.
    harness.get_by_label("diagram only").click();
    harness.run();
    assert!(harness.query_by_label("Inspector").is_none(), "no window");
    assert!(harness.state().inspector.breakdown().is_some(), "still inspecting");
    harness.get_by_label("Inspector: show the table").click();
    harness.run();
    harness.get_by_label_contains("The lighting model at the clicked point");
}

#[test]
fn the_saved_state_reopens_and_a_broken_one_falls_back_with_a_note() {
    let mut saved = shading_explorer::scene::Scene {
        model: Model::Phong,
        ..Default::default()
    };
    saved.objects.truncate(1);
    let (scene, note) = starting_scene(None, Some(&saved.to_toml()));
    assert_eq!(scene, saved, "the last session's scene comes back");
    assert!(note.is_empty(), "no note: {note}");

    let (scene, note) = starting_scene(None, Some("model = \"gouraud\"\n"));
    assert_eq!(scene, shading_explorer::scene::Scene::default());
    assert!(
        note.contains("saved state could not be read") && note.contains("gouraud") && note.contains("default scene"),
        "the note says what was wrong: {note}"
    );

    let missing = std::path::Path::new("no-such-scene.toml");
    let (scene, note) = starting_scene(Some(missing), Some(&saved.to_toml()));
    assert_eq!(
        scene,
        shading_explorer::scene::Scene::default(),
        "a --scene file wins over the saved state"
    );
    assert!(note.contains("no-such-scene.toml"), "the note names the file: {note}");
}

#[test]
fn the_specular_lobe_window_shows_both_models_and_the_best_beta() {
    let Some(mut harness) = harness() else { return };
    harness.run();
    open_more(&mut harness);
    click_in_panel(&mut harness, "Specular lobe…");
    // The default scene's gold: α = 51.2, β following it at the default ratio 4.
    harness.get_by_label_contains("α = 51.2000, β = 204.8000 (β/α = 4.00); best β on the two slices plotted");
    harness.get_by_label_contains("across the plane it is not");
    harness.get_by_label_contains("RMS difference from Phong over both slices: ");
    harness.get_by_label("Set β to the best").click();
    harness.run();
    let best = shading_explorer::analysis::studies::best_beta_on_slices(51.2, 30.0);
    let set = harness.state().scene.objects[0].material.halfway_exponent;
    assert_eq!(set, Some(best), "the selected material's β, unlinked from α");
    settle(&mut harness);
    keep_screenshot(&harness.render().expect("the harness renders"), "app-lobe.png");
}

/// The normals view shows each pixel's world normal as (n + 1)/2: on the default scene's sphere
/// the pixel facing the eye (n ≈ +z) is blueish-violet, brighter in blue than in red or green.
#[test]
fn the_normals_view_colours_pixels_by_their_normal() {
    let Some(mut harness) = harness() else { return };
    harness.state_mut().scene.shading = shading_explorer::scene::ShadingFrequency::Normals;
    settle(&mut harness);
    let image = harness.render().expect("the harness renders");
    keep_screenshot(&image, "app-normals.png");
    let app = harness.state();
    let viewport = app.viewport.as_ref().expect("viewport");
    assert_eq!(app.scene.objects[0].shape, shading_explorer::scene::Shape::Sphere);
    let centre = app.scene.objects[0].translate;
    let at = viewport
        .screen_position(centre)
        .expect("the sphere is in front of the eye");
    let towards_eye = (app.scene.camera.eye - centre).normalize();
    let p = image.get_pixel(at.x as u32, at.y as u32).0;
    let expected = (towards_eye + glam::Vec3::ONE) * 0.5 * 255.0;
    for k in 0..3 {
        assert!(
            (f32::from(p[k]) - expected[k]).abs() < 40.0,
            "pixel {p:?} at the sphere's centre, expected about {expected}"
        );
    }
}

#[test]
fn dragging_a_light_marker_moves_the_light_in_the_screen_plane() {
    let Some(mut harness) = harness() else { return };
    // A light inside the view, above and in front of the objects.
    harness.state_mut().scene.lights[0].position = Some(glam::Vec3::new(0.5, 0.8, 2.0));
    settle(&mut harness);
    let (from, before) = {
        let app = harness.state();
        let viewport = app.viewport.as_ref().expect("viewport");
        let light = app.scene.lights[0]
            .position
            .expect("the default light is a point light");
        let at = viewport
            .screen_position(light)
            .expect("the light is in front of the eye");
        (at, light)
    };
    let to = from + egui::vec2(-60.0, 40.0);
    let events = [
        egui::Event::PointerMoved(from),
        egui::Event::PointerButton {
            pos: from,
            button: egui::PointerButton::Primary,
            pressed: true,
            modifiers: egui::Modifiers::NONE,
        },
    ];
    harness.input_mut().events.extend(events);
    harness.step();
    for k in 1..=10 {
        let at = from + (to - from) * (k as f32 / 10.0);
        harness.input_mut().events.push(egui::Event::PointerMoved(at));
        harness.step();
    }
    harness.input_mut().events.push(egui::Event::PointerButton {
        pos: to,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    harness.step();
    let app = harness.state();
    let moved = app.scene.lights[0].position.expect("still a point light");
    assert_ne!(moved, before, "the light moved (camera {:?})", app.scene.camera);
    assert_eq!(
        app.scene.camera,
        starting_scene(None, None).0.camera,
        "the view did not orbit"
    );
    let viewport = app.viewport.as_ref().expect("viewport");
    let at = viewport.screen_position(moved).expect("in front of the eye");
    assert!(
        (at - to).length() < 8.0,
        "the marker followed the pointer to {to:?}: {at:?}"
    );
    settle(&mut harness);
    keep_screenshot(&harness.render().expect("the harness renders"), "app-light-marker.png");
}

/// Pixels above the legend (the bottom 60 rows) that differ between `before` and `after` and
/// in `after` have a quill's colour of the hedgehog's scale (blue 60): how many are red (≥ 7°
/// off the exact normal) and how many green (< 2° off).
fn quill_pixels(before: &image::RgbaImage, after: &image::RgbaImage) -> (usize, usize) {
    let (mut red, mut green) = (0, 0);
    let above_legend = (after.height() - 60) * after.width();
    for (b, a) in before.pixels().zip(after.pixels()).take(above_legend as usize) {
        let [r, g, bl, _] = a.0;
        if b == a || !(55..=65).contains(&bl) {
            continue;
        }
        red += usize::from(r >= 230 && g <= 140);
        green += usize::from(g >= 210 && r <= 110);
    }
    (red, green)
}

#[test]
fn the_hedgehog_colours_quills_by_their_error_and_rings_the_poles() {
    let Some(mut harness) = harness() else { return };
    let coarse = |harness: &mut Harness<'static, ExplorerApp>, normals| {
        let app = harness.state_mut();
        app.selected_object = 0;
        app.scene.objects.truncate(1);
        let object = &mut app.scene.objects[0];
        object.translate = glam::Vec3::ZERO;
        object.normals = normals;
        object.tessellation = shading_explorer::scene::Tessellation::Level(6);
        // From above, so the north pole faces the eye.
        app.scene.camera.eye = glam::Vec3::new(0.0, 3.5, 3.0);
        app.scene.camera.target = glam::Vec3::ZERO;
    };
    coarse(&mut harness, shading_explorer::geometry::NormalMethod::Face);
    settle(&mut harness);
    let plain = harness.render().expect("the harness renders");
    open_more(&mut harness);
    click_in_panel(&mut harness, "hedgehog");
    assert!(harness.state().hedgehog.shown);
    let faces = harness.render().expect("the harness renders");
    let (red, green) = quill_pixels(&plain, &faces);
    assert!(
        red > 50,
        "face normals at 6 bands lean by up to 21°: {red} red, {green} green"
    );
    coarse(&mut harness, shading_explorer::geometry::NormalMethod::Gradient);
    settle(&mut harness);
    let before = harness.render().expect("the harness renders");
    harness.state_mut().hedgehog.shown = false;
    harness.run();
    let off = harness.render().expect("the harness renders");
    keep_screenshot(&faces, "app-hedgehog-face.png");
    keep_screenshot(&before, "app-hedgehog-gradient.png");
    let (red, green) = quill_pixels(&off, &before);
    assert!(
        red == 0 && green > 50,
        "gradient normals are exact: {red} red, {green} green"
    );
    let ringed = before
        .pixels()
        .zip(off.pixels())
        .filter(|(a, b)| a != b && a.0[0] >= 250 && (140..=160).contains(&a.0[1]) && a.0[2] <= 50)
        .count();
    assert!(ringed > 20, "the pole is ringed: {ringed} pixels");
    // The raw formula at the pole: dp/du × dp/dv is rounding noise, drawn in magenta beside the
    // handled limit normal.
    harness.state_mut().hedgehog.shown = true;
    harness.get_by_label("raw formula").click();
    harness.run();
    let raw = harness.render().expect("the harness renders");
    keep_screenshot(&raw, "app-hedgehog-raw.png");
    let magenta = raw
        .pixels()
        .zip(before.pixels())
        .filter(|(a, b)| a != b && a.0[0] >= 240 && a.0[1] <= 100 && a.0[2] >= 240)
        .count();
    assert!(magenta > 5, "the raw direction is drawn: {magenta} pixels");
}

/// Saves `image` as `name` in the folder SHADING_EXPLORER_SCREENSHOTS names, if it is set (how
/// the README's app pictures are made).
fn keep_screenshot(image: &image::RgbaImage, name: &str) {
    if let Some(dir) = std::env::var_os("SHADING_EXPLORER_SCREENSHOTS") {
        image
            .save(std::path::Path::new(&dir).join(name))
            .expect("the screenshot folder is writable");
    }
}

/// Runs frames until the viewport shows the full picture of the scene and the A/B view's B
/// picture is of it too.
fn settle_ab(harness: &mut Harness<'static, ExplorerApp>) {
    let start = std::time::Instant::now();
    loop {
        settle(harness);
        harness.step();
        let app = harness.state();
        if !app.ab.busy() && app.ab.current_for(&app.scene) {
            return;
        }
        assert!(start.elapsed().as_secs() < 180, "B was never drawn");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

#[test]
fn the_wipe_shows_a_left_and_b_right_where_it_is_dragged() {
    use shading_explorer::app::{AbMode, BSource};
    let Some(mut harness) = harness() else { return };
    {
        let app = harness.state_mut();
        let mut blue = app.scene.clone();
        blue.background = glam::Vec3::new(0.0, 0.0, 1.0);
        app.ab.source = BSource::Snapshot(Box::new(blue));
        app.ab.mode = AbMode::Wipe;
        app.ab.wipe = 0.25;
        app.scene.background = glam::Vec3::new(1.0, 0.0, 0.0);
    }
    settle_ab(&mut harness);
    let rect = harness
        .state()
        .viewport
        .as_ref()
        .and_then(Viewport::rect)
        .expect("laid out");
    let at = |image: &image::RgbaImage, fraction: f32| {
        let x = rect.min.x + fraction * rect.width();
        image.get_pixel(x as u32, (rect.max.y - 30.0) as u32).0
    };
    let image = harness.render().expect("the harness renders");
    assert_eq!(at(&image, 0.1), [255, 0, 0, 255], "A left of the wipe");
    assert_eq!(at(&image, 0.6), [0, 0, 255, 255], "B right of it");
    // Drag the handle from a quarter to three quarters of the width.
    let grab = egui::pos2(rect.min.x + 0.25 * rect.width(), rect.center().y + 100.0);
    let drop = egui::pos2(rect.min.x + 0.75 * rect.width(), grab.y);
    harness.input_mut().events.push(egui::Event::PointerMoved(grab));
    harness.step();
    harness.input_mut().events.push(egui::Event::PointerButton {
        pos: grab,
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    harness.step();
    for k in 1..=10 {
        let t = k as f32 / 10.0;
        harness
            .input_mut()
            .events
            .push(egui::Event::PointerMoved(grab + t * (drop - grab)));
        harness.step();
    }
    harness.input_mut().events.push(egui::Event::PointerButton {
        pos: drop,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    harness.step();
    let app = harness.state();
    assert!(
        (app.ab.wipe - 0.75).abs() < 0.01,
        "the wipe follows the handle: {}",
        app.ab.wipe
    );
    assert_eq!(
        app.scene.background,
        glam::Vec3::new(1.0, 0.0, 0.0),
        "dragging the handle edits nothing"
    );
    let image = harness.render().expect("the harness renders");
    keep_screenshot(&image, "app-wipe-test.png");
    assert_eq!(at(&image, 0.6), [255, 0, 0, 255], "A now reaches past 0.6");
    assert_eq!(at(&image, 0.8), [0, 0, 255, 255], "B beyond the wipe");
}

/// Renders the harness, keeps the picture as `name`, and counts the black and the coloured
/// pixels of the view's picture (clear of the A/B row and the status line), returning also
/// the test for that area.
fn difference_pixels(
    harness: &mut Harness<'_, ExplorerApp>,
    name: &str,
) -> (usize, usize, impl Fn(u32, u32) -> bool + use<>) {
    let rect = harness
        .state()
        .viewport
        .as_ref()
        .and_then(Viewport::rect)
        .expect("laid out");
    let image = harness.render().expect("the harness renders");
    keep_screenshot(&image, name);
    let inside = move |x: u32, y: u32| {
        let p = egui::pos2(x as f32, y as f32);
        rect.contains(p) && p.y > rect.min.y + 30.0 && p.y < rect.max.y - 60.0
    };
    let (mut black, mut coloured) = (0, 0);
    for (x, y, p) in image.enumerate_pixels() {
        if inside(x, y) {
            black += usize::from(p.0 == [0, 0, 0, 255]);
            coloured += usize::from(p.0 != [0, 0, 0, 255]);
        }
    }
    (black, coloured, inside)
}

#[test]
fn the_difference_view_shows_where_phong_and_blinn_differ() {
    use shading_explorer::app::{AbMode, BSource};
    let Some(mut harness) = harness() else { return };
    {
        let app = harness.state_mut();
        app.ab.source = BSource::SwitchedModel;
        app.ab.mode = AbMode::Difference;
    }
    settle_ab(&mut harness);
    let (black, coloured, inside) = difference_pixels(&mut harness, "app-difference.png");
    // The background and the diffuse-only parts agree (black); the highlights differ.
    assert!(black > coloured && coloured > 500, "{black} black, {coloured} coloured");
    // The score over the objects (the legend writes it): Phong against Blinn at β = 4α
    // differ by some steps on average and by many at the highlights.
    let score = harness.state().ab.score().expect("both pictures on show");
    assert!(score.rms > 0.5 && score.max >= 8, "{score:?}");
    // The same B in the wipe: the pictures themselves come back in place of the heat map.
    harness.state_mut().ab.mode = AbMode::Wipe;
    settle_ab(&mut harness);
    let wipe = harness.render().expect("the harness renders");
    keep_screenshot(&wipe, "app-wipe.png");
    let lit = wipe
        .enumerate_pixels()
        .filter(|&(x, y, p)| inside(x, y) && p.0[0] > 100)
        .count();
    assert!(lit > 2000, "the wipe shows the lit objects: {lit} pixels");
}

/// "B: ground truth" after another B: B becomes A's exact picture at once, though A did not
/// change, and against the default exact per-fragment shading |A − B| is black inside the
/// objects (their outlines differ by MSAA's smoothing); swapping is off.
#[test]
fn the_ground_truth_as_b_differs_from_exact_shading_only_on_the_outline() {
    use shading_explorer::app::{AbMode, BSource};
    let Some(mut harness) = harness() else { return };
    {
        let app = harness.state_mut();
        app.ab.source = BSource::SwitchedModel;
        app.ab.mode = AbMode::Difference;
    }
    settle_ab(&mut harness);
    harness.get_by_label("B: ground truth").click();
    harness.run();
    assert_eq!(harness.state().ab.source, BSource::Truth);
    settle_ab(&mut harness);
    let (black, coloured, _) = difference_pixels(&mut harness, "app-difference-truth.png");
    assert!(
        black > 20 * coloured && coloured > 0,
        "{black} black, {coloured} coloured"
    );
    let swap = harness.get_by_label("swap");
    assert!(
        egui_kittest::kittest::NodeT::accesskit_node(&swap).is_disabled(),
        "the truth cannot be swapped into A"
    );
}

#[test]
fn snapshot_as_b_then_swap_exchanges_a_and_b() {
    use shading_explorer::app::{AbMode, BSource};
    let Some(mut harness) = harness() else { return };
    harness.run();
    harness.get_by_label("Snapshot as B").click();
    harness.run();
    assert_eq!(harness.state().ab.mode, AbMode::Wipe, "a new B shows at once");
    harness.get_by_label("Blinn (n·h)^β").click();
    harness.run();
    assert_eq!(harness.state().scene.model, Model::Blinn);
    harness.get_by_label("swap").click();
    harness.run();
    let app = harness.state();
    assert_eq!(app.scene.model, Model::Phong, "A is the snapshot again");
    assert!(
        matches!(&app.ab.source, BSource::Snapshot(b) if b.model == Model::Blinn),
        "B is the edited A"
    );
    harness.get_by_label("B: Phong/Blinn").click();
    harness.run();
    assert_eq!(harness.state().ab.source, BSource::SwitchedModel);
}

#[test]
fn showing_a_loaded_scene_never_changes_its_values() {
    let Some(mut harness) = harness() else { return };
    let text = "[[lights]]\nposition = [3.0, 4.0, 5.0]\ndiffuse = [50.0, 50.0, 50.0]\nattenuation = [1.0, 20.0, 0.0]\n\
                [[objects]]\nscale = [0.001, 1000.0, 2.0]\n[objects.material]\nshininess = 9000.0\n\
                [[lights]]\ndirection = [0.0, 0.0, 1.0]\nspecular = [100.0, 0.5, 0.0]\n";
    let loaded = shading_explorer::scene::parse(text, "edge.toml").expect("a valid scene at its limits");
    harness.state_mut().set_scene(loaded.clone());
    for light in [0, 1] {
        harness.state_mut().selected_light = light;
        settle(&mut harness);
        assert_eq!(harness.state().scene, loaded, "light {light} shown: nothing rewritten");
    }
    let dir = std::env::temp_dir().join(format!("shading-explorer-edge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("edge.toml");
    harness.state_mut().file_path = path.display().to_string();
    harness.get_by_label("Save").click();
    harness.run();
    let saved = shading_explorer::scene::load(&path).expect("the saved scene loads");
    assert_eq!(saved, loaded, "saved with the same numbers");
    std::fs::remove_dir_all(&dir).ok();
}

/// The 8-bit colour the core gives for the surface under pixel (x, y) of the viewport's view.
fn core_pixel(
    scene: &shading_explorer::scene::Scene,
    view: &shading_explorer::render::View,
    x: u32,
    y: u32,
) -> Option<[u8; 4]> {
    let (object, position, normal) = shading_explorer::render::pick(scene, view, x as f32 + 0.5, y as f32 + 0.5)?;
    let lights = scene.lights();
    let lighting = scene.lighting(&lights);
    let color = shading_explorer::shading::shade(&lighting, &scene.material(object), position, normal);
    Some(shading_explorer::render::to_rgba8(scene.displayed(color)))
}

#[test]
fn switching_the_specular_term_off_changes_the_pixels_as_the_core_predicts() {
    let Some(mut harness) = harness() else { return };
    // The sphere alone, so picking (which builds the meshes) stays cheap.
    harness.state_mut().scene.objects.truncate(1);
    settle(&mut harness);
    let with = harness.state().scene.clone();
    let viewport = harness.state().viewport.as_ref().expect("viewport");
    let (rect, view) = (viewport.rect().expect("laid out"), *viewport.view().expect("laid out"));
    let mut without = with.clone();
    without.terms.specular = false;
    // The view pixel where the core says the switch matters most.
    let (mut best, mut gap) = ((0, 0), 0);
    for y in (0..view.height).step_by(8) {
        for x in (0..view.width).step_by(8) {
            if let (Some(a), Some(b)) = (core_pixel(&with, &view, x, y), core_pixel(&without, &view, x, y)) {
                let d = (0..3).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0);
                if d > gap {
                    (best, gap) = ((x, y), d);
                }
            }
        }
    }
    assert!(gap > 40, "the highlight is worth {gap} steps");
    let on_screen = |image: &image::RgbaImage| {
        image
            .get_pixel(rect.min.x.ceil() as u32 + best.0, rect.min.y.ceil() as u32 + best.1)
            .0
    };
    let before = harness.render().expect("the harness renders");
    harness
        .get_all_by_label("specular")
        .next()
        .expect("the scene's term switch")
        .click();
    settle(&mut harness);
    assert_eq!(harness.state().scene, without, "only the specular switch changed");
    let after = harness.render().expect("the harness renders");
    keep_screenshot(&after, "app-terms.png");
    for (image, scene, what) in [(&before, &with, "specular on"), (&after, &without, "specular off")] {
        let (shown, core) = (
            on_screen(image),
            core_pixel(scene, &view, best.0, best.1).expect("on the surface"),
        );
        let d = (0..3).map(|k| shown[k].abs_diff(core[k])).max().unwrap_or(0);
        assert!(d <= 3, "{what}: shown {shown:?}, core {core:?}");
    }
}

#[test]
fn an_unreadable_session_scene_is_kept_and_not_overwritten_until_an_edit() {
    if shading_explorer::render::gpu::or_skip(shading_explorer::render::gpu::GpuContext::new()).is_none() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("shading-explorer-session-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("session-scene.toml");
    std::fs::write(&file, "model = \"gouraud\"\n").expect("writable");
    let state_dir = dir.clone();
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1100.0, 900.0))
        .with_max_steps(64)
        .wgpu()
        .build_eframe(move |cc| {
            ExplorerApp::new(
                cc,
                Options {
                    state_dir: Some(state_dir.clone()),
                    ..Options::default()
                },
            )
        });
    harness.run();
    assert!(harness.state().status.contains("kept as"), "{}", harness.state().status);
    harness.state_mut().save_session();
    assert_eq!(
        std::fs::read_to_string(&file).expect("there"),
        "model = \"gouraud\"\n",
        "held"
    );
    harness.get_by_label("Blinn (n·h)^β").click();
    harness.run();
    harness.state_mut().save_session();
    let saved = shading_explorer::scene::load(&file).expect("the edited scene was written");
    assert_eq!(saved.model, Model::Blinn);
    let aside = std::fs::read_to_string(dir.join("session-scene.unreadable.toml")).expect("kept beside");
    assert_eq!(aside, "model = \"gouraud\"\n");
    std::fs::remove_dir_all(dir).ok();
}

/// Steps enough frames for an edit to settle into an undo step (the harness's clock runs
/// 0.25 s a frame; a step is made after 0.5 s without change).
fn let_settle(harness: &mut Harness<'static, ExplorerApp>) {
    for _ in 0..4 {
        harness.step();
    }
}

#[test]
fn undo_and_redo_step_through_edits_and_a_drag_is_one_step() {
    use egui::{Key, Modifiers};
    let Some(mut harness) = harness() else { return };
    let_settle(&mut harness);
    let alpha = |h: &Harness<'static, ExplorerApp>| h.state().scene.objects[0].material().shininess;
    let (start_alpha, start_model) = (alpha(&harness), harness.state().scene.model);
    harness.get_by_label("Phong (v·r)^α").click();
    let_settle(&mut harness);
    // A drag: the slider moves on four frames in a row, then rests.
    for value in [100.0, 200.0, 300.0, 500.0] {
        harness
            .get_by_role_and_label(Role::Slider, "α")
            .set_value_accesskit(value);
        harness.step();
    }
    let_settle(&mut harness);
    assert!((alpha(&harness) - 500.0).abs() < 1.0);
    let camera = harness.state().scene.camera;
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.step();
    assert_eq!(alpha(&harness), start_alpha, "the whole drag undone at once");
    assert_eq!(harness.state().scene.model, Model::Phong, "the edit before it stays");
    assert_eq!(harness.state().scene.camera, camera, "undo leaves the view alone");
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.step();
    assert_eq!(harness.state().scene.model, start_model, "the model edit undone");
    harness.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    harness.step();
    assert_eq!(harness.state().scene.model, Model::Phong, "redo");
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Y);
    harness.step();
    assert!((alpha(&harness) - 500.0).abs() < 1.0, "redo again brings the drag back");
}

#[test]
fn shortcuts_switch_the_model_and_shading_hide_the_panel_present_and_open_help() {
    use egui::Key;
    use shading_explorer::scene::ShadingFrequency;
    let Some(mut harness) = harness() else { return };
    harness.run();
    harness.key_press(Key::M);
    harness.step();
    assert_eq!(harness.state().scene.model, Model::Blinn, "M");
    harness.key_press(Key::V);
    harness.step();
    assert_eq!(harness.state().scene.shading, ShadingFrequency::Vertex, "V");
    harness.key_press(Key::F1);
    harness.step();
    harness.step();
    harness.get_by_label_contains("Ctrl+Shift+Z");
    harness.get_by_label_contains("zoom the whole UI");
    harness.key_press(Key::P);
    harness.step();
    assert!(!harness.state().panel_shown);
    assert!(harness.query_by_label("Scene file").is_none(), "the panel is hidden");
    harness.key_press(Key::P);
    harness.step();
    // Presentation mode: larger UI, light theme, no panel; F11 again goes back. (Help closed,
    // and the model and shading switched back, for its picture.)
    for key in [Key::F1, Key::M, Key::V] {
        harness.key_press(key);
        harness.step();
    }
    assert!(!harness.state().help_open, "F1 again closes the help");
    harness.key_press(Key::F11);
    harness.step();
    assert!(harness.state().presentation);
    assert!((harness.ctx.zoom_factor() - 1.6).abs() < 1e-6);
    assert_eq!(harness.ctx.theme(), egui::Theme::Light);
    assert!(
        harness.query_by_label("Scene file").is_none(),
        "no panel while presenting"
    );
    harness.get_by_label_contains("Phong · α = 51.2 · per fragment");
    harness.key_press(Key::P);
    harness.step();
    harness.get_by_label("Scene file");
    harness.key_press(Key::P);
    harness.step();
    assert!(harness.query_by_label("Scene file").is_none(), "P hides it again");
    settle(&mut harness);
    keep_screenshot(&harness.render().expect("the harness renders"), "app-presentation.png");
    harness.key_press(Key::F11);
    harness.step();
    assert_eq!(harness.ctx.zoom_factor(), 1.0);
    assert_eq!(harness.ctx.theme(), egui::Theme::Dark);
    harness.get_by_label("Scene file");
    assert!(
        harness
            .query_by_label_contains("Phong · α = 51.2 · per fragment")
            .is_none(),
        "the caption is a switch outside presentation mode"
    );
    harness.get_by_label("caption").click();
    harness.step();
    harness.step();
    harness.get_by_label_contains("Phong · α = 51.2 · per fragment");
}

/// A file dropped on the window, as egui-winit hands it over.
#[derive(Debug)]
struct Dropped(std::path::PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &std::path::Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn a_dropped_scene_loads_names_the_title_and_asks_before_discarding_edits() {
    let Some(mut harness) = harness() else { return };
    harness.run();
    let plane = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/plane.toml");
    harness
        .input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(plane.clone())));
    harness.run();
    let app = harness.state();
    assert_eq!(
        app.scene.objects[0].shape,
        shading_explorer::scene::Shape::Plane,
        "{}",
        app.status
    );
    assert_eq!(app.window_title(), "plane.toml - shading-explorer");
    // An edit marks the title, and dropping a file now asks first.
    harness.get_by_label("Blinn (n·h)^β").click();
    harness.run();
    assert_eq!(harness.state().window_title(), "plane.toml * - shading-explorer");
    let sphere = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sphere.toml");
    harness
        .input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(sphere.clone())));
    harness.run();
    assert_eq!(
        harness.state().scene.objects[0].shape,
        shading_explorer::scene::Shape::Plane,
        "not yet"
    );
    harness.get_by_label("Cancel").click();
    harness.run();
    assert_eq!(harness.state().scene.model, Model::Blinn, "the edit is kept");
    assert!(
        harness.state().file_path.ends_with("plane.toml"),
        "a cancelled open leaves the file box naming the open file, for Ctrl+S: {}",
        harness.state().file_path
    );
    harness
        .input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(sphere.clone())));
    harness.run();
    harness.get_by_label("Discard and open").click();
    harness.run();
    assert_eq!(
        harness.state().scene.objects[0].shape,
        shading_explorer::scene::Shape::Sphere
    );
    assert_eq!(harness.state().window_title(), "sphere.toml - shading-explorer");
    // Both files are among the recent ones, newest first, and one click reopens the plane.
    let recent = harness.state().recent.clone();
    assert!(
        recent.len() == 2 && recent[0].ends_with("sphere.toml") && recent[1].ends_with("plane.toml"),
        "{recent:?}"
    );
    harness.get_by_role_and_label(Role::ComboBox, "recent").click();
    harness.run();
    harness.get_by_label(recent[1].as_str()).click_accesskit();
    harness.run();
    assert_eq!(
        harness.state().scene.objects[0].shape,
        shading_explorer::scene::Shape::Plane
    );
}

#[test]
fn a_modified_preset_says_so_and_a_field_resets_to_its_default() {
    let Some(mut harness) = harness() else { return };
    harness.run();
    harness.state_mut().scene.objects[0].material.diffuse = Some(glam::Vec3::new(0.1, 0.2, 0.3));
    harness.run();
    let combo = harness.get_by_role_and_label(Role::ComboBox, "preset");
    assert_eq!(combo.value().as_deref(), Some("gold (modified)"), "{combo:?}");
    harness.get_by_role_and_label(Role::Label, "k_d").scroll_to_me();
    harness.run();
    harness.get_by_role_and_label(Role::Label, "k_d").click_secondary();
    harness.run();
    harness.get_by_label_contains("Reset to the default (0.75164").click();
    harness.run();
    let gold = shading_explorer::scene::preset_material("gold").expect("known");
    assert_eq!(
        harness.state().scene.objects[0].material().diffuse,
        gold.diffuse,
        "k_d back to gold's"
    );
    harness.state_mut().scene.lights[0].diffuse = glam::Vec3::splat(7.0);
    harness.run();
    harness.get_by_role_and_label(Role::Label, "I_d").scroll_to_me();
    harness.run();
    harness.get_by_role_and_label(Role::Label, "I_d").click_secondary();
    harness.run();
    harness.get_by_label("Reset to the default (1, 1, 1)").click();
    harness.run();
    assert_eq!(
        harness.state().scene.lights[0].diffuse,
        shading_explorer::scene::LightSpec::default().diffuse
    );
    harness.state_mut().scene.objects[0].material.shininess = Some(3.0);
    harness.run();
    harness.get_by_label("reset").scroll_to_me();
    harness.run();
    harness.get_by_label("reset").click();
    harness.run();
    assert_eq!(
        harness.state().scene.objects[0].material,
        shading_explorer::scene::MaterialSpec::from_preset("gold"),
        "every field back to the preset's"
    );
}

#[test]
fn controls_explain_themselves_with_the_lectures_formulas() {
    let Some(mut harness) = harness() else { return };
    harness.run();
    open_more(&mut harness);
    for (control, formula) in [
        ("Phong (v·r)^α", "r = 2(l·n)n − l"),
        ("Blinn (n·h)^β", "h = (l + v)/|l + v|"),
        ("lecture", "I = k_a I_a + f(d)"),
        ("per vertex (Gouraud)", "interpolated across each triangle"),
    ] {
        harness.get_by_label(control).hover();
        harness.run();
        harness.get_by_label_contains(formula);
    }
    // Fields labelled together (a vector's three numbers) each say what they are and their range.
    for (label, text) in [
        ("scale", "unequal scales show why"),
        ("f(d) = 1/(a + b d + c d²)", "the constant part"),
    ] {
        let first = harness.get_all_by_label(label).next().expect("a labelled field");
        first.scroll_to_me();
        harness.run();
        harness
            .get_all_by_label(label)
            .next()
            .expect("a labelled field")
            .hover();
        harness.run();
        harness.get_by_label_contains(text);
    }
}

#[test]
fn a_field_resets_to_the_loaded_files_value() {
    let Some(mut harness) = harness() else { return };
    harness.run();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/sphere.toml");
    let file = shading_explorer::scene::load(&path).expect("shipped");
    harness.state_mut().file_path = path.display().to_string();
    harness.state_mut().load_file();
    harness.run();
    harness.state_mut().scene.objects[0].material.ambient = Some(glam::Vec3::splat(0.9));
    harness.run();
    harness.get_by_role_and_label(Role::Label, "k_a").scroll_to_me();
    harness.run();
    harness.get_by_role_and_label(Role::Label, "k_a").click_secondary();
    harness.run();
    harness.get_by_label_contains("Reset to sphere.toml's value").click();
    harness.run();
    let ambient = harness.state().scene.objects[0].material().ambient;
    assert_eq!(ambient, file.objects[0].material().ambient);
    assert_ne!(
        ambient,
        shading_explorer::scene::preset_material(shading_explorer::scene::DEFAULT_PRESET)
            .expect("known")
            .ambient,
        "the file's value is not the preset's, so the test tells them apart"
    );
}

/// Runs frames until the dialog's thread has answered (5 s at most).
fn until_answered(harness: &mut Harness<'static, ExplorerApp>) {
    let start = std::time::Instant::now();
    while harness.state().dialogs.is_open() {
        assert!(start.elapsed().as_secs() < 5, "the dialog never answered");
        harness.step();
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    harness.run();
}

#[test]
fn a_file_chosen_in_a_dialog_is_loaded_or_saved_and_a_cancel_changes_nothing() {
    use shading_explorer::app::Purpose;
    let Some(mut harness) = harness() else { return };
    harness.run();
    let ctx = harness.ctx.clone();
    // Open: the chosen file loads, as the Load button would.
    let plane = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/plane.toml");
    let chosen = plane.clone();
    harness
        .state_mut()
        .dialogs
        .ask(Purpose::Open, &ctx, move || Some(chosen));
    until_answered(&mut harness);
    assert_eq!(
        harness.state().scene.objects[0].shape,
        shading_explorer::scene::Shape::Plane,
        "{}",
        harness.state().status
    );
    assert_eq!(harness.state().file_path, plane.display().to_string());
    // Save as: the scene is written to the chosen file, which becomes the file box's path.
    let folder = tempfile::tempdir().expect("a temporary folder");
    let target = folder.path().join("chosen.toml");
    let chosen = target.clone();
    harness.get_by_label("Blinn (n·h)^β").click();
    harness.run();
    harness
        .state_mut()
        .dialogs
        .ask(Purpose::Save, &ctx, move || Some(chosen));
    until_answered(&mut harness);
    let saved = shading_explorer::scene::load(&target).expect("the chosen file holds the scene");
    assert_eq!(saved.model, Model::Blinn);
    assert_eq!(harness.state().window_title(), "chosen.toml - shading-explorer");
    // Cancel: nothing changes but the status line.
    harness.state_mut().dialogs.ask(Purpose::Open, &ctx, || None);
    until_answered(&mut harness);
    assert_eq!(harness.state().status, "no file chosen");
    assert_eq!(harness.state().file_path, target.display().to_string());
    assert_eq!(harness.state().scene.model, Model::Blinn);
}

/// eframe's storage, in memory: what the window keeps between sessions.
#[derive(Default)]
struct MemoryStorage(std::collections::HashMap<String, String>);

impl eframe::Storage for MemoryStorage {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_owned(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

#[test]
fn a_collapsed_section_stays_collapsed_in_the_next_session() {
    let Some(mut first) = harness() else { return };
    first.run();
    assert!(first.query_by_label("Lights (1)").is_some(), "Lights opens by default");
    first.get_by_label("Lights").click();
    first.run();
    assert!(first.query_by_label("Lights (1)").is_none(), "collapsed");
    // What eframe writes on exit (egui's memory, as RON under its key) and reads at start.
    let mut storage = MemoryStorage::default();
    first
        .ctx
        .memory(|memory| eframe::set_value(&mut storage, "egui", memory));
    drop(first);
    let Some(mut next) = harness() else { return };
    let memory: egui::Memory = eframe::get_value(&storage, "egui").expect("egui's memory reads back");
    next.ctx.memory_mut(|m| *m = memory);
    next.run();
    assert!(next.query_by_label("Lights (1)").is_none(), "still collapsed");
    assert!(
        next.query_by_role_and_label(Role::Slider, "α").is_some(),
        "Material stays open"
    );
}

#[test]
fn built_in_scenes_open_untitled_reset_the_view_aids_and_ask_over_unsaved_edits() {
    let Some(mut harness) = harness() else { return };
    harness.run();
    // A shipped scene writes its preset's values out: it is not "(modified)".
    let teapot = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/teapot.toml");
    harness.state_mut().file_path = teapot.display().to_string();
    harness.state_mut().load_file();
    harness.run();
    let combo = harness.get_by_role_and_label(Role::ComboBox, "preset");
    assert_eq!(combo.value().as_deref(), Some("chrome"), "{combo:?}");
    // A gallery case replaces it untitled: Ctrl+S can no longer write over teapot.toml.
    let before = std::fs::read(&teapot).expect("the shipped scene");
    harness.state_mut().hedgehog.shown = true;
    open_more(&mut harness);
    harness.get_by_role_and_label(Role::ComboBox, "failure gallery").click();
    harness.run();
    harness.get_by_label("Gouraud at 8 bands, α = 200").click();
    harness.run();
    assert!(
        harness.state().file_path.is_empty(),
        "untitled: {}",
        harness.state().file_path
    );
    assert!(
        harness.state().window_title().starts_with("untitled"),
        "{}",
        harness.state().window_title()
    );
    assert!(
        !harness.state().hedgehog.shown,
        "the hedgehog was about the scene that went"
    );
    harness.state_mut().scene.exposure = 2.0;
    harness.run();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    harness.run();
    assert_eq!(
        std::fs::read(&teapot).expect("still there"),
        before,
        "the shipped file is untouched"
    );
    assert!(
        harness.state().status.contains("untitled"),
        "{}",
        harness.state().status
    );
    // With that edit unsaved, a layout asks first; Cancel keeps the edited scene.
    click_in_panel(&mut harness, "Red Book plate");
    harness.get_by_label("Cancel").click();
    harness.run();
    assert_eq!(harness.state().scene.exposure, 2.0, "kept");
    assert_eq!(harness.state().scene.objects.len(), 1, "still the gallery case");
    click_in_panel(&mut harness, "Red Book plate");
    harness.get_by_label("Discard and open").click();
    harness.run();
    assert_eq!(harness.state().scene.objects.len(), 24, "the plate");
}

#[test]
fn a_scene_over_the_frame_budget_is_not_drawn_and_says_why() {
    let Some(mut harness) = harness() else { return };
    settle(&mut harness);
    let teapot = shading_explorer::scene::ObjectSpec {
        shape: shading_explorer::scene::Shape::Teapot,
        tessellation: shading_explorer::scene::Tessellation::Level(128),
        ..shading_explorer::scene::ObjectSpec::default()
    };
    // 64 teapots at level 128: 28 M triangles, 3.2 s and 1.2 GB a frame before the check.
    harness.state_mut().scene.objects = vec![teapot; 64];
    harness.run();
    harness.get_by_label_contains("not drawn: the scene asks for");
    harness.get_by_label_contains("over the budget of 8000000");
    let viewport = harness.state().viewport.as_ref().expect("viewport");
    assert!(!viewport.busy(), "nothing was asked of the drawing threads");
    // Back within the budget, it draws again.
    harness.state_mut().scene.objects.truncate(1);
    settle(&mut harness);
    assert!(harness.query_by_label_contains("not drawn:").is_none());
}

#[test]
fn the_labels_switch_writes_each_objects_material_under_it() {
    let Some(mut harness) = harness() else { return };
    settle(&mut harness);
    let plain = harness.render().expect("the harness renders");
    harness.get_by_label("labels").click();
    harness.run();
    assert!(harness.state().viewport.as_ref().expect("viewport").labels);
    let labelled = harness.render().expect("the harness renders");
    keep_screenshot(&labelled, "app-labels.png");
    // "gold" and "plain" on their plates below the sphere and the teapot: changed pixels in
    // the view's lower half only (the checkbox itself changes a few at the top).
    let (w, h) = labelled.dimensions();
    let changed = |rows: std::ops::Range<u32>| {
        rows.flat_map(|y| (0..w).map(move |x| (x, y)))
            .filter(|&(x, y)| plain.get_pixel(x, y) != labelled.get_pixel(x, y))
            .count()
    };
    assert!(changed(h / 2..h) > 200, "the names are drawn: {}", changed(h / 2..h));
}

#[test]
fn a_selection_past_the_lists_end_is_brought_back_not_indexed() {
    let Some(mut harness) = harness() else { return };
    harness.run();
    // As after an undo that removes the object or light just added and selected.
    harness.state_mut().selected_object = 5;
    harness.state_mut().selected_light = 3;
    harness.run();
    assert_eq!(harness.state().selected_object, harness.state().scene.objects.len() - 1);
    assert_eq!(harness.state().selected_light, 0);
}
