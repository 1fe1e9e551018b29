//! One parameter of a kind of thing: its key in the scene format, its type and range, its
//! default, its unit and doc line, and what an edit of it invalidates. Written as `const`
//! data (`Spec::float("ior", 1.5)...`), read by the parser, the checks, the invalidation
//! rule, the editors and the scene format's key tables. Every constructor takes the key and
//! the editor's label first.

use super::value::Value;

/// The range a number must lie in (checked after it is read).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// Any finite number.
    Finite,
    /// Finite and above zero.
    Positive,
    /// Finite and not below zero.
    NonNegative,
    /// In (lo, hi].
    AboveUpTo(f32, f32),
}

/// A parameter's type, with the checks its values must pass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamType {
    Float(Range),
    /// A whole number in [min, max].
    Int {
        min: u64,
        max: u64,
    },
    /// An RGB triple, finite and not negative (reflectances, radiances, intensities).
    Color,
    /// An RGB triple, finite and not negative, not bounded by 1 (emitted radiance, a point
    /// light's intensity): edited as numbers, not with a colour picker.
    Radiance,
    /// A point in space, finite.
    Point,
    /// A direction, finite and not zero (need not be unit length).
    Direction,
    Bool,
    /// A file name relative to the scene file, optional unless the parameter is required.
    File,
    /// One of the named values.
    Choice(&'static [&'static str]),
    /// The ten coefficients `a`..`j` of a quadric, as a table; absent ones are zero.
    Coefficients,
    /// An optional box `{ min = [..], max = [..] }`.
    Clip,
}

/// The stages of a render, from the most to the least expensive to redo.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Stage {
    /// The scene is compiled again (meshes, textures, BVH), then everything after.
    Scene,
    /// Light paths are traced again (photon maps), then everything after.
    Photons,
    /// A new estimator over the same photons, then a new image.
    Estimate,
    /// The image starts again.
    Image,
    /// Only the anti-aliasing mask and its extra samples are redone.
    Aa,
    /// Nothing is redone (a budget).
    Nothing,
}

impl Stage {
    pub fn name(self) -> &'static str {
        match self {
            Stage::Scene => "scene",
            Stage::Photons => "photons",
            Stage::Estimate => "estimate",
            Stage::Image => "image",
            Stage::Aa => "AA",
            Stage::Nothing => "nothing",
        }
    }
}

/// What an edit of a parameter invalidates.
#[derive(Clone, Copy, Debug)]
pub enum Invalidates {
    Always(Stage),
    /// Decided from the old and new values (the final gather's count re-estimates, but
    /// turning it on or off retraces).
    Depends(fn(&Value, &Value) -> Stage),
}

/// A default a `const` can hold (no heap): what a parameter takes when the file leaves it
/// out, and what an editor starts a fresh one from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DefaultValue {
    Float(f32),
    Int(u64),
    Triple([f32; 3]),
    Bool(bool),
    NoFile,
    Choice(&'static str),
    Coefficients([f64; 10]),
    NoClip,
    /// Absent unless given.
    Unset,
}

impl DefaultValue {
    pub fn value(self) -> Value {
        match self {
            DefaultValue::Float(x) => Value::Float(x),
            DefaultValue::Int(x) => Value::Int(x),
            DefaultValue::Triple(x) => Value::Triple(x),
            DefaultValue::Bool(x) => Value::Bool(x),
            DefaultValue::NoFile => Value::File(None),
            DefaultValue::Choice(x) => Value::Choice(x),
            DefaultValue::Coefficients(x) => Value::Coefficients(x),
            DefaultValue::NoClip => Value::Clip(None),
            DefaultValue::Unset => Value::Unset,
        }
    }
}

/// How an editor shows a number: its widget's range and drag speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slider {
    pub min: f64,
    pub max: f64,
    pub speed: f64,
}

/// A parameter's own check beyond its type's, with the message of its failure.
pub type ValueCheck = fn(&Value) -> Result<(), String>;

/// One parameter of a kind.
#[derive(Clone, Copy, Debug)]
pub struct Spec {
    pub key: &'static str,
    /// The editor's label.
    pub label: &'static str,
    pub ty: ParamType,
    pub default: DefaultValue,
    /// A file must give it (the default then only starts an editor's fresh one).
    pub required: bool,
    /// What an editor's fresh thing takes, where that is not the default.
    pub fresh: Option<DefaultValue>,
    /// For a parameter absent by default: what the editor sets when it is given.
    pub example: Option<DefaultValue>,
    pub unit: &'static str,
    pub doc: &'static str,
    pub invalidates: Invalidates,
    pub slider: Slider,
    /// A check beyond the type's, with its message (photons that would not fit in memory).
    pub check: Option<ValueCheck>,
}

const fn base(
    key: &'static str,
    label: &'static str,
    ty: ParamType,
    default: DefaultValue,
) -> Spec {
    Spec {
        key,
        label,
        ty,
        default,
        required: false,
        fresh: None,
        example: None,
        unit: "",
        doc: "",
        invalidates: Invalidates::Always(Stage::Scene),
        slider: Slider { min: f64::MIN, max: f64::MAX, speed: 0.01 },
        check: None,
    }
}

