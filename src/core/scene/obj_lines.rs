//! Finds the line of an OBJ file that breaks it, so that an OBJ error can name the line as
//! a scene error does (tobj reports what failed, not where): a vertex whose coordinates are
//! missing, not numbers or not finite, or a face index that is zero, not a number, or
//! refers to a vertex, texture coordinate or normal not defined before it.

use std::path::Path;

/// The first offending line (1-based) of the OBJ at `path` and what is wrong with it; None
/// when every line reads well (or the file cannot be read: the caller's error says so).
pub fn first_bad_line(path: &Path) -> Option<(usize, String)> {
    let text = std::fs::read(path).ok()?;
    let text = String::from_utf8_lossy(&text);
    let (mut v, mut vt, mut vn) = (0i64, 0i64, 0i64);
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let Some(tag) = words.next() else { continue };
        let problem = match tag {
            "v" | "vn" | "vt" => {
                let needed = if tag == "vt" { 2 } else { 3 };
                let coords: Vec<&str> = words.take(3).collect();
                let counter = match tag {
                    "v" => &mut v,
                    "vt" => &mut vt,
                    _ => &mut vn,
                };
                *counter += 1;
                if coords.len() < needed {
                    Some(format!("'{tag}' needs {needed} coordinates"))
                } else {
                    coords.iter().find_map(|c| match c.parse::<f32>() {
                        Ok(x) if x.is_finite() => None,
                        Ok(_) => Some(format!("coordinate {c} is not finite")),
                        Err(_) => Some(format!("coordinate {c:?} is not a number")),
                    })
                }
            }
            "f" => {
                let corners: Vec<&str> = words.collect();
                if corners.len() < 3 {
                    Some("a face needs at least 3 vertices".to_string())
                } else {
                    corners.iter().find_map(|corner| bad_corner(corner, [v, vt, vn]))
                }
            }
            _ => None,
        };
        if let Some(p) = problem {
            return Some((i + 1, p));
        }
    }
    None
}

/// What is wrong with one face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`, given how many
/// positions, texture coordinates and normals precede it.
fn bad_corner(corner: &str, counts: [i64; 3]) -> Option<String> {
    const WHAT: [&str; 3] = ["vertex", "texture coordinate", "normal"];
    for (k, part) in corner.split('/').enumerate().take(3) {
        if part.is_empty() && k > 0 {
            continue;
        }
        let Ok(index) = part.parse::<i64>() else {
            return Some(format!("face index {part:?} is not a number"));
        };
        let n = counts[k];
        let ok = if index > 0 { index <= n } else { index < 0 && -index <= n };
        if !ok {
            return Some(format!(
                "face refers to {} {index}, but {n} are defined before it",
                WHAT[k]
            ));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(src: &str) -> Option<(usize, String)> {
        let dir = std::env::temp_dir().join(format!("caustic-obj-lines-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("{}.obj", src.len()));
        std::fs::write(&path, src).unwrap();
        let r = first_bad_line(&path);
        let _ = std::fs::remove_file(&path);
        r
    }

    #[test]
    fn names_the_line_that_breaks_the_file() {
        let good = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\nf -1 -2 -3\n";
        assert_eq!(check(good), None);
        assert_eq!(check("v 0 0 0\nv 1 0\n").unwrap().0, 2);
        assert_eq!(check("v 0 0 0\nv 1 x 0\n").unwrap().0, 2);
        assert_eq!(check("v 0 0 0\nv 1 nan 0\n").unwrap().0, 2);
        let (line, what) = check("v 0 0 0\nv 1 0 0\n\nf 1 2 4\n").unwrap();
        assert_eq!(line, 4);
        assert!(what.contains("vertex 4"), "{what}");
        assert_eq!(check("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").unwrap().0, 4);
        assert_eq!(check("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n").unwrap().0, 4);
    }
}
