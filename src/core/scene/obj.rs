//! Wavefront OBJ meshes through `tobj`: triangulated, with UVs and vertex normals when the
//! file has them, and the OBJ's MTL materials when the scene names none.

use super::textures::TextureCache;
use crate::core::geometry::Mesh;
use crate::core::material::dielectric::Dielectric;
use crate::core::material::diffuse::Diffuse;
use crate::core::material::phong::Phong;
use crate::core::material::texture_filter::TextureFilter;
use crate::core::material::{ColorSource, Material};
use glam::{DAffine3, DVec3, Vec2, Vec3};
use std::path::Path;

/// Where a mesh's faces get their materials from.
pub enum MeshMaterials {
    /// The material the scene names for the object.
    Fixed(u32),
    /// The OBJ's own MTL materials, appended to the scene's material table.
    FromMtl,
}

/// Loads `path`, transforms it to world space by `to_world`, and returns the mesh. With
/// [`MeshMaterials::FromMtl`], MTL materials are converted and pushed to `materials`. An
/// error names the OBJ's offending line where one line is to blame.
pub fn load_obj(
    path: &Path,
    to_world: &DAffine3,
    smooth: bool,
    which: MeshMaterials,
    materials: &mut Vec<(String, Material)>,
    textures: &mut TextureCache,
) -> Result<Mesh, String> {
    let mut read = || -> Result<Mesh, String> {
        let opts = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ignore_points: true,
            ignore_lines: true,
        };
        let (models, mtl) = tobj::load_obj(path, &opts)
            .map_err(|e| format!("cannot load OBJ {}: {e}", path.display()))?;

        let mtl_base = materials.len() as u32;
        let mtl_count = match (&which, mtl) {
            (MeshMaterials::Fixed(_), _) => 0,
            (MeshMaterials::FromMtl, Ok(list)) if !list.is_empty() => {
                let dir = path.parent().unwrap_or(Path::new("."));
                for m in &list {
                    let name = format!(
                        "{}:{}",
                        path.file_name().unwrap_or_default().to_string_lossy(),
                        m.name
                    );
                    materials.push((name, convert_mtl(m, dir, textures)?));
                }
                list.len() as u32
            }
            (MeshMaterials::FromMtl, Ok(_)) => {
                return Err(format!(
                    "OBJ {} has no MTL materials: give the object a material",
                    path.display()
                ));
            }
            (MeshMaterials::FromMtl, Err(e)) => {
                return Err(format!(
                    "OBJ {} has no usable MTL materials ({e}): give the object a material",
                    path.display()
                ));
            }
        };

        let normal_matrix = to_world.matrix3.inverse().transpose();
        let flips = to_world.matrix3.determinant() < 0.0;
        let mut mesh = Mesh { smooth, ..Default::default() };
        let mut all_have_normals = true;
        let mut all_have_uvs = true;
        for model in &models {
            let m = &model.mesh;
            all_have_normals &= !m.normals.is_empty() || m.positions.is_empty();
            all_have_uvs &= !m.texcoords.is_empty() || m.positions.is_empty();
        }
        for model in &models {
            let m = &model.mesh;
            let base = mesh.positions.len() as u32;
            let nverts = m.positions.len() / 3;
            if m.positions.iter().any(|x| !x.is_finite()) {
                return Err(format!(
                    "OBJ {}: a vertex position is not a finite number",
                    path.display()
                ));
            }
            for v in m.positions.chunks_exact(3) {
                let p =
                    to_world.transform_point3(DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64));
                mesh.positions.push(p.as_vec3());
            }
            if all_have_normals {
                if m.normals.len() != m.positions.len() {
                    return Err(format!(
                        "OBJ {}: normal count does not match vertex count",
                        path.display()
                    ));
                }
                for n in m.normals.chunks_exact(3) {
                    let w = normal_matrix * DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64);
                    mesh.normals.push(w.normalize_or_zero().as_vec3());
                }
            }
            if all_have_uvs {
                if m.texcoords.len() / 2 != nverts {
                    return Err(format!(
                        "OBJ {}: texture coordinate count does not match vertex count",
                        path.display()
                    ));
                }
                for t in m.texcoords.chunks_exact(2) {
                    mesh.uvs.push(Vec2::new(t[0], t[1]));
                }
            }
            let face_material = match (&which, m.material_id) {
                (MeshMaterials::Fixed(id), _) => *id,
                (MeshMaterials::FromMtl, Some(id)) if (id as u32) < mtl_count => {
                    mtl_base + id as u32
                }
                (MeshMaterials::FromMtl, _) => {
                    return Err(format!(
                        "OBJ {}: group {:?} uses no MTL material: give the object a material",
                        path.display(),
                        model.name
                    ));
                }
            };
            for tri in m.indices.chunks_exact(3) {
                if tri.iter().any(|&i| i as usize >= nverts) {
                    return Err(format!(
                        "OBJ {}: a face refers to a vertex that does not exist",
                        path.display()
                    ));
                }
                let [a, b, c] = [tri[0] + base, tri[1] + base, tri[2] + base];
                mesh.indices.push(if flips { [a, c, b] } else { [a, b, c] });
                mesh.face_materials.push(face_material);
            }
        }
        if mesh.indices.is_empty() {
            return Err(format!("OBJ {} has no faces", path.display()));
        }
        Ok(mesh)
    };
    read().map_err(|e| match super::obj_lines::first_bad_line(path) {
        Some((line, what)) => format!("OBJ {}:{line}: {what}", path.display()),
        None => e,
    })
}

fn convert_mtl(
    m: &tobj::Material,
    dir: &Path,
    textures: &mut TextureCache,
) -> Result<Material, String> {
    let kd = Vec3::from(m.diffuse.unwrap_or([0.8; 3]));
    let ks = Vec3::from(m.specular.unwrap_or([0.0; 3]));
    let diffuse = match &m.diffuse_texture {
        Some(file) => {
            ColorSource::Texture(textures.get(&dir.join(file))?, TextureFilter::default())
        }
        None => ColorSource::Constant(kd),
    };
    let transparent =
        m.dissolve.is_some_and(|d| d < 1.0) || matches!(m.illumination_model, Some(4 | 6 | 7));
    let finite = |v: Vec3| v.is_finite() && v.min_element() >= 0.0;
    if !finite(kd) || !finite(ks) {
        return Err(format!(
            "MTL material {:?}: Kd and Ks must be finite and not negative",
            m.name
        ));
    }
    Ok(if transparent {
        let ior = m.optical_density.unwrap_or(1.5);
        if !(ior.is_finite() && ior > 0.0) {
            return Err(format!("MTL material {:?}: Ni must be positive", m.name));
        }
        Material::Dielectric(Dielectric::smooth(ior, Vec3::ONE))
    } else if ks.max_element() > 0.0 {
        Material::Phong(Phong {
            diffuse,
            specular: ks,
            shininess: m.shininess.unwrap_or(50.0).max(0.0),
        })
    } else {
        Material::Diffuse(Diffuse { albedo: diffuse })
    })
}
