//! `caustic bench raycast MESH.obj`: ray-casting throughput on one mesh with the camera
//! rule of the Embree yardstick (`../shared/tools/embree_raycast.py`): a pinhole with a 40
//! degree field of view over res x res pixel centres, the eye on +z at a distance that frames
//! the bounding box, looking down -z. Prints the hit fraction (to check against the
//! yardstick's), closest-hit Mrays/s (best of the repeats), BVH build time and memory per
//! triangle; then incoherent rays (random directions from the primary hits) for the shading
//! case.

use crate::core::accel::Aggregate;
use crate::core::geometry::{Mesh, Shapes};
use crate::core::math::offset::offset_ray_origin;
use crate::core::math::sampling::uniform_sphere;
use crate::core::math::{Pcg32, Ray};
use crate::core::sampler::streams;
use crate::core::scene::ply::{is_ply, load_ply};
use clap::Args;
use glam::Vec3;
use rayon::prelude::*;
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Args, Debug, Clone)]
pub struct RaycastArgs {
    /// Triangle mesh (OBJ, or PLY / .ply.gz).
    pub mesh: PathBuf,
    /// Image side: res x res primary rays.
    #[arg(long, default_value_t = 1024)]
    pub res: u32,
    /// Timed repeats; the best is reported.
    #[arg(long, default_value_t = 5)]
    pub reps: u32,
    /// Threads casting rays.
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
}

/// Positions and triangles of every model in the OBJ (or the PLY), as the file lists them.
fn load(path: &PathBuf) -> Result<Mesh, String> {
    if is_ply(path) {
        return Ok(load_ply(path)?.into_world(&glam::DAffine3::IDENTITY, false, 0));
    }
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _) =
        tobj::load_obj(path, &opts).map_err(|e| format!("cannot load {}: {e}", path.display()))?;
    let mut mesh = Mesh::default();
    for model in &models {
        let base = mesh.positions.len() as u32;
        let m = &model.mesh;
        mesh.positions.extend(m.positions.chunks_exact(3).map(|p| Vec3::new(p[0], p[1], p[2])));
        mesh.indices
            .extend(m.indices.chunks_exact(3).map(|t| [t[0] + base, t[1] + base, t[2] + base]));
    }
    if mesh.indices.is_empty() {
        return Err(format!("{} has no triangles", path.display()));
    }
    mesh.face_materials = vec![0; mesh.indices.len()];
    Ok(mesh)
}

/// The yardstick's primary rays, row by row from the top.
fn camera_rays(positions: &[Vec3], res: u32) -> Vec<Ray> {
    let (lo, hi) = positions
        .iter()
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    let (c, ext) = ((lo + hi) * 0.5, hi - lo);
    let t = 20f32.to_radians().tan();
    let dist = 0.5 * ext.x.max(ext.y) * 1.1 / t + 0.5 * ext.z;
    let eye = c + Vec3::new(0.0, 0.0, dist);
    let s = |i: u32| ((i as f32 + 0.5) / res as f32 * 2.0 - 1.0) * t;
    (0..res)
        .flat_map(|j| (0..res).map(move |i| (i, j)))
        .map(|(i, j)| Ray::new(eye, Vec3::new(s(i), -s(j), -1.0).normalize()))
        .collect()
}

/// Casts every ray (closest hit) `reps` times; returns the hit count and the best time.
fn cast(agg: &Aggregate, rays: &[Ray], reps: u32) -> (usize, Duration) {
    let mut best = Duration::MAX;
    let mut hits = 0;
    for _ in 0..reps.max(1) {
        let t0 = Instant::now();
        hits = rays
            .par_chunks(4096)
            .map(|c| c.iter().filter(|r| agg.intersect_prim(r, f32::INFINITY).is_some()).count())
            .sum();
        best = best.min(t0.elapsed());
    }
    (hits, best)
}

/// From each primary hit, one ray in a random direction on the side the primary came from.
fn incoherent_rays(agg: &Aggregate, primary: &[Ray]) -> Vec<Ray> {
    primary
        .par_iter()
        .enumerate()
        .filter_map(|(i, r)| {
            let h = agg.intersect(r, f32::INFINITY)?;
            let n = if h.n.dot(r.d) < 0.0 { h.n } else { -h.n };
            let mut rng = Pcg32::new(streams::BENCH_INCOHERENT, i as u64);
            let mut w = uniform_sphere(rng.next_2d());
            if w.dot(n) < 0.0 {
                w = -w;
            }
            Some(Ray::new(offset_ray_origin(h.p, h.p_err, n, w), w))
        })
        .collect()
}

pub fn run(args: &RaycastArgs) -> Result<(), String> {
    let t0 = Instant::now();
    let mesh = load(&args.mesh)?;
    let load_time = t0.elapsed();
    let (verts, tris) = (mesh.positions.len(), mesh.indices.len());
    let rays = camera_rays(&mesh.positions, args.res);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.max(1))
        .build()
        .map_err(|e| format!("thread pool: {e}"))?;
    let t1 = Instant::now();
    let mut shapes = Shapes::default();
    shapes.add_mesh(mesh);
    let agg = pool.install(|| Aggregate::new(shapes));
    let build = t1.elapsed();
    let bvh_bytes = agg.memory_bytes();
    // Positions, indices and per-face materials.
    let mesh_bytes = verts * 12 + tris * 16;
    let (hits, best) = pool.install(|| cast(&agg, &rays, args.reps));
    let n = rays.len();
    say!(
        "mesh={} verts={verts} tris={tris} rays={n} ({r}x{r}) obj_load={:.2}s bvh_build={:.1}ms threads={}",
        args.mesh.file_name().unwrap_or_default().to_string_lossy(),
        load_time.as_secs_f64(),
        build.as_secs_f64() * 1e3,
        args.threads,
        r = args.res
    );
    say!(
        "memory: BVH {:.1} bytes/triangle ({} nodes, {} leaves, {:.2} triangles/leaf), mesh {:.1} bytes/triangle",
        bvh_bytes as f64 / tris as f64,
        agg.bvh().node_count(),
        agg.bvh().leaves().len(),
        tris as f64 / agg.bvh().leaves().len().max(1) as f64,
        mesh_bytes as f64 / tris as f64
    );
    say!("hits={:.3}", hits as f64 / n as f64);
    say!(
        "RESULT caustic {} thread(s): {:.2} Mrays/s (best of {}, closest hit, primary rays)",
        args.threads,
        n as f64 / best.as_secs_f64() / 1e6,
        args.reps
    );
    let secondary = pool.install(|| incoherent_rays(&agg, &rays));
    let (shits, sbest) = pool.install(|| cast(&agg, &secondary, args.reps));
    say!(
        "RESULT caustic {} thread(s): {:.2} Mrays/s incoherent ({} rays from the hits in random directions, {:.3} hit)",
        args.threads,
        secondary.len() as f64 / sbest.as_secs_f64() / 1e6,
        secondary.len(),
        shits as f64 / secondary.len().max(1) as f64
    );
    Ok(())
}
