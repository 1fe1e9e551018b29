//! The values of a thing's parameters ([`Params`]), keyed by the specs' keys, with typed
//! reads for the code that compiles or runs the thing.

use super::spec::Spec;
use std::collections::BTreeMap;

/// One parameter's value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Float(f32),
    Int(u64),
    Triple([f32; 3]),
    Bool(bool),
    File(Option<String>),
    Choice(&'static str),
    Coefficients([f64; 10]),
    /// A box's min and max corners, or none.
    Clip(Option<[[f64; 3]; 2]>),
    /// Not given, for a parameter whose default is to be absent (a conductor's `metal`
    /// when it gives `eta` and `k`).
    Unset,
}

/// A thing's parameter values, every key of its specs present.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Params {
    values: BTreeMap<&'static str, Value>,
}

impl Params {
    /// Every parameter of `specs` at its default.
    pub fn defaults<'a>(specs: impl IntoIterator<Item = &'a Spec>) -> Params {
        let mut p = Params::default();
        for s in specs {
            p.values.entry(s.key).or_insert_with(|| s.default.value());
        }
        p
    }

    /// What an editor starts a fresh thing from: each spec's `fresh` value, else its
    /// default.
    pub fn fresh<'a>(specs: impl IntoIterator<Item = &'a Spec>) -> Params {
        let mut p = Params::default();
        for s in specs {
            p.values.entry(s.key).or_insert_with(|| s.fresh.unwrap_or(s.default).value());
        }
        p
    }

    pub fn get(&self, key: &str) -> Option<&Value> {
        self.values.get(key)
    }

    /// Sets `key` (one of the specs' keys: the static key is kept).
    pub fn set(&mut self, key: &str, value: Value) {
        match self.values.get_mut(key) {
            Some(v) => *v = value,
            None => panic!("no parameter {key:?} to set"),
        }
    }

    pub fn insert(&mut self, key: &'static str, value: Value) {
        self.values.insert(key, value);
    }

    pub fn iter(&self) -> impl Iterator<Item = (&'static str, &Value)> {
        self.values.iter().map(|(k, v)| (*k, v))
    }

    pub fn get_mut(&mut self, key: &str) -> Option<&mut Value> {
        self.values.get_mut(key)
    }

    fn value(&self, key: &str) -> &Value {
        self.values.get(key).unwrap_or_else(|| panic!("no parameter {key:?}"))
    }

    /// The typed reads panic on a key the thing's specs do not have, or of another type: a
    /// mistake in the code, caught by every test that builds the thing.
    fn read<T>(&self, key: &str, what: &str, read: impl FnOnce(&Value) -> Option<T>) -> T {
        let v = self.value(key);
        read(v).unwrap_or_else(|| panic!("{key} is {v:?}, not {what}"))
    }

    pub fn f32(&self, key: &str) -> f32 {
        self.read(key, "a float", |v| if let Value::Float(x) = v { Some(*x) } else { None })
    }

    pub fn u64(&self, key: &str) -> u64 {
        self.read(key, "an integer", |v| if let Value::Int(x) = v { Some(*x) } else { None })
    }

    /// An integer whose spec bounds it to u32.
    pub fn u32(&self, key: &str) -> u32 {
        u32::try_from(self.u64(key)).unwrap_or(u32::MAX)
    }

    pub fn triple(&self, key: &str) -> [f32; 3] {
        self.read(key, "a triple", |v| if let Value::Triple(x) = v { Some(*x) } else { None })
    }

    pub fn bool(&self, key: &str) -> bool {
        self.read(key, "a bool", |v| if let Value::Bool(x) = v { Some(*x) } else { None })
    }

    pub fn file(&self, key: &str) -> Option<&str> {
        match self.value(key) {
            Value::File(x) => x.as_deref(),
            v => panic!("{key} is {v:?}, not a file"),
        }
    }

    pub fn choice(&self, key: &str) -> &'static str {
        self.read(key, "a choice", |v| if let Value::Choice(x) = v { Some(*x) } else { None })
    }

    pub fn coefficients(&self, key: &str) -> [f64; 10] {
        let read = |v: &Value| if let Value::Coefficients(x) = v { Some(*x) } else { None };
        self.read(key, "coefficients", read)
    }

    pub fn clip(&self, key: &str) -> Option<[[f64; 3]; 2]> {
        self.read(key, "a clip box", |v| if let Value::Clip(x) = v { Some(*x) } else { None })
    }

    /// Whether an optional parameter was given.
    pub fn is_set(&self, key: &str) -> bool {
        !matches!(self.value(key), Value::Unset)
    }

    /// Builder-style set, for tests and presets: `params.with("ior", Value::Float(1.3))`.
    pub fn with(mut self, key: &str, value: Value) -> Params {
        self.set(key, value);
        self
    }
}
