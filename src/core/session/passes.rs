//! The passes the worker runs over the image, each through the one tile loop
//! (`render::for_each_tile`): coarse previews, uniform passes, and the adaptive
//! anti-aliasing pass. Finished tiles go straight into the shared image, so a viewer sees
//! the image refine tile by tile.

use super::progress::PassKind;
use super::state::State;
use super::worker::Worker;
use crate::core::aa::{edge_mask, quadrant_jitter};
use crate::core::film::PixelSum;
use crate::core::integrator::footprint::CameraRay;
use crate::core::integrator::{RayCounter, Skip};
use crate::core::render::{
    Tile, add_tile, for_each_tile, sample_at, shade_tile, tiles, uniform_sample, uniform_sampler,
};
use crate::core::sampler::{AnySampler, PixelSampler, Sampler, streams};
use glam::Vec3;

impl Worker {
    /// Renders `tiles` with `shade`, writing each finished tile into the shared state with
    /// `store`; stops at the first tile of a stale generation, and holds every tile while
    /// the render is paused.
    fn run_tiles<S, F>(&self, tiles: &[Tile], shade: F, store: S)
    where
        F: Fn(&Tile, &mut RayCounter) -> Vec<PixelSum> + Sync,
        S: Fn(&mut State, &Tile, &[PixelSum]) + Sync,
    {
        let stale = || {
            self.hold_while_paused();
            self.stale()
        };
        for_each_tile(tiles, &stale, shade, |tile, out, counter| {
            let mut st = self.shared.lock();
            store(&mut st, tile, &out);
            st.stats.runs.tiles += 1;
            st.count(counter);
            drop(st);
            self.shared.changed();
        });
    }

    /// One sample at the centre of each `block` x `block` block, shown over the whole block.
    /// The sample is the centre pixel's first uniform sample, kept for the base pass.
    pub(super) fn preview_pass(&self, block: u32) {
        self.set_pass(PassKind::Preview(block));
        let scene = self.scene.as_ref().expect("compiled");
        let integ = self.integ();
        let (w, h) = (scene.camera.width, scene.camera.height);
        let seed = scene.settings.seed;
        // Pixels a coarser preview took already (at the image's edges, where block centres
        // are clamped into the image, two block sizes can pick one pixel).
        let taken: Vec<bool> = {
            let mut st = self.shared.lock();
            let n = (w * h) as usize;
            if st.preview.len() != n {
                st.preview = vec![Vec3::ZERO; n];
            }
            if st.preview_samples.len() != n {
                st.preview_samples = vec![PixelSum::default(); n];
            }
            st.preview_samples.iter().map(|p| p.count > 0).collect()
        };
        let centre =
            move |bx: u32, by: u32| ((bx + block / 2).min(w - 1), (by + block / 2).min(h - 1));
        let blocks = |t: &Tile| {
            let b = block as usize;
            (t.y0..t.y1)
                .step_by(b)
                .flat_map(move |by| (t.x0..t.x1).step_by(b).map(move |bx| (bx, by)))
                .collect::<Vec<_>>()
        };
        let list = tiles(w, h, self.options.tile_size.max(block) / block * block);
        self.run_tiles(
            &list,
            |t, counter| {
                let mut sampler = uniform_sampler(scene, seed);
                blocks(t)
                    .into_iter()
                    .map(|(bx, by)| {
                        let (cx, cy) = centre(bx, by);
                        let mut px = PixelSum::default();
                        if !taken[(cy * w + cx) as usize] {
                            px.add_numbered(
                                uniform_sample(scene, integ, cx, cy, 0, &mut sampler, counter),
                                0,
                            );
                        }
                        px
                    })
                    .collect()
            },
            |st, t, out| {
                for ((bx, by), px) in blocks(t).into_iter().zip(out) {
                    let (cx, cy) = centre(bx, by);
                    let kept = &mut st.preview_samples[(cy * w + cx) as usize];
                    if px.count > 0 {
                        *kept = *px;
                    }
                    let value = kept.sum;
                    for y in by..(by + block).min(t.y1) {
                        for x in bx..(bx + block).min(t.x1) {
                            st.preview[(y * w + x) as usize] = value;
                        }
                    }
                }
            },
        );
    }

