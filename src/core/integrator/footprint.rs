//! Texture footprints of camera paths, from ray differentials as pbrt-v4 carries them: two
//! offset rays, one scaled pixel step to the right of and below the camera ray, meet the
//! tangent plane of each hit, and the texture coordinates there say how wide a texture
//! lookup is. Through a perfect mirror or glass the offset rays are reflected or refracted
//! by the shape's own normal at their points (which bends them as a curved mirror does:
//! the dn/du terms of Igehy's differentials, for every shape alike); past a glossy or
//! diffuse bounce the footprint at each hit is approximated from the camera, as if the
//! point were seen directly (pbrt-v4's `Approximate_dp_dxy`). The step shrinks as a pixel's
//! samples accumulate, 1 / sqrt(n + 1) pixels for its sample n but never below 1/8, so the
//! image converges to the unfiltered one. Light paths have no footprint: they read the
//! texture at the point.

use crate::core::geometry::SurfaceHit;
use crate::core::material::bsdf::Shading;
use crate::core::material::{Footprint, Material};
use crate::core::math::Ray;
use crate::core::scene::Scene;
use glam::Vec3;

/// A ray from the camera with what its path knows of its footprint.
#[derive(Clone, Copy, Debug)]
pub struct CameraRay {
    pub ray: Ray,
    pub footprint: PathFootprint,
}

impl CameraRay {
    /// The camera ray through film position (x, y), in pixels, for a pixel's sample
    /// `sample`: with its offset rays where the scene has textures to filter.
    pub fn through(scene: &Scene, x: f32, y: f32, sample: u32) -> CameraRay {
        let ray = scene.camera.ray(x, y);
        if scene.stats.textures == 0 {
            return CameraRay::from(ray);
        }
        let step = pixel_step(sample);
        let footprint = match scene.camera.offset_rays(ray.o + ray.d, step) {
            Some([x, y]) => PathFootprint::Offsets { x, y, step },
            None => PathFootprint::None,
        };
        CameraRay { ray, footprint }
    }
}

/// A ray with no footprint (texture lookups at the point).
impl From<Ray> for CameraRay {
    fn from(ray: Ray) -> CameraRay {
        CameraRay { ray, footprint: PathFootprint::None }
    }
}

/// How a camera path finds the footprint of its next hit.
#[derive(Clone, Copy, Debug)]
pub enum PathFootprint {
    /// The offset rays, while the path has met only delta lobes; `step` is their pixel step.
    Offsets { x: Ray, y: Ray, step: f32 },
    /// Past a non-delta bounce: approximated at each hit from the camera, with this step.
    FromCamera(f32),
    /// None kept (no texture in the scene, a preview, a test's ray): lookups at the point.
    None,
}

/// The offset rays' step, in pixels, for a pixel's sample `n` (0 the first).
pub fn pixel_step(n: u32) -> f32 {
    (1.0 / ((n + 1) as f32).sqrt()).max(1.0 / 8.0)
}

/// The most a footprint may span, in texture repeats: past it a lookup reads the coarsest
/// level anyway, and a grazing offset ray's tangent-plane point runs to infinity.
const MAX_SPAN: f32 = 1e4;

impl PathFootprint {
    /// The footprint at `hit`, where the path's ray arrived (None: read at the point).
    pub fn at(&self, scene: &Scene, hit: &SurfaceHit) -> Option<Footprint> {
        let [x, y] = match *self {
            PathFootprint::Offsets { x, y, .. } => [x, y],
            PathFootprint::FromCamera(step) => scene.camera.offset_rays(hit.p, step)?,
            PathFootprint::None => return None,
        };
        let shapes = &scene.geometry.shapes;
        let wraps = shapes.wraps_u(hit.prim);
        let delta = |r: &Ray| {
            let q = on_tangent_plane(r, hit)?;
            let mut d = shapes.attributes_near(hit.prim, q).1 - hit.uv;
            if wraps {
                d.x -= d.x.round();
            }
            (d.is_finite() && d.abs().max_element() < MAX_SPAN).then_some(d)
        };
        Some(Footprint { dx: delta(&x)?, dy: delta(&y)? })
    }

    /// The shading frame at `hit` of `material`, seen from `wo`, its texture filtered over
    /// the footprint there (computed only when the material reads a texture).
    pub fn shading(
        &self,
        scene: &Scene,
        hit: &SurfaceHit,
        wo: Vec3,
        material: &Material,
    ) -> Shading {
        let footprint = if material.is_textured() { self.at(scene, hit) } else { None };
        Shading::filtered(hit, wo, material, footprint.as_ref())
    }

    /// The footprint past a delta branch at `hit` (through the surface if `transmitted`):
    /// each offset ray reflected or refracted by the material at its own point, with the
    /// shape's normal there; the camera's approximation if an offset ray finds no such
    /// branch (total internal reflection for it alone).
    pub fn past_delta(
        &self,
        scene: &Scene,
        hit: &SurfaceHit,
        material: &Material,
        transmitted: bool,
    ) -> PathFootprint {
        let PathFootprint::Offsets { x, y, step } = *self else {
            return *self;
        };
        let follow = |r: &Ray| {
            let q = on_tangent_plane(r, hit)?;
            let n = scene.geometry.shapes.attributes_near(hit.prim, q).0;
            let ns = if n.dot(hit.ns) < 0.0 { -n } else { n };
            let at = SurfaceHit { p: q, ns, ..*hit };
            let sh = Shading::new(&at, -r.d, material);
            let b = material.branches(&sh, -r.d).iter().find(|b| b.transmitted == transmitted)?.wi;
            Some(Ray::new(q, b))
        };
        match (follow(&x), follow(&y)) {
            (Some(x), Some(y)) => PathFootprint::Offsets { x, y, step },
            _ => PathFootprint::FromCamera(step),
        }
    }

