//! Filtered texture lookups: a footprint (how far the texture coordinates move between a
//! sample and its neighbours one pixel step, scaled, away) chooses the MIP level whose
//! texels are about as wide, as pbrt-v4's `MIPMap` does. `texture_filter` names the filter:
//! "nearest" is the lookup with no footprint (one bilinear read of the image at the point,
//! the lookup every light path makes), "bilinear" reads the one level nearest the footprint,
//! "trilinear" blends the two levels around it, "ewa" weights the texels of an elliptical
//! footprint by a Gaussian (Heckbert's elliptically weighted average) for footprints
//! stretched along one axis, as floors toward the horizon are. Both centre a lookup on the
//! part of the pixel its sample stands for (`Footprint::to_centre`) and read the bilinear
//! reconstruction's mean over the footprint's box within a texel.

use super::texture::{Level, Texture};
use glam::{Vec2, Vec3};

/// How a textured material filters its lookups (the `texture_filter` key).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TextureFilter {
    Nearest,
    Bilinear,
    #[default]
    Trilinear,
    Ewa,
}

impl TextureFilter {
    pub const NAMES: &'static [&'static str] = &["nearest", "bilinear", "trilinear", "ewa"];

    pub fn from_name(name: &str) -> Option<TextureFilter> {
        Some(match name {
            "nearest" => TextureFilter::Nearest,
            "bilinear" => TextureFilter::Bilinear,
            "trilinear" => TextureFilter::Trilinear,
            "ewa" => TextureFilter::Ewa,
            _ => return None,
        })
    }
}

/// The texture coordinates' differences from a sample to its two neighbours, one scaled
/// pixel step to the right (`dx`) and down (`dy`), the step in pixels (`step`, 1 /
/// sqrt(samples)), and the way from the sample to the centre of the part of the pixel it
/// stands for, in steps (`to_centre`): a filtered lookup is centred there.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Footprint {
    pub dx: Vec2,
    pub dy: Vec2,
    pub step: f32,
    pub to_centre: Vec2,
}

impl Footprint {
    /// `uv` moved toward the sample's cell centre, the share `along` of the way on each of
    /// the footprint's axes.
    #[inline]
    fn centred(&self, uv: Vec2, along: Vec2) -> Vec2 {
        let c = self.to_centre * along;
        uv + self.dx * c.x + self.dy * c.y
    }
}

/// The most an EWA footprint's long axis may be over its short one: past it the short axis
/// is widened (a coarser level), so a lookup reads a bounded number of texels.
const MAX_ANISOTROPY: f32 = 8.0;

/// The EWA ellipse's semi-axes over the footprint's steps, as pbrt-v4's (0.6 and 1.4 read
/// 10% and 33% more error at one sample a pixel on scenes/texture_horizon.toml).
const EWA_REACH: f32 = 1.0;

