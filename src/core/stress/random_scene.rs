//! Random scenes for the stability checks: spheres, planes, clipped quadrics and meshes with
//! random materials (every kind, IOR 1 to 3, Phong exponents to 2000), point lights, a
//! random camera and background. Relative paths resolve against the crate's `scenes/`.

use crate::core::integrator;
use crate::core::math::Pcg32;
use crate::core::render::{RenderOptions, render};
use crate::core::scene::{IntegratorKind, Scene, parse_scene};
use std::fmt::Write as _;
use std::path::Path;

/// A random scene: spheres, planes, quadrics and a mesh with random materials, lights and
/// camera.
pub fn random_scene(seed: u64) -> String {
    let mut r = Pcg32::new(seed, 77);
    let mut f = |lo: f32, hi: f32| lo + (hi - lo) * r.next_f32();
    let mut s = String::new();
    let cam = [f(-3.0, 3.0), f(0.2, 3.0), f(2.0, 5.0)];
    let _ = write!(
        s,
        "[camera]\nposition = [{}, {}, {}]\nlook_at = [{}, {}, {}]\nfov_y = {}\nwidth = 12\nheight = 9\n\
         [render]\nmax_depth = 8\nphotons = 3000\ncaustic_photons = 6000\nk_nearest = 8\nbackground = [{}, {}, {}]\n",
        cam[0],
        cam[1],
        cam[2],
        f(-0.5, 0.5),
        f(0.0, 1.0),
        f(-0.5, 0.5),
        f(10.0, 120.0),
        f(0.0, 0.3),
        f(0.0, 0.3),
        f(0.0, 0.3)
    );
    let kinds = ["diffuse", "phong", "mirror", "dielectric", "emissive"];
    for (i, k) in kinds.iter().enumerate() {
        let _ = write!(s, "[materials.m{i}]\nkind = \"{k}\"\n");
        match *k {
            "dielectric" => {
                let _ = writeln!(s, "ior = {}", f(1.0, 3.0));
            }
            "emissive" => {
                let _ = writeln!(
                    s,
                    "radiance = [{}, {}, {}]",
                    f(0.0, 50.0),
                    f(0.0, 50.0),
                    f(0.0, 50.0)
                );
            }
            "phong" => {
                let _ = writeln!(s, "shininess = {}", f(0.0, 2000.0));
            }
            _ => {}
        }
    }
    for _ in 0..(f(0.0, 3.0) as u32) {
        let _ = write!(
            s,
            "[[lights]]\nkind = \"point\"\nposition = [{}, {}, {}]\nintensity = [{}, {}, {}]\n",
            f(-2.0, 2.0),
            f(0.0, 3.0),
            f(-2.0, 2.0),
            f(0.0, 20.0),
            f(0.0, 20.0),
            f(0.0, 20.0)
        );
    }
    for _ in 0..(f(2.0, 7.0) as u32) {
        let m = (f(0.0, 4.999)) as u32;
        let m_opaque = (f(0.0, 3.999)) as u32; // planes and quadrics cannot be emissive
        match f(0.0, 4.0) as u32 {
            0 => {
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"sphere\"\ncenter = [{}, {}, {}]\nradius = {}\nmaterial = \"m{m}\"\n",
                    f(-1.0, 1.0),
                    f(0.0, 1.5),
                    f(-1.0, 1.0),
                    f(0.01, 0.8)
                );
            }
            1 => {
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"plane\"\npoint = [0.0, {}, 0.0]\nnormal = [{}, 1.0, {}]\nmaterial = \"m{m_opaque}\"\n",
                    f(-0.5, 0.0),
                    f(-0.3, 0.3),
                    f(-0.3, 0.3)
                );
            }
            2 => {
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"quadric\"\ncoefficients = {{ a = {}, e = {}, h = {}, g = {}, j = {} }}\nclip = {{ min = [-0.5, -0.5, -0.5], max = [0.5, 0.5, 0.5] }}\nmaterial = \"m{m_opaque}\"\n[objects.transform]\ntranslate = [{}, {}, {}]\nrotate = [{}, {}, {}]\n",
                    f(-1.0, 1.0),
                    f(-1.0, 1.0),
                    f(-1.0, 1.0),
                    f(-0.5, 0.5),
                    f(-0.3, 0.1),
                    f(-1.0, 1.0),
                    f(0.0, 1.0),
                    f(-1.0, 1.0),
                    f(0.0, 360.0),
                    f(0.0, 360.0),
                    f(0.0, 360.0)
                );
            }
            _ => {
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"mesh\"\nfile = \"../assets/torus.obj\"\nmaterial = \"m{m}\"\n[objects.transform]\ntranslate = [{}, {}, {}]\nscale = [{}, {}, {}]\n",
                    f(-1.0, 1.0),
                    f(0.0, 1.0),
                    f(-1.0, 1.0),
                    f(0.2, 3.0),
                    f(0.2, 3.0),
                    f(0.2, 3.0)
                );
            }
        }
    }
    s
}

/// What rendering one random scene with every integrator found.
#[derive(Clone, Copy, Debug, Default)]
pub struct SceneCounts {
    pub scenes: u64,
    pub samples: u64,
    pub non_finite: u64,
}

/// Renders random scene `seed` with Whitted, path and photon (3 spp each) and SPPM (two
/// iterations); None when the random text is not a valid scene (a dielectric plane).
/// `Err` names the integrator whose image had a non-finite pixel, with the scene text.
pub fn render_random_scene(seed: u64, base: &Path) -> Option<Result<SceneCounts, String>> {
    let src = random_scene(seed);
    let doc = parse_scene(&src, None).ok()?;
    let scene = match Scene::compile(&doc, base) {
        Ok(s) => s,
        Err(e) => return Some(Err(format!("seed {seed}: {e}"))),
    };
    let pixels = u64::from(scene.camera.width * scene.camera.height);
    let mut counts = SceneCounts {
        scenes: 1,
        ..Default::default()
    };
    // Every integrator, SPPM's iterations included, through the one render loop.
    for kind in IntegratorKind::ALL {
        let mut integ = integrator::create(kind, &scene);
        let opts = RenderOptions {
            spp: 3,
            seed,
            ..Default::default()
        };
        let (film, stats) = render(&scene, integ.as_mut(), &opts);
        counts.samples += 3 * pixels;
        counts.non_finite += stats.non_finite;
        if film.non_finite_count() > 0 || stats.non_finite > 0 {
            return Some(Err(format!(
                "seed {seed}, {}: {} non-finite samples, {} non-finite pixels\n{src}",
                kind.name(),
                stats.non_finite,
                film.non_finite_count()
            )));
        }
    }
    Some(Ok(counts))
}
