//! Random scenes for the stability checks: spheres, planes, clipped quadrics, rectangles and
//! meshes with random materials (every kind of the registry, each parameter drawn from its
//! spec's range, its ends and the least step above its floor included: IOR 1 to 4, Phong
//! exponents to 2000, roughness 0, 1e-6 and 1), lights of every kind, a random camera
//! and background. Relative paths resolve against the crate's `scenes/`.

use crate::core::describe::check::check_value;
use crate::core::describe::{KeyPath, ParamType, Params, Spec, Value};
use crate::core::integrator;
use crate::core::light::LightKind;
use crate::core::material::MaterialKind;
use crate::core::math::Pcg32;
use crate::core::render::{RenderOptions, render};
use crate::core::scene::doc::{LightDoc, MaterialDoc};
use crate::core::scene::{IntegratorKind, Scene, parse_scene};
use std::fmt::Write as _;
use std::path::Path;

/// Uniform draws for the scene text.
struct Draw(Pcg32);

impl Draw {
    /// A number between `lo` and `hi`.
    fn f(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.0.next_f32()
    }

    /// `[x, y, z]`, each coordinate drawn between its bounds (x first).
    fn vec3(&mut self, lo: [f32; 3], hi: [f32; 3]) -> String {
        let v = [self.f(lo[0], hi[0]), self.f(lo[1], hi[1]), self.f(lo[2], hi[2])];
        format!("[{}, {}, {}]", v[0], v[1], v[2])
    }

    /// Every parameter of `specs` drawn within its type's range (its editor's where the type
    /// has none): colours in [0, 1], radiances and intensities to 50, points in the room,
    /// directions anywhere, choices among their names. Files and optional ones are left.
    fn params(&mut self, specs: &[Spec], p: &mut Params) {
        for spec in specs {
            let v = match (spec.ty, p.get(spec.key)) {
                (_, Some(Value::Unset | Value::File(_))) | (_, None) => continue,
                (ParamType::Float(_), _) => {
                    let (lo, hi) =
                        (spec.slider.min.max(0.0) as f32, spec.slider.max.min(2000.0) as f32);
                    // The ends of the range and the least step above its floor (a roughness
                    // of 1e-6), where they are valid values, a draw in ten each.
                    let pick = self.f(0.0, 1.0);
                    let edge = [(0.1, lo), (0.2, hi), (0.3, lo + 1e-6)]
                        .into_iter()
                        .find(|&(p, _)| pick < p)
                        .map(|(_, x)| Value::Float(x))
                        .filter(|v| check_value(spec, v, &KeyPath::root()).is_ok());
                    edge.unwrap_or_else(|| Value::Float(self.f(lo, hi)))
                }
                (ParamType::Color, _) => {
                    Value::Triple([self.f(0.0, 1.0), self.f(0.0, 1.0), self.f(0.0, 1.0)])
                }
                (ParamType::Radiance, _) => {
                    Value::Triple([self.f(0.0, 50.0), self.f(0.0, 50.0), self.f(0.0, 50.0)])
                }
                (ParamType::Point, _) => {
                    Value::Triple([self.f(-2.0, 2.0), self.f(0.0, 3.0), self.f(-2.0, 2.0)])
                }
                (ParamType::Direction, _) => {
                    Value::Triple([self.f(-1.0, 1.0), self.f(-1.0, -0.1), self.f(-1.0, 1.0)])
                }
                (ParamType::Choice(names), _) => {
                    Value::Choice(names[(self.f(0.0, 0.999) * names.len() as f32) as usize])
                }
                _ => continue,
            };
            p.set(spec.key, v);
        }
    }
}

