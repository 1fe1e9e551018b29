//! Texture footprints of camera paths, from ray differentials as pbrt-v4 carries them: two
//! offset rays, one scaled pixel step to the right of and below the camera ray, meet the
//! tangent plane of each hit, and the texture coordinates there say how wide a texture
//! lookup is. Through a perfect mirror or glass the offset rays are reflected or refracted
//! by the shape's own normal at their points (which bends them as a curved mirror does:
//! the dn/du terms of Igehy's differentials, for every shape alike); past a glossy or
//! diffuse bounce the footprint at each hit is approximated from the camera, as if the
//! point were seen directly (pbrt-v4's `Approximate_dp_dxy`). The step shrinks with the
//! samples a render plans (and past them with each pixel's count, `pixel_step`), never below
//! 1/8 of a pixel, so the image converges to the unfiltered one. Light paths have no footprint: they read the
//! texture at the point.

use crate::core::geometry::SurfaceHit;
use crate::core::material::bsdf::Shading;
use crate::core::material::fresnel::{reflect, refract};
use crate::core::material::{Footprint, Material};
use crate::core::math::Ray;
use crate::core::scene::Scene;
use glam::{Vec2, Vec3};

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
        CameraRay::planned(scene, x, y, sample, scene.settings.samples)
    }

    /// The camera ray for sample `sample` of `planned` samples a pixel (the anti-aliasing
    /// pass plans four, one a quadrant: sample q of 4 stands for quadrant q).
    pub fn planned(scene: &Scene, x: f32, y: f32, sample: u32, planned: u32) -> CameraRay {
        let ray = scene.camera.ray(x, y);
        let footprint = if scene.stats.textures == 0 {
            PathFootprint::None
        } else {
            PathFootprint::Camera(FilterCell::of(x, y, sample, planned))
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
    /// The camera ray itself, its offset rays the cell's step apart (made only where a hit
    /// needs them: at a textured surface, or to follow a mirror).
    Camera(FilterCell),
    /// The offset rays (their directions not always unit), while the path has met only delta
    /// lobes, and the camera sample's cell.
    Offsets { x: Ray, y: Ray, cell: FilterCell },
    /// Past a non-delta bounce: approximated at each hit from the camera, with this step.
    FromCamera(f32),
    /// None kept (no texture in the scene, a preview, a test's ray): lookups at the point.
    None,
}

/// The offset rays' step, in pixels, for a pixel's sample `n` (0 the first) of a render that
/// plans `planned` samples a pixel: 1 / sqrt(planned), as pbrt-v4 scales them, for the
/// samples a render plans, and 1 / sqrt(n + 1) past them, never below 1/8. Scaled by each
/// sample's own count alone, the first samples' blur stayed in the image: 4x the error at 64
/// samples on scenes/texture_horizon.toml (EWA), 3x today's.
pub fn pixel_step(n: u32, planned: u32) -> f32 {
    (1.0 / ((n + 1).max(planned) as f32).sqrt()).max(1.0 / 8.0)
}

/// The part of its pixel a camera sample's texture lookups stand for: the way from the
/// sample to its cell's centre, in steps of the footprint (`step` pixels, [`pixel_step`]'s,
/// square: the cell's side where the grid is square, between its two sides where it is
/// 2:1, and past the plan up to a factor sqrt(2) under the block's cell). Its lookups are centred
/// there: the filter then covers the cell the sample stands for, as the film's box does,
/// instead of a cell's width around a point anywhere in it (pbrt-v4's, which blurs a texture
/// by the pixel twice over and reads a magnified texel's ramp wherever the sample fell).
///
/// The cells: the first 2^k samples of a pixel under the Sobol sampler put one sample in each
/// cell of a 2^ceil(k/2) x 2^floor(k/2) grid over the pixel (a (0, k, 2)-net), and so does
/// each later block [2^k, 2^(k+1)). A sample is in the grid of the samples it is planned
/// with, 2^floor(log2 planned), or past them in its block's, so where the plan is a power of
/// two every cell of a grid is read by as many samples (other plans read some cells once
/// more than others).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterCell {
    pub step: f32,
    pub to_centre: Vec2,
}

/// The finest grid of cells a sample is centred in, 2^k cells (64 x 64): past it the move to a
/// cell's centre is under 1/128 of a pixel, where the footprint stays 1/8 of a pixel wide.
const MAX_CELL_LEVEL: u32 = 12;

