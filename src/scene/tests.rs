//! Scene files: defaults, presets, validation messages with their locations, round trips.

use super::*;

fn parse_err(text: &str) -> SceneError {
    parse(text, "test.toml").expect_err("the scene must be rejected")
}

#[test]
fn empty_file_is_the_default_scene() {
    assert_eq!(parse("", "empty.toml").expect("valid"), Scene::default());
}

#[test]
fn absent_lights_and_objects_mean_the_built_in_ones_and_empty_lists_mean_none() {
    let absent = parse("model = \"phong\"", "absent.toml").expect("valid");
    assert_eq!((absent.lights.len(), absent.objects.len()), (1, 2));
    let empty = parse("lights = []\nobjects = []", "empty-lists.toml").expect("valid");
    assert_eq!((empty.lights.len(), empty.objects.len()), (0, 0));
    let round = parse(&empty.to_toml(), "round.toml").expect("valid");
    assert_eq!(
        (round.lights.len(), round.objects.len()),
        (0, 0),
        "an empty scene stays empty when saved"
    );
}

#[test]
fn default_scene_round_trips_through_toml() {
    let scene = Scene::default();
    let text = scene.to_toml();
    assert_eq!(parse(&text, "round.toml").expect("valid"), scene);
}

#[test]
fn issue_example_parses_with_preset_overrides() {
    let text = r#"
model = "blinn"
shading = "fragment"
convention = "lecture"
viewer = "local"
background = [0.0, 0.0, 0.0]
global_ambient = [0.0, 0.0, 0.0]

[camera]
eye = [0.0, 0.0, 5.0]
target = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
projection = "perspective"
fov_y_deg = 45.0

[[lights]]
position = [5.0, 5.0, 5.0]
ambient = [0.2, 0.2, 0.2]
diffuse = [1.0, 1.0, 1.0]
specular = [1.0, 1.0, 1.0]
attenuation = [1.0, 0.0, 0.0]

[[objects]]
shape = "sphere"
translate = [0.0, 0.0, 0.0]
scale = [1.0, 1.0, 1.0]
rotate_deg = [0.0, 0.0, 0.0]
tessellation = "auto"
[objects.material]
preset = "gold"
specular = [0.63, 0.56, 0.37]
shininess = 51.2
"#;
    let scene = parse(text, "example.toml").expect("valid");
    let m = scene.objects[0].material();
    assert_eq!(
        m.ambient,
        glam::Vec3::new(0.24725, 0.1995, 0.0745),
        "from the gold preset"
    );
    assert_eq!(m.specular, glam::Vec3::new(0.63, 0.56, 0.37), "overridden");
    assert!((m.halfway_exponent - 204.8).abs() < 1e-4, "β = 4α when absent");
}

#[test]
fn red_book_presets_use_table_shine_times_128() {
    let gold = preset_material("gold").expect("known");
    assert!((gold.shininess - 51.2).abs() < 1e-4);
    assert_eq!(red_book_names().count(), 24);
    assert!(red_book_names().all(|n| preset_material(n).is_some()));
    assert!((preset_material("black_rubber").expect("known").shininess - 10.0).abs() < 1e-4);
}

#[test]
fn validation_errors_name_file_line_column_field_and_range() {
    let e = parse_err("[[objects]]\nshape = \"teapot\"\n\n[[objects]]\n[objects.material]\nshininess = -3.0\n");
    assert_eq!(e.path.as_deref(), Some("objects[1].material.shininess"));
    assert_eq!(e.location, Some((6, 13)));
    assert!(e.message.contains("[0, 10000]"), "{e}");
    assert!(
        e.to_string()
            .starts_with("test.toml:6:13: objects[1].material.shininess:"),
        "{e}"
    );
}

