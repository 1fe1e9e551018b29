//! Works out what an edit of the scene document invalidates: each stage of a render is keyed
//! by the inputs it reads. Integrators read the result to say what they must redo.

use crate::core::scene::SceneDoc;

/// What an edit requires, from the most to the least expensive.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Invalidation {
    /// Objects, materials or lights changed: recompile the scene (meshes, textures, BVH).
    pub recompile: bool,
    /// Light paths change (depth, seed, photon counts, shadow photons): integrators that
    /// trace photons trace them again.
    pub retrace: bool,
    /// Only the estimate settings changed (k, radius, kernel, final gather count): keep the
    /// photons, make a new estimator.
    pub reestimate: bool,
    /// Only the camera changed: new camera, photon maps kept.
    pub camera: bool,
    /// The image must start again (any of the above, or background, depth, seed...).
    pub restart_image: bool,
    /// Only the AA threshold changed: redo the edge mask and its extra samples.
    pub redo_aa: bool,
}

impl Invalidation {
    pub fn is_nothing(&self) -> bool {
        *self == Invalidation::default()
    }
}

pub fn classify(old: &SceneDoc, new: &SceneDoc) -> Invalidation {
    let mut inv = Invalidation::default();
    if old.objects != new.objects || old.materials != new.materials || old.lights != new.lights {
        inv.recompile = true;
        inv.retrace = true;
        inv.restart_image = true;
        return inv;
    }
    if old.camera != new.camera {
        inv.camera = true;
        inv.restart_image = true;
    }
    let (a, b) = (&old.render, &new.render);
    if a.integrator != b.integrator
        || a.max_depth != b.max_depth
        || a.seed != b.seed
        || a.sampler != b.sampler
        || a.photons != b.photons
        || a.caustic_photons != b.caustic_photons
        || a.shadow_photons != b.shadow_photons
        || (a.final_gather == 0) != (b.final_gather == 0)
    {
        inv.retrace = true;
        inv.reestimate = true;
        inv.restart_image = true;
    }
    if a.background != b.background
        || a.vcm_radius != b.vcm_radius
        || a.vcm_alpha != b.vcm_alpha
        || a.light_paths != b.light_paths
        || a.vcm_strategies != b.vcm_strategies
    {
        inv.restart_image = true;
    }
    if a.k_nearest != b.k_nearest
        || a.max_radius != b.max_radius
        || a.kernel != b.kernel
        || a.final_gather != b.final_gather
    {
        inv.reestimate = true;
        inv.restart_image = true;
    }
    if a.aa_threshold != b.aa_threshold && !inv.restart_image {
        inv.redo_aa = true;
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::scene::doc::IntegratorKind;
    use crate::core::scene::parse_scene;

    fn doc() -> SceneDoc {
        parse_scene(crate::core::scene::DEFAULT_SCENE, None).unwrap()
    }

    #[test]
    fn each_edit_invalidates_what_it_touches() {
        let a = doc();
        let mut b = a.clone();
        b.camera.position[0] += 0.1;
        let i = classify(&a, &b);
        assert!(i.camera && i.restart_image && !i.retrace && !i.recompile);

        let mut b = a.clone();
        b.render.k_nearest += 1;
        let i = classify(&a, &b);
        assert!(i.reestimate && !i.retrace && !i.recompile);

        let mut b = a.clone();
        b.render.aa_threshold = 0.3;
        assert_eq!(classify(&a, &b), Invalidation { redo_aa: true, ..Default::default() });

        let mut b = a.clone();
        b.render.samples = 99;
        assert!(classify(&a, &b).is_nothing());

        let mut b = a.clone();
        if let Some(m) = b.materials.values_mut().next() {
            *m = crate::core::scene::doc::MaterialDoc::Mirror { color: [0.5; 3] };
        }
        let i = classify(&a, &b);
        assert!(i.recompile && i.retrace && i.restart_image);

        let mut b = a.clone();
        b.render.integrator = IntegratorKind::Photon;
        let mut c = b.clone();
        c.render.photons += 1;
        assert!(classify(&b, &c).retrace);
    }
}