impl Texture {
    /// The texture at `uv` read through `filter` over `footprint`.
    pub fn filtered(&self, uv: Vec2, footprint: &Footprint, filter: TextureFilter) -> Vec3 {
        let levels = self.levels();
        let size = Vec2::new(self.width as f32, self.height as f32);
        let (dx, dy) = (footprint.dx * size, footprint.dy * size);
        if filter == TextureFilter::Nearest || !uv.is_finite() || !(dx + dy).is_finite() {
            return self.sample(uv);
        }
        let last = (levels.len() - 1) as f32;
        if filter == TextureFilter::Ewa {
            // EWA filters the whole footprint: centred on the sample's cell.
            return ewa_in_level(levels, footprint.centred(uv, Vec2::ONE), dx, dy, last);
        }
        // The footprint's width in texels of the image, and the level whose texels are as
        // wide: short^(1/3) long^(2/3), the area's side (short long)^(1/2) leaned toward the
        // longer side. The longer side alone (pbrt's) blurred a floor toward the horizon
        // across its rows, 5x today's error at 16 samples on scenes/texture_horizon.toml;
        // the area's side left it speckled at one sample (docs/performance.md).
        let (area, long2) = (dx.perp_dot(dy).abs(), dx.length_squared().max(dy.length_squared()));
        let lod = if area > 0.0 && long2 > 1.0 {
            ((fast_log2(area) + 0.5 * fast_log2(long2)) / 3.0).clamp(0.0, last)
        } else {
            0.0
        };
        if filter == TextureFilter::Bilinear {
            return levels[lod.round() as usize].bilinear(uv);
        }
        // Centred on the sample's cell along each axis as far as the filter is as wide as
        // the footprint there. Where it is narrower, by w (the long axis of a footprint
        // toward the horizon), the cells' centres sample the texture on a regular grid and
        // alias, where jittered samples would average: it moves w^(1 / step) of the way, w
        // at one sample a pixel, w^8 from 64 on (w alone read 1.09x the point lookup's
        // error at 64 samples on scenes/texture_horizon.toml, w^(1 / step) 0.42x).
        let uv = if footprint.to_centre == Vec2::ZERO {
            uv
        } else {
            let (width, sharpness) = (lod.exp2(), 1.0 / footprint.step.max(1e-3));
            let weight = |d: Vec2| {
                let w = width / d.length();
                if w < 1.0 { w.powf(sharpness) } else { 1.0 }
            };
            footprint.centred(uv, Vec2::new(weight(dx), weight(dy)))
        };
        if long2 <= 1.0 {
            return levels[0].box_mean(uv, box_width(dx, dy));
        }
        let below = lod.floor();
        let t = lod - below;
        let near = levels[below as usize].bilinear(uv);
        if t == 0.0 { near } else { near.lerp(levels[below as usize + 1].bilinear(uv), t) }
    }
}

/// log2 of a positive finite `x`, exact at powers of two and linear between them (within 0.09
/// of the true value): a level's choice and its blend weight need no more, and `log2f` was a
/// measurable share of the preview.
#[inline]
fn fast_log2(x: f32) -> f32 {
    let bits = x.to_bits();
    let exponent = ((bits >> 23) & 0xff) as f32 - 127.0;
    let mantissa = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    exponent + (mantissa - 1.0)
}

/// The width on each axis, in texels, of the box with the footprint's spread along it: the
/// parallelogram of steps `dx` and `dy` around a point has the variance (dx^2 + dy^2) / 12
/// along an axis, as a box of width sqrt(dx^2 + dy^2) has.
fn box_width(dx: Vec2, dy: Vec2) -> Vec2 {
    (dx * dx + dy * dy).map(f32::sqrt)
}

/// EWA in the finer of the two levels around the one whose texels are as wide as the
/// ellipse's short axis (its long one held to `MAX_ANISOTROPY` times that). The ellipse is
/// the same in either level; pbrt-v4 reads both and blends them, which costs a quarter more
/// texels and blurs a little more: the finer alone read 0.057 of the point lookup's error
/// at one sample on scenes/texture_horizon.toml against the blend's 0.068, and the default
/// scene's preview took 1.04x the unfiltered time against 1.14x.
fn ewa_in_level(levels: &[Level], uv: Vec2, dx: Vec2, dy: Vec2, last: f32) -> Vec3 {
    let (mut major, mut minor) = (dx * EWA_REACH, dy * EWA_REACH);
    if minor.length_squared() > major.length_squared() {
        std::mem::swap(&mut major, &mut minor);
    }
    let (long, mut short) = (major.length(), minor.length());
    // A footprint within a texel reads the image's bilinear reconstruction over its box, as
    // the film's box filter does: EWA's least support of a texel would blur a magnified
    // texture beyond it.
    if long <= 1.0 {
        return levels[0].box_mean(uv, box_width(dx, dy));
    }
    if short * MAX_ANISOTROPY < long && short > 0.0 {
        minor *= long / (MAX_ANISOTROPY * short);
        short = long / MAX_ANISOTROPY;
    }
    if short == 0.0 {
        return levels[0].bilinear(uv);
    }
    let lod = if short > 1.0 { fast_log2(short).min(last) } else { 0.0 };
    ewa(&levels[lod.floor() as usize], uv, major, minor, levels[0].width, levels[0].height)
}

