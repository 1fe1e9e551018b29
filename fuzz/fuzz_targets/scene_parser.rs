//! Fuzzes the scene parser and validator, then compilation of what they accept (relative
//! files resolve in an empty folder, so meshes and textures fail to load, cleanly).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(doc) = caustic::core::scene::parse_scene(src, None) {
        let empty = std::env::temp_dir().join("caustic-fuzz-empty");
        let _ = std::fs::create_dir_all(&empty);
        let _ = caustic::core::scene::Scene::compile(&doc, &empty);
    }
});
