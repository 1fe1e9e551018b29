//! Stanford PLY meshes (ASCII and binary, either byte order, optionally gzip-compressed
//! as `.ply.gz`): vertex positions, normals (`nx ny nz`) and texture coordinates (`u v`,
//! `s t` or `texture_u texture_v`) when present, and polygon faces, fan-triangulated.
//! Elements other than `vertex` and `face` are read past. Errors name the file and, for
//! ASCII files, the line.

use crate::core::geometry::Mesh;
use glam::{DAffine3, Vec2, Vec3};
use std::io::Read;
use std::path::Path;

mod body;
mod header;

use body::{AsciiBody, Body};
use header::{Element, Format, parse_header};

/// A PLY mesh in its own (object) space.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlyMesh {
    pub positions: Vec<Vec3>,
    /// One per vertex, or empty.
    pub normals: Vec<Vec3>,
    /// One per vertex, or empty.
    pub uvs: Vec<Vec2>,
    pub triangles: Vec<[u32; 3]>,
}

impl PlyMesh {
    /// The mesh in world space: positions through `to_world`, normals through its inverse
    /// transpose, winding reversed when `to_world` mirrors; every face gets `material`.
    pub fn into_world(self, to_world: &DAffine3, smooth: bool, material: u32) -> Mesh {
        let normal_matrix = to_world.matrix3.inverse().transpose();
        let flips = to_world.matrix3.determinant() < 0.0;
        Mesh {
            positions: self
                .positions
                .iter()
                .map(|p| to_world.transform_point3(p.as_dvec3()).as_vec3())
                .collect(),
            normals: self
                .normals
                .iter()
                .map(|n| (normal_matrix * n.as_dvec3()).normalize_or_zero().as_vec3())
                .collect(),
            uvs: self.uvs,
            face_materials: vec![material; self.triangles.len()],
            indices: self
                .triangles
                .into_iter()
                .map(|[a, b, c]| if flips { [a, c, b] } else { [a, b, c] })
                .collect(),
            smooth,
        }
    }
}

/// Whether a mesh file is PLY (`.ply` or `.ply.gz`, any case); everything else is OBJ.
pub fn is_ply(path: &Path) -> bool {
    let name = path.file_name().unwrap_or_default().to_string_lossy().to_ascii_lowercase();
    name.ends_with(".ply") || name.ends_with(".ply.gz")
}

/// Reads `path` (gunzipping it when it starts with the gzip magic bytes).
pub fn load_ply(path: &Path) -> Result<PlyMesh, String> {
    let raw =
        std::fs::read(path).map_err(|e| format!("cannot read PLY {}: {e}", path.display()))?;
    let bytes = if raw.starts_with(&[0x1f, 0x8b]) {
        let mut out = Vec::with_capacity(raw.len() * 4);
        flate2::read::MultiGzDecoder::new(&raw[..])
            .read_to_end(&mut out)
            .map_err(|e| format!("PLY {}: cannot decompress: {e}", path.display()))?;
        out
    } else {
        raw
    };
    parse_ply(&bytes).map_err(|e| format!("PLY {}{e}", path.display()))
}

/// Parses a whole PLY file. Errors start with ":LINE: " where a line is to blame, else ": ".
pub fn parse_ply(bytes: &[u8]) -> Result<PlyMesh, String> {
    let header = parse_header(bytes)?;
    let mut reader = match header.format {
        Format::Ascii => Body::Ascii(AsciiBody::new(header.body, header.lines)?),
        format => {
            Body::Binary { bytes: header.body, at: 0, little: format == Format::BinaryLittleEndian }
        }
    };
    let elements = header.elements;
    let mut mesh = PlyMesh::default();
    let mut vertex_count = None;
    for element in &elements {
        match element.name.as_str() {
            "vertex" => {
                read_vertices(&mut reader, element, &mut mesh)?;
                vertex_count = Some(element.count);
            }
            "face" => {
                let n = vertex_count.ok_or(": the face element comes before the vertices")?;
                read_faces(&mut reader, element, n, &mut mesh)?;
            }
            // An element without properties takes no bytes, however many it claims.
            _ if element.properties.is_empty() => {}
            _ => {
                for _ in 0..element.count {
                    for p in &element.properties {
                        reader.skip(p)?;
                    }
                    reader.end_item()?;
                }
            }
        }
    }
    if mesh.triangles.is_empty() {
        return Err(": no faces".into());
    }
    Ok(mesh)
}

fn read_vertices(body: &mut Body, e: &Element, mesh: &mut PlyMesh) -> Result<(), String> {
    let find = |names: &[&str]| e.properties.iter().position(|p| names.contains(&p.name.as_str()));
    let xyz = [find(&["x"]), find(&["y"]), find(&["z"])];
    let [Some(x), Some(y), Some(z)] = xyz else {
        return Err(": the vertex element lacks x, y or z".into());
    };
    let normal = [find(&["nx"]), find(&["ny"]), find(&["nz"])];
    let uv =
        [find(&["u", "s", "texture_u", "texture_s"]), find(&["v", "t", "texture_v", "texture_t"])];
    let normal = if let [Some(a), Some(b), Some(c)] = normal { Some([a, b, c]) } else { None };
    let uv = if let [Some(a), Some(b)] = uv { Some([a, b]) } else { None };
    mesh.positions.reserve(body.room_for(e));
    let mut values = vec![0.0f64; e.properties.len()];
    for _ in 0..e.count {
        for (k, p) in e.properties.iter().enumerate() {
            if p.list.is_some() {
                body.skip(p)?;
            } else {
                values[k] = body.value(p.value)?;
            }
        }
        let at = body.where_();
        body.end_item()?;
        let p = Vec3::new(values[x] as f32, values[y] as f32, values[z] as f32);
        if !p.is_finite() {
            return Err(format!("{at}a vertex position is not a finite number"));
        }
        mesh.positions.push(p);
        if let Some([a, b, c]) = normal {
            mesh.normals.push(Vec3::new(values[a] as f32, values[b] as f32, values[c] as f32));
        }
        if let Some([u, v]) = uv {
            mesh.uvs.push(Vec2::new(values[u] as f32, values[v] as f32));
        }
    }
    Ok(())
}

