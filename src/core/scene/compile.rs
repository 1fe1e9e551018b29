//! Turns a validated [`SceneDoc`] into a renderable [`Scene`]: loads meshes and textures,
//! applies transforms, flattens materials and builds the BVH.

use super::doc::{CameraDoc, LightDoc, MaterialDoc, RenderSettings, SceneDoc, ShapeDoc};
use super::error::{KeyError, KeyPath};
use super::obj::{MeshMaterials, load_obj};
use super::ply::{is_ply, load_ply};
use super::textures::TextureCache;
use crate::core::accel::Aggregate;
use crate::core::camera::Camera;
use crate::core::geometry::plane::default_tangents;
use crate::core::geometry::quadric::QuadricCoefficients;
use crate::core::geometry::{Plane, PrimRef, Quadric, Shapes, Sphere};
use crate::core::light::{Lights, PointLight};
use crate::core::material::{ColorSource, Material};
use glam::{DAffine3, DVec3, Mat3, Vec3};
use std::collections::HashMap;
use std::path::Path;
use std::time::{Duration, Instant};

/// A scene ready to render.
pub struct Scene {
    pub camera: Camera,
    pub settings: RenderSettings,
    pub materials: Vec<Material>,
    pub material_names: Vec<String>,
    pub lights: Lights,
    pub geometry: Aggregate,
    pub background: Vec3,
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
}

