//! Starting points the editors offer: named quadric shapes, and a fresh material of each
//! kind for a material switched to it.

use super::doc::MaterialDoc;
use crate::core::geometry::quadric::QuadricCoefficients;

/// Every coefficient zero: the base the presets fill in.
const ZERO: QuadricCoefficients = QuadricCoefficients {
    a: 0.0,
    b: 0.0,
    c: 0.0,
    d: 0.0,
    e: 0.0,
    f: 0.0,
    g: 0.0,
    h: 0.0,
    i: 0.0,
    j: 0.0,
};

/// Quadric presets by name, unit size in object space (scale them with the transform).
pub const QUADRIC_PRESETS: [(&str, QuadricCoefficients); 7] = [
    ("sphere", QuadricCoefficients { a: 1.0, e: 1.0, h: 1.0, j: -0.25, ..ZERO }),
    ("ellipsoid", QuadricCoefficients { a: 4.0, e: 1.0, h: 1.0, j: -0.25, ..ZERO }),
    ("cylinder", QuadricCoefficients { a: 1.0, h: 1.0, j: -0.04, ..ZERO }),
    ("cone", QuadricCoefficients { a: 1.0, e: -0.25, h: 1.0, ..ZERO }),
    ("paraboloid", QuadricCoefficients { a: 1.0, h: 1.0, g: -0.5, ..ZERO }),
    ("hyperboloid, one sheet", QuadricCoefficients { a: 1.0, e: -1.0, h: 1.0, j: -0.02, ..ZERO }),
    ("hyperboloid, two sheets", QuadricCoefficients { a: -1.0, e: 1.0, h: -1.0, j: -0.02, ..ZERO }),
];

impl MaterialDoc {
    /// A fresh material of `kind` (one of [`MaterialDoc::KINDS`]) for an editor to start
    /// from; None for an unknown kind. These are not the scene format's defaults for keys a
    /// file leaves out (an emissive material there must give its radiance).
    pub fn default_for(kind: &str) -> Option<MaterialDoc> {
        Some(match kind {
            "diffuse" => MaterialDoc::Diffuse { color: [0.6; 3], texture: None },
            "phong" => MaterialDoc::Phong {
                color: [0.5; 3],
                specular: [0.2; 3],
                shininess: 50.0,
                texture: None,
            },
            "mirror" => MaterialDoc::Mirror { color: [0.95; 3] },
            "dielectric" => MaterialDoc::Dielectric { ior: 1.5, color: [1.0; 3] },
            "emissive" => MaterialDoc::Emissive { radiance: [5.0; 3], albedo: [0.0; 3] },
            _ => return None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_has_a_default_of_that_kind() {
        for kind in MaterialDoc::KINDS {
            assert_eq!(MaterialDoc::default_for(kind).unwrap().kind_name(), kind);
        }
        assert_eq!(MaterialDoc::default_for("velvet"), None);
    }

    #[test]
    fn presets_are_surfaces() {
        for (name, c) in QUADRIC_PRESETS {
            assert!(!c.is_zero(), "{name}");
        }
    }
}
