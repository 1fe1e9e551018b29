//! Caustic connections: light that a caustic throws on a diffuse surface and that surface
//! passes on (a floor's bright caustic lighting the wall: light -> specular+ -> diffuse ->
//! diffuse -> camera). A final-gather ray finds such a patch only where it happens to land,
//! and its rare hits are most of the walls' noise on scenes/frosted_caustic.toml. The caustic
//! cache's sites are photons, light subpaths that end on the patch: joined to the camera
//! path's diffuse vertex by a shadow ray (a vertex connection, as in VCM), they find it by
//! where the light is. The two techniques are weighted by the balance heuristic over the
//! patch's area: a gather ray's density there is its BSDF pdf times cos / d^2, a
//! connection's the caustic photons' power in a grid cell around the point over the cell's
//! face and the caustic's flux (the same function on both sides, so the weights sum to one;
//! made of the photons the sites are not, so it does not favour a site for being one). On
//! with `caustic_connections = true` and a final gather: where caustic light is everywhere,
//! the gather ends' caustic lookups cost more than the connections save.

use super::irradiance::STRIDE;
use super::map::Photon;
use crate::core::color::luminance;
use crate::core::integrator::counters::RayCounter;
use crate::core::integrator::hash_grid::cell_of;
use crate::core::integrator::walk::DiffuseVertex;
use crate::core::material::bsdf::Shading;
use crate::core::sampler::Sampler;
use crate::core::scene::Scene;
use glam::{IVec3, Vec3};
use std::collections::HashMap;

/// The caustic photons a camera vertex may connect to: the caustic cache's sites (not
/// counted in its estimates, so a connection and a cache lookup are independent).
#[derive(Default)]
pub struct CausticSites {
    photons: Vec<Photon>,
    /// Cells `1 / inv_cell` wide, each with the connections' density in it (per unit area).
    density: HashMap<IVec3, f32>,
    inv_cell: f32,
}

impl CausticSites {
    /// The sites to connect to, and their density from the other caustic photons
    /// (`estimators`) in cells `cell` wide.
    pub fn new(photons: Vec<Photon>, estimators: &[Photon], cell: f32) -> CausticSites {
        let flux: f32 = estimators.iter().map(|p| luminance(p.power)).sum();
        if photons.is_empty() || flux <= 0.0 || cell <= 0.0 {
            return CausticSites::default();
        }
        let inv_cell = 1.0 / cell;
        let mut density = HashMap::new();
        let per_area = inv_cell * inv_cell / flux;
        for p in estimators {
            *density.entry(cell_of(p.position, inv_cell)).or_insert(0.0) +=
                luminance(p.power) * per_area;
        }
        CausticSites { photons, density, inv_cell }
    }

    pub fn is_empty(&self) -> bool {
        self.photons.is_empty()
    }

    /// The sites, and the cells of their density grid.
    pub fn counts(&self) -> (usize, usize) {
        (self.photons.len(), self.density.len())
    }

    /// How densely the connections (one per camera vertex, to a site chosen uniformly)
    /// land near `p`, per unit area: the caustic photons' share of the flux in its cell
    /// over the cell's face (the sites' density if they carry equal power).
    pub fn density(&self, p: Vec3) -> f32 {
        if self.is_empty() {
            return 0.0;
        }
        self.density.get(&cell_of(p, self.inv_cell)).copied().unwrap_or(0.0)
    }

    /// The balance-heuristic weight of a final-gather ray (of `gathers`) that left `v` and
    /// landed directly on `end`, against the connections' density there.
    pub fn gather_weight(
        &self,
        scene: &Scene,
        v: &DiffuseVertex,
        end: &DiffuseVertex,
        gathers: u32,
    ) -> f32 {
        self.weights(scene, v, end.hit.p, end.sh.ng, gathers).map_or(1.0, |(gather, _)| gather)
    }

    /// The balance-heuristic weights (gather, connection) of light from `at` (a surface
    /// facing `ng`) reflected at `v`, by `gathers` gather rays or one connection; None where
    /// no connection lands. A gather ray's density is the BSDF's pdf (as `eval_bsdf` gives
    /// it) times cos / d^2, the same for the ray that landed there and the connection made
    /// there, so the two weights of one path sum to one.
    pub fn weights(
        &self,
        scene: &Scene,
        v: &DiffuseVertex,
        at: Vec3,
        ng: Vec3,
        gathers: u32,
    ) -> Option<(f32, f32)> {
        if self.density(at) <= 0.0 {
            return None;
        }
        let to = at - v.hit.p;
        let d2 = to.length_squared();
        let wi = to / d2.sqrt();
        let pdf = scene.material(v.hit.material).eval_bsdf(&v.sh, v.wo, wi).1;
        self.balance(at, ng.dot(wi).abs() / d2, pdf, gathers)
    }

