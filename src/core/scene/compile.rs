//! Turns a validated [`SceneDoc`] into a renderable [`Scene`]: loads meshes and textures,
//! applies transforms, flattens materials and builds the BVH.

use super::doc::{CameraDoc, EnvironmentDoc, MaterialDoc, RenderSettings, SceneDoc};
use super::error::{KeyError, KeyPath};
use super::shapes::ShapeContext;
use super::textures::TextureCache;
use crate::core::accel::Aggregate;
use crate::core::camera::Camera;
use crate::core::geometry::{PrimRef, Shapes};
use crate::core::image_io::read_radiance_image;
use crate::core::light::{EnvironmentMap, Light, Lights};
use crate::core::material::{Material, Texture, TextureSource};
use glam::Vec3;
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// A scene ready to render.
pub struct Scene {
    pub camera: Camera,
    pub settings: RenderSettings,
    pub materials: Vec<Material>,
    pub material_names: Vec<String>,
    pub lights: Lights,
    pub geometry: Aggregate,
    pub stats: CompileStats,
    /// Which document object each primitive came from.
    pub objects: ObjectMap,
}

/// For each document object, how many spheres, planes, quadrics and meshes the shape arrays
/// held once it was compiled: enough to find the object of any primitive.
#[derive(Clone, Debug, Default)]
pub struct ObjectMap {
    ends: Vec<(usize, [usize; 4])>,
}

impl ObjectMap {
    fn record(&mut self, object: usize, shapes: &Shapes) {
        self.ends.push((
            object,
            [shapes.spheres.len(), shapes.planes.len(), shapes.quadrics.len(), shapes.meshes.len()],
        ));
    }

    fn find(&self, kind: usize, index: usize) -> Option<usize> {
        let i = self.ends.partition_point(|(_, ends)| ends[kind] <= index);
        self.ends.get(i).map(|(o, _)| *o)
    }

    /// The document object a primitive belongs to.
    pub fn object_of(&self, prim: PrimRef, shapes: &Shapes) -> Option<usize> {
        match prim {
            PrimRef::Sphere(i) => self.find(0, i as usize),
            PrimRef::Plane(i) => self.find(1, i as usize),
            PrimRef::Quadric(i) => self.find(2, i as usize),
            PrimRef::Triangle(t) => self.find(3, shapes.triangle_faces.get(t as usize)?.0 as usize),
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct CompileStats {
    pub triangles: usize,
    pub load_time: Duration,
    pub bvh_time: Duration,
    pub bvh_nodes: usize,
    pub bvh_bytes: usize,
    /// Objects left out because their material is an invisible IOR-1 interface.
    pub skipped_invisible: usize,
    /// Texture files loaded, the bytes of their MIP chains, and the chains' build time.
    pub textures: usize,
    pub texture_bytes: usize,
    pub mip_time: Duration,
}

impl CompileStats {
    /// The scene's textures, or None when it reads none.
    pub fn texture_summary(&self) -> Option<TextureSummary> {
        (self.textures > 0).then_some(TextureSummary {
            files: self.textures,
            bytes: self.texture_bytes,
            build_time: self.mip_time,
        })
    }
}

/// What a scene's textures cost: the files, the bytes of their MIP chains and their build
/// time (the CLI's summary and the window's status say it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureSummary {
    pub files: usize,
    pub bytes: usize,
    pub build_time: Duration,
}

impl TextureSummary {
    pub fn mebibytes(&self) -> f64 {
        self.bytes as f64 / (1024.0 * 1024.0)
    }
}

impl std::fmt::Display for TextureSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} files, {:.1} MiB with their MIP chains, built in {:.3} s",
            self.files,
            self.mebibytes(),
            self.build_time.as_secs_f64()
        )
    }
}

