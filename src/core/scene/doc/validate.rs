//! The checks that make a document renderable: every value finite and in range, every
//! material named by an object present. The first problem found is returned with its key
//! path.

use super::limits::MAX_IMAGE_SIDE;
use super::render::{COMMON, integrator_specs};
use super::{ObjectDoc, SceneDoc};
use crate::core::describe::check::{check_value, finite};
use crate::core::scene::error::{KeyError, KeyPath};
use glam::Vec3;

type R<T> = Result<T, KeyError>;

impl SceneDoc {
    /// Checks every value; the first problem found is returned with its key path.
    pub fn validate(&self) -> R<()> {
        let root = KeyPath::root();
        let cp = root.key("camera");
        let c = &self.camera;
        finite(c.position, &cp.key("position"))?;
        finite(c.look_at, &cp.key("look_at"))?;
        finite(c.up, &cp.key("up"))?;
        let view = Vec3::from(c.look_at) - Vec3::from(c.position);
        if view.length_squared() == 0.0 {
            return Err(KeyError::new(
                cp.key("look_at"),
                "look_at equals position: no view direction",
            ));
        }
        let up = Vec3::from(c.up);
        if up.length_squared() == 0.0 || view.normalize().cross(up.normalize()).length() < 1e-6 {
            return Err(KeyError::new(
                cp.key("up"),
                "up must be non-zero and not parallel to the view direction",
            ));
        }
        if !(c.fov_y.is_finite() && c.fov_y > 0.0 && c.fov_y < 180.0) {
            return Err(KeyError::new(
                cp.key("fov_y"),
                format!("fov_y must be between 0 and 180 degrees, got {}", c.fov_y),
            ));
        }
        for (key, v) in [("width", c.width), ("height", c.height)] {
            if v == 0 || v > MAX_IMAGE_SIDE {
                return Err(KeyError::new(
                    cp.key(key),
                    format!("must be between 1 and {MAX_IMAGE_SIDE}, got {v}"),
                ));
            }
        }

        let rp = root.key("render");
        let r = &self.render;
        let common = r.common();
        for spec in COMMON {
            check_value(spec, common.get(spec.key).expect("every common key"), &rp.key(spec.key))?;
        }
        for spec in integrator_specs() {
            let v = r.params.get(spec.key).expect("every integrator key");
            check_value(spec, v, &rp.key(spec.key))?;
        }

        for (name, m) in &self.materials {
            m.validate(&root.key("materials").key(name))?;
        }
        for (i, l) in self.lights.iter().enumerate() {
            l.validate(&root.key("lights").index(i))?;
        }

        if let Some(env) = &self.environment {
            let ep = root.key("environment");
            env.validate(&ep)?;
            if self.render.background.iter().any(|&c| c != 0.0) {
                return Err(KeyError::new(
                    rp.key("background"),
                    "both render.background and [environment] give the light of rays that leave the \
                     scene: keep one (a constant [environment] color is the background)",
                ));
            }
        }
        if self.objects.is_empty() {
            return Err(KeyError::new(root.key("objects"), "the scene has no objects"));
        }
        for (i, o) in self.objects.iter().enumerate() {
            self.validate_object(o, &root.key("objects").index(i))?;
        }
        Ok(())
    }

    fn validate_object(&self, o: &ObjectDoc, op: &KeyPath) -> R<()> {
        let material = match &o.material {
            Some(name) => Some(self.materials.get(name).ok_or_else(|| {
                let known: Vec<&str> = self.materials.keys().map(String::as_str).collect();
                KeyError::new(
                    op.key("material"),
                    format!("no material named {name:?} (known: {})", known.join(", ")),
                )
            })?),
            None => None,
        };
        o.shape.validate(op)?;
        let emits = material.is_some_and(|m| m.kind.description().build.emits);
        if emits && let Some(why) = o.shape.kind.description().build.cannot_emit {
            return Err(KeyError::new(op.key("material"), why));
        }
        if let Some(t) = &o.transform {
            let tp = op.key("transform");
            finite(t.translate, &tp.key("translate"))?;
            finite(t.rotate, &tp.key("rotate"))?;
            finite(t.scale, &tp.key("scale"))?;
            if t.scale.contains(&0.0) {
                return Err(KeyError::new(
                    tp.key("scale"),
                    format!("a zero scale {:?} makes the transform singular", t.scale),
                ));
            }
        }
        Ok(())
    }
}