    /// [`weights`](Self::weights) from what the caller has already: the gather rays' pdf of
    /// the direction to `at` and the solid angle's conversion to area there, cos / d^2.
    fn balance(&self, at: Vec3, cos_over_d2: f32, pdf: f32, gathers: u32) -> Option<(f32, f32)> {
        let connection = self.density(at);
        if connection <= 0.0 {
            return None;
        }
        let gather = gathers as f32 * pdf * cos_over_d2;
        let sum = gather + connection;
        Some((gather / sum, connection / sum))
    }

    /// Light from one caustic photon chosen at random, reflected at `v` towards the walk,
    /// from photons of at most `budget` bounces, weighted against `gathers` gather rays.
    #[allow(clippy::too_many_arguments)]
    pub fn connect(
        &self,
        scene: &Scene,
        v: &DiffuseVertex,
        budget: u32,
        gathers: u32,
        sampler: &mut impl Sampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        if self.is_empty() {
            return Vec3::ZERO;
        }
        let n = self.photons.len();
        let pick = ((sampler.get_1d() * n as f32) as usize).min(n - 1);
        let ph = &self.photons[pick];
        if u32::from(ph.bounces) > budget {
            return Vec3::ZERO;
        }
        let to = ph.position - v.hit.p;
        let d2 = to.length_squared();
        let d = d2.sqrt();
        let wi = to / d;
        if d2 <= 0.0 || wi.dot(v.sh.ng) <= 0.0 || ph.normal.dot(-wi) <= 0.0 {
            return Vec3::ZERO;
        }
        let material = scene.material(v.hit.material);
        let (f, pdf) = material.eval_bsdf(&v.sh, v.wo, wi);
        if f == Vec3::ZERO {
            return Vec3::ZERO;
        }
        // The ray finds the photon's surface (its material, and that nothing is between).
        counter.rays += 1;
        let ray = v.hit.spawn_ray(v.sh.ng, wi);
        let Some(hit) = scene.geometry.intersect(&ray, f32::INFINITY) else {
            return Vec3::ZERO;
        };
        if (hit.t - d).abs() > CONNECTION_TOLERANCE * d {
            return Vec3::ZERO;
        }
        let at = scene.material(hit.material);
        let sh = Shading::new(&hit, -wi, at);
        let f_at = at.eval_bsdf(&sh, -wi, ph.incoming).0;
        if f_at == Vec3::ZERO {
            return Vec3::ZERO;
        }
        let cos_over_d2 = sh.ng.dot(-wi).abs() / d2;
        let Some((_, weight)) = self.balance(hit.p, cos_over_d2, pdf, gathers) else {
            return Vec3::ZERO;
        };
        // One site of n stands for STRIDE photons each: n * STRIDE times its light.
        let g = wi.dot(v.sh.n).abs() * cos_over_d2;
        (n * STRIDE) as f32 * ph.power * f_at * f * (g * weight)
    }
}