impl Scene {
    /// Checks and compiles `doc`; relative file names are resolved against `base_dir`.
    pub fn compile(doc: &SceneDoc, base_dir: &Path) -> Result<Scene, KeyError> {
        doc.validate()?;
        let t0 = Instant::now();
        let mut textures = TextureCache::default();
        let mut materials: Vec<(String, Material)> = Vec::new();
        let mut index_of: HashMap<&str, u32> = HashMap::new();
        for (name, m) in &doc.materials {
            let path = KeyPath::root().key("materials").key(name);
            index_of.insert(name.as_str(), materials.len() as u32);
            materials.push((name.clone(), compile_material(m, base_dir, &mut textures, &path)?));
        }

        let mut shapes = Shapes::default();
        let mut objects = ObjectMap::default();
        let mut skipped_invisible = 0;
        for (i, o) in doc.objects.iter().enumerate() {
            let op = KeyPath::root().key("objects").index(i);
            let material = o.material.as_deref().map(|n| index_of[n]);
            if material.is_some_and(|m| materials[m as usize].1.is_invisible()) {
                // Clear glass with IOR 1 neither bends nor dims any ray: leave it out, so that
                // shadow rays pass it too.
                skipped_invisible += 1;
                continue;
            }
            let transform = o.transform.unwrap_or_default();
            let mut cx = ShapeContext {
                shapes: &mut shapes,
                transform,
                matrix: transform.matrix(),
                material,
                base_dir,
                materials: &mut materials,
                textures: &mut textures,
                path: op,
            };
            (o.shape.kind.description().build.build)(&o.shape.params, &mut cx)?;
            objects.record(i, &shapes);
        }
        let load_time = t0.elapsed();

        let camera = camera_from_doc(&doc.camera);
        let doc_lights: Vec<Light> =
            doc.lights.iter().map(|l| (l.kind.description().build)(&l.params)).collect();

        let triangles = shapes.triangle_count();
        let (texture_count, texture_bytes, mip_time) = textures.summary();
        // Spherical texture coordinates (atan2 and acos per hit) only where a texture reads them.
        shapes.skip_spherical_uvs = !materials.iter().any(|(_, m)| m.is_textured());
        let t1 = Instant::now();
        let geometry = Aggregate::new(shapes);
        let bvh_time = t1.elapsed();
        let (material_names, materials): (Vec<String>, Vec<Material>) =
            materials.into_iter().unzip();
        // Distant lights shine on the finite geometry and the camera (planes are unbounded).
        let lit = geometry.bounds().grow(camera.position);
        let environment = environment_of(doc, base_dir)?;
        let lights = Lights::new(doc_lights, environment, &geometry.shapes, &materials, lit);
        Ok(Scene {
            camera,
            settings: doc.render.clone(),
            materials,
            material_names,
            lights,
            stats: CompileStats {
                triangles,
                load_time,
                bvh_time,
                bvh_nodes: geometry.bvh().node_count(),
                bvh_bytes: geometry.memory_bytes(),
                skipped_invisible,
                textures: texture_count,
                texture_bytes,
                mip_time,
            },
            objects,
            geometry,
        })
    }

    pub fn material(&self, id: u32) -> &Material {
        &self.materials[id as usize]
    }

    /// The document object seen through film position (x, y), in pixels.
    pub fn object_at(&self, x: f32, y: f32) -> Option<usize> {
        let ray = self.camera.ray(x, y);
        let (prim, _) = self.geometry.intersect_prim(&ray, f32::INFINITY)?;
        self.objects.object_of(prim, &self.geometry.shapes)
    }
}

/// The scene's environment light: its `[environment]` (an image read from the scene file's
/// folder, or a constant colour), else the render settings' `background` as a constant one,
/// else none (nothing is built for a scene whose escaping rays find black).
fn environment_of(doc: &SceneDoc, base_dir: &Path) -> Result<Option<EnvironmentMap>, KeyError> {
    let path = KeyPath::root().key("environment");
    let Some(env) = &doc.environment else {
        let background = Vec3::from(doc.render.background);
        if background == Vec3::ZERO {
            return Ok(None);
        }
        let map = EnvironmentMap::constant(background)
            .map_err(|e| KeyError::new(KeyPath::root().key("render").key("background"), e))?;
        return Ok(Some(map));
    };
    let map = match env.image() {
        Some(file) => image_environment(env, &base_dir.join(file)),
        None => EnvironmentMap::constant(Vec3::from(env.color()) * env.intensity()),
    };
    let key = if env.image().is_some() { "image" } else { "color" };
    map.map(Some).map_err(|e| KeyError::new(path.key(key), e))
}

/// The environment of the image at `file`, with `env`'s intensity and rotation.
fn image_environment(env: &EnvironmentDoc, file: &Path) -> Result<EnvironmentMap, String> {
    let (w, h, texels) = read_radiance_image(file)?;
    EnvironmentMap::new(w as usize, h as usize, texels, env.intensity(), env.rotation())
        .map_err(|e| format!("{}: {e}", file.display()))
}

/// The camera a scene document describes (already validated).
pub fn camera_from_doc(doc: &CameraDoc) -> Camera {
    Camera::look_at(
        Vec3::from(doc.position),
        Vec3::from(doc.look_at),
        Vec3::from(doc.up),
        doc.fov_y,
        doc.width,
        doc.height,
    )
}

/// The textures a material's build asks for, from the scene's cache by the scene file's
/// folder.
struct SceneTextures<'a> {
    cache: &'a mut TextureCache,
    base_dir: &'a Path,
}

impl TextureSource for SceneTextures<'_> {
    fn texture(&mut self, file: &str) -> Result<Arc<Texture>, String> {
        self.cache.get(&self.base_dir.join(file))
    }
}

fn compile_material(
    m: &MaterialDoc,
    base_dir: &Path,
    textures: &mut TextureCache,
    path: &KeyPath,
) -> Result<Material, KeyError> {
    let mut source = SceneTextures { cache: textures, base_dir };
    (m.kind.description().build.build)(&m.params, &mut source)
        .map_err(|(key, e)| KeyError::new(path.key(key), e))
}
