//! A directional light (a sun without an angle): parallel rays of a given irradiance from
//! outside the scene. Next-event estimation sees it as a delta direction; photons and light
//! sub-paths leave a disc across the scene's bounding sphere (`scene_sphere.rs`), upstream,
//! so its power is the irradiance times the disc's area (pbrt-v4's DistantLight, SmallVCM's
//! DirectionalLight).

use super::model::{DeltaIllumination, EmissionPoint, LightModel};
use super::scene_sphere::SceneSphere;
use super::{Light, LightBuild, LightSample};
use crate::core::color::luminance;
use crate::core::describe::{Description, KeyError, KeyPath, Params, Range, Spec};
use crate::core::geometry::Aabb;
use glam::{Vec2, Vec3};

pub static DESCRIPTION: Description<LightBuild> = Description::<LightBuild>::new(
    "directional",
    "A distant light: parallel rays of the given irradiance (a sun without an angle).",
    &[
        Spec::direction("direction", "Direction", [-0.3, -1.0, -0.2])
            .required()
            .doc("the direction the light travels"),
        Spec::radiance("irradiance", "Irradiance", [3.0; 3])
            .required()
            .unit("W/m^2")
            .doc("on a surface facing the light"),
        Spec::float("angle", "Angle", 0.0, Range::NonNegative)
            .unit("degrees")
            .slider(0.0, 0.0, 0.01)
            .doc("angular radius; only 0 (a delta light) so far"),
    ],
    build,
)
.checked(check);

fn check(p: &Params, path: &KeyPath) -> Result<(), KeyError> {
    if p.f32("angle") != 0.0 {
        return Err(KeyError::new(
            path.key("angle"),
            "a sun with an angle is not supported yet: only angle = 0, a delta light",
        ));
    }
    Ok(())
}

fn build(p: &Params) -> Light {
    Light::Directional(DirectionalLight {
        direction: Vec3::from(p.triple("direction")).normalize(),
        irradiance: Vec3::from(p.triple("irradiance")),
        bounds: SceneSphere::default(),
    })
}

/// Parallel light travelling along `direction` (unit) with `irradiance` (W/m^2 on a surface
/// facing it), shining on the sphere that bounds the scene.
#[derive(Clone, Debug)]
pub struct DirectionalLight {
    pub direction: Vec3,
    pub irradiance: Vec3,
    pub bounds: SceneSphere,
}

impl LightModel for DirectionalLight {
    fn power(&self) -> f32 {
        luminance(self.irradiance) * self.bounds.disc_area()
    }

    fn is_delta(&self) -> bool {
        true
    }

    fn is_finite(&self) -> bool {
        false
    }

    fn cover(&mut self, bounds: Aabb) {
        self.bounds = self.bounds.around(bounds);
    }

    fn delta_illumination(&self, p: Vec3) -> Option<DeltaIllumination> {
        Some(DeltaIllumination {
            wi: -self.direction,
            target: self.bounds.beyond(p, -self.direction),
            intensity: self.irradiance,
            dist2: 1.0,
        })
    }

    fn emission_point(&self, draw: &mut dyn FnMut() -> Vec2) -> EmissionPoint {
        let x = self.bounds.point_on_disc(self.direction, draw());
        EmissionPoint::distant(x, self.direction, self.bounds.disc_area())
    }

    fn emission_direction(&self, _e: &EmissionPoint, _u: Vec2) -> (Vec3, f32) {
        (self.direction, 1.0)
    }

    fn photon_flux(&self, e: &EmissionPoint) -> Vec3 {
        self.irradiance * e.inv_pdf_area
    }

    fn aimable(&self) -> bool {
        false
    }

    fn aimed_flux(&self, _n: Vec3, _w: Vec3, _inv_pdf_area: f32, _pdf: f32) -> Option<Vec3> {
        None
    }

    /// The disc's area density; the direction is a delta.
    fn vcm_emission(&self, e: &EmissionPoint, _cos: f32, choice: f32) -> (Vec3, f32) {
        (self.irradiance, choice / e.inv_pdf_area)
    }

    fn emission_pdf(&self, choice: f32, _cos: f32, _wi: Vec3) -> f32 {
        choice / self.bounds.disc_area()
    }

    fn vcm_illumination(&self, ls: &LightSample, _d2: f32) -> (Vec3, f32, f32) {
        (ls.radiance, ls.pdf, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::core::light::model::LightModel;
    use std::f32::consts::PI;

    fn sun() -> DirectionalLight {
        let mut d = DirectionalLight {
            direction: Vec3::new(0.0, -1.0, 0.0),
            irradiance: Vec3::splat(3.0),
            bounds: SceneSphere::default(),
        };
        d.cover(Aabb::from_points(&[Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 2.0, 1.0)]));
        d
    }

    /// Emission leaves a disc as wide as the bounding sphere, outside it, facing the
    /// direction; the shadow target lies beyond the sphere towards the light.
    #[test]
    fn the_disc_covers_the_scene_from_upstream() {
        let d = sun();
        let b = d.bounds;
        assert!((b.center - Vec3::new(0.0, 1.0, 0.0)).length() < 1e-6);
        assert!((b.radius - 3f32.sqrt()).abs() < 1e-5);
        let mut far = 0.0f32;
        for i in 0..64 {
            let u = Vec2::new((i % 8) as f32 / 8.0 + 0.06, (i / 8) as f32 / 8.0 + 0.06);
            let x = b.point_on_disc(d.direction, u);
            assert!((x.y - (1.0 + b.radius)).abs() < 1e-5, "upstream plane: {x:?}");
            far = far.max(Vec2::new(x.x, x.z).length());
        }
        assert!(far <= b.radius + 1e-5 && far > 0.8 * b.radius);
        let p = Vec3::new(0.5, 0.1, 0.2);
        let t = b.beyond(p, -d.direction);
        assert!((t - p).normalize().dot(Vec3::Y) > 0.99999);
        assert!((t - b.center).length() > b.radius);
        assert!((b.disc_area() - PI * 3.0).abs() < 1e-4);
    }
}