/// A dielectric of IOR 1 and white tint: light passes it unchanged.
fn is_null_interface(m: &Material) -> bool {
    matches!(m, Material::Dielectric { ior, tint } if *ior == 1.0 && *tint == Vec3::ONE)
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
            if material.is_some_and(|m| is_null_interface(&materials[m as usize].1)) {
                // Clear glass with IOR 1 neither bends nor dims any ray: leave it out, so that
                // shadow rays pass it too.
                skipped_invisible += 1;
                continue;
            }
            let transform = o.transform.unwrap_or_default();
            let m = transform.matrix();
            match &o.shape {
                ShapeDoc::Sphere { center, radius } => {
                    let material = material.expect("validated: spheres have a material");
                    add_sphere(&mut shapes, Vec3::from(*center), *radius, &transform, m, material);
                }
                ShapeDoc::Plane { point, normal, uv_scale } => {
                    let material = material.expect("validated: planes have a material");
                    shapes.planes.push(make_plane(
                        Vec3::from(*point),
                        Vec3::from(*normal),
                        *uv_scale,
                        m,
                        material,
                    ));
                }
                ShapeDoc::Quadric { coefficients, clip } => {
                    let material = material.expect("validated: quadrics have a material");
                    let clip = clip.map(|c| (DVec3::from(c.min), DVec3::from(c.max)));
                    shapes.quadrics.push(Quadric::new(coefficients, m, clip, material));
                }
                ShapeDoc::Mesh { file, smooth } => {
                    let path = base_dir.join(file);
                    let mesh = if is_ply(&path) {
                        let material = material.ok_or_else(|| {
                            format!(
                                "PLY {} has no materials of its own: give the object a material",
                                path.display()
                            )
                        });
                        material
                            .and_then(|id| Ok(load_ply(&path)?.into_world(&m, *smooth, id)))
                            .map_err(|e| KeyError::new(op.key("file"), e))?
                    } else {
                        let which = match material {
                            Some(id) => MeshMaterials::Fixed(id),
                            None => MeshMaterials::FromMtl,
                        };
                        load_obj(&path, &m, *smooth, which, &mut materials, &mut textures)
                            .map_err(|e| KeyError::new(op.key("file"), e))?
                    };
                    shapes.add_mesh(mesh);
                }
            }
            objects.record(i, &shapes);
        }
        let load_time = t0.elapsed();

        let camera = camera_from_doc(&doc.camera);
        let point_lights: Vec<PointLight> = doc
            .lights
            .iter()
            .map(|l| match l {
                LightDoc::Point { position, intensity } => PointLight {
                    position: Vec3::from(*position),
                    intensity: Vec3::from(*intensity),
                },
            })
            .collect();

        let triangles = shapes.triangle_count();
        // Spherical texture coordinates (atan2 and acos per hit) only where a texture reads them.
        shapes.skip_spherical_uvs = !materials.iter().any(|(_, m)| m.is_textured());
        let t1 = Instant::now();
        let geometry = Aggregate::new(shapes);
        let bvh_time = t1.elapsed();
        let (material_names, materials): (Vec<String>, Vec<Material>) =
            materials.into_iter().unzip();
        let lights = Lights::new(point_lights, &geometry.shapes, &materials);
        Ok(Scene {
            camera,
            settings: doc.render.clone(),
            materials,
            material_names,
            lights,
            background: Vec3::from(doc.render.background),
            stats: CompileStats {
                triangles,
                load_time,
                bvh_time,
                bvh_nodes: geometry.bvh().node_count(),
                bvh_bytes: geometry.memory_bytes(),
                skipped_invisible,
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

fn compile_material(
    m: &MaterialDoc,
    base_dir: &Path,
    textures: &mut TextureCache,
    path: &KeyPath,
) -> Result<Material, KeyError> {
    let mut source =
        |color: &[f32; 3], texture: &Option<String>| -> Result<ColorSource, KeyError> {
            Ok(match texture {
                Some(file) => ColorSource::Texture(
                    textures
                        .get(&base_dir.join(file))
                        .map_err(|e| KeyError::new(path.key("texture"), e))?,
                ),
                None => ColorSource::Constant(Vec3::from(*color)),
            })
        };
    Ok(match m {
        MaterialDoc::Diffuse { color, texture } => {
            Material::Diffuse { albedo: source(color, texture)? }
        }
        MaterialDoc::Phong { color, specular, shininess, texture } => Material::Phong {
            diffuse: source(color, texture)?,
            specular: Vec3::from(*specular),
            shininess: *shininess,
        },
        MaterialDoc::Mirror { color } => Material::Mirror { color: Vec3::from(*color) },
        MaterialDoc::Dielectric { ior, color } => {
            Material::Dielectric { ior: *ior, tint: Vec3::from(*color) }
        }
        MaterialDoc::Emissive { radiance, albedo } => {
            Material::Emissive { radiance: Vec3::from(*radiance), albedo: Vec3::from(*albedo) }
        }
    })
}

/// A sphere under a similarity transform stays a sphere (its rotation kept for the texture);
/// under a non-uniform scale it becomes an ellipsoid, compiled as a clipped quadric.
fn add_sphere(
    shapes: &mut Shapes,
    center: Vec3,
    radius: f32,
    t: &super::doc::TransformDoc,
    m: DAffine3,
    material: u32,
) {
    if t.is_similarity() {
        let (scale, rotation, _) = m.to_scale_rotation_translation();
        let world_center = m.transform_point3(center.as_dvec3()).as_vec3();
        shapes.spheres.push(Sphere {
            center: world_center,
            radius: radius * scale.x.abs() as f32,
            world_to_local: Mat3::from_quat(rotation.inverse().as_quat()),
            material,
        });
    } else {
        let unit = QuadricCoefficients::unit_sphere();
        let to_world = m * DAffine3::from_scale_rotation_translation(
            DVec3::splat(radius as f64),
            glam::DQuat::IDENTITY,
            center.as_dvec3(),
        );
        let pad = 1.0 + 1e-9;
        shapes.quadrics.push(Quadric::new(
            &unit,
            to_world,
            Some((DVec3::splat(-pad), DVec3::splat(pad))),
            material,
        ));
    }
}

fn make_plane(point: Vec3, normal: Vec3, uv_scale: f32, m: DAffine3, material: u32) -> Plane {
    let n_obj = normal.normalize();
    let (tu, tv) = default_tangents(n_obj);
    let normal_matrix = m.matrix3.inverse().transpose();
    let n = (normal_matrix * n_obj.as_dvec3()).normalize().as_vec3();
    let tu = (m.matrix3 * tu.as_dvec3()).as_vec3();
    let tu = (tu - n * tu.dot(n)).normalize();
    let tv_dir = (m.matrix3 * tv.as_dvec3()).as_vec3();
    let tv = n.cross(tu);
    let tv = if tv.dot(tv_dir) < 0.0 { -tv } else { tv };
    Plane {
        point: m.transform_point3(point.as_dvec3()).as_vec3(),
        normal: n,
        tangent_u: tu,
        tangent_v: tv,
        uv_scale,
        material,
    }
}
