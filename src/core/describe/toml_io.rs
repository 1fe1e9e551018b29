//! Reading a described thing from its TOML table and writing it back: each key read by its
//! spec's type, keys of other kinds and unknown keys refused by name, required keys
//! demanded. Errors carry the key path; the scene loader adds the file and line.

use super::spec::{ParamType, Spec};
use super::value::{Params, Value};
use super::{KeyError, KeyPath, Kind, KindDoc};
use toml::{Table, Value as Toml};

type R<T> = Result<T, KeyError>;

/// A TOML value as serde names it in its errors: `string "big"`, `integer `3``.
fn describe(v: &Toml) -> String {
    match v {
        Toml::String(s) => format!("string {s:?}"),
        Toml::Integer(i) => format!("integer `{i}`"),
        Toml::Float(f) => format!("floating point `{f}`"),
        Toml::Boolean(b) => format!("boolean `{b}`"),
        Toml::Datetime(d) => format!("datetime `{d}`"),
        Toml::Array(_) => "a sequence".into(),
        Toml::Table(_) => "a map".into(),
    }
}

pub fn invalid(v: &Toml, expected: &str, path: &KeyPath) -> KeyError {
    KeyError::new(path.clone(), format!("invalid type: {}, expected {expected}", describe(v)))
}

fn number(v: &Toml, path: &KeyPath) -> R<f64> {
    match v {
        Toml::Float(f) => Ok(*f),
        Toml::Integer(i) => Ok(*i as f64),
        _ => Err(invalid(v, "a number", path)),
    }
}

/// Three numbers, each converted by `conv`.
pub fn triple<T>(v: &Toml, path: &KeyPath, conv: fn(f64) -> T) -> R<[T; 3]> {
    let Toml::Array(a) = v else {
        return Err(invalid(v, "an array of three numbers", path));
    };
    if a.len() != 3 {
        return Err(KeyError::new(
            path.clone(),
            format!("invalid length {}, expected an array of three numbers", a.len()),
        ));
    }
    Ok([conv(number(&a[0], path)?), conv(number(&a[1], path)?), conv(number(&a[2], path)?)])
}

fn string<'a>(v: &'a Toml, path: &KeyPath) -> R<&'a str> {
    v.as_str().ok_or_else(|| invalid(v, "a string", path))
}

fn table<'a>(v: &'a Toml, path: &KeyPath) -> R<&'a Table> {
    v.as_table().ok_or_else(|| invalid(v, "a table", path))
}

/// The coefficient keys of a quadric, in order.
pub const COEFFICIENT_KEYS: [&str; 10] = ["a", "b", "c", "d", "e", "f", "g", "h", "i", "j"];

/// One value read as `spec` types it.
pub fn read_value(spec: &Spec, v: &Toml, path: &KeyPath) -> R<Value> {
    Ok(match spec.ty {
        ParamType::Float(_) => Value::Float(number(v, path)? as f32),
        ParamType::Int { .. } => match v {
            Toml::Integer(i) if *i >= 0 => Value::Int(*i as u64),
            Toml::Integer(i) => {
                return Err(KeyError::new(
                    path.clone(),
                    format!("invalid value: integer `{i}`, expected a whole number >= 0"),
                ));
            }
            _ => return Err(invalid(v, "an integer", path)),
        },
        ParamType::Color | ParamType::Radiance | ParamType::Point | ParamType::Direction => {
            Value::Triple(triple(v, path, |x| x as f32)?)
        }
        ParamType::Bool => Value::Bool(v.as_bool().ok_or_else(|| invalid(v, "a boolean", path))?),
        ParamType::File => Value::File(Some(string(v, path)?.to_string())),
        ParamType::Choice(names) => {
            let name = string(v, path)?;
            match names.iter().find(|n| **n == name) {
                Some(n) => Value::Choice(n),
                None => {
                    return Err(KeyError::new(
                        path.clone(),
                        format!("unknown {} {name:?} (expected {})", spec.key, sentence(names)),
                    ));
                }
            }
        }
        ParamType::Coefficients => {
            let t = table(v, path)?;
            let mut c = [0.0; 10];
            for (k, x) in t {
                let Some(i) = COEFFICIENT_KEYS.iter().position(|n| n == k) else {
                    return Err(KeyError::new(
                        path.key(k),
                        format!("unknown field `{k}`, expected one of a..j"),
                    ));
                };
                c[i] = number(x, &path.key(k))?;
            }
            Value::Coefficients(c)
        }
        ParamType::Clip => {
            let t = table(v, path)?;
            if let Some(k) = t.keys().find(|k| *k != "min" && *k != "max") {
                return Err(KeyError::new(
                    path.key(k),
                    format!("unknown field `{k}`, expected `min` or `max`"),
                ));
            }
            let corner = |k: &str| -> R<[f64; 3]> {
                let p = path.key(k);
                let v = t.get(k).ok_or_else(|| KeyError::new(p.clone(), "missing clip corner"))?;
                triple(v, &p, |x| x)
            };
            Value::Clip(Some([corner("min")?, corner("max")?]))
        }
    })
}

