//! The balance-heuristic weights of VCM's strategies, written as pure functions of the three
//! quantities each sub-path carries (dVCM, dVC, dVM: "Implementing Vertex Connection and
//! Merging", Georgiev 2012, whose equation numbers the comments give) and of the densities
//! at the vertices a strategy joins. The tests build short paths by hand and check that the
//! weights every strategy gives the same path sum to one.

use super::settings::VcmStrategies;
use std::f32::consts::PI;

/// What one iteration's weights and normalisations depend on.
#[derive(Clone, Copy, Debug)]
pub struct Constants {
    pub connect: bool,
    pub merge: bool,
    /// Light sub-paths traced (the number of samples merging and light tracing take).
    pub light_paths: f32,
    /// eta_VCM = pi r^2 N, or 0 without merging: the weight of merging seen from a
    /// connection.
    pub mis_vm: f32,
    /// 1 / eta_VCM, or 0 without connections.
    pub mis_vc: f32,
    /// 1 / (pi r^2 N): what merged flux is divided by.
    pub vm_normalisation: f32,
    /// Segments a path may have: max_depth + 1.
    pub max_length: u32,
}

impl Constants {
    pub fn new(strategies: VcmStrategies, radius: f32, light_paths: u64, max_depth: u32) -> Self {
        let connect = strategies != VcmStrategies::Merge;
        let merge = strategies != VcmStrategies::Connect;
        let n = light_paths as f32;
        let eta = PI * radius * radius * n;
        Constants {
            connect,
            merge,
            light_paths: n,
            mis_vm: if merge { eta } else { 0.0 },
            mis_vc: if connect { 1.0 / eta } else { 0.0 },
            vm_normalisation: 1.0 / eta,
            max_length: max_depth + 1,
        }
    }
}

/// A sub-path's recursive MIS quantities at its current vertex.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Mis {
    pub d_vcm: f32,
    pub d_vc: f32,
    pub d_vm: f32,
}

impl Mis {
    /// A camera sub-path whose first ray has solid-angle density `camera_pdf_w` per pixel
    /// (eqs. 31-33, first half).
    pub fn camera(c: &Constants, camera_pdf_w: f32) -> Mis {
        Mis { d_vcm: c.light_paths / camera_pdf_w, d_vc: 0.0, d_vm: 0.0 }
    }

    /// A light sub-path leaving its light with emission density `emission_pdf_w` at cosine
    /// `cos_light` to the light's normal (eqs. 31-33 and 48-50 for delta lights, first
    /// half; dVCM waits for the first hit).
    pub fn light(c: &Constants, emission_pdf_w: f32, cos_light: f32, is_delta: bool) -> Mis {
        let d_vc = if is_delta { 0.0 } else { cos_light / emission_pdf_w };
        Mis { d_vcm: 0.0, d_vc, d_vm: d_vc * c.mis_vc }
    }

    /// A light sub-path's first hit, `distance` from the light at cosine `cos`, where
    /// next-event estimation would choose the light's point with area density `direct_pdf_a`
    /// (for a sphere sampled by its cone that depends on the hit, so it is known only here).
    pub fn first_light_hit(
        &mut self,
        direct_pdf_a: f32,
        emission_pdf_w: f32,
        distance: f32,
        cos: f32,
    ) {
        self.d_vcm = direct_pdf_a * distance * distance / emission_pdf_w / cos;
        self.d_vc /= cos;
        self.d_vm /= cos;
    }

    /// The vertex a sub-path's ray reached, `distance` away, at cosine `cos` to its
    /// shading normal (eqs. 31-36, second half).
    pub fn arrive(&mut self, distance: f32, cos: f32) {
        self.d_vcm *= distance * distance;
        self.d_vcm /= cos;
        self.d_vc /= cos;
        self.d_vm /= cos;
    }

    /// Leaving a vertex by a delta lobe at cosine `cos_out`: its forward and reverse
    /// densities are equal and cancel (eqs. 53-55).
    pub fn scatter_delta(&mut self, cos_out: f32) {
        self.d_vcm = 0.0;
        self.d_vc *= cos_out;
        self.d_vm *= cos_out;
    }

