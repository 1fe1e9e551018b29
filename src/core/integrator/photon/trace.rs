//! Pass 1 of photon mapping: photons leave the lights in proportion to their power, are
//! traced with importance transport (no 1/eta^2 scaling), and Russian roulette at each hit
//! picks absorb, reflect or refract. Photons are stored only on non-delta surfaces: the
//! caustic map keeps light -> specular+ -> diffuse paths (for the photon mapper a light's
//! highlight off a glossy lobe over a diffuse one counts as specular), from photons aimed at
//! those objects; the global map keeps every diffuse hit after the first. Shadow
//! photons continue each first hit through the scene and mark where that light is blocked.

use super::map::Photon;
use crate::core::color::luminance;
use crate::core::light::scene_sphere::SceneSphere;
use crate::core::light::{EmissionPoint, Light, emission_ray};
use crate::core::material::bsdf::{Lobes, Shading};
use crate::core::material::{BsdfSample, Material};
use crate::core::math::rng::mix64;
use crate::core::math::sampling::{uniform_cone, uniform_sphere};
use crate::core::math::{Frame, Pcg32, Ray};
use crate::core::sampler::{Sampler, streams};
use crate::core::scene::Scene;
use glam::Vec3;
use rayon::prelude::*;
use std::f32::consts::PI;

/// Photons traced per parallel work item; fixed, so results do not depend on threads.
const CHUNK: u64 = 2048;

/// A mark left by a shadow photon: whether light `light` reaches `position` directly.
#[derive(Clone, Copy, Debug)]
pub struct ShadowMark {
    pub position: Vec3,
    pub light: u32,
    pub lit: bool,
}

/// The bounding sphere of a specular object, at which caustic photons are aimed.
#[derive(Clone, Copy, Debug)]
pub struct Target {
    pub center: Vec3,
    pub radius: f32,
}

/// Where caustic photons go: cones towards each specular object's bounding sphere, and the
/// whole sphere of directions if an unbounded specular surface (plane, open quadric) exists;
/// a distant light's start on the spheres' discs across its direction, upstream of `scene`,
/// the sphere around the finite geometry (`parallel_aim.rs`).
#[derive(Clone, Debug, Default)]
pub struct CausticTargets {
    pub targets: Vec<Target>,
    pub everywhere: bool,
    pub scene: SceneSphere,
}

impl CausticTargets {
    /// The objects whose lobes make caustics, and with `highlights` those with a glossy lobe
    /// over a diffuse one too (whose highlights of the lights are then caustics).
    pub fn of(scene: &Scene, highlights: bool) -> CausticTargets {
        let shapes = &scene.geometry.shapes;
        // Caustic photons are aimed at whatever passes light on to a caustic.
        let specular = |m: u32| {
            let lobes = scene.material(m).lobes();
            lobes.makes_caustics() || (highlights && lobes.has_glossy_over_diffuse())
        };
        let mut t = CausticTargets {
            scene: SceneSphere::default().around(scene.geometry.bounds()),
            ..Default::default()
        };
        for s in &shapes.spheres {
            if specular(s.material) {
                t.targets.push(Target { center: s.center, radius: s.radius });
            }
        }
        for q in &shapes.quadrics {
            if specular(q.material) {
                match q.bounds() {
                    Some(b) => t
                        .targets
                        .push(Target { center: b.centroid(), radius: 0.5 * b.extent().length() }),
                    None => t.everywhere = true,
                }
            }
        }
        for p in &shapes.planes {
            t.everywhere |= specular(p.material);
        }
        for m in &shapes.meshes {
            let mut b = crate::core::geometry::Aabb::EMPTY;
            for (face, &mat) in m.face_materials.iter().enumerate() {
                if specular(mat) {
                    b = b.union(m.face_bounds(face));
                }
            }
            if !b.is_empty() {
                t.targets.push(Target {
                    center: b.centroid(),
                    radius: 0.5 * b.extent().length() * (1.0 + 1e-4),
                });
            }
        }
        t
    }

    pub fn is_empty(&self) -> bool {
        self.targets.is_empty() && !self.everywhere
    }

    fn components(&self) -> usize {
        self.targets.len() + usize::from(self.everywhere)
    }