/// The Gaussian-weighted mean of `level`'s texels inside the ellipse of semi-axes `major` and
/// `minor` (in texels of the image, `w0` x `h0`) around `uv` (Heckbert 1989, as pbrt-v4
/// evaluates it; a texel's worth is added to each axis so that a lookup reads at least one).
fn ewa(level: &Level, uv: Vec2, major: Vec2, minor: Vec2, w0: usize, h0: usize) -> Vec3 {
    let scale = Vec2::new(level.width as f32 / w0 as f32, level.height as f32 / h0 as f32);
    let (a_axis, b_axis) = (major * scale, minor * scale);
    let s = (uv.x - uv.x.floor()) * level.width as f32 - 0.5;
    let t = (1.0 - (uv.y - uv.y.floor())) * level.height as f32 - 0.5;
    // The ellipse A s^2 + B s t + C t^2 < F, its axes `a_axis` and `b_axis` (t grows down,
    // as rows do; v grows up, so the axes' second components change sign).
    let (a0, a1) = (a_axis.x, -a_axis.y);
    let (b0, b1) = (b_axis.x, -b_axis.y);
    let mut a = a1 * a1 + b1 * b1 + 1.0;
    let mut b = -2.0 * (a0 * a1 + b0 * b1);
    let mut c = a0 * a0 + b0 * b0 + 1.0;
    let inv_f = 1.0 / (a * c - b * b * 0.25);
    a *= inv_f;
    b *= inv_f;
    c *= inv_f;
    let det = -b * b + 4.0 * a * c;
    let inv_det = 1.0 / det;
    let (u_reach, v_reach) = ((det * c).sqrt() * inv_det * 2.0, (det * a).sqrt() * inv_det * 2.0);
    let (s0, s1) = ((s - u_reach).ceil() as i64, (s + u_reach).floor() as i64);
    let (t0, t1) = ((t - v_reach).ceil() as i64, (t + v_reach).floor() as i64);
    let (mut sum, mut weights) = (Vec3::ZERO, 0.0f32);
    for y in t0..=t1 {
        let ty = y as f32 - t;
        // The row's span inside the ellipse, a s^2 + (b t) s + (c t^2 - 1) < 0: a thin
        // ellipse across the grid covers a small part of its bounding box.
        let disc = (b * ty) * (b * ty) - 4.0 * a * (c * ty * ty - 1.0);
        if disc <= 0.0 {
            continue;
        }
        let (mid, half) = (-b * ty / (2.0 * a), disc.sqrt() / (2.0 * a));
        let (x0, x1) =
            (((s + mid - half).ceil() as i64).max(s0), ((s + mid + half).floor() as i64).min(s1));
        for x in x0..=x1 {
            let sx = x as f32 - s;
            let r2 = a * sx * sx + b * sx * ty + c * ty * ty;
            if r2 < 1.0 {
                let w = (-2.0 * r2).exp() - (-2.0f32).exp();
                sum += level.texel(x, y) * w;
                weights += w;
            }
        }
    }
    if weights > 0.0 { sum / weights } else { level.bilinear(uv) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;

    fn random_texture(w: usize, h: usize) -> Texture {
        let mut rng = Pcg32::new(w as u64, h as u64);
        Texture::from_linear(w, h, (0..w * h).map(|_| Vec3::splat(rng.next_f32())).collect())
    }

    /// At footprint zero every filter but EWA reads the image bilinearly, as "nearest" does.
    #[test]
    fn a_zero_footprint_reads_the_image_bilinearly() {
        let t = random_texture(37, 20);
        let mut rng = Pcg32::new(1, 2);
        for _ in 0..200 {
            let uv = Vec2::new(rng.next_f32() * 3.0 - 1.0, rng.next_f32() * 3.0 - 1.0);
            let want = t.sample(uv);
            for f in [TextureFilter::Nearest, TextureFilter::Bilinear, TextureFilter::Trilinear] {
                assert_eq!(t.filtered(uv, &Footprint::default(), f), want, "{f:?} at {uv}");
            }
        }
    }

    /// A footprint as wide as the whole texture reads its mean (EWA nearly); one 2^k texels
    /// wide (k > 0) reads level k alone (trilinear at a whole level is that level's bilinear
    /// lookup).
    #[test]
    fn the_footprint_picks_the_level_as_wide_as_it() {
        let t = random_texture(64, 64);
        let uv = Vec2::new(0.3, 0.7);
        let whole = Footprint {
            dx: Vec2::new(1.0, 0.0),
            dy: Vec2::new(0.0, 1.0),
            step: 1.0,
            to_centre: Vec2::ZERO,
        };
        for f in [TextureFilter::Bilinear, TextureFilter::Trilinear, TextureFilter::Ewa] {
            // EWA's Gaussian weighs the last levels' few texels unevenly.
            let tolerance = if f == TextureFilter::Ewa { 0.02 } else { 1e-4 };
            let got = t.filtered(uv, &whole, f);
            assert!((got - t.average()).abs().max_element() < tolerance, "{f:?}: {got}");
        }
        for k in 0..6 {
            let step = (1 << k) as f32 / 64.0;
            let fp = Footprint {
                dx: Vec2::new(step, 0.0),
                dy: Vec2::new(0.0, step),
                step: 1.0,
                to_centre: Vec2::ZERO,
            };
            let want = t.levels()[k].bilinear(uv);
            // A footprint of one texel reads the bilinear reconstruction over its box.
            let trilinear =
                if k == 0 { t.levels()[0].box_mean(uv, Vec2::splat(step * 64.0)) } else { want };
            assert_eq!(t.filtered(uv, &fp, TextureFilter::Trilinear), trilinear, "level {k}");
            assert_eq!(t.filtered(uv, &fp, TextureFilter::Bilinear), want, "level {k}");
        }
    }

    /// EWA over a footprint stretched along u on a texture of vertical stripes (one texel
    /// each, black and white) reads their mean; across the stripes' direction (along v) a
    /// narrow footprint keeps them apart.
    #[test]
    fn ewa_averages_along_its_long_axis_only() {
        let (w, h) = (64, 64);
        let texels = (0..w * h).map(|i| Vec3::splat((i % w % 2) as f32)).collect();
        let t = Texture::from_linear(w, h, texels);
        let texel = 1.0 / 64.0;
        let uv = Vec2::new(10.5 * texel, 0.5);
        let along = Footprint {
            dx: Vec2::new(8.0 * texel, 0.0),
            dy: Vec2::new(0.0, 0.1 * texel),
            step: 1.0,
            to_centre: Vec2::ZERO,
        };
        let across = Footprint {
            dx: Vec2::new(0.0, 8.0 * texel),
            dy: Vec2::new(0.1 * texel, 0.0),
            step: 1.0,
            to_centre: Vec2::ZERO,
        };
        let mean = t.filtered(uv, &along, TextureFilter::Ewa).x;
        let stripe = t.filtered(uv, &across, TextureFilter::Ewa).x;
        assert!((mean - 0.5).abs() < 0.1, "along the stripes' row: {mean}");
        assert!(stripe < 0.35, "down one black stripe: {stripe}");
    }

    #[test]
    fn one_texel_and_very_wide_textures_filter() {
        let one = Texture::from_linear(1, 1, vec![Vec3::new(0.2, 0.4, 0.6)]);
        let wide = random_texture(16384, 1);
        let fp = Footprint {
            dx: Vec2::new(1e-3, 0.0),
            dy: Vec2::new(0.0, 1e-3),
            step: 1.0,
            to_centre: Vec2::ZERO,
        };
        for f in [TextureFilter::Bilinear, TextureFilter::Trilinear, TextureFilter::Ewa] {
            let v = one.filtered(Vec2::new(0.3, 0.9), &fp, f);
            assert!((v - Vec3::new(0.2, 0.4, 0.6)).abs().max_element() < 1e-6, "{f:?}: {v}");
            let v = wide.filtered(Vec2::new(0.37, 0.5), &fp, f);
            assert!(v.is_finite() && v.x >= 0.0 && v.x <= 1.0, "{f:?}: {v}");
        }
    }
}
