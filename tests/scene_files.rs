//! Scene files: every malformed file in `tests/bad_input` is rejected with the line, key and
//! message its first line expects; every scene in `scenes/` loads; documents round-trip.

use caustic::core::material::Material;
use caustic::core::scene::{SceneDoc, load_scene, parse_scene};
use std::path::{Path, PathBuf};

struct Expectation {
    line: Option<usize>,
    key: Option<String>,
    msg: String,
}

/// Parses `# expect: line=N key=K msg=TEXT` (empty values mean "none").
fn expectation(src: &str) -> Expectation {
    let first = src.lines().next().unwrap_or_default();
    let rest = first.strip_prefix("# expect:").expect("first line is an expectation").trim();
    let field = |name: &str| -> String {
        let start = rest.find(&format!("{name}=")).map(|i| i + name.len() + 1).unwrap();
        let tail = &rest[start..];
        let end = if name == "msg" { tail.len() } else { tail.find(' ').unwrap_or(tail.len()) };
        tail[..end].trim().to_string()
    };
    let line = field("line");
    let key = field("key");
    Expectation {
        line: if line.is_empty() { None } else { Some(line.parse().unwrap()) },
        key: if key.is_empty() { None } else { Some(key) },
        msg: field("msg"),
    }
}

fn files_in(dir: &str, ext: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    v.sort();
    v
}

#[test]
fn every_bad_scene_is_rejected_with_line_key_and_message() {
    let files = files_in("tests/bad_input", "toml");
    assert!(files.len() >= 10, "the corpus must hold at least ten malformed scenes");
    for path in files {
        let src = std::fs::read_to_string(&path).unwrap();
        let want = expectation(&src);
        let err = match load_scene(&path) {
            Ok(_) => panic!("{} was accepted", path.display()),
            Err(e) => e,
        };
        let name = path.display();
        assert_eq!(err.line, want.line, "{name}: line of {err}");
        assert_eq!(err.key, want.key, "{name}: key of {err}");
        assert!(
            err.message.contains(&want.msg),
            "{name}: message {:?} lacks {:?}",
            err.message,
            want.msg
        );
        let text = err.to_string();
        assert!(!text.contains('\n'), "{name}: error is not one line: {text}");
        assert!(
            text.contains(path.file_name().unwrap().to_str().unwrap()),
            "{name}: error does not name the file"
        );
    }
}

#[test]
fn every_example_scene_loads() {
    let files = files_in("scenes", "toml");
    assert!(files.len() >= 4);
    for path in files {
        let (doc, scene) = load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(!doc.objects.is_empty());
        assert_eq!(scene.camera.width, doc.camera.width);
    }
}

/// The full Stanford dragon, a gzipped ASCII PLY, loads with every vertex and face of its
/// header (`element vertex 437645`, `element face 871414`), and its lowest vertex is the
/// file's (0.0527295, found with awk on the decompressed text).
#[test]
fn full_dragon_ply_loads_every_triangle() {
    let (_, scene) = load_scene(Path::new("scenes/dragon_full.toml")).unwrap();
    assert_eq!(scene.stats.triangles, 871_414);
    let mesh = caustic::core::scene::ply::load_ply(Path::new("assets/dragon_vrip.ply.gz")).unwrap();
    assert_eq!(mesh.positions.len(), 437_645);
    assert_eq!(mesh.triangles.len(), 871_414);
    let b = mesh.positions.iter().fold(f32::INFINITY, |m, p| m.min(p.y));
    assert_eq!(b, 0.0527295, "lowest y");
}

#[test]
fn documents_round_trip_through_toml() {
    for path in files_in("scenes", "toml") {
        let (doc, _) = load_scene(&path).unwrap();
        let text = doc.to_toml();
        let again: SceneDoc =
            parse_scene(&text, None).unwrap_or_else(|e| panic!("{}: {e}\n{text}", path.display()));
        assert_eq!(doc, again, "{}", path.display());
    }
}

#[test]
fn mesh_without_material_uses_its_mtl_materials() {
    let dir = tempfile::tempdir().unwrap();
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    let scene = format!(
        r#"
[camera]
position = [0.0, 0.0, 3.0]
look_at = [0.0, 0.0, 0.0]
fov_y = 40.0
[[objects]]
kind = "mesh"
file = "{}"
"#,
        assets.join("mtl_cube.obj").display()
    );
    let path = dir.path().join("cube.toml");
    std::fs::write(&path, scene).unwrap();
    let (_, scene) = load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.materials.len(), 2, "{:?}", scene.material_names);
    let textured = scene
        .materials
        .iter()
        .filter(|m| matches!(m, Material::Diffuse(d) if d.albedo.is_textured()))
        .count();
    let phong = scene
        .materials
        .iter()
        .filter(|m| matches!(m, Material::Phong(p) if p.shininess == 80.0))
        .count();
    assert_eq!((textured, phong), (1, 1));
    let mesh = &scene.geometry.shapes.meshes[0];
    assert_eq!(mesh.indices.len(), 12);
    let used: std::collections::BTreeSet<u32> = mesh.face_materials.iter().copied().collect();
    assert_eq!(used.len(), 2, "both MTL materials are used by faces");
}

#[test]
fn unknown_keys_anywhere_are_errors() {
    let base = "[camera]\nposition = [0.0, 0.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 40.0\n";
    for extra in [
        "[render]\nsampels = 4\n",
        "[camera2]\nx = 1\n",
        "[materials.m]\nkind = \"diffuse\"\ncolour = [1.0, 1.0, 1.0]\n",
    ] {
        let src = format!("{base}{extra}");
        let err = parse_scene(&src, None).unwrap_err();
        assert!(err.message.contains("unknown field"), "{err}");
        assert!(err.line.is_some_and(|l| l >= 5), "{err}");
    }
}