    /// The footprint past a glossy or diffuse bounce: the camera's approximation.
    pub fn past_scattering(&self) -> PathFootprint {
        match *self {
            PathFootprint::Offsets { step, .. } => PathFootprint::FromCamera(step),
            other => other,
        }
    }
}

/// Where `r` meets the tangent plane of `hit` (None if it runs along it or away).
fn on_tangent_plane(r: &Ray, hit: &SurfaceHit) -> Option<Vec3> {
    let denom = r.d.dot(hit.n);
    let t = (hit.p - r.o).dot(hit.n) / denom;
    (denom != 0.0 && t.is_finite() && t > 0.0).then(|| r.at(t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::material::fresnel::reflect;
    use crate::core::scene::compile_text;

    /// A camera at z = 3 looking down -z at a mirror (the plane z = 0) or a mirror ball, and
    /// a textured wall at z = 4 facing it (behind the camera, seen in the mirror), or at
    /// z = 0 itself: `uv_scale` 1, so texture coordinates are metres.
    fn scene(mirror: &str, wall_z: f32) -> Scene {
        let wall_normal = if wall_z > 3.0 { "[0.0, 0.0, -1.0]" } else { "[0.0, 0.0, 1.0]" };
        compile_text(&format!(
            "[camera]\nposition = [0.0, 0.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 40.0\n\
             width = 64\nheight = 64\n\
             [materials.wall]\nkind = \"diffuse\"\ntexture = \"assets/checker.png\"\n\
             [materials.mirror]\nkind = \"mirror\"\ncolor = [1.0, 1.0, 1.0]\n\
             [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, {wall_z}]\nnormal = {wall_normal}\n\
             uv_scale = 1.0\nmaterial = \"wall\"\n{mirror}"
        ))
    }

    /// The footprint where a camera ray through (x, y), sample `n`, lands after its mirror
    /// bounces, and the hit's texture coordinates.
    fn landed(scene: &Scene, x: f32, y: f32, n: u32) -> (Footprint, glam::Vec2) {
        let CameraRay { mut ray, mut footprint } = CameraRay::through(scene, x, y, n);
        loop {
            let hit = scene.geometry.intersect(&ray, f32::INFINITY).expect("a hit");
            let material = scene.material(hit.material);
            if material.is_textured() {
                return (footprint.at(scene, &hit).expect("a footprint"), hit.uv);
            }
            footprint = footprint.past_delta(scene, &hit, material, false);
            ray = Ray::new(hit.p + hit.n * 1e-4, reflect(-ray.d, hit.n));
        }
    }

    /// Seen straight on, a pixel's footprint is the pixel's size on the wall, in metres of
    /// texture (one step for the first sample, 1/8 of it from sample 63 on); seen in a flat
    /// mirror, it is the size at the unfolded distance, 3 + 4.
    #[test]
    fn a_facing_walls_footprint_is_the_pixels_size() {
        let direct = scene("", 0.0);
        for (n, step) in [(0, 1.0), (3, 0.5), (63, 0.125), (500, 0.125)] {
            let (fp, _) = landed(&direct, 32.0, 32.0, n);
            let want = direct.camera.pixel_footprint(3.0) * step;
            assert!((fp.dx.length() / want - 1.0).abs() < 0.01, "sample {n}: {fp:?}, {want}");
            assert!((fp.dy.length() / want - 1.0).abs() < 0.01, "sample {n}: {fp:?}, {want}");
            assert!(fp.dx.dot(fp.dy).abs() < 1e-3 * want * want, "square: {fp:?}");
        }
        let mirror = "[[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\n\
                      normal = [0.0, 0.0, 1.0]\nmaterial = \"mirror\"\n";
        let mirrored = scene(mirror, 4.0);
        let (fp, _) = landed(&mirrored, 32.0, 32.0, 0);
        let want = mirrored.camera.pixel_footprint(7.0);
        assert!((fp.dx.length() / want - 1.0).abs() < 0.01, "{fp:?}, {want}");
    }

    /// Past a mirror ball (radius 0.5) the footprint on the wall behind the camera is what
    /// two real rays a small step apart find there, each reflected by the ball's own normal
    /// at its hit, within 3%; a flat mirror's (the size at the unfolded distance) is several
    /// times smaller, so the ball's curvature is what the footprint follows.
    #[test]
    fn a_curved_mirror_spreads_the_footprint_as_real_rays_spread() {
        let ball = "[[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 0.5\n\
                    material = \"mirror\"\n";
        let s = scene(ball, 4.0);
        let (x, y) = (36.5, 30.25);
        let (fp, uv) = landed(&s, x, y, 63);
        let real = |x: f32, y: f32| {
            let mut ray = s.camera.ray(x, y);
            let hit = s.geometry.intersect(&ray, f32::INFINITY).expect("the ball");
            ray = Ray::new(hit.p + hit.n * 1e-4, reflect(-ray.d, hit.n));
            s.geometry.intersect(&ray, f32::INFINITY).expect("the wall").uv
        };
        let (real_dx, real_dy) = (real(x + 0.125, y) - uv, real(x, y + 0.125) - uv);
        for (got, want) in [(fp.dx, real_dx), (fp.dy, real_dy)] {
            assert!((got - want).length() < 0.03 * want.length(), "{got} against {want}");
        }
        let flat = s.camera.pixel_footprint(7.0) * 0.125;
        assert!(fp.dx.length() > 4.0 * flat, "{} against a flat mirror's {flat}", fp.dx.length());
    }
}
