//! The PLY body, read value by value from ASCII lines or binary bytes.

use super::header::{Element, Property, Scalar};

/// The body, read value by value.
pub(super) enum Body<'a> {
    Ascii(AsciiBody<'a>),
    Binary { bytes: &'a [u8], at: usize, little: bool },
}

/// ASCII body: one element item per line.
pub(super) struct AsciiBody<'a> {
    /// Bytes of the whole ASCII body.
    len: usize,
    lines: std::str::Lines<'a>,
    words: std::str::SplitAsciiWhitespace<'a>,
    line_no: usize,
}

impl<'a> AsciiBody<'a> {
    pub(super) fn new(body: &'a [u8], header_lines: usize) -> Result<Self, String> {
        let text = std::str::from_utf8(body).map_err(|e| {
            format!(": the ASCII body is not text (byte {} of the body)", e.valid_up_to())
        })?;
        Ok(AsciiBody {
            len: text.len(),
            lines: text.lines(),
            words: "".split_ascii_whitespace(),
            line_no: header_lines,
        })
    }

    fn word(&mut self) -> Result<&'a str, String> {
        loop {
            if let Some(w) = self.words.next() {
                return Ok(w);
            }
            let line = self
                .lines
                .next()
                .ok_or_else(|| format!(":{}: the file ends early", self.line_no))?;
            self.line_no += 1;
            self.words = line.split_ascii_whitespace();
        }
    }
}

impl Body<'_> {
    /// How many items of `e` the body could hold at most (each needs at least a byte per
    /// binary value left or two characters per ASCII value in the whole text): what it is
    /// safe to reserve room for, whatever count the header claims.
    pub(super) fn room_for(&self, e: &Element) -> usize {
        let (left, per_value) = match self {
            Body::Ascii(a) => (a.len, 2),
            Body::Binary { bytes, at, .. } => (bytes.len().saturating_sub(*at), 1),
        };
        let min_item = (e.properties.len() * per_value).max(1);
        e.count.min(left / min_item)
    }

    pub(super) fn where_(&self) -> String {
        match self {
            Body::Ascii(a) => format!(":{}: ", a.line_no),
            Body::Binary { at, .. } => format!(": at byte {at} of the body: "),
        }
    }

    pub(super) fn value(&mut self, ty: Scalar) -> Result<f64, String> {
        match self {
            Body::Ascii(a) => {
                let w = a.word()?;
                let v = match ty {
                    Scalar::F32 | Scalar::F64 => w.parse::<f64>().ok(),
                    _ => w.parse::<i64>().ok().map(|i| i as f64),
                };
                v.ok_or_else(|| format!(":{}: {w:?} is not a {ty:?} number", a.line_no))
            }
            Body::Binary { bytes, at, little } => {
                let n = ty.size();
                let Some(b) = bytes.get(*at..*at + n) else {
                    return Err(format!(": the file ends early (byte {at} of the body)"));
                };
                *at += n;
                let mut buf = [0u8; 8];
                buf[..n].copy_from_slice(b);
                if !*little {
                    buf[..n].reverse();
                }
                Ok(match ty {
                    Scalar::I8 => buf[0] as i8 as f64,
                    Scalar::U8 => buf[0] as f64,
                    Scalar::I16 => i16::from_le_bytes([buf[0], buf[1]]) as f64,
                    Scalar::U16 => u16::from_le_bytes([buf[0], buf[1]]) as f64,
                    Scalar::I32 => i32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as f64,
                    Scalar::U32 => u32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as f64,
                    Scalar::F32 => f32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]]) as f64,
                    Scalar::F64 => f64::from_le_bytes(buf),
                })
            }
        }
    }

    /// A list's length.
    pub(super) fn count(&mut self, ty: Scalar) -> Result<usize, String> {
        let v = self.value(ty)?;
        if v < 0.0 || v.fract() != 0.0 {
            return Err(format!("{}a list length of {v}", self.where_()));
        }
        Ok(v as usize)
    }

    pub(super) fn skip(&mut self, p: &Property) -> Result<(), String> {
        let n = match p.list {
            Some(ty) => self.count(ty)?,
            None => 1,
        };
        for _ in 0..n {
            self.value(p.value)?;
        }
        Ok(())
    }

    /// End of one element item: in ASCII, the rest of its line must be empty.
    pub(super) fn end_item(&mut self) -> Result<(), String> {
        if let Body::Ascii(a) = self
            && let Some(w) = a.words.next()
        {
            return Err(format!(":{}: unexpected {w:?} after the item", a.line_no));
        }
        Ok(())
    }
}