impl FilterCell {
    /// The cell of sample `n` (0 the first) at film position (x, y), in a render planning
    /// `planned` samples a pixel.
    pub fn of(x: f32, y: f32, n: u32, planned: u32) -> FilterCell {
        let level = planned.max(1).ilog2().max(n.max(1).ilog2()).min(MAX_CELL_LEVEL);
        let grid = Vec2::new((1u32 << level.div_ceil(2)) as f32, (1u32 << (level / 2)) as f32);
        let at = Vec2::new(x, y);
        let inside = at - at.floor();
        let centre = ((inside * grid).floor() + 0.5) / grid;
        let step = pixel_step(n, planned);
        let to_centre = (centre - inside) / step;
        FilterCell { step, to_centre: if to_centre.is_finite() { to_centre } else { Vec2::ZERO } }
    }
}

/// The most a footprint may span, in texture repeats: past it a lookup reads the coarsest
/// level anyway, and a grazing offset ray's tangent-plane point runs to infinity.
const MAX_SPAN: f32 = 1e4;

impl PathFootprint {
    /// The footprint at `hit`, where the path's ray arrived (None: read at the point).
    pub fn at(&self, scene: &Scene, hit: &SurfaceHit) -> Option<Footprint> {
        let (x, y, cell) = match *self {
            PathFootprint::Offsets { x, y, cell } => (x, y, cell),
            PathFootprint::Camera(cell) => {
                let [x, y] = scene.camera.offset_rays(hit.p, cell.step)?;
                (x, y, cell)
            }
            // Past a scattering bounce the camera's pixel is not where the hit is seen.
            PathFootprint::FromCamera(step) => {
                let [x, y] = scene.camera.offset_rays(hit.p, step)?;
                (x, y, FilterCell { step, to_centre: Vec2::ZERO })
            }
            PathFootprint::None => return None,
        };
        let shapes = &scene.geometry.shapes;
        let delta = |r: &Ray| {
            let d = shapes.uv_step(hit, on_tangent_plane(r, hit)?);
            (d.is_finite() && d.abs().max_element() < MAX_SPAN).then_some(d)
        };
        let (dx, dy) = (delta(&x)?, delta(&y)?);
        Some(Footprint { dx, dy, to_centre: cell.to_centre, step: cell.step })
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

    /// The footprint past a delta bounce at `hit`, where the path left `wo` for `wi` about
    /// the shading normal `n` (on `wo`'s side): each offset ray reflected, or refracted with
    /// the same ratio of tangential components (Snell's law at the same relative index), about
    /// the shape's own normal at its point. The camera's approximation where that cannot be
    /// done (an offset ray meets total internal reflection, or the bounce is at normal
    /// incidence and the index cannot be read from it).
    pub fn past_delta(
        &self,
        scene: &Scene,
        hit: &SurfaceHit,
        bounce: DeltaBounce,
    ) -> PathFootprint {
        let (x, y, cell) = match *self {
            PathFootprint::Offsets { x, y, cell } => (x, y, cell),
            PathFootprint::Camera(cell) => match scene.camera.offset_rays(hit.p, cell.step) {
                Some([x, y]) => (x, y, cell),
                None => return PathFootprint::FromCamera(cell.step),
            },
            other => return other,
        };
        let step = cell.step;
        let DeltaBounce { wo, n, wi } = bounce;
        let transmitted = wi.dot(n) < 0.0;
        // Snell's law as the ratio of the tangential components, sin(out) / sin(in).
        let ratio = if transmitted {
            let (t_in, t_out) = ((wo - n * wo.dot(n)).length(), (wi - n * wi.dot(n)).length());
            if t_in < 1e-4 {
                return PathFootprint::FromCamera(step);
            }
            t_out / t_in
        } else {
            0.0
        };
        let follow = |r: &Ray| {
            let q = on_tangent_plane(r, hit)?;
            let wo_x = -r.d.normalize();
            let m = scene.geometry.shapes.normal_near(hit.prim, q);
            let m = if m.dot(n) < 0.0 { -m } else { m };
            // `m` is on `wo_x`'s side, so refract's index is the path's own, sin(in) / sin(out).
            let d = if transmitted { refract(wo_x, m, 1.0 / ratio)?.0 } else { reflect(wo_x, m) };
            Some(Ray::new(q, d))
        };
        match (follow(&x), follow(&y)) {
            (Some(x), Some(y)) => PathFootprint::Offsets { x, y, cell },
            _ => PathFootprint::FromCamera(step),
        }
    }

    /// The footprint past a glossy or diffuse bounce: the camera's approximation.
    pub fn past_scattering(&self) -> PathFootprint {
        match *self {
            PathFootprint::Offsets { cell, .. } | PathFootprint::Camera(cell) => {
                PathFootprint::FromCamera(cell.step)
            }
            other => other,
        }
    }
}

/// A delta bounce as the path took it: from `wo` to `wi` about the shading normal `n` on
/// `wo`'s side (`wi` through the surface for a refraction).
#[derive(Clone, Copy, Debug)]
pub struct DeltaBounce {
    pub wo: Vec3,
    pub n: Vec3,
    pub wi: Vec3,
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
    use crate::core::scene::compile_text;

