//! The scene format's key tables, made from the descriptions: docs/scene-format.md holds
//! each between `<!-- keys: NAME -->` and `<!-- end keys -->`, and the test below fails when
//! the document and the code disagree (run it with `CAUSTIC_WRITE_KEY_TABLES=1` to rewrite
//! the document's tables from the code).

use super::environment::ENVIRONMENT;
use super::render::COMMON;
use crate::core::describe::doc_table::{kinds_tables, specs_table};
use crate::core::integrator::IntegratorKind;
use crate::core::light::LightKind;
use crate::core::material::MaterialKind;
use crate::core::scene::shapes::ShapeKind;

/// Every generated section: its name and its text.
pub fn key_tables() -> Vec<(&'static str, String)> {
    vec![
        ("render", specs_table(COMMON)),
        ("integrators", kinds_tables::<IntegratorKind>("integrator")),
        ("materials", kinds_tables::<MaterialKind>("kind")),
        ("lights", kinds_tables::<LightKind>("kind")),
        ("environment", specs_table(ENVIRONMENT)),
        ("objects", kinds_tables::<ShapeKind>("kind")),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::describe::doc_table::{replace_section, section};
    use std::path::Path;

    #[test]
    fn the_documents_key_tables_are_the_descriptions() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/scene-format.md");
        let mut doc = std::fs::read_to_string(&path).unwrap();
        let write = std::env::var_os("CAUSTIC_WRITE_KEY_TABLES").is_some();
        for (name, text) in key_tables() {
            let found = section(&doc, name)
                .unwrap_or_else(|| panic!("docs/scene-format.md has no `<!-- keys: {name} -->`"));
            if write {
                doc = replace_section(&doc, name, &text).unwrap();
            } else {
                assert_eq!(
                    found, text,
                    "docs/scene-format.md's {name} table differs from the descriptions \
                     (CAUSTIC_WRITE_KEY_TABLES=1 rewrites it)"
                );
            }
        }
        if write {
            std::fs::write(&path, doc).unwrap();
        }
    }

    /// A fresh thing of every kind (what the editor starts from) passes the checks, but
    /// for a file a kind requires (a mesh's).
    #[test]
    fn a_fresh_thing_of_every_kind_is_valid() {
        use crate::core::describe::{KeyPath, KindDoc, ParamType};
        for &k in MaterialKind::ALL {
            KindDoc::new(k).validate(&KeyPath::root()).unwrap_or_else(|e| panic!("{k:?}: {e}"));
        }
        for &k in LightKind::ALL {
            KindDoc::new(k).validate(&KeyPath::root()).unwrap_or_else(|e| panic!("{k:?}: {e}"));
        }
        for &k in ShapeKind::ALL {
            let needs_file =
                k.description().params.iter().any(|s| s.ty == ParamType::File && s.required);
            if !needs_file {
                KindDoc::new(k).validate(&KeyPath::root()).unwrap_or_else(|e| panic!("{k:?}: {e}"));
            }
        }
    }

    #[test]
    fn every_kind_is_in_a_table() {
        let all: String = key_tables().into_iter().map(|(_, t)| t).collect();
        let kinds = MaterialKind::ALL.iter().map(|k| k.name());
        let kinds = kinds.chain(LightKind::ALL.iter().map(|k| k.name()));
        for name in kinds.chain(ShapeKind::ALL.iter().map(|k| k.name())) {
            assert!(all.contains(&format!("`kind = \"{name}\"`")), "{name}");
        }
        for k in IntegratorKind::ALL {
            assert!(all.contains(&format!("`integrator = \"{}\"`", k.name())), "{k:?}");
        }
    }
}