/// How far from the photon, relative to its distance, the connection's ray may hit and
/// still count as reaching its surface.
const CONNECTION_TOLERANCE: f32 = 1e-3;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::integrator::walk::walk_to_diffuse;
    use crate::core::math::{Pcg32, Ray};
    use crate::core::sampler::MostLikely;
    use crate::core::scene::compile_text;
    use std::f32::consts::PI;

    const FLOOR_AND_WALL: &str = r#"
        [camera]
        position = [0.0, 1.0, 3.0]
        look_at = [0.0, 0.0, 0.0]
        fov_y = 40.0
        width = 4
        height = 4
        [materials.floor]
        kind = "diffuse"
        color = [0.8, 0.8, 0.8]
        [materials.wall]
        kind = "diffuse"
        color = [0.5, 0.5, 0.5]
        [[objects]]
        kind = "plane"
        point = [0.0, 0.0, 0.0]
        normal = [0.0, 1.0, 0.0]
        material = "floor"
        [[objects]]
        kind = "plane"
        point = [1.0, 0.0, 0.0]
        normal = [-1.0, 0.0, 0.0]
        material = "wall"
    "#;

    /// A wall (x = 1, albedo 0.5) beside a floor (albedo 0.8) whose square [-0.5, 0.5]^2
    /// holds a caustic of uniform irradiance: connections alone (no gather ray to weigh them
    /// against) estimate the light the wall reflects from it, and agree with the integral
    /// of the floor's radiance over the wall point's hemisphere, by quadrature. A wrong
    /// count of the sites, a missing cosine or a connection that misses its photon's surface
    /// fails it.
    #[test]
    fn connections_alone_find_the_light_a_caustic_passes_on() {
        let scene = compile_text(FLOOR_AND_WALL);
        let x = Vec3::new(1.0, 0.4, 0.1);
        let ray = Ray::new(Vec3::new(0.0, 0.4, 0.1), Vec3::X);
        let mut counter = RayCounter::default();
        let v =
            walk_to_diffuse(&scene, ray.into(), Vec3::ONE, 4, &mut MostLikely, &mut counter, None)
                .vertex
                .expect("the wall");
        assert!((v.hit.p - x).length() < 1e-4);
        // Photons of equal power on the square, total flux 2 (irradiance 2 W/m^2).
        let mut rng = Pcg32::new(7, 1);
        let total = 2.0;
        let count = 40_000;
        let photons: Vec<Photon> = (0..count)
            .map(|_| {
                let (u, w) = (rng.get_1d() - 0.5, rng.get_1d() - 0.5);
                Photon {
                    position: Vec3::new(u, 0.0, w),
                    incoming: Vec3::Y,
                    power: Vec3::splat(total / count as f32),
                    normal: Vec3::Y,
                    bounces: 1,
                }
            })
            .collect();
        let (sites, estimators) = super::super::irradiance::split_sites(photons);
        let connections = CausticSites::new(sites, &estimators, 0.1);
        let samples = 200_000;
        let mut sum = Vec3::ZERO;
        for _ in 0..samples {
            sum += connections.connect(&scene, &v, 4, 0, &mut rng, &mut counter);
        }
        let estimate = sum.x / samples as f32;
        // The floor's radiance 0.8 * 2 / pi, the wall's BSDF 0.5 / pi, over the square.
        let cells = 400;
        let mut integral = 0.0;
        for i in 0..cells {
            for j in 0..cells {
                let y = Vec3::new(
                    (i as f32 + 0.5) / cells as f32 - 0.5,
                    0.0,
                    (j as f32 + 0.5) / cells as f32 - 0.5,
                );
                let d = y - x;
                let d2 = d.length_squared();
                let cos_x = (-d.x) / d2.sqrt();
                let cos_y = x.y / d2.sqrt();
                integral += cos_x * cos_y / d2 / (cells * cells) as f32;
            }
        }
        let expected = 0.5 / PI * (0.8 * total / PI) * integral;
        assert!(
            (estimate / expected - 1.0).abs() < 0.02,
            "connections {estimate}, quadrature {expected}"
        );
    }

    /// A gather ray from the wall that lands on the caustic and a connection made to the
    /// photon there weigh the same path: their weights sum to one (each side computed from
    /// what it has, the gather ray's walked vertex and the connection's hit). A weight from
    /// another density (the sampled direction's pdf where `eval_bsdf` differs, the
    /// photon's normal for the hit's) fails it. (Within 1e-6 of a grid cell's face the two
    /// sides' rounding may read different cells: x = 0.45 does, 0.42 does not.)
    #[test]
    fn a_gathered_and_a_connected_caustic_weigh_one_path_once() {
        let scene = compile_text(FLOOR_AND_WALL);
        let mut counter = RayCounter::default();
        let walk = |from: Vec3, to: Vec3, counter: &mut RayCounter| {
            let ray = Ray::new(from, (to - from).normalize());
            walk_to_diffuse(&scene, ray.into(), Vec3::ONE, 4, &mut MostLikely, counter, None)
                .vertex
                .expect("a diffuse hit")
        };
        let v = walk(Vec3::new(0.0, 0.4, 0.1), Vec3::new(1.0, 0.4, 0.1), &mut counter);
        let mut rng = Pcg32::new(3, 5);
        let photons: Vec<Photon> = (0..4000)
            .map(|_| Photon {
                position: Vec3::new(rng.get_1d() - 0.5, 0.0, rng.get_1d() - 0.5),
                incoming: Vec3::Y,
                power: Vec3::splat(1e-3),
                normal: Vec3::Y,
                bounces: 1,
            })
            .collect();
        let (sites, estimators) = super::super::irradiance::split_sites(photons);
        let connections = CausticSites::new(sites, &estimators, 0.1);
        for y in [Vec3::new(0.2, 0.0, 0.1), Vec3::new(-0.3, 0.0, -0.4), Vec3::new(0.42, 0.0, 0.3)] {
            let end = walk(v.hit.p + v.sh.ng * 1e-4, y, &mut counter);
            assert!((end.hit.p - y).length() < 1e-3);
            for gathers in [1, 4] {
                let gathered = connections.gather_weight(&scene, &v, &end, gathers);
                let ray = v.hit.spawn_ray(v.sh.ng, (y - v.hit.p).normalize());
                let hit = scene.geometry.intersect(&ray, f32::INFINITY).expect("the floor");
                let material = scene.material(hit.material);
                let sh = Shading::new(&hit, -ray.d, material);
                let (_, connected) =
                    connections.weights(&scene, &v, hit.p, sh.ng, gathers).expect("a caustic");
                assert!(gathered > 0.0 && connected > 0.0, "{gathered} {connected}");
                assert!((gathered + connected - 1.0).abs() < 1e-3, "{gathered} + {connected}");
            }
        }
    }
}