#[test]
fn rejects_each_kind_of_bad_value() {
    let cases = [
        ("background = [0.0, nan, 0.0]", "background", "range"),
        ("global_ambient = [0.0, inf, 0.0]", "global_ambient", "range"),
        (
            "[[lights]]\ndirection = [0.0, 0.0, 0.0]",
            "lights[0].direction",
            "non-zero",
        ),
        (
            "[[lights]]\nposition = [1.0, 0.0, 0.0]\ndirection = [0.0, 1.0, 0.0]",
            "lights[0]",
            "both",
        ),
        (
            "[[lights]]\nposition = [1.0, 0.0, 0.0]\nattenuation = [0.0, 0.0, 0.0]",
            "lights[0].attenuation",
            "all 0",
        ),
        (
            "[[lights]]\nposition = [1.0, 0.0, 0.0]\ndiffuse = [-1.0, 0.0, 0.0]",
            "lights[0].diffuse",
            "range",
        ),
        (
            "[camera]\neye = [1.0, 2.0, 3.0]\ntarget = [1.0, 2.0, 3.0]",
            "camera.target",
            "differ",
        ),
        ("[camera]\nup = [0.0, 0.0, -2.0]", "camera.up", "parallel"),
        ("[camera]\nfov_y_deg = 180.0", "camera.fov_y_deg", "(0, 180)"),
        (
            "[[objects]]\ntessellation = 100000",
            "objects[0].tessellation",
            "[2, 128]",
        ),
        ("[[objects]]\nscale = [1.0, 0.0, 1.0]", "objects[0].scale", "range"),
        (
            "[[objects]]\n[objects.material]\npreset = \"unobtainium\"",
            "objects[0].material.preset",
            "gold",
        ),
        (
            "[[objects]]\n[objects.material]\ndiffuse = [2.0, 0.0, 0.0]",
            "objects[0].material.diffuse",
            "[0, 1]",
        ),
    ];
    for (text, path, needle) in cases {
        let e = parse_err(text);
        assert_eq!(e.path.as_deref(), Some(path), "{text}: {e}");
        assert!(e.message.contains(needle), "{text}: {e}");
        assert!(e.location.is_some(), "{text}: {e}");
    }
}

#[test]
fn light_without_position_or_direction_is_rejected() {
    let e = parse_err("[[lights]]\nposition = [1.0, 2.0, 3.0]\n[[lights]]\nambient = [0.1, 0.1, 0.1]\n");
    assert_eq!(e.path.as_deref(), Some("lights[1]"));
    assert!(e.message.contains("neither"), "{e}");
}

#[test]
fn syntax_and_type_errors_carry_location_and_path() {
    let e = parse_err("[[objects]]\nshape = \"cube\"\n");
    assert_eq!(e.location, Some((2, 9)));
    assert_eq!(e.path.as_deref(), Some("objects[0].shape"));
    assert!(e.message.contains("sphere"), "{e}");

    let e = parse_err("model = \"phong\"\nshinyness = 3\n");
    assert_eq!(e.location.map(|l| l.0), Some(2));
    assert!(e.message.contains("unknown field"), "{e}");

    let e = parse_err("[camera\n");
    assert_eq!(e.location.map(|l| l.0), Some(1));

    let e = parse_err("[[objects]]\ntessellation = \"fine\"\n");
    assert_eq!(e.path.as_deref(), Some("objects[0].tessellation"));
}

