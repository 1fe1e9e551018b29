//! Fuzzes the OBJ path: tobj, caustic's checks of what it returns (indices, counts, finite
//! vertices) and the line locator that names the offending line in errors.
#![no_main]

use caustic::core::scene::obj::{MeshMaterials, load_obj};
use caustic::core::scene::textures::TextureCache;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("caustic-fuzz-{}.obj", std::process::id()));
    if std::fs::write(&path, data).is_err() {
        return;
    }
    let mut materials = Vec::new();
    let mut textures = TextureCache::default();
    let _ = load_obj(
        &path,
        &glam::DAffine3::IDENTITY,
        true,
        MeshMaterials::Fixed(0),
        &mut materials,
        &mut textures,
    );
});
