//! The scene format's key tables, written from the descriptions: docs/scene-format.md holds
//! them between `<!-- keys: NAME -->` and `<!-- end keys -->` markers, and a test compares
//! the two, so the document cannot drift from the code.

use super::Kind;
use super::spec::{DefaultValue, Spec};

fn default_text(s: &Spec) -> String {
    if s.required {
        return "required".into();
    }
    let f = |x: f32| format!("{x}");
    match s.default {
        DefaultValue::Float(x) => f(x),
        DefaultValue::Int(x) => x.to_string(),
        DefaultValue::Triple([a, b, c]) => format!("[{}, {}, {}]", f(a), f(b), f(c)),
        DefaultValue::Bool(b) => b.to_string(),
        DefaultValue::NoFile | DefaultValue::NoClip => "none".into(),
        DefaultValue::Choice(c) => format!("`{c}`"),
        DefaultValue::Coefficients(_) => "all 0".into(),
        DefaultValue::Unset => "none".into(),
    }
}

/// One table: a row a parameter.
pub fn specs_table<'a>(specs: impl IntoIterator<Item = &'a Spec>) -> String {
    let mut out = String::from(
        "| key | type | default | unit | an edit redoes | meaning |\n|---|---|---|---|---|---|\n",
    );
    for s in specs {
        let redoes = match s.invalidates {
            super::Invalidates::Always(stage) => stage.name().to_string(),
            super::Invalidates::Depends(_) => "depends".to_string(),
        };
        out += &format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            s.key,
            s.ty_text(),
            default_text(s),
            s.unit,
            redoes,
            s.doc
        );
    }
    out
}

/// Every kind of a category: a line naming it (`key = "name"`) and its table.
pub fn kinds_tables<K: Kind>(key: &str) -> String {
    let mut out = String::new();
    for k in K::all() {
        let d = k.description();
        out += &format!("\n`{key} = \"{}\"`: {}\n\n", d.name, d.doc);
        if d.params.is_empty() {
            out += "No keys of its own.\n";
        } else {
            out += &specs_table(d.params);
        }
    }
    out
}

/// The text between `<!-- keys: name -->` and `<!-- end keys -->` in `doc`, if present.
pub fn section<'a>(doc: &'a str, name: &str) -> Option<&'a str> {
    let start_marker = format!("<!-- keys: {name} -->\n");
    let start = doc.find(&start_marker)? + start_marker.len();
    let end = doc[start..].find("<!-- end keys -->")? + start;
    Some(&doc[start..end])
}

/// `doc` with the section `name` replaced by `text` (for regenerating the document).
pub fn replace_section(doc: &str, name: &str, text: &str) -> Option<String> {
    let old = section(doc, name)?;
    let start = old.as_ptr() as usize - doc.as_ptr() as usize;
    Some(format!("{}{}{}", &doc[..start], text, &doc[start + old.len()..]))
}