#[test]
fn save_writes_through_a_temporary_file() {
    let dir = std::env::temp_dir().join(format!("scene-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("s.toml");
    let scene = Scene {
        model: crate::shading::Model::Phong,
        ..Scene::default()
    };
    save(&scene, &path).expect("written");
    assert_eq!(load(&path).expect("valid"), scene);
    assert_eq!(
        std::fs::read_dir(&dir).expect("listable").count(),
        1,
        "no temporary file left"
    );
    let missing = save(&scene, &dir.join("no-such-dir").join("s.toml"));
    assert!(missing.is_err());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn term_switches_zero_what_they_turn_off_and_round_trip() {
    let text = r#"
global_ambient = [0.1, 0.1, 0.1]

[terms]
specular = false
emission = false

[[lights]]
position = [5.0, 5.0, 5.0]
diffuse = [0.7, 0.7, 0.7]
specular = [0.9, 0.9, 0.9]

[[lights]]
direction = [0.0, 1.0, 0.0]
terms = { diffuse = false }

[[objects]]
material = { preset = "gold", emission = [0.3, 0.0, 0.0] }
"#;
    let scene = parse(text, "terms.toml").expect("valid");
    let lights = scene.lights();
    assert_eq!(
        lights[0].diffuse,
        Vec3::splat(0.7),
        "diffuse stays on for the first light"
    );
    assert_eq!(lights[0].specular, Vec3::ZERO, "specular is off for the scene");
    assert_eq!(lights[1].diffuse, Vec3::ZERO, "diffuse is off for the second light");
    assert_eq!(lights[1].ambient, Vec3::splat(0.2), "its ambient stays on");
    assert_eq!(scene.material(0).emission, Vec3::ZERO, "emission is off");
    assert_eq!(
        scene.objects[0].material().emission,
        Vec3::new(0.3, 0.0, 0.0),
        "the file keeps it"
    );
    assert_eq!(scene.lighting(&lights).global_ambient, Vec3::splat(0.1));
    let text = scene.to_toml();
    assert!(text.contains("[terms]") && text.contains("specular = false"), "{text}");
    assert_eq!(parse(&text, "round.toml").expect("valid"), scene, "round trip");
    assert!(
        !Scene::default().to_toml().contains("terms"),
        "all-on switches are not written"
    );

    let mut dark = scene.clone();
    dark.terms.ambient = false;
    let lights = dark.lights();
    assert_eq!(
        dark.lighting(&lights).global_ambient,
        Vec3::ZERO,
        "ambient off drops k_a A"
    );
    assert!(lights.iter().all(|l| l.ambient == Vec3::ZERO), "and every k_a I_a");

    let error = parse_err("[[lights]]\nposition = [1.0, 1.0, 1.0]\nterms = { emission = false }\n");
    assert!(error.to_string().contains("emission"), "{error}");
}

#[test]
fn exposure_is_a_display_multiplier_validated_and_round_tripped() {
    let scene = parse("exposure = 8.0\n", "exposure.toml").expect("valid");
    assert_eq!(
        scene.displayed(Vec3::new(0.05, 0.2, 0.0)),
        Vec3::new(0.4, 1.0, 0.0),
        "times 8, clamped"
    );
    assert_eq!(parse(&scene.to_toml(), "round.toml").expect("valid"), scene);
    let error = parse_err("exposure = 0.0\n");
    assert!(
        error.to_string().contains("exposure") && error.to_string().contains("[0.015625, 64]"),
        "{error}"
    );
}

#[test]
fn the_shipped_plane_loads_and_normal_methods_follow_the_shape() {
    let scene = load(std::path::Path::new("scenes/plane.toml")).expect("shipped plane scene");
    assert_eq!(scene.objects[0].shape, Shape::Plane);
    let teapot = "[[objects]]\nshape = \"teapot\"\nnormals = \"face\"\n";
    assert_eq!(
        parse(teapot, "t.toml").expect("teapots take face normals").objects[0].normals,
        NormalMethod::Face
    );
    let error = parse("[[objects]]\nshape = \"teapot\"\nnormals = \"parametric\"\n", "t.toml")
        .expect_err("the teapot's partials are its gradient")
        .to_string();
    assert!(
        error.contains("objects[0].normals") && error.contains("\"parametric\" does not apply to a teapot"),
        "{error}"
    );
    assert!(
        error.contains("\"exact\", \"gradient\", \"averaged\", \"face\""),
        "{error}"
    );
}

#[test]
fn a_vector_is_exactly_three_numbers() {
    for (text, expected) in [
        (
            "background = [0.1, 0.2, 0.3, 0.4]\n",
            "invalid length 4, expected exactly three numbers",
        ),
        (
            "background = [0.1, 0.2]\n",
            "invalid length 2, expected exactly three numbers",
        ),
        ("background = [0.1, 0.2, 0.3, \"junk\", {a = 1}]\n", "invalid type"),
        ("[[lights]]\nposition = [1.0, 2.0, 3.0, 4.0]\n", "invalid length 4"),
        ("[[objects]]\n[objects.material]\ndiffuse = [0.5]\n", "invalid length 1"),
    ] {
        let error = parse_err(text).to_string();
        assert!(
            error.contains(expected) && error.starts_with("test.toml:"),
            "{text}: {error}"
        );
    }
    let scene = parse(
        "background = [0.1, 0.2, 0.3]\n[[lights]]\nposition = [1.0, 2.0, 3.0]\n",
        "t.toml",
    )
    .expect("valid");
    assert_eq!(scene.background, Vec3::new(0.1, 0.2, 0.3));
    assert_eq!(scene.lights[0].position, Some(Vec3::new(1.0, 2.0, 3.0)));
}

#[test]
fn messages_name_the_key_the_table_kind_and_cut_long_quotes() {
    let error = parse_err("model = \"phong\"\nmodel = \"blinn\"\n").to_string();
    assert_eq!(
        error,
        "test.toml:2:1: duplicate key `model`: each key may appear once in a table"
    );
    let error = parse_err("[[camera]]\neye = [0.0, 0.0, 1.0]\n").to_string();
    assert_eq!(
        error,
        "test.toml:1:3: camera: is one table: write [camera], not [[camera]]"
    );
    let error = parse_err("[objects]\nshape = \"teapot\"\n").to_string();
    assert!(error.contains("objects: is a list: write [[objects]]"), "{error}");
    let error = parse_err("[[objects]]\ntessellation = 9223372036854775808\n").to_string();
    assert!(error.ends_with("a whole number in [2, 128]"), "{error}");
    let error = parse_err(&format!("model = \"{}\"\n", "x".repeat(100_000))).to_string();
    assert!(error.chars().count() < 250 && error.contains("xxx…xxx"), "{error}");
}

#[test]
fn a_long_bad_value_is_quoted_to_about_a_hundred_characters() {
    let long = "y".repeat(300_000);
    let cases = [
        format!("[[objects]]\n[objects.material]\npreset = \"{long}\"\n"),
        format!("exposure = \"{long}\"\n"),
        format!("[[objects]]\nshape = \"{long}\"\n"),
        format!("{long} = 1\n"),
    ];
    for text in cases {
        let error = parse_err(&text).to_string();
        let run = error.split(|c| c != 'y').map(str::len).max().unwrap_or(0);
        assert!(
            run <= 100 && error.contains("y…y"),
            "{}",
            &error[..error.len().min(500)]
        );
    }
}

#[test]
fn an_extreme_number_is_quoted_as_written() {
    let error = parse_err("exposure = 1e308\n").to_string();
    assert!(error.contains("1e308 is outside the allowed range"), "{error}");
    let error = parse_err("[[objects]]\nscale = [1.0, 5e-324, 1.0]\n").to_string();
    assert!(error.contains("5e-324, component 1, is outside"), "{error}");
    let error = parse_err("[camera]\nfov_y_deg = -1e40\n").to_string();
    assert!(error.contains("-1e40 must be inside (0, 180)"), "{error}");
    let error = parse_err("exposure = 100\n").to_string();
    assert!(error.contains("100 is outside"), "{error}");
}

#[test]
fn a_saved_scene_reads_like_a_shipped_one_and_loads_back() {
    let text = Scene::default().to_toml();
    assert!(text.starts_with("# A scene written by shading-explorer"), "{text}");
    assert!(
        text.contains("background = [0.08, 0.08, 0.08]\n"),
        "vectors on one line: {text}"
    );
    assert!(text.lines().count() < 50, "{} lines:\n{text}", text.lines().count());
    let order: Vec<usize> = ["model = ", "[camera]", "[[lights]]", "[[objects]]"]
        .iter()
        .map(|key| text.find(key).unwrap_or_else(|| panic!("{key} in {text}")))
        .collect();
    assert!(
        order.windows(2).all(|w| w[0] < w[1]),
        "the shipped files' order: {text}"
    );
    // Non-default scenes: fixed levels, directional lights, every normal method, term switches.
    let mut scene = parse(include_str!("../../scenes/redbook-teapots.toml"), "plate").expect("shipped");
    scene.exposure = 4.0;
    scene.terms.specular = false;
    for (k, &method) in Shape::Sphere.normal_methods().iter().enumerate() {
        let mut object = ObjectSpec {
            normals: method,
            tessellation: Tessellation::Level(3 + k as i64),
            ..ObjectSpec::default()
        };
        object.material.halfway_ratio = Some(2.0);
        scene.objects.push(object);
    }
    scene.lights[0].terms = Some(LightTermSwitches {
        diffuse: false,
        ..LightTermSwitches::default()
    });
    assert_eq!(parse(&scene.to_toml(), "round trip").expect("loads back"), scene);
}

#[test]
fn field_paths_split_into_keys_and_indices() {
    use PathStep::{Index, Key};
    assert_eq!(
        field_path("objects[1].material.shininess"),
        Ok(vec![Key("objects"), Index(1), Key("material"), Key("shininess")])
    );
    assert_eq!(field_path("grid[2][3]"), Ok(vec![Key("grid"), Index(2), Index(3)]));
    assert_eq!(
        field_path("objects[x].scale"),
        Err("bad index in \"objects[x]\"".to_owned())
    );
    assert_eq!(field_path("objects[1"), Err("bad index in \"objects[1\"".to_owned()));
    assert_eq!(field_path("lights..position"), Err("empty name in \"\"".to_owned()));
}