/// "a, b or c".
pub fn sentence(names: &[&str]) -> String {
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => names.join(""),
    }
}

/// The parameters of `specs` from `table`, the keys in `skip` left to the caller; a key of
/// no spec is refused through `unknown`.
pub fn read_params<'a>(
    specs: impl IntoIterator<Item = &'a Spec> + Clone,
    table: &Table,
    path: &KeyPath,
    skip: &[&str],
    unknown: &dyn Fn(&str) -> KeyError,
    missing: &dyn Fn(&Spec) -> String,
) -> R<Params> {
    let mut params = Params::defaults(specs.clone());
    for (key, v) in table {
        if skip.contains(&key.as_str()) {
            continue;
        }
        let Some(spec) = specs.clone().into_iter().find(|s| s.key == key) else {
            return Err(unknown(key));
        };
        params.set(key, read_value(spec, v, &path.key(key))?);
    }
    for spec in specs {
        if spec.required && !table.contains_key(spec.key) {
            return Err(KeyError::new(path.key(spec.key), format!("missing {}", missing(spec))));
        }
    }
    Ok(params)
}

impl<K: Kind> KindDoc<K> {
    /// Reads a thing from its table: `kind` names its kind, `common` lists the keys every
    /// kind of the category takes (read by the caller).
    pub fn from_table(table: &Table, path: &KeyPath, common: &[&str]) -> R<KindDoc<K>> {
        let kp = path.key("kind");
        let name = match table.get("kind") {
            Some(v) => string(v, &kp)?,
            None => return Err(KeyError::new(kp, format!("missing {} kind", K::CATEGORY))),
        };
        let kind = K::parse(name).ok_or_else(|| {
            KeyError::new(
                kp.clone(),
                format!("unknown {} kind {name:?} (expected {})", K::CATEGORY, K::names_sentence()),
            )
        })?;
        let d = kind.description();
        let unknown = |key: &str| -> KeyError {
            let elsewhere = K::all().iter().any(|k| k.description().spec(key).is_some());
            if elsewhere {
                let noun = kind.noun();
                KeyError::new(
                    path.key(key),
                    format!("`{key}` is not a key of a {noun} (a {noun} takes {})", d.key_list()),
                )
            } else {
                let mut all: Vec<&str> = common.to_vec();
                all.extend(d.params.iter().map(|s| s.key));
                KeyError::new(
                    path.key(key),
                    format!("unknown field `{key}`, expected one of {}", all.join(", ")),
                )
            }
        };
        let mut skip = common.to_vec();
        skip.push("kind");
        let missing = |s: &Spec| format!("{} {}", kind.name(), s.key);
        let params = read_params(d.params, table, path, &skip, &unknown, &missing)?;
        Ok(KindDoc { kind, params })
    }

    /// The thing as its table: `kind`, then every parameter in the description's order.
    pub fn to_table(&self) -> Table {
        let mut t = Table::new();
        t.insert("kind".into(), Toml::String(self.kind_name().into()));
        write_params(self.kind.description().params, &self.params, &mut t);
        t
    }
}

/// Writes the parameters of `specs` into `t` (absent files and clip boxes are left out).
pub fn write_params<'a>(specs: impl IntoIterator<Item = &'a Spec>, p: &Params, t: &mut Table) {
    for spec in specs {
        if let Some(v) = p.get(spec.key).and_then(write_value) {
            t.insert(spec.key.into(), v);
        }
    }
}

/// A float as TOML, written with the shortest digits that read back as the same f32.
fn float(x: f32) -> Toml {
    Toml::Float(x.to_string().parse::<f64>().unwrap_or(x as f64))
}

fn write_value(v: &Value) -> Option<Toml> {
    let triple = |a: [f64; 3]| Toml::Array(a.iter().map(|x| Toml::Float(*x)).collect());
    Some(match v {
        Value::Float(x) => float(*x),
        Value::Int(x) => Toml::Integer(i64::try_from(*x).unwrap_or(i64::MAX)),
        Value::Triple(a) => Toml::Array(a.iter().map(|x| float(*x)).collect()),
        Value::Bool(b) => Toml::Boolean(*b),
        Value::File(f) => Toml::String(f.clone()?),
        Value::Choice(c) => Toml::String((*c).into()),
        Value::Coefficients(c) => {
            let mut t = Table::new();
            for (k, x) in COEFFICIENT_KEYS.iter().zip(c) {
                if *x != 0.0 {
                    t.insert((*k).into(), Toml::Float(*x));
                }
            }
            Toml::Table(t)
        }
        Value::Unset => return None,
        Value::Clip(c) => {
            let [min, max] = (*c)?;
            let mut t = Table::new();
            t.insert("min".into(), triple(min));
            t.insert("max".into(), triple(max));
            Toml::Table(t)
        }
    })
}
