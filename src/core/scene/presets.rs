//! Starting points the editors offer: named quadric shapes (a fresh thing of any kind starts
//! from its description's defaults).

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_surfaces() {
        for (name, c) in QUADRIC_PRESETS {
            assert!(!c.is_zero(), "{name}");
        }
    }
}