impl Spec {
    pub const fn float(key: &'static str, label: &'static str, default: f32, range: Range) -> Spec {
        base(key, label, ParamType::Float(range), DefaultValue::Float(default))
    }

    pub const fn int(
        key: &'static str,
        label: &'static str,
        default: u64,
        min: u64,
        max: u64,
    ) -> Spec {
        let mut s = base(key, label, ParamType::Int { min, max }, DefaultValue::Int(default));
        s.slider = Slider { min: min as f64, max: max as f64, speed: 1.0 };
        s
    }

    pub const fn color(key: &'static str, label: &'static str, default: [f32; 3]) -> Spec {
        base(key, label, ParamType::Color, DefaultValue::Triple(default))
    }

    pub const fn radiance(key: &'static str, label: &'static str, default: [f32; 3]) -> Spec {
        let mut s = base(key, label, ParamType::Radiance, DefaultValue::Triple(default));
        s.slider = Slider { min: 0.0, max: f64::MAX, speed: 0.1 };
        s
    }

    pub const fn point(key: &'static str, label: &'static str, default: [f32; 3]) -> Spec {
        base(key, label, ParamType::Point, DefaultValue::Triple(default))
    }

    pub const fn direction(key: &'static str, label: &'static str, default: [f32; 3]) -> Spec {
        base(key, label, ParamType::Direction, DefaultValue::Triple(default))
    }

    pub const fn bool(key: &'static str, label: &'static str, default: bool) -> Spec {
        base(key, label, ParamType::Bool, DefaultValue::Bool(default))
    }

    pub const fn file(key: &'static str, label: &'static str) -> Spec {
        base(key, label, ParamType::File, DefaultValue::NoFile)
    }

    pub const fn choice(
        key: &'static str,
        label: &'static str,
        default: &'static str,
        names: &'static [&'static str],
    ) -> Spec {
        base(key, label, ParamType::Choice(names), DefaultValue::Choice(default))
    }

    pub const fn coefficients(key: &'static str, label: &'static str, default: [f64; 10]) -> Spec {
        base(key, label, ParamType::Coefficients, DefaultValue::Coefficients(default))
    }

    pub const fn clip(key: &'static str, label: &'static str) -> Spec {
        base(key, label, ParamType::Clip, DefaultValue::NoClip)
    }

    pub const fn doc(mut self, doc: &'static str) -> Spec {
        self.doc = doc;
        self
    }

    pub const fn unit(mut self, unit: &'static str) -> Spec {
        self.unit = unit;
        self
    }

    /// Absent by default (the kind's check decides what its absence means); `example` is
    /// what an editor sets when it is given.
    pub const fn optional(mut self, example: DefaultValue) -> Spec {
        self.default = DefaultValue::Unset;
        self.example = Some(example);
        self
    }

    /// What an editor's fresh thing takes, where that is not the default.
    pub const fn fresh(mut self, fresh: DefaultValue) -> Spec {
        self.fresh = Some(fresh);
        self
    }

    pub const fn required(mut self) -> Spec {
        self.required = true;
        self
    }

    pub const fn invalidates(mut self, stage: Stage) -> Spec {
        self.invalidates = Invalidates::Always(stage);
        self
    }

    pub const fn invalidates_by(mut self, rule: fn(&Value, &Value) -> Stage) -> Spec {
        self.invalidates = Invalidates::Depends(rule);
        self
    }

    /// The editor's range and drag speed.
    pub const fn slider(mut self, min: f64, max: f64, speed: f64) -> Spec {
        self.slider = Slider { min, max, speed };
        self
    }

    pub const fn check(mut self, check: ValueCheck) -> Spec {
        self.check = Some(check);
        self
    }

    /// What changing this parameter from `old` to `new` invalidates.
    pub fn stage_of_edit(&self, old: &Value, new: &Value) -> Stage {
        if old == new {
            return Stage::Nothing;
        }
        match self.invalidates {
            Invalidates::Always(s) => s,
            Invalidates::Depends(rule) => rule(old, new),
        }
    }

    /// The type as the key tables name it.
    pub fn ty_text(&self) -> String {
        match self.ty {
            ParamType::Float(Range::Finite) => "float".into(),
            ParamType::Float(Range::Positive) => "float > 0".into(),
            ParamType::Float(Range::NonNegative) => "float >= 0".into(),
            ParamType::Float(Range::AboveUpTo(lo, hi)) => format!("float in ({lo}, {hi}]"),
            ParamType::Int { min, max } if max >= u32::MAX as u64 => format!("integer >= {min}"),
            ParamType::Int { min, max } => format!("integer in [{min}, {max}]"),
            ParamType::Color => "RGB >= 0".into(),
            ParamType::Radiance => "RGB >= 0".into(),
            ParamType::Point => "[x, y, z]".into(),
            ParamType::Direction => "[x, y, z] != 0".into(),
            ParamType::Bool => "bool".into(),
            ParamType::File => "file".into(),
            ParamType::Choice(names) => {
                names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(" \\| ")
            }
            ParamType::Coefficients => "table a..j".into(),
            ParamType::Clip => "table min, max".into(),
        }
    }
}
