//! Fuzzes the PLY reader on raw bytes (header, ASCII and binary bodies): it must return a
//! mesh or an error, never panic, and every face index must name a vertex.
#![no_main]

use caustic::core::scene::ply::parse_ply;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(mesh) = parse_ply(data) {
        let n = mesh.positions.len() as u32;
        assert!(mesh.triangles.iter().flatten().all(|&i| i < n));
        assert!(mesh.normals.is_empty() || mesh.normals.len() == mesh.positions.len());
        assert!(mesh.uvs.is_empty() || mesh.uvs.len() == mesh.positions.len());
    }
});