    /// Cone (axis, cos_max, 1 - cos_max) of target `i` seen from `x`; None when `x` is inside
    /// its bounding sphere (the whole sphere of directions then).
    fn cone(&self, i: usize, x: Vec3) -> Option<(Vec3, f32, f32)> {
        let t = self.targets.get(i)?;
        let d = t.center - x;
        let dist2 = d.length_squared();
        let r2 = t.radius * t.radius;
        if dist2 <= r2 {
            return None;
        }
        let sin2 = r2 / dist2;
        let cos_max = (1.0 - sin2).sqrt();
        let one_minus = if sin2 < 1e-3 { sin2 * 0.5 + sin2 * sin2 * 0.125 } else { 1.0 - cos_max };
        Some((d / dist2.sqrt(), cos_max, one_minus))
    }

    /// Samples a direction from `x` by the equal-weight mixture of the cones; returns it
    /// with the mixture's pdf (so overlapping cones are not counted twice).
    fn sample(&self, x: Vec3, rng: &mut impl Sampler) -> Option<(Vec3, f32)> {
        let m = self.components();
        if m == 0 {
            return None;
        }
        let j = ((rng.get_1d() * m as f32) as usize).min(m - 1);
        let u = rng.get_2d();
        let w = match self.cone(j, x) {
            Some((axis, cos_max, _)) => Frame::from_normal(axis).to_world(uniform_cone(u, cos_max)),
            None => uniform_sphere(u),
        };
        Some((w, self.pdf(x, w)))
    }

    fn pdf(&self, x: Vec3, w: Vec3) -> f32 {
        let m = self.components();
        let mut sum = 0.0;
        for j in 0..m {
            sum += match self.cone(j, x) {
                Some((axis, cos_max, one_minus)) => {
                    if w.dot(axis) >= cos_max {
                        1.0 / (2.0 * PI * one_minus)
                    } else {
                        0.0
                    }
                }
                None => 1.0 / (4.0 * PI),
            };
        }
        sum / m as f32
    }
}

/// Which map a batch of photons is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapKind {
    Global,
    Caustic,
    /// Progressive photon mapping: every diffuse hit but the first bounce from the light
    /// (direct light is estimated by rays), into `indirect`.
    Progressive,
}

/// What one batch of emitted photons left behind.
#[derive(Default)]
pub struct Traced {
    /// Diffuse hits after the first diffuse bounce (global map, indirect light).
    pub indirect: Vec<Photon>,
    /// First diffuse hits of global photons (kept only for final gathering).
    pub first_hits: Vec<Photon>,
    /// Light -> specular+ -> diffuse hits (caustic map).
    pub caustic: Vec<Photon>,
    pub shadow: Vec<ShadowMark>,
    /// Photon segments traced (rays).
    pub rays: u64,
}

pub struct TraceOptions {
    pub max_depth: u32,
    pub seed: u64,
    pub keep_first_hits: bool,
    pub shadow_photons: bool,
    /// Split a light's highlights off glossy lobes over diffuse ones into the caustics
    /// (`highlight_splits`): only where a caustic map is traced to hold them.
    pub split_highlights: bool,
}

/// Traces `count` photons for `kind`; their powers are divided by `count`.
pub fn trace_photons(
    scene: &Scene,
    kind: MapKind,
    count: u64,
    targets: &CausticTargets,
    opts: &TraceOptions,
) -> Traced {
    if count == 0 || scene.lights.is_empty() {
        return Traced::default();
    }
    let chunks = count.div_ceil(CHUNK);
    let scale = 1.0 / count as f32;
    let parts: Vec<Traced> = (0..chunks)
        .into_par_iter()
        .map(|c| {
            let mut out = Traced::default();
            let stream = mix64(
                opts.seed
                    ^ if kind == MapKind::Caustic {
                        streams::CAUSTIC_PHOTONS
                    } else {
                        streams::GLOBAL_PHOTONS
                    },
            );
            let mut rng = Pcg32::new(stream, c);
            for _ in c * CHUNK..((c + 1) * CHUNK).min(count) {
                let emitted = match kind {
                    MapKind::Global | MapKind::Progressive => emit_global(scene, &mut rng),
                    MapKind::Caustic => emit_caustic(scene, targets, &mut rng),
                };
                if let Some((ray, power, light)) = emitted {
                    trace_one(scene, kind, ray, power * scale, light, &mut rng, opts, &mut out);
                }
            }
            out
        })
        .collect();
    let mut all = Traced::default();
    for p in parts {
        all.indirect.extend(p.indirect);
        all.first_hits.extend(p.first_hits);
        all.caustic.extend(p.caustic);
        all.shadow.extend(p.shadow);
        all.rays += p.rays;
    }
    all
}