    /// A camera at z = 3 looking down -z at a mirror (the plane z = 0) or a mirror ball, and
    /// a textured wall at z = 4 facing it (behind the camera, seen in the mirror), or at
    /// z = 0 itself: `uv_scale` 1, so texture coordinates are metres.
    fn scene(mirror: &str, wall_z: f32) -> Scene {
        let wall_normal = if wall_z > 3.0 { "[0.0, 0.0, -1.0]" } else { "[0.0, 0.0, 1.0]" };
        compile_text(&format!(
            "[camera]\nposition = [0.0, 0.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 40.0\n\
             width = 64\nheight = 64\n[render]\nsamples = 1\n\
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
            if scene.material(hit.material).is_textured() {
                return (footprint.at(scene, &hit).expect("a footprint"), hit.uv);
            }
            let (wo, n) = (-ray.d, if hit.n.dot(ray.d) < 0.0 { hit.n } else { -hit.n });
            let wi = reflect(wo, n);
            footprint = footprint.past_delta(scene, &hit, DeltaBounce { wo, n, wi });
            ray = Ray::new(hit.p + n * 1e-4, wi);
        }
    }

    /// The cells of a pixel's samples under the Sobol sampler: the first 2^k samples of a
    /// render planning 2^k read each cell of the 2^ceil(k/2) x 2^floor(k/2) grid once, and
    /// past the plan each block [2^j, 2^(j+1)) reads each cell of its own grid once; the
    /// centre a cell names is the cell's. A cell rule that ignored the samples' nets (the
    /// planned grid kept past the plan, or a square grid at odd k) reads some cells twice.
    #[test]
    fn each_cell_of_a_grid_is_read_by_one_sample_of_its_block() {
        use crate::core::sampler::{PixelSampler, SobolSampler};
        let mut sampler = SobolSampler::new(17);
        let position = |sampler: &mut SobolSampler, n: u32| {
            sampler.start_pixel_sample(4321, n as u64);
            Vec2::new(12.0, 7.0) + sampler.get_pixel_2d()
        };
        let cells_read = |sampler: &mut SobolSampler, block: std::ops::Range<u32>, planned| {
            let mut seen = std::collections::BTreeMap::new();
            for n in block {
                let at = position(sampler, n);
                let cell = FilterCell::of(at.x, at.y, n, planned);
                let centre = at + cell.to_centre * cell.step - Vec2::new(12.0, 7.0);
                *seen
                    .entry(((centre.x * 1e4).round() as i64, (centre.y * 1e4).round() as i64))
                    .or_insert(0) += 1;
            }
            seen
        };
        for k in 0..=8u32 {
            let (n, grid) = (1u32 << k, [1u32 << k.div_ceil(2), 1u32 << (k / 2)]);
            let want: std::collections::BTreeMap<_, _> = (0..grid[0])
                .flat_map(|i| (0..grid[1]).map(move |j| (i, j)))
                .map(|(i, j)| {
                    let c = Vec2::new(
                        (i as f32 + 0.5) / grid[0] as f32,
                        (j as f32 + 0.5) / grid[1] as f32,
                    );
                    (((c.x * 1e4).round() as i64, (c.y * 1e4).round() as i64), 1)
                })
                .collect();
            assert_eq!(cells_read(&mut sampler, 0..n, n), want, "planned {n}");
            assert_eq!(cells_read(&mut sampler, n..2 * n, 1), want, "block from {n}, planned 1");
        }
    }

    /// Seen straight on, a pixel's footprint is the pixel's size on the wall, in metres of
    /// texture (one step for the first sample of a render planning one, 1/8 of it from
    /// sample 63 on); seen in a flat mirror, it is the size at the unfolded distance, 3 + 4.
    /// A render planning 16 samples steps 1/4 for those, and 1 / sqrt(n + 1) past them.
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
        assert_eq!(pixel_step(0, 16), 0.25);
        assert_eq!(pixel_step(15, 16), 0.25);
        assert_eq!(pixel_step(24, 16), 0.2);
        assert_eq!(pixel_step(5000, 16), 0.125);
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
