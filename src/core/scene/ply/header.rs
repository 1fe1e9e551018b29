//! The PLY header: the body's format, and the elements with their properties.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Format {
    Ascii,
    BinaryLittleEndian,
    BinaryBigEndian,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    pub(super) fn parse(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    pub(super) fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
}

#[derive(Clone, Debug)]
pub(super) struct Property {
    pub(super) name: String,
    /// `Some(count type)` for a list property.
    pub(super) list: Option<Scalar>,
    pub(super) value: Scalar,
}

#[derive(Clone, Debug)]
pub(super) struct Element {
    pub(super) name: String,
    pub(super) count: usize,
    pub(super) properties: Vec<Property>,
}

/// What the header says, and where the body starts.
pub(super) struct Header<'a> {
    pub(super) format: Format,
    pub(super) elements: Vec<Element>,
    pub(super) body: &'a [u8],
    /// Lines before the body (for line numbers in errors).
    pub(super) lines: usize,
}

pub(super) fn parse_header(bytes: &[u8]) -> Result<Header<'_>, String> {
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut at = 0;
    let mut line_no = 0;
    loop {
        let Some(len) = bytes[at..].iter().position(|&b| b == b'\n') else {
            return Err(": no end_header line".into());
        };
        line_no += 1;
        let line = std::str::from_utf8(&bytes[at..at + len])
            .map_err(|_| format!(":{line_no}: the header is not text"))?
            .trim_end_matches('\r');
        at += len + 1;
        let err = |what: &str| Err(format!(":{line_no}: {what}"));
        let words: Vec<&str> = line.split_ascii_whitespace().collect();
        match words.as_slice() {
            ["ply"] if line_no == 1 => {}
            _ if line_no == 1 => return err("not a PLY file (the first line must be `ply`)"),
            ["format", kind, "1.0"] => {
                format = Some(match *kind {
                    "ascii" => Format::Ascii,
                    "binary_little_endian" => Format::BinaryLittleEndian,
                    "binary_big_endian" => Format::BinaryBigEndian,
                    _ => return err(&format!("unknown format {kind:?}")),
                })
            }
            ["comment", ..] | ["obj_info", ..] | [] => {}
            ["element", name, count] => {
                let Ok(count) = count.parse::<usize>() else {
                    return err(&format!("element {name}: count {count:?} is not a number"));
                };
                elements.push(Element { name: name.to_string(), count, properties: Vec::new() });
            }
            ["property", "list", count_ty, value_ty, name] => {
                let (Some(list), Some(value)) = (Scalar::parse(count_ty), Scalar::parse(value_ty))
                else {
                    return err(&format!("property {name}: unknown type"));
                };
                let Some(e) = elements.last_mut() else {
                    return err("a property before any element");
                };
                e.properties.push(Property { name: name.to_string(), list: Some(list), value });
            }
            ["property", ty, name] => {
                let Some(value) = Scalar::parse(ty) else {
                    return err(&format!("property {name}: unknown type {ty:?}"));
                };
                let Some(e) = elements.last_mut() else {
                    return err("a property before any element");
                };
                e.properties.push(Property { name: name.to_string(), list: None, value });
            }
            ["end_header"] => break,
            _ => return err(&format!("cannot read header line {line:?}")),
        }
    }
    let format = format.ok_or(": the header has no format line")?;
    Ok(Header { format, elements, body: &bytes[at..], lines: line_no })
}
