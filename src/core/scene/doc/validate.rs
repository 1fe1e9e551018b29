//! The checks that make a document renderable: every value finite and in range, every
//! material named by an object present. The first problem found is returned with its key
//! path.

use super::limits::{MAX_DEPTH_LIMIT, MAX_IMAGE_SIDE, MAX_PHOTONS, PHOTON_BYTES};
use super::{LightDoc, MaterialDoc, ObjectDoc, SceneDoc, ShapeDoc};
use crate::core::scene::error::{KeyError, KeyPath};
use glam::Vec3;

type R<T> = Result<T, KeyError>;

fn finite<const N: usize, T: Into<f64> + Copy>(v: [T; N], path: &KeyPath) -> R<()> {
    if v.iter().all(|x| (*x).into().is_finite()) {
        Ok(())
    } else {
        Err(KeyError::new(path.clone(), "must be finite (no NaN or infinity)"))
    }
}

fn colour(v: [f32; 3], path: &KeyPath) -> R<()> {
    finite(v, path)?;
    if v.iter().any(|&x| x < 0.0) {
        return Err(KeyError::new(path.clone(), format!("colour must not be negative, got {v:?}")));
    }
    Ok(())
}

fn positive(x: f32, path: &KeyPath, what: &str) -> R<()> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(KeyError::new(path.clone(), format!("{what} must be positive and finite, got {x}")))
    }
}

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
        if r.max_depth == 0 {
            return Err(KeyError::new(rp.key("max_depth"), "must be at least 1"));
        }
        if r.max_depth > MAX_DEPTH_LIMIT {
            // Whitted recurses once per bounce: an unbounded depth between two perfect
            // mirrors would overflow the stack.
            return Err(KeyError::new(
                rp.key("max_depth"),
                format!("must be at most {MAX_DEPTH_LIMIT}, got {}", r.max_depth),
            ));
        }
        if r.samples == 0 {
            return Err(KeyError::new(rp.key("samples"), "must be at least 1"));
        }
        if !(r.aa_threshold.is_finite() && r.aa_threshold >= 0.0) {
            return Err(KeyError::new(
                rp.key("aa_threshold"),
                format!("must be finite and not negative, got {}", r.aa_threshold),
            ));
        }
        for (key, v) in [("photons", r.photons), ("caustic_photons", r.caustic_photons)] {
            if v > MAX_PHOTONS {
                return Err(KeyError::new(
                    rp.key(key),
                    format!(
                        "{v} photons would not fit in memory: they would need about {:.1} GB \
                         ({PHOTON_BYTES} bytes each with their kd-tree); at most {MAX_PHOTONS}",
                        v as f64 * PHOTON_BYTES as f64 / 1e9
                    ),
                ));
            }
        }
        if r.k_nearest == 0 {
            return Err(KeyError::new(rp.key("k_nearest"), "must be at least 1"));
        }
        positive(r.max_radius, &rp.key("max_radius"), "max_radius")?;
        if !(r.sppm_radius.is_finite() && r.sppm_radius >= 0.0) {
            return Err(KeyError::new(
                rp.key("sppm_radius"),
                format!("must be finite and not negative, got {}", r.sppm_radius),
            ));
        }
        if !(r.vcm_radius.is_finite() && r.vcm_radius >= 0.0) {
            return Err(KeyError::new(
                rp.key("vcm_radius"),
                format!("must be finite and not negative, got {}", r.vcm_radius),
            ));
        }
        if !(r.vcm_alpha > 0.0 && r.vcm_alpha <= 1.0) {
            return Err(KeyError::new(
                rp.key("vcm_alpha"),
                format!("must be in (0, 1], got {}", r.vcm_alpha),
            ));
        }
        if r.light_paths > MAX_PHOTONS {
            return Err(KeyError::new(
                rp.key("light_paths"),
                format!("must be at most {MAX_PHOTONS}, got {}", r.light_paths),
            ));
        }
        colour(r.background, &rp.key("background"))?;

        for (name, m) in &self.materials {
            let mp = root.key("materials").key(name);
            match m {
                MaterialDoc::Diffuse { color, texture } => {
                    colour(*color, &mp.key("color"))?;
                    nonempty_path(texture.as_deref(), &mp.key("texture"))?;
                }
                MaterialDoc::Phong { color, specular, shininess, texture } => {
                    colour(*color, &mp.key("color"))?;
                    colour(*specular, &mp.key("specular"))?;
                    if !(shininess.is_finite() && *shininess >= 0.0) {
                        return Err(KeyError::new(
                            mp.key("shininess"),
                            format!("must be finite and not negative, got {shininess}"),
                        ));
                    }
                    nonempty_path(texture.as_deref(), &mp.key("texture"))?;
                }
                MaterialDoc::Mirror { color } => colour(*color, &mp.key("color"))?,
                MaterialDoc::Dielectric { ior, color } => {
                    positive(*ior, &mp.key("ior"), "ior")?;
                    colour(*color, &mp.key("color"))?;
                }
                MaterialDoc::Emissive { radiance, albedo } => {
                    colour(*radiance, &mp.key("radiance"))?;
                    colour(*albedo, &mp.key("albedo"))?;
                }
            }
        }

        for (i, l) in self.lights.iter().enumerate() {
            let lp = root.key("lights").index(i);
            match l {
                LightDoc::Point { position, intensity } => {
                    finite(*position, &lp.key("position"))?;
                    colour(*intensity, &lp.key("intensity"))?;
                }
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
        let emissive = matches!(material, Some(MaterialDoc::Emissive { .. }));
        match &o.shape {
            ShapeDoc::Sphere { center, radius } => {
                finite(*center, &op.key("center"))?;
                positive(*radius, &op.key("radius"), "radius")?;
            }
            ShapeDoc::Plane { point, normal, uv_scale } => {
                finite(*point, &op.key("point"))?;
                finite(*normal, &op.key("normal"))?;
                if Vec3::from(*normal).length_squared() == 0.0 {
                    return Err(KeyError::new(op.key("normal"), "normal must not be zero"));
                }
                positive(*uv_scale, &op.key("uv_scale"), "uv_scale")?;
                if emissive {
                    return Err(KeyError::new(
                        op.key("material"),
                        "a plane cannot be emissive (it would emit infinite power)",
                    ));
                }
            }
            ShapeDoc::Quadric { coefficients, clip } => {
                let cp = op.key("coefficients");
                if !coefficients.as_array().iter().all(|x| x.is_finite()) {
                    return Err(KeyError::new(cp, "coefficients must be finite"));
                }
                if coefficients.is_zero() {
                    return Err(KeyError::new(
                        cp,
                        "all coefficients are zero: that is not a surface",
                    ));
                }
                let [a, b, c, d, e, f, g, h, i, _] = coefficients.as_array();
                if [a, b, c, d, e, f, g, h, i].iter().all(|&x| x == 0.0) {
                    return Err(KeyError::new(
                        cp,
                        "only j is non-zero: the equation has no solutions",
                    ));
                }
                if let Some(clip) = clip {
                    finite(clip.min, &op.key("clip").key("min"))?;
                    finite(clip.max, &op.key("clip").key("max"))?;
                    if (0..3).any(|k| clip.min[k] > clip.max[k]) {
                        return Err(KeyError::new(
                            op.key("clip"),
                            format!("clip min {:?} exceeds max {:?}", clip.min, clip.max),
                        ));
                    }
                }
                if emissive {
                    return Err(KeyError::new(
                        op.key("material"),
                        "only spheres and meshes can be emissive",
                    ));
                }
            }
            ShapeDoc::Mesh { file, .. } => {
                if file.trim().is_empty() {
                    return Err(KeyError::new(op.key("file"), "empty file name"));
                }
            }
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

fn nonempty_path(p: Option<&str>, path: &KeyPath) -> R<()> {
    match p {
        Some(s) if s.trim().is_empty() => Err(KeyError::new(path.clone(), "empty file name")),
        _ => Ok(()),
    }
}
