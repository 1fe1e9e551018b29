//! What a compiled scene contains, so that stages which cannot contribute are skipped.

use super::Scene;
use crate::core::material::{Lobes, Material};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SceneFeatures {
    /// Mirrors or dielectrics on some object.
    pub specular: bool,
    /// Smooth dielectrics on some object.
    pub refractive: bool,
    /// Glossy lobes (Phong, rough metal, rough glass, a plastic's rough coat).
    pub glossy: bool,
    /// Diffuse lobes (diffuse, Phong, plastic).
    pub diffuse: bool,
    /// Some material reads a texture.
    pub textures: bool,
    /// Point or directional lights (seen by shadow rays, never hit).
    pub delta_lights: bool,
    /// Emissive spheres or triangles.
    pub area_lights: bool,
    /// Planes or unclipped quadrics (tested beside the BVH).
    pub unbounded: bool,
}

impl SceneFeatures {
    pub fn of(scene: &Scene) -> SceneFeatures {
        let shapes = &scene.geometry.shapes;
        let mut used: Vec<u32> = shapes.spheres.iter().map(|s| s.material).collect();
        used.extend(shapes.planes.iter().map(|p| p.material));
        used.extend(shapes.quadrics.iter().map(|q| q.material));
        for m in &shapes.meshes {
            used.extend(m.face_materials.iter().copied());
        }
        used.sort_unstable();
        used.dedup();
        let mats: Vec<&Material> = used.iter().map(|&m| scene.material(m)).collect();
        SceneFeatures {
            specular: mats.iter().any(|m| m.lobes().has_delta()),
            refractive: mats.iter().any(|m| m.lobes().contains(Lobes::DELTA_TRANSMISSION)),
            glossy: mats.iter().any(|m| m.lobes().has_glossy()),
            diffuse: mats.iter().any(|m| m.lobes().has_diffuse()),
            textures: mats.iter().any(|m| m.is_textured()),
            delta_lights: scene.lights.lights.iter().any(|l| l.is_delta()),
            area_lights: scene.lights.has_area_lights(),
            unbounded: !shapes.planes.is_empty()
                || shapes.quadrics.iter().any(|q| q.bounds().is_none()),
        }
    }

    /// A one-line summary, e.g. "specular, diffuse, point lights".
    pub fn summary(&self) -> String {
        let names = [
            (self.specular, "specular"),
            (self.refractive, "refractive"),
            (self.glossy, "glossy"),
            (self.diffuse, "diffuse"),
            (self.textures, "textures"),
            (self.delta_lights, "delta lights"),
            (self.area_lights, "area lights"),
            (self.unbounded, "unbounded objects"),
        ];
        let v: Vec<&str> = names.iter().filter(|(b, _)| *b).map(|(_, n)| *n).collect();
        if v.is_empty() { "nothing".into() } else { v.join(", ") }
    }
}