fn read_faces(
    body: &mut Body,
    e: &Element,
    vertex_count: usize,
    mesh: &mut PlyMesh,
) -> Result<(), String> {
    let index_list = e
        .properties
        .iter()
        .position(|p| {
            p.list.is_some() && matches!(p.name.as_str(), "vertex_indices" | "vertex_index")
        })
        .ok_or(": the face element has no vertex_indices list")?;
    mesh.triangles.reserve(body.room_for(e));
    let mut polygon = Vec::new();
    for _ in 0..e.count {
        for (k, p) in e.properties.iter().enumerate() {
            if k != index_list {
                body.skip(p)?;
                continue;
            }
            let n = body.count(p.list.expect("found as a list"))?;
            let at = body.where_();
            polygon.clear();
            for _ in 0..n {
                let i = body.value(p.value)?;
                if i < 0.0 || i >= vertex_count as f64 || i.fract() != 0.0 {
                    return Err(format!(
                        "{at}vertex index {i} is not one of the {vertex_count} vertices"
                    ));
                }
                polygon.push(i as u32);
            }
            if n < 3 {
                return Err(format!("{at}a face with {n} vertices"));
            }
            for k in 1..n - 1 {
                mesh.triangles.push([polygon[0], polygon[k], polygon[k + 1]]);
            }
        }
        body.end_item()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const QUAD: &str = "ply\nformat ascii 1.0\ncomment a unit quad\nelement vertex 4\n\
        property float x\nproperty float y\nproperty float z\nproperty float u\nproperty float v\n\
        element face 1\nproperty list uchar int vertex_indices\nend_header\n\
        0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n4 0 1 2 3\n";

    #[test]
    fn ascii_quad_is_fan_triangulated_with_uvs() {
        let m = parse_ply(QUAD.as_bytes()).unwrap();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(m.uvs[2], Vec2::new(1.0, 1.0));
        assert!(m.normals.is_empty());
    }

    /// The same quad written as binary in both byte orders, with an extra element and a
    /// double-precision property, reads back identically.
    #[test]
    fn binary_both_byte_orders_match_ascii() {
        let ascii = parse_ply(QUAD.as_bytes()).unwrap();
        for little in [true, false] {
            let mut b: Vec<u8> = format!(
                "ply\nformat {} 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
                 property double z\nproperty float u\nproperty float v\nelement face 1\n\
                 property list uchar uint vertex_indices\nelement edge 1\nproperty int a\nend_header\n",
                if little { "binary_little_endian" } else { "binary_big_endian" }
            )
            .into_bytes();
            let f32b = |v: f32| {
                if little { v.to_le_bytes() } else { v.to_be_bytes() }
            };
            for (p, uv) in ascii.positions.iter().zip(&ascii.uvs) {
                b.extend(f32b(p.x));
                b.extend(f32b(p.y));
                b.extend(if little {
                    (p.z as f64).to_le_bytes()
                } else {
                    (p.z as f64).to_be_bytes()
                });
                b.extend(f32b(uv.x));
                b.extend(f32b(uv.y));
            }
            b.push(4);
            for i in 0u32..4 {
                b.extend(if little { i.to_le_bytes() } else { i.to_be_bytes() });
            }
            b.extend(7i32.to_le_bytes());
            assert_eq!(parse_ply(&b).unwrap(), ascii, "little endian: {little}");
        }
    }

    /// A header that claims far more items than the body holds (found by the fuzzer: 300
    /// million faces made the reader reserve 3.6 GB and abort; 10^18 overflows the
    /// capacity) is an error, not an allocation.
    #[test]
    fn huge_counts_in_the_header_allocate_nothing() {
        for (from, to) in [
            ("element face 1", "element face 1000000000000000000"),
            ("element vertex 4", "element vertex 1000000000000000000"),
        ] {
            let e = parse_ply(QUAD.replace(from, to).as_bytes()).unwrap_err();
            assert!(e.contains("the file ends early"), "{e}");
        }
    }

    #[test]
    fn bad_files_name_the_line() {
        let cases = [
            (QUAD.replace("4 0 1 2 3", "4 0 1 2 9"), ":17: vertex index 9"),
            (QUAD.replace("1 1 0 1 1", "1 1 zero 1 1"), ":15: \"zero\" is not"),
            (QUAD.replace("4 0 1 2 3", "4 0 1 2 3 5"), ":17: unexpected \"5\""),
            (QUAD.replace("property float y\n", ""), "lacks x, y or z"),
            (QUAD.replace("format ascii 1.0", "format jpeg 1.0"), ":2: unknown format"),
            (QUAD.replace("4 0 1 2 3", "2 0 1"), "a face with 2 vertices"),
            (QUAD.replace("0 1 0 0 1\n", ""), "the file ends early"),
            (QUAD.replace("1 1 0 1 1", "1 1 nan 1 1"), ":15: a vertex position is not a finite"),
            ("solid cube\n".to_string(), ":1: not a PLY file"),
        ];
        for (text, want) in cases {
            let e = parse_ply(text.as_bytes()).unwrap_err();
            assert!(e.contains(want), "{e:?} should contain {want:?}");
        }
    }
}