/// A random scene: spheres, planes, quadrics and a mesh with random materials, lights and
/// camera.
pub fn random_scene(seed: u64) -> String {
    let mut r = Draw(Pcg32::new(seed, 77));
    let mut s = String::new();
    let _ = write!(
        s,
        "[camera]\nposition = {}\nlook_at = {}\nfov_y = {}\nwidth = 12\nheight = 9\n\
         [render]\nmax_depth = 8\nphotons = 3000\ncaustic_photons = 6000\nk_nearest = 8\nbackground = {}\n",
        r.vec3([-3.0, 0.2, 2.0], [3.0, 3.0, 5.0]),
        r.vec3([-0.5, 0.0, -0.5], [0.5, 1.0, 0.5]),
        r.f(10.0, 120.0),
        r.vec3([0.0; 3], [0.3; 3])
    );
    // Every material kind and every light kind of the registries, each parameter drawn
    // from its spec's range: a kind added to a registry is soaked with no change here.
    let mut opaque = Vec::new();
    for (i, &kind) in MaterialKind::ALL.iter().enumerate() {
        let mut m = MaterialDoc::new(kind);
        r.params(kind.description().params, &mut m.params);
        let _ = write!(s, "[materials.m{i}]\n{}", toml::to_string(&m.to_table()).unwrap());
        if !kind.description().build.emits {
            opaque.push(i);
        }
    }
    let materials = MaterialKind::ALL.len() as f32;
    for _ in 0..(r.f(0.0, 3.0) as u32) {
        let kind = LightKind::ALL[(r.f(0.0, 0.999) * LightKind::ALL.len() as f32) as usize];
        let mut l = LightDoc::new(kind);
        r.params(kind.description().params, &mut l.params);
        let _ = write!(s, "[[lights]]\n{}", toml::to_string(&l.to_table()).unwrap());
    }
    for _ in 0..(r.f(2.0, 7.0) as u32) {
        let m = (r.f(0.0, materials - 0.001)) as u32;
        // Planes and quadrics cannot be emissive.
        let m_opaque = opaque[(r.f(0.0, opaque.len() as f32 - 0.001)) as usize];
        match r.f(0.0, 5.0) as u32 {
            0 => {
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"sphere\"\ncenter = {}\nradius = {}\nmaterial = \"m{m}\"\n",
                    r.vec3([-1.0, 0.0, -1.0], [1.0, 1.5, 1.0]),
                    r.f(0.01, 0.8)
                );
            }
            1 => {
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"plane\"\npoint = [0.0, {}, 0.0]\nnormal = [{}, 1.0, {}]\nmaterial = \"m{m_opaque}\"\n",
                    r.f(-0.5, 0.0),
                    r.f(-0.3, 0.3),
                    r.f(-0.3, 0.3)
                );
            }
            2 => {
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"quadric\"\ncoefficients = {{ a = {}, e = {}, h = {}, g = {}, j = {} }}\nclip = {{ min = [-0.5, -0.5, -0.5], max = [0.5, 0.5, 0.5] }}\nmaterial = \"m{m_opaque}\"\n[objects.transform]\ntranslate = {}\nrotate = {}\n",
                    r.f(-1.0, 1.0),
                    r.f(-1.0, 1.0),
                    r.f(-1.0, 1.0),
                    r.f(-0.5, 0.5),
                    r.f(-0.3, 0.1),
                    r.vec3([-1.0, 0.0, -1.0], [1.0, 1.0, 1.0]),
                    r.vec3([0.0; 3], [360.0; 3])
                );
            }
            3 => {
                // A rectangle of random size and tilt (any material: it may be a lamp).
                let (a, b) = (r.f(0.05, 2.0), r.f(0.05, 2.0));
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"rectangle\"\ncenter = {}\nu = [{a}, 0.0, 0.0]\nv = [0.0, {}, {b}]\nmaterial = \"m{m}\"\n[objects.transform]\nrotate = {}\n",
                    r.vec3([-1.0, 0.0, -1.0], [1.0, 2.0, 1.0]),
                    0.0,
                    r.vec3([0.0; 3], [360.0; 3])
                );
            }
            _ => {
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"mesh\"\nfile = \"../assets/torus.obj\"\nmaterial = \"m{m}\"\n[objects.transform]\ntranslate = {}\nscale = {}\n",
                    r.vec3([-1.0, 0.0, -1.0], [1.0, 1.0, 1.0]),
                    r.vec3([0.2; 3], [3.0; 3])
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
    let mut counts = SceneCounts { scenes: 1, ..Default::default() };
    // Every integrator, SPPM's iterations included, through the one render loop.
    for &kind in IntegratorKind::ALL {
        let mut integ = integrator::create(kind, &scene);
        let opts = RenderOptions { spp: 3, seed, ..Default::default() };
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
