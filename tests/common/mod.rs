//! Helpers shared by the integration tests.
#![allow(dead_code)]

use caustic::core::film::Film;
use caustic::core::integrator;
use caustic::core::render::{RenderOptions, render};
use caustic::core::scene::{Scene, parse_scene};
use glam::Vec3;
use std::path::Path;

/// Compiles scene text; relative paths resolve against the crate's `scenes/` folder.
pub fn scene_from_str(src: &str) -> Scene {
    let doc = parse_scene(src, None).unwrap_or_else(|e| panic!("{e}"));
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    Scene::compile(&doc, &base).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders with the scene's integrator; panics if any sample came out NaN or infinite.
pub fn render_scene(scene: &Scene, spp: u32, seed: u64) -> Film {
    let integrator = integrator::create(scene.settings.integrator, scene).unwrap();
    let opts = RenderOptions {
        spp,
        seed,
        ..Default::default()
    };
    let (film, stats) = render(scene, integrator.as_ref(), &opts);
    assert_eq!(stats.non_finite, 0, "non-finite samples");
    film
}

/// A camera looking down -z at the origin from z = 3 with a narrow field of view.
pub const CAMERA: &str = "[camera]\nposition = [0.0, 0.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 2.0\nwidth = 8\nheight = 8\n";

/// A subdivided icosahedron on the unit sphere, wound outwards: (vertices, faces).
pub fn icosphere(levels: u32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut v: Vec<Vec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid: std::collections::HashMap<(u32, u32), u32> = std::collections::HashMap::new();
        let mut next = Vec::new();
        for [a, b, c] in f {
            let mut m = |x: u32, y: u32| {
                *mid.entry((x.min(y), x.max(y))).or_insert_with(|| {
                    v.push(((v[x as usize] + v[y as usize]) * 0.5).normalize());
                    v.len() as u32 - 1
                })
            };
            let (ab, bc, ca) = (m(a, b), m(b, c), m(c, a));
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = next;
    }
    (v, f)
}

/// An example scene from `scenes/`, resized to `width` (keeping its aspect) and edited.
pub fn example_scene(
    name: &str,
    width: u32,
    edit: impl FnOnce(&mut caustic::core::scene::SceneDoc),
) -> (caustic::core::scene::SceneDoc, Scene) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name);
    let (mut doc, _) = caustic::core::scene::load_scene(&path).unwrap();
    let aspect = doc.camera.height as f32 / doc.camera.width as f32;
    doc.camera.width = width;
    doc.camera.height = (width as f32 * aspect).round() as u32;
    edit(&mut doc);
    let scene = Scene::compile(&doc, path.parent().unwrap()).unwrap();
    (doc, scene)
}
