//! The `[render]` table's keys: those every integrator reads ([`COMMON`], typed in
//! [`RenderSettings`]), the `integrator` key naming one of the registry's kinds, and each
//! integrator's own, declared in its description and gathered here.

use super::limits::MAX_DEPTH_LIMIT;
use super::{IntegratorKind, RenderSettings, SamplerKind};
use crate::core::describe::{Kind, Params, Range, Spec, Stage, Value};

/// The settings every integrator reads.
pub static COMMON: &[Spec] = &[
    Spec::int("max_depth", "Max depth", 10, 1, MAX_DEPTH_LIMIT as u64)
        .invalidates(Stage::Photons)
        .doc("longest light path, in bounces"),
    Spec::int("samples", "Samples", 16, 1, u32::MAX as u64)
        .slider(1.0, 100_000.0, 1.0)
        .invalidates(Stage::Nothing)
        .doc("samples per pixel: the command line's budget and the app's optional stop"),
    Spec::float("aa_threshold", "AA threshold", 0.5, Range::NonNegative)
        .slider(0.0, 2.0, 0.01)
        .invalidates(Stage::Aa)
        .doc("mean colour distance to the neighbours above which a pixel gets four more samples"),
    Spec::color("background", "Background", [0.0; 3])
        .invalidates(Stage::Scene)
        .doc("radiance of rays that leave the scene: a constant environment light"),
    Spec::int("seed", "Seed", 1, 0, i64::MAX as u64)
        .invalidates(Stage::Photons)
        .doc("seed of every random stream"),
    Spec::choice("sampler", "Sampler", "sobol", SamplerKind::NAMES)
        .invalidates(Stage::Photons)
        .doc("Owen-scrambled Sobol or independent numbers"),
    Spec::bool("adaptive", "Adaptive sampling", true)
        .invalidates(Stage::Nothing)
        .doc("passes sample where the estimated error is (with a time budget, in the app, or to a noise target)"),
    Spec::float("noise", "Noise target", 0.0, Range::NonNegative)
        .slider(0.0, 0.2, 0.001)
        .check(at_most_one)
        .invalidates(Stage::Nothing)
        .doc("stop when the estimated relative error (the root of relMSE) falls to this; 0: off"),
];

/// A relative error above 1 is no target.
fn at_most_one(v: &Value) -> Result<(), String> {
    match v {
        Value::Float(x) if *x > 1.0 => {
            Err(format!("{x} is a relative error above 1 (100%); at most 1, 0 for no target"))
        }
        _ => Ok(()),
    }
}

/// The key naming the integrator, with the invalidation its change brings.
pub const INTEGRATOR_KEY: &str = "integrator";
pub const INTEGRATOR_EDIT: Stage = Stage::Photons;

/// Every integrator's own settings, each key once (integrators that share a key, as
/// photon mapping and SPPM share `photons`, read the one value).
pub fn integrator_specs() -> impl Iterator<Item = &'static Spec> + Clone {
    IntegratorKind::all().iter().enumerate().flat_map(|(i, k)| {
        k.description().params.iter().filter(move |s| {
            // Only the first integrator to declare a key lists it.
            !IntegratorKind::all()[..i].iter().any(|e| e.description().spec(s.key).is_some())
        })
    })
}

impl RenderSettings {
    /// The common settings as parameters (what the file, the checks and the edit rule read).
    pub fn common(&self) -> Params {
        let mut p = Params::default();
        p.insert("max_depth", Value::Int(self.max_depth.into()));
        p.insert("samples", Value::Int(self.samples.into()));
        p.insert("aa_threshold", Value::Float(self.aa_threshold));
        p.insert("background", Value::Triple(self.background));
        p.insert("seed", Value::Int(self.seed));
        p.insert("sampler", Value::Choice(self.sampler.name()));
        p.insert("adaptive", Value::Bool(self.adaptive));
        p.insert("noise", Value::Float(self.noise));
        p
    }

    /// Takes the common settings from `p` (already checked against [`COMMON`]).
    pub fn set_common(&mut self, p: &Params) {
        self.max_depth = p.u32("max_depth");
        self.samples = p.u32("samples");
        self.aa_threshold = p.f32("aa_threshold");
        self.background = p.triple("background");
        self.seed = p.u64("seed");
        self.sampler = SamplerKind::parse(p.choice("sampler")).expect("a sampler of NAMES");
        self.adaptive = p.bool("adaptive");
        self.noise = p.f32("noise");
    }

    /// The chosen integrator's own settings.
    pub fn own_specs(&self) -> &'static [Spec] {
        self.integrator.description().params
    }

    /// What going from `self` to `new` invalidates, by the specs: the common settings, the
    /// integrator, and the settings of the integrator in use (another's do nothing).
    pub fn edit_stage(&self, new: &RenderSettings) -> Stage {
        if self.integrator != new.integrator {
            return INTEGRATOR_EDIT;
        }
        let (a, b) = (self.common(), new.common());
        let common = COMMON.iter().map(|s| (s, &a, &b));
        let own = self.own_specs().iter().map(|s| (s, &self.params, &new.params));
        common
            .chain(own)
            .map(|(s, a, b)| {
                let (x, y) = (a.get(s.key), b.get(s.key));
                match (x, y) {
                    (Some(x), Some(y)) => s.stage_of_edit(x, y),
                    _ => Stage::Image,
                }
            })
            .min()
            .unwrap_or(Stage::Nothing)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrators that share a key read one value: they must agree on what it is.
    #[test]
    fn integrators_sharing_a_key_agree_on_its_type_default_and_edit() {
        for a in IntegratorKind::all() {
            for b in IntegratorKind::all() {
                for s in a.description().params {
                    let Some(t) = b.description().spec(s.key) else { continue };
                    assert_eq!(s.ty, t.ty, "{} in {a:?} and {b:?}", s.key);
                    assert_eq!(s.default, t.default, "{} in {a:?} and {b:?}", s.key);
                    assert_eq!(format!("{:?}", s.invalidates), format!("{:?}", t.invalidates));
                }
            }
        }
        let keys: Vec<&str> = integrator_specs().map(|s| s.key).collect();
        let mut dedup = keys.clone();
        dedup.sort();
        dedup.dedup();
        assert_eq!(keys.len(), dedup.len(), "each key once: {keys:?}");
        for s in COMMON {
            assert!(!keys.contains(&s.key), "{} is common and an integrator's", s.key);
        }
    }

    #[test]
    fn defaults_are_the_documented_ones() {
        let r = RenderSettings::default();
        assert_eq!((r.max_depth, r.samples, r.seed, r.aa_threshold), (10, 16, 1, 0.5));
        assert_eq!(r.integrator, IntegratorKind::Photon);
        assert_eq!(r.params.u64("photons"), 200_000);
    }
}