/// A global photon: a light chosen by power, a point on it, a direction by its emission
/// distribution (uniform for points, cosine for area lights). Returns flux / p_light.
fn emit_global(scene: &Scene, rng: &mut impl Sampler) -> Option<(Ray, Vec3, u32)> {
    let l = scene.lights.choose(rng.get_1d());
    let p_light = scene.lights.probability(l);
    let light = &scene.lights.lights[l];
    let e = light.emission_point(&mut || rng.get_2d());
    leave_unaimed(light, l, p_light, &e, rng)
}

/// A photon leaving the point `e` of light `l` (chosen with `p_light`) by the light's own
/// emission distribution: its ray, flux / p_light and the light.
fn leave_unaimed(
    light: &Light,
    l: usize,
    p_light: f32,
    e: &EmissionPoint,
    rng: &mut impl Sampler,
) -> Option<(Ray, Vec3, u32)> {
    let (w, _) = light.emission_direction(e, rng.get_2d());
    let power = light.photon_flux(e);
    (p_light > 0.0).then(|| (emission_ray(e.x, e.err, e.n, w), power / p_light, l as u32))
}

/// A caustic photon: aimed at the specular objects by the cone mixture; its flux is the
/// emitted radiance (or intensity) over the joint pdf of point and direction. A distant
/// light's direction is its own; its photon starts on the specular objects' discs across
/// it instead (`parallel_aim.rs`), or where they cannot be aimed at, leaves as a global
/// one does.
fn emit_caustic(
    scene: &Scene,
    targets: &CausticTargets,
    rng: &mut impl Sampler,
) -> Option<(Ray, Vec3, u32)> {
    let l = scene.lights.choose(rng.get_1d());
    let p_light = scene.lights.probability(l);
    let light = &scene.lights.lights[l];
    let e = light.emission_point(&mut || rng.get_2d());
    if !light.aimable() {
        if !light.is_finite()
            && p_light > 0.0
            && let Some(s) = targets.parallel_start(e.w, &targets.scene, rng.get_1d(), rng.get_2d())
        {
            let power = light.photon_flux(&EmissionPoint::distant(s.x, e.w, s.area));
            return Some((
                emission_ray(s.x, Vec3::ZERO, Vec3::ZERO, e.w),
                power / p_light,
                l as u32,
            ));
        }
        return leave_unaimed(light, l, p_light, &e, rng);
    }
    let (w, pdf) = targets.sample(e.x, rng)?;
    if pdf <= 0.0 || p_light <= 0.0 {
        return None;
    }
    let power = light.aimed_flux(e.n, w, e.inv_pdf_area, pdf)?;
    Some((emission_ray(e.x, e.err, e.n, w), power / p_light, l as u32))
}

/// Photons are stored (and shadow photons marked) where a diffuse lobe is: a density
/// estimate there sees them; delta and glossy lobes pass them on, as the camera walk passes
/// those lobes (walk.rs), so that light through them reaches the map as a caustic.
fn stores_photons(material: &Material) -> bool {
    material.lobes().has_diffuse()
}

/// Continues the first segment of a global photon past its first hit, marking every
/// further surface it crosses as shadowed from `light`.
fn shadow_photons(scene: &Scene, ray: &Ray, first_t: f32, light: u32, out: &mut Traced) {
    let mut o = ray.at(first_t);
    for _ in 0..4 {
        let r = Ray::new(o + ray.d * (1e-4 * (1.0 + o.abs().max_element())), ray.d);
        out.rays += 1;
        let Some(h) = scene.geometry.intersect(&r, f32::INFINITY) else {
            return;
        };
        if stores_photons(scene.material(h.material)) {
            out.shadow.push(ShadowMark { position: h.p, light, lit: false });
        }
        o = h.p;
    }
}

/// Whether a photon scattered at its `bounce` off a surface of `lobes` is split into its
/// highlight and the rest (Jensen's f = f_S + f_D): a glossy lobe over a diffuse one
/// reflecting light straight from a light, where `opts` asks for it.
/// The final gather leaves that highlight out where its rays end
/// (`NextEvent::without_highlights`), so the caustic map holds it alone.
fn highlight_splits(opts: &TraceOptions, bounce: u32, lobes: Lobes) -> bool {
    opts.split_highlights && bounce == 0 && lobes.has_glossy_over_diffuse()
}