    /// Adds uniform (stratified) sample `k` to every pixel, or with `sampled` (adaptive
    /// sampling) the next sample of its own sequence to each pixel marked there.
    pub(super) fn uniform_pass(&self, k: u32, pass: PassKind, sampled: Option<&[bool]>) {
        self.set_pass(pass);
        let scene = self.scene.as_ref().expect("compiled");
        let integ = self.integ();
        let (w, h) = (scene.camera.width, scene.camera.height);
        let seed = scene.settings.seed;
        // The previews' samples, for the base pass (cloned: tiles run without the lock).
        let taken = if k == 0 { self.shared.lock().preview_samples.clone() } else { Vec::new() };
        // Each marked pixel's next sample number (its count so far); None: passed over.
        let next: Vec<Option<u32>> = sampled.map_or_else(Vec::new, |m| {
            let st = self.shared.lock();
            st.film.pixels.iter().zip(m).map(|(p, &s)| s.then_some(p.count)).collect()
        });
        self.run_tiles(
            &tiles(w, h, self.options.tile_size),
            |t, counter| {
                if !next.is_empty() {
                    let mut sampler = uniform_sampler(scene, seed);
                    return t
                        .pixels()
                        .map(|(x, y)| {
                            let mut px = PixelSum::default();
                            if let Some(s) = next[(y * w + x) as usize] {
                                let l =
                                    uniform_sample(scene, integ, x, y, s, &mut sampler, counter);
                                px.add_numbered(l, s);
                            }
                            px
                        })
                        .collect();
                }
                if taken.is_empty() {
                    return shade_tile(scene, integ, t, k, 1, seed, counter);
                }
                let mut sampler = uniform_sampler(scene, seed);
                t.pixels()
                    .map(|(x, y)| {
                        let known = taken[(y * w + x) as usize];
                        if known.count > 0 {
                            return known;
                        }
                        let mut px = PixelSum::default();
                        px.add_numbered(
                            uniform_sample(scene, integ, x, y, 0, &mut sampler, counter),
                            0,
                        );
                        px
                    })
                    .collect()
            },
            |st, t, out| add_tile(&mut st.film, t, out),
        );
    }

    /// The edge mask from the one-sample image, then four quadrant samples per edge pixel.
    pub(super) fn aa_pass(&self) {
        self.set_pass(PassKind::AntiAlias);
        let scene = self.scene.as_ref().expect("compiled");
        let integ = self.integ();
        let (w, h) = (scene.camera.width, scene.camera.height);
        let mask = {
            let mut st = self.shared.lock();
            let mask = edge_mask(&st.base, w, h, scene.settings.aa_threshold);
            st.stats.edge_pixels = mask.iter().filter(|&&m| m).count();
            st.stats.runs.edge_mask += 1;
            st.mask = mask.clone();
            st.stats.skipped.retain(|s| s.stage != "anti-aliasing pass");
            if st.stats.edge_pixels == 0 {
                st.stats.skipped.push(Skip::new("anti-aliasing pass", "the edge mask is empty"));
                return;
            }
            mask
        };
        let seed = scene.settings.seed ^ streams::ANTI_ALIAS;
        self.run_tiles(
            &tiles(w, h, self.options.tile_size),
            |t, counter| {
                let mut sampler = AnySampler::new(scene.settings.sampler, seed);
                t.pixels()
                    .map(|(x, y)| {
                        let i = (y * w + x) as usize;
                        let mut px = PixelSum::default();
                        if mask[i] {
                            for q in 0..4 {
                                sampler.start_pixel_sample(i as u64, q as u64);
                                let j = quadrant_jitter(q, sampler.get_2d());
                                // Sample q of four stands for quadrant q.
                                let (fx, fy) = (x as f32 + j.x, y as f32 + j.y);
                                let ray = CameraRay::planned(scene, fx, fy, q, 4);
                                px.add(sample_at(scene, integ, &ray, &mut sampler, counter));
                            }
                        }
                        px
                    })
                    .collect()
            },
            |st, t, out| {
                for ((x, y), px) in t.pixels().zip(out) {
                    *st.aa.pixel_mut(x, y) = *px;
                }
            },
        );
        if !self.stale() {
            self.shared.lock().stats.runs.aa_pass += 1;
        }
    }
}