    /// Leaving a vertex by a non-delta lobe at cosine `cos_out`, sampled with density `fwd`,
    /// whose reverse density is `rev` (both with the continuation probability; eqs. 34-36,
    /// first half).
    pub fn scatter(&mut self, c: &Constants, cos_out: f32, fwd: f32, rev: f32) {
        self.d_vc = cos_out / fwd * (self.d_vc * rev + self.d_vcm + c.mis_vm);
        self.d_vm = cos_out / fwd * (self.d_vm * rev + self.d_vcm * c.mis_vc + 1.0);
        self.d_vcm = 1.0 / fwd;
    }
}

/// A camera sub-path that hit an emitter, where next-event estimation from the previous
/// vertex picks the point with area density `direct_pdf_a` and emission leaves it backwards
/// with `emission_pdf_w` (eqs. 42-43).
pub fn hit(camera: &Mis, direct_pdf_a: f32, emission_pdf_w: f32) -> f32 {
    1.0 / (1.0 + direct_pdf_a * camera.d_vcm + emission_pdf_w * camera.d_vc)
}

/// Next-event estimation at a camera vertex: the light sample's solid-angle density
/// `direct_pdf_w`, its emission density `emission_pdf_w` and cosine `cos_at_light`, the
/// vertex's BSDF densities towards the light `bsdf_fwd` (0 for a delta light) and back
/// `bsdf_rev`, the cosine there `cos` (eqs. 44-45).
#[allow(clippy::too_many_arguments)]
pub fn next_event(
    c: &Constants,
    camera: &Mis,
    direct_pdf_w: f32,
    emission_pdf_w: f32,
    cos_at_light: f32,
    bsdf_fwd: f32,
    bsdf_rev: f32,
    cos: f32,
) -> f32 {
    let w_light = bsdf_fwd / direct_pdf_w;
    let w_camera = emission_pdf_w * cos / (direct_pdf_w * cos_at_light)
        * (c.mis_vm + camera.d_vcm + camera.d_vc * bsdf_rev);
    1.0 / (w_light + 1.0 + w_camera)
}

/// A connection between a camera and a light vertex: the area densities of each side
/// sampling the other (`camera_pdf_a`: the camera vertex's BSDF choosing the light vertex)
/// and each side's reverse density (eqs. 40-41).
pub fn connect(
    c: &Constants,
    camera: &Mis,
    light: &Mis,
    (camera_pdf_a, camera_rev): (f32, f32),
    (light_pdf_a, light_rev): (f32, f32),
) -> f32 {
    let w_light = camera_pdf_a * (c.mis_vm + light.d_vcm + light.d_vc * light_rev);
    let w_camera = light_pdf_a * (c.mis_vm + camera.d_vcm + camera.d_vc * camera_rev);
    1.0 / (w_light + 1.0 + w_camera)
}

/// Light tracing: a light vertex seen by the camera, `image_to_surface` the camera's
/// density of that vertex per unit area, `rev` the vertex's BSDF density back along the
/// light's way (eqs. 46-47).
pub fn light_trace(c: &Constants, light: &Mis, image_to_surface: f32, rev: f32) -> f32 {
    let w_light = image_to_surface / c.light_paths * (c.mis_vm + light.d_vcm + light.d_vc * rev);
    1.0 / (w_light + 1.0)
}