/// Splits the sample `bs` of a glossy lobe over a diffuse one: with the highlight's share
/// of the BSDF there (by luminance), `u` picks the highlight and returns true, else the
/// rest; `bs.weight` becomes the picked part's over the chance of picking it. A caustic
/// photon, which the rest would end, always keeps the highlight, by its own weight.
fn split_highlight(
    kind: MapKind,
    material: &Material,
    sh: &Shading,
    wo: Vec3,
    bs: &mut BsdfSample,
    u: f32,
) -> bool {
    let cos = bs.wi.dot(sh.n).abs();
    if bs.pdf <= 0.0 || cos <= 0.0 {
        return false;
    }
    let f = bs.weight * (bs.pdf / cos);
    let highlight = material.glossy_over_diffuse(sh, wo, bs.wi).min(f);
    if kind == MapKind::Caustic {
        bs.weight = highlight * (cos / bs.pdf);
        return true;
    }
    let total = luminance(f);
    let share = if total > 0.0 { (luminance(highlight) / total).clamp(0.0, 1.0) } else { 0.0 };
    let picked = u < share;
    let (part, chance) = if picked { (highlight, share) } else { (f - highlight, 1.0 - share) };
    bs.weight = if chance > 0.0 { part * (cos / (bs.pdf * chance)) } else { Vec3::ZERO };
    picked
}

#[allow(clippy::too_many_arguments)]
fn trace_one(
    scene: &Scene,
    kind: MapKind,
    mut ray: Ray,
    mut power: Vec3,
    light: u32,
    rng: &mut impl Sampler,
    opts: &TraceOptions,
    out: &mut Traced,
) {
    let mut diffuse_seen = false;
    for bounce in 0..opts.max_depth.max(1) {
        out.rays += 1;
        let Some(hit) = scene.geometry.intersect(&ray, f32::INFINITY) else {
            return;
        };
        let material = scene.material(hit.material);
        let wo = -ray.d;
        if bounce == 0 && kind == MapKind::Global && opts.shadow_photons {
            if stores_photons(material) {
                out.shadow.push(ShadowMark { position: hit.p, light, lit: true });
            }
            shadow_photons(scene, &ray, hit.t, light, out);
        }
        let stores = stores_photons(material);
        if stores {
            let ng = if hit.n.dot(wo) < 0.0 { -hit.n } else { hit.n };
            let bounces = bounce.min(u32::from(u16::MAX)) as u16;
            let photon = Photon { position: hit.p, incoming: wo, power, normal: ng, bounces };
            match kind {
                MapKind::Caustic if bounce > 0 => out.caustic.push(photon),
                MapKind::Caustic => {}
                MapKind::Global if diffuse_seen => out.indirect.push(photon),
                MapKind::Global if opts.keep_first_hits => out.first_hits.push(photon),
                MapKind::Global => {}
                MapKind::Progressive if bounce > 0 => out.indirect.push(photon),
                MapKind::Progressive => {}
            }
            // A caustic photon ends at its diffuse surface, unless a delta lobe there (a
            // smooth plastic's coat) passes it on below, or a highlight can (below).
            let lobes = material.lobes();
            if kind == MapKind::Caustic
                && !lobes.has_delta()
                && !highlight_splits(opts, bounce, lobes)
            {
                return;
            }
        } else if material.lobes().is_empty() {
            return; // an emitter that reflects nothing absorbs the photon
        }
        let sh = Shading::new(&hit, wo, material);
        let Some(mut bs) = material.sample_bsdf(&sh, wo, rng.get_1d(), rng.get_2d()) else {
            return;
        };
        // A path is a caustic until it scatters off a diffuse lobe, or off a glossy lobe
        // over one other than by a highlight of its light at its first bounce.
        if stores && !bs.is_delta {
            let highlight = highlight_splits(opts, bounce, material.lobes())
                && split_highlight(kind, material, &sh, wo, &mut bs, rng.get_1d());
            if !highlight {
                if kind == MapKind::Caustic {
                    return;
                }
                diffuse_seen = true;
            }
        }
        // Importance transport: undo the radiance compression of refraction.
        let weight = if bs.transmitted { bs.weight * (bs.eta * bs.eta) } else { bs.weight };
        let survive = weight.max_element().min(1.0);
        if survive <= 0.0 || rng.get_1d() >= survive {
            return;
        }
        power *= weight / survive;
        ray = hit.spawn_ray(sh.ng, bs.wi);
    }
}
