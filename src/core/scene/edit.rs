//! Works out what an edit of the scene document invalidates: each stage of a render is keyed
//! by the inputs it reads. Integrators read the result to say what they must redo.

use crate::core::describe::Stage;
use crate::core::scene::SceneDoc;

/// What an edit requires, from the most to the least expensive.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Invalidation {
    /// Objects, materials, lights or the environment (the background with it) changed:
    /// recompile the scene (meshes, textures, BVH).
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
    let lights = old.lights != new.lights
        || old.environment != new.environment
        || old.render.background != new.render.background;
    if old.objects != new.objects || old.materials != new.materials || lights {
        inv.recompile = true;
        inv.retrace = true;
        inv.restart_image = true;
        return inv;
    }
    if old.camera != new.camera {
        inv.camera = true;
        inv.restart_image = true;
    }
    // The render settings say what they invalidate in their specs (`doc::render`).
    match old.render.edit_stage(&new.render) {
        Stage::Scene | Stage::Photons => {
            inv.retrace = true;
            inv.reestimate = true;
            inv.restart_image = true;
        }
        Stage::Estimate => {
            inv.reestimate = true;
            inv.restart_image = true;
        }
        Stage::Image => inv.restart_image = true,
        Stage::Aa => inv.redo_aa = !inv.restart_image,
        Stage::Nothing => {}
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::describe::{Kind, ParamType, Spec, Value};
    use crate::core::scene::doc::{IntegratorKind, MaterialDoc, render};
    use crate::core::scene::parse_scene;

    fn doc() -> SceneDoc {
        parse_scene(crate::core::scene::DEFAULT_SCENE, None).unwrap()
    }

    /// Another valid value of the same type (for the edit tests).
    fn changed(spec: &Spec, v: &Value) -> Value {
        match (spec.ty, v) {
            (ParamType::Choice(names), Value::Choice(c)) => {
                Value::Choice(names.iter().find(|n| *n != c).expect("two choices"))
            }
            (_, Value::Float(x)) => Value::Float(x * 0.5 + 0.25),
            (_, Value::Int(x)) => Value::Int(x + 1),
            (_, Value::Triple([a, b, c])) => Value::Triple([a + 0.1, *b, *c]),
            (_, Value::Bool(b)) => Value::Bool(!b),
            (_, other) => other.clone(),
        }
    }

    #[test]
    fn each_edit_invalidates_what_it_touches() {
        let a = doc();
        let mut b = a.clone();
        b.camera.position[0] += 0.1;
        let i = classify(&a, &b);
        assert!(i.camera && i.restart_image && !i.retrace && !i.recompile);

        let mut b = a.clone();
        b.render.aa_threshold = 0.3;
        assert_eq!(classify(&a, &b), Invalidation { redo_aa: true, ..Default::default() });

        let mut b = a.clone();
        b.render.samples = 99;
        assert!(classify(&a, &b).is_nothing());

        let mut b = a.clone();
        if let Some(m) = b.materials.values_mut().next() {
            *m = MaterialDoc::named("mirror").unwrap();
        }
        let i = classify(&a, &b);
        assert!(i.recompile && i.retrace && i.restart_image);
    }

    /// Under every integrator, an edit of each of its own settings invalidates what the
    /// setting's spec says, and an edit of another integrator's setting nothing (SPPM's
    /// radius once restarted nothing; a VCM key restarted a photon-mapped image).
    #[test]
    fn every_integrator_setting_invalidates_what_its_spec_says() {
        let mut a = doc();
        for kind in IntegratorKind::all() {
            a.render.integrator = *kind;
            let own = kind.description().params;
            for spec in render::integrator_specs() {
                let mut b = a.clone();
                let v = changed(spec, b.render.params.get(spec.key).unwrap());
                b.render.params.set(spec.key, v);
                let i = classify(&a, &b);
                let want = match own.iter().find(|s| s.key == spec.key) {
                    None => Stage::Nothing,
                    Some(s) => s.stage_of_edit(
                        a.render.params.get(s.key).unwrap(),
                        b.render.params.get(s.key).unwrap(),
                    ),
                };
                let got = if i.retrace {
                    Stage::Photons
                } else if i.reestimate {
                    Stage::Estimate
                } else if i.restart_image {
                    Stage::Image
                } else {
                    Stage::Nothing
                };
                assert_eq!(got, want, "{kind:?}: {}", spec.key);
                if own.iter().any(|s| s.key == spec.key) {
                    assert!(i.restart_image, "{kind:?}: {} restarts nothing", spec.key);
                }
            }
        }
        // The final gather re-estimates, but turning it off or on retraces.
        a.render.integrator = IntegratorKind::Photon;
        a.render.params.set("final_gather", Value::Int(1));
        let mut b = a.clone();
        b.render.params.set("final_gather", Value::Int(0));
        assert!(classify(&a, &b).retrace);
        let mut c = a.clone();
        c.render.params.set("final_gather", Value::Int(a.render.params.u64("final_gather") + 3));
        let i = classify(&a, &c);
        assert!(i.reestimate && !i.retrace);
    }
}