/// Merging a camera vertex with a light vertex: the camera vertex's BSDF density towards
/// where the light came from `camera_fwd` (with its continuation) and back `camera_rev`
/// (with the light vertex's; eqs. 37-39).
pub fn merge(c: &Constants, camera: &Mis, light: &Mis, camera_fwd: f32, camera_rev: f32) -> f32 {
    let w_light = light.d_vcm * c.mis_vc + light.d_vm * camera_fwd;
    let w_camera = camera.d_vcm * c.mis_vc + camera.d_vm * camera_rev;
    1.0 / (w_light + 1.0 + w_camera)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use std::f32::consts::FRAC_1_PI;

    /// A pinhole at `eye` looking along `axis`, a unit-pixel plane at distance `plane`.
    struct Pinhole {
        eye: Vec3,
        axis: Vec3,
        plane: f32,
    }

    impl Pinhole {
        /// Solid-angle density per pixel of the ray towards `p`.
        fn pdf_w(&self, p: Vec3) -> f32 {
            let cos = self.axis.dot((p - self.eye).normalize());
            let d = self.plane / cos;
            d * d / cos
        }
    }

    /// A diffuse vertex: position, normal, albedo (its continuation probability too).
    #[derive(Clone, Copy)]
    struct Diffuse {
        p: Vec3,
        n: Vec3,
        rho: f32,
    }

    impl Diffuse {
        fn cos(&self, towards: Vec3) -> f32 {
            self.n.dot((towards - self.p).normalize()).abs()
        }
        /// The BSDF's density of the direction towards `q`, times the continuation.
        fn pdf(&self, q: Vec3) -> f32 {
            self.cos(q) * FRAC_1_PI * self.rho
        }
    }

    /// An area light of area `area` (chosen with probability `choice`) sampled uniformly by
    /// area, emitting with a cosine distribution.
    struct AreaLight {
        p: Vec3,
        n: Vec3,
        area: f32,
        choice: f32,
    }

    impl AreaLight {
        fn direct_pdf_a(&self) -> f32 {
            self.choice / self.area
        }
        fn emission_pdf_w(&self, towards: Vec3) -> f32 {
            self.choice / self.area * self.cos(towards) * FRAC_1_PI
        }
        fn cos(&self, towards: Vec3) -> f32 {
            self.n.dot((towards - self.p).normalize()).max(0.0)
        }
    }

    fn dist(a: Vec3, b: Vec3) -> f32 {
        (a - b).length()
    }

    fn scene() -> (Constants, Pinhole, Diffuse, Diffuse, AreaLight) {
        let c = Constants::new(VcmStrategies::All, 0.01, 4096, 10);
        let cam = Pinhole {
            eye: Vec3::new(0.0, 1.0, 3.0),
            axis: Vec3::new(0.0, -0.3, -1.0).normalize(),
            plane: 300.0,
        };
        let x1 = Diffuse { p: Vec3::new(0.2, 0.0, 0.5), n: Vec3::Y, rho: 0.7 };
        let x2 = Diffuse { p: Vec3::new(-0.9, 0.6, -0.3), n: Vec3::X, rho: 0.5 };
        let light =
            AreaLight { p: Vec3::new(0.1, 1.9, -0.2), n: -Vec3::Y, area: 0.09, choice: 0.6 };
        (c, cam, x1, x2, light)
    }

    /// camera -> x1 -> light: the light hit from x1, next-event at x1, light tracing of the
    /// light vertex at x1, merging at x1.
    #[test]
    fn weights_of_a_two_segment_path_sum_to_one() {
        let (c, cam, x1, _, light) = scene();
        let y0 = light.p;
        // The camera sub-path at x1.
        let mut camera1 = Mis::camera(&c, cam.pdf_w(x1.p));
        camera1.arrive(dist(cam.eye, x1.p), x1.cos(cam.eye));
        // ... and at the light, after a diffuse bounce at x1.
        let mut camera2 = camera1;
        camera2.scatter(&c, x1.cos(y0), x1.pdf(y0), x1.pdf(cam.eye));
        camera2.arrive(dist(x1.p, y0), light.cos(x1.p));
        // The light sub-path at x1.
        let mut light1 = Mis::light(&c, light.emission_pdf_w(x1.p), light.cos(x1.p), false);
        light1.first_light_hit(
            light.direct_pdf_a(),
            light.emission_pdf_w(x1.p),
            dist(y0, x1.p),
            x1.cos(y0),
        );
        let d2 = dist(x1.p, y0).powi(2);
        let direct_pdf_w = light.direct_pdf_a() * d2 / light.cos(x1.p);
        let plane = cam.pdf_w(x1.p);
        let image_to_surface = plane * x1.cos(cam.eye) / dist(cam.eye, x1.p).powi(2);
        let weights = [
            hit(&camera2, light.direct_pdf_a(), light.emission_pdf_w(x1.p)),
            next_event(
                &c,
                &camera1,
                direct_pdf_w,
                light.emission_pdf_w(x1.p),
                light.cos(x1.p),
                x1.pdf(y0),
                x1.pdf(cam.eye),
                x1.cos(y0),
            ),
            light_trace(&c, &light1, image_to_surface, x1.pdf(y0)),
            merge(&c, &camera1, &light1, x1.pdf(y0), x1.pdf(cam.eye)),
        ];
        let sum: f32 = weights.iter().sum();
        assert!((sum - 1.0).abs() < 1e-4, "weights {weights:?} sum to {sum}");
        assert!(weights.iter().all(|&w| w > 1e-6), "every strategy has a share: {weights:?}");
    }

    /// camera -> x1 -> x2 -> light: the hit, next-event at x2, the connection x1 - x2 (light
    /// vertex x2), light tracing of x1, merging at x1 and at x2.
    #[test]
    fn weights_of_a_three_segment_path_sum_to_one() {
        let (c, cam, x1, x2, light) = scene();
        let y0 = light.p;
        let mut camera1 = Mis::camera(&c, cam.pdf_w(x1.p));
        camera1.arrive(dist(cam.eye, x1.p), x1.cos(cam.eye));
        let mut camera2 = camera1;
        camera2.scatter(&c, x1.cos(x2.p), x1.pdf(x2.p), x1.pdf(cam.eye));
        camera2.arrive(dist(x1.p, x2.p), x2.cos(x1.p));
        let mut camera3 = camera2;
        camera3.scatter(&c, x2.cos(y0), x2.pdf(y0), x2.pdf(x1.p));
        camera3.arrive(dist(x2.p, y0), light.cos(x2.p));
        // The light sub-path: y0 -> x2 (light vertex 1) -> x1 (light vertex 2).
        let emission = light.emission_pdf_w(x2.p);
        let mut light1 = Mis::light(&c, emission, light.cos(x2.p), false);
        light1.first_light_hit(light.direct_pdf_a(), emission, dist(y0, x2.p), x2.cos(y0));
        let mut light2 = light1;
        light2.scatter(&c, x2.cos(x1.p), x2.pdf(x1.p), x2.pdf(y0));
        light2.arrive(dist(x2.p, x1.p), x1.cos(x2.p));

        let d2 = dist(x2.p, y0).powi(2);
        let direct_pdf_w = light.direct_pdf_a() * d2 / light.cos(x2.p);
        let g12 = dist(x1.p, x2.p).powi(2);
        let plane = cam.pdf_w(x1.p);
        let image_to_surface = plane * x1.cos(cam.eye) / dist(cam.eye, x1.p).powi(2);
        let weights = [
            hit(&camera3, light.direct_pdf_a(), emission),
            next_event(
                &c,
                &camera2,
                direct_pdf_w,
                emission,
                light.cos(x2.p),
                x2.pdf(y0),
                x2.pdf(x1.p),
                x2.cos(y0),
            ),
            connect(
                &c,
                &camera1,
                &light1,
                (x1.pdf(x2.p) * x2.cos(x1.p) / g12, x1.pdf(cam.eye)),
                (x2.pdf(x1.p) * x1.cos(x2.p) / g12, x2.pdf(y0)),
            ),
            light_trace(&c, &light2, image_to_surface, x1.pdf(x2.p)),
            merge(&c, &camera1, &light2, x1.pdf(x2.p), x1.pdf(cam.eye)),
            merge(&c, &camera2, &light1, x2.pdf(y0), x2.pdf(x1.p)),
        ];
        let sum: f32 = weights.iter().sum();
        assert!((sum - 1.0).abs() < 1e-4, "weights {weights:?} sum to {sum}");
        assert!(weights.iter().all(|&w| w > 1e-7), "every strategy has a share: {weights:?}");
    }
}
